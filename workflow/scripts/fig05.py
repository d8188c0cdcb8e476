"""Fig. 5: onset of overstability in self-gravitating patches against tau and v_c/v_B.

One panel per v_c/v_B of the Bridges law: the whole-box rms radial velocity (one-orbit
means, mm/s) after the seed for each optical depth tau at the same internal density;
the legend gives the onset decision of ``ringsim onset`` (rms v_x growing by more than
three standard errors over the second half) for each tau.

    python workflow/scripts/fig05.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out fig05.pdf --out fig05.png ANALYSIS.nc ...
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, finish, setup_matplotlib  # noqa: E402
from _overstability import load_analyses, plain_log_ticks  # noqa: E402


def vc_ratio(d) -> float:
    return float(json.loads(d.attrs["source_config"])["run"]["box"]["vc_ratio"])


def figure(runs):
    groups: dict[float, list] = {}
    for d in runs:
        groups.setdefault(vc_ratio(d), []).append(d)
    plt = setup_matplotlib()
    fig, axes = plt.subplots(1, len(groups), figsize=(3.4 * len(groups), 3.6), squeeze=False)
    for ax, vc in zip(axes[0], sorted(groups), strict=True):
        for i, d in enumerate(sorted(groups[vc], key=lambda d: float(d["tau"]))):
            v_unit = float(d["radius_m"]) * float(d["omega_s"]) * 1e3
            ax.plot(
                d["orbit"].values,
                d["rms_vx_orbit"].values * v_unit,
                color=f"C{i}",
                lw=1.1,
                label=rf"$\tau$ = {float(d['tau']):.2f}"
                + (" growing" if int(d["growing"]) else " not growing"),
            )
        ax.set_yscale("log")
        plain_log_ticks(ax)
        ax.set_xlabel("time after the seed [orbits]")
        ax.set_title(rf"$v_c/v_B$ = {vc:g}", fontsize=8)
        ax.legend(fontsize=6.5)
    axes[0, 0].set_ylabel(r"rms $\langle v_x^2\rangle^{1/2}$ [mm s$^{-1}$]")
    d0 = runs[0]
    fig.suptitle(
        rf"Onset with self-gravity: $\rho$ = {float(d0['rho']):g} kg m$^{{-3}}$, "
        rf"$L_x \times L_y$ = {float(d0['lx_m']):.0f} m $\times$ {float(d0['ly_m']):.0f} m "
        rf"(at $\tau$ = {float(d0['tau']):.2f}; the box scales with $\lambda_{{cr}}$)",
        fontsize=8,
    )
    return fig


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    args = parser.parse_args(argv)
    runs = load_analyses(args.inputs)
    prov = Provenance(args, runs)
    fig = figure(runs)
    finish(fig, prov, args.out, rect=(0, 0.06, 1, 0.94))
    print(f"wrote {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
