"""Fig. 5: onset of overstability in self-gravitating patches (tau, v_c/v_B, sizes).

Top row, one panel per v_c/v_B of the Bridges law (physical v_B = 0.077 mm/s): the
whole-box rms radial velocity (one-orbit means, mm/s) after the seed for each optical
depth tau of identical particles at the same internal density; the legend gives the
onset decision of ``ringsim onset`` (rms v_x growing by more than three standard errors
over the second half). Bottom row, one panel per impact law of the runs with a power-law
size distribution: the rms v_x of each of six logarithmic size bins (thin, from the
run's snapshots every half orbit; small particles are the fastest) and of the whole
box (black, one-orbit means).

    python workflow/scripts/fig05.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out fig05.pdf --out fig05.png \\
        ANALYSIS.nc ... [--runs RUN.nc ...]

``--runs`` gives the ``ringsim selfgravity`` files of the analyses (any order; only
those of size-distribution runs are read).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, finish, load_datasets, setup_matplotlib  # noqa: E402
from _overstability import load_analyses, plain_log_ticks  # noqa: E402

from ringsim.kernels.restitution import engine_to_physical_vc  # noqa: E402


def law_label(d) -> str:
    """'v_c/v_B = 1' (Bridges, physical) or 'eps_n = 0.1' (constant) of a dataset."""
    box = json.loads(d.attrs["source_config"] if "source_config" in d.attrs else d.attrs["config"])
    box = box["run"]["box"]
    if box["law"] == "constant":
        return rf"$\varepsilon_n$ = {box['epsilon']:g}"
    if "vc_ratio_physical" in d:
        vc = float(d["vc_ratio_physical"])
    else:
        vc = engine_to_physical_vc(box["vc_ratio"], float(d["radius_m"]), float(d["omega_s"]))
    return rf"$v_c/v_B$ = {vc:.3g}"


def box_label(d) -> str:
    """'5 x 2 lambda_cr': the run's box in units of its lambda_cr."""
    lam = float(d["lambda_cr_m"])
    return rf"{float(d['lx_m']) / lam:.3g} $\times$ {float(d['ly_m']) / lam:.3g} $\lambda_{{cr}}$"


def is_sized(d) -> bool:
    return d.attrs.get("size_distribution", "identical") != "identical"


def figure(analyses, runs=()):
    """Fig. 5 of the onset analyses (and the size-distribution run files)."""
    mono = [d for d in analyses if not is_sized(d)]
    sized = [d for d in analyses if is_sized(d)]
    run_of = {Path(r.encoding.get("source", "")).name: r for r in runs}
    groups: dict[str, list] = {}
    for d in mono:
        groups.setdefault(law_label(d), []).append(d)
    ncol = max(len(groups), len(sized), 1)
    nrow = 1 + (1 if sized else 0)
    plt = setup_matplotlib()
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.4 * ncol, 3.4 * nrow), squeeze=False)
    for ax in axes.flat:
        ax.set_visible(False)
    order = sorted(groups, key=lambda g: float(g.split("=")[-1]))
    for ax, law in zip(axes[0], order, strict=False):
        ax.set_visible(True)
        for i, d in enumerate(sorted(groups[law], key=lambda d: float(d["tau"]))):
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
        boxes = sorted({box_label(d) for d in groups[law]})
        ax.set_title(f"identical particles, {law}\nbox {', '.join(boxes)}", fontsize=8)
        ax.legend(fontsize=6.5)
    if groups:
        axes[0, 0].set_ylabel(r"rms $\langle v_x^2\rangle^{1/2}$ [mm s$^{-1}$]")
    for ax, d in zip(axes[-1], sized, strict=False):
        ax.set_visible(True)
        v_unit = float(d["radius_m"]) * float(d["omega_s"]) * 1e3
        run = run_of.get(Path(d.attrs["path"]).name)
        if run is not None and "rms_vx_size_bin" in run:
            edges = run["size_edges_m"].values
            colours = plt.cm.viridis(np.linspace(0.0, 0.9, edges.size - 1))
            for b in range(edges.size - 1):
                ax.plot(
                    run["snap_t"].values,
                    run["rms_vx_size_bin"].values[:, b] * 1e3,
                    color=colours[b],
                    lw=0.8,
                    label=f"{edges[b]:.2g}-{edges[b + 1]:.2g} m",
                )
        ax.plot(
            d["orbit"].values,
            d["rms_vx_orbit"].values * v_unit,
            color="k",
            lw=1.4,
            label="all" + (" (growing)" if int(d["growing"]) else " (not growing)"),
        )
        ax.set_yscale("log")
        plain_log_ticks(ax)
        ax.set_xlabel("time after the seed [orbits]")
        ax.set_title(
            f"{d.attrs['size_distribution']}, {law_label(d)}\n"
            rf"$\tau$ = {float(d['tau']):.2f}, box {box_label(d)}",
            fontsize=8,
        )
    spare = len(sized) < ncol  # an empty slot in the bottom row takes the size-bin legend
    for ax in axes[-1, : len(sized)] if sized else ():
        handles, labels = ax.get_legend_handles_labels()
        if spare:
            ax.legend(handles[-1:], labels[-1:], fontsize=6.5)  # the whole box only
        else:
            ax.legend(fontsize=6, ncol=2)
    if sized and spare:
        handles, labels = axes[-1, 0].get_legend_handles_labels()
        key = axes[-1, len(sized)]
        key.set_visible(True)
        key.axis("off")
        key.legend(
            handles[:-1], labels[:-1], title="size bin (particle radius)", loc="center left",
            fontsize=7, title_fontsize=7, frameon=False,
        )  # fmt: skip
    if sized:
        axes[-1, 0].set_ylabel(r"rms $v_x$ per size bin [mm s$^{-1}$]")
    d0 = analyses[0]
    fig.suptitle(
        rf"Onset with self-gravity: $\rho$ = {float(d0['rho']):g} kg m$^{{-3}}$"
        "\n"
        r"(boxes in units of $\lambda_{cr}$, which follows $\sigma$, which follows $\tau$)",
        fontsize=8,
    )
    return fig


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    parser.add_argument(
        "--runs", nargs="*", default=[], help="ringsim selfgravity files of the analyses"
    )
    args = parser.parse_args(argv)
    analyses = load_analyses(args.inputs)
    runs = load_datasets(args.runs)
    for r, p in zip(runs, args.runs, strict=True):
        r.encoding["source"] = str(p)
    prov = Provenance(args, analyses)
    finish(figure(analyses, runs), prov, args.out, rect=(0, 0.05, 1, 0.95))
    print(f"wrote {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
