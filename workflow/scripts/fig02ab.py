"""Figs. 2a/2b: radial profiles over one orbital period in self-gravitating patches.

For the run with full self-gravity (a) and the run with only its vertical component
F_z (b), at the same density: zone profiles of tau, the local vertical thickness
H = sqrt(6 <z^2>), v_x and v_y + (3/2) Omega x for every 0.05-orbit interval of the
last orbit (thin grey), the first one thick solid and the last one thick dashed, as in
Fig. 2c (``fig02c.py``, whose panels this figure shares). Lengths in m, velocities in
mm/s.

    python workflow/scripts/fig02ab.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out fig02ab.pdf --out fig02ab.png \\
        FULL_RUN.nc VERTICAL_RUN.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, finish, setup_matplotlib  # noqa: E402
from fig02c import PANELS  # noqa: E402

#: unit of each panel: "length" (r -> m), "velocity" (r Omega -> mm/s) or None
UNITS = {"tau_zone": None, "H_zone": "length", "vx_zone": "velocity", "vy_zone": "velocity"}
LABELS = {
    "tau_zone": r"$\tau$",
    "H_zone": r"$H = \sqrt{6\langle z^2\rangle}$ [m]",
    "vx_zone": r"$v_x$ [mm s$^{-1}$]",
    "vy_zone": r"$v_y + \frac{3}{2}\Omega x$ [mm s$^{-1}$]",
}


def figure(runs: list[xr.Dataset]):
    plt = setup_matplotlib()
    fig, axes = plt.subplots(4, len(runs), figsize=(4.2 * len(runs), 8.0), squeeze=False)
    for j, ds in enumerate(runs):
        r = float(ds["radius_m"])
        scale = {None: 1.0, "length": r, "velocity": r * float(ds["omega_s"]) * 1e3}
        t = ds["t"].values
        last = np.nonzero(t > float(t.max()) - 1.0 + 1e-9)[0]
        x = ds["x_zone"].values * r
        for i, (name, _) in enumerate(PANELS):
            ax = axes[i, j]
            prof = ds[name].values * scale[UNITS[name]]
            for n in last[1:-1]:
                ax.plot(x, prof[n], color="0.75", lw=0.5)
            ax.plot(x, prof[last[0]], "k-", lw=1.4, label=f"$t$ = {t[last[0]]:.2f} orbits")
            ax.plot(x, prof[last[-1]], "k--", lw=1.4, label=f"$t$ = {t[last[-1]]:.2f} orbits")
            if j == 0:
                ax.set_ylabel(LABELS[name])
            if i < len(PANELS) - 1:
                ax.tick_params(labelbottom=False)
        axes[-1, j].set_xlabel(r"radial position $x$ [m]")
        letter = "ab"[j] if j < 2 else str(j)
        what = "full self-gravity" if ds.attrs["gravity"] == "full" else r"only $F_z$"
        axes[0, j].set_title(
            rf"({letter}) {what}, $\rho$ = {float(ds['rho']):g} kg m$^{{-3}}$, "
            rf"$\tau$ = {float(ds['tau']):.2f}: one orbit after {t[last[0]]:.0f} orbits",
            fontsize=8,
        )
        axes[0, j].legend(fontsize=6.5, loc="upper right")
    return fig


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    args = parser.parse_args(argv)
    runs = []
    for p in args.inputs:
        with xr.open_dataset(p) as ds:
            runs.append(ds.load())
    order = {"full": 0, "vertical": 1, "cut": 2}
    runs.sort(key=lambda d: order.get(d.attrs.get("gravity", ""), 3))
    prov = Provenance(args, runs)
    fig = figure(runs)
    finish(fig, prov, args.out, rect=(0, 0.05, 1, 1))
    print(f"wrote {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
