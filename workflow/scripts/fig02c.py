"""Fig. 2c: radial perturbation profiles over one orbital period, no self-gravity.

The large-box run with the enhanced vertical frequency (Omega_z/Omega = 3.6 in the paper)
after ~100 orbits: zone profiles of tau, the local vertical thickness H = sqrt(6 <z^2>),
the radial velocity v_x and the shear-corrected azimuthal velocity v_y + (3/2) Omega x,
for every 0.05-orbit collection interval of the last orbit of the run (thin grey), the
first one thick solid and the last one thick dashed, as in the paper. (Panels 2a and 2b,
the self-gravitating runs, are ``fig02ab.py``.)

    python workflow/scripts/fig02c.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out fig02c.pdf --out fig02c.png RUN.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, finish, fmt_grid, setup_matplotlib  # noqa: E402

PANELS = [
    ("tau_zone", r"$\tau$"),
    ("H_zone", r"$H = \sqrt{6\langle z^2\rangle}$ [$r$]"),
    ("vx_zone", r"$v_x$ [$r\Omega$]"),
    ("vy_zone", r"$v_y + \frac{3}{2}\Omega x$ [$r\Omega$]"),
]


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    args = parser.parse_args(argv)
    if len(args.inputs) != 1:
        parser.error("give exactly one ringsim overstability run file")
    with xr.open_dataset(args.inputs[0]) as ds:
        ds = ds.load()
    prov = Provenance(args, [ds])
    fig = figure(ds)
    finish(fig, prov, args.out, rect=(0, 0.05, 1, 1))
    print(f"wrote {', '.join(args.out)}")
    return 0


def figure(ds):
    """Fig. 2c of one overstability run dataset (zone profiles over its last orbit)."""
    t = ds["t"].values
    t_end = float(t.max())
    last = np.nonzero(t > t_end - 1.0 + 1e-9)[0]
    x = ds["x_zone"].values
    plt = setup_matplotlib()
    fig, axes = plt.subplots(4, 1, figsize=(6.0, 8.0), sharex=True)
    for ax, (name, label) in zip(axes, PANELS, strict=True):
        prof = ds[name].values
        for i in last[1:-1]:
            ax.plot(x, prof[i], color="0.75", lw=0.5)
        ax.plot(x, prof[last[0]], "k-", lw=1.6, label=f"$t$ = {t[last[0]]:.2f} orbits")
        ax.plot(x, prof[last[-1]], "k--", lw=1.6, label=f"$t$ = {t[last[-1]]:.2f} orbits")
        ax.set_ylabel(label)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel(r"radial position $x$  [$r$]")
    axes[0].set_title(
        rf"(c) no self-gravity, $\Omega_z/\Omega$ = {fmt_grid(float(ds['omegaz']))}, "
        rf"$\tau$ = {float(ds['tau']):.3g}, $L_x \times L_y$ = {ds.attrs['lx']:g} $r$ $\times$ "
        f"{ds.attrs['ly']:g} $r$: one orbit after {t[last[0]]:.0f} orbits",
        fontsize=8,
    )
    return fig


if __name__ == "__main__":
    raise SystemExit(main())
