"""figures/selfgravity_summary.csv: one row per self-gravitating run.

Columns: rho [kg m^-3], radius [m], n, tau, vc_ratio, gravity (full | vertical | cut),
size_distribution, epsilon_law, lx and ly [m], orbits (after the seed), lambda_cr [m],
Q_T (last orbit), growing (the onset decision of ``ringsim onset``), dominant_k (at the
end), dominant_lambda_m, growth_rate [Omega] (fastest-growing k, early window, of
|A_k|), frequency [Omega] (Lomb peak of the dominant k) and mode_growth (the dominant
k's largest orbit-mean |A_k| over its mean in the first 5 orbits after the seed: a wave
that grew and saturated early, which the onset test reads as "not growing", shows here;
blank for a run under two orbits,
:func:`ringsim.overstability_analysis.mode_amplification`); then the wake analysis of the
final snapshot (:func:`ringsim.wakes.wake_analysis`, wavelengths 0.3-3 lambda_cr):
wake_lambda_m and wake_pitch_deg of the strongest non-axisymmetric mode, whether it
trails, and the power ratio of non-axisymmetric to axisymmetric modes; the orientation
of the density autocorrelation's central ridge (:func:`ringsim.wakes.autocorrelation_pitch`,
lags within lambda_cr / 2): acf_pitch_deg, acf_trailing and acf_axis_ratio (its elongation;
near 1 the angle means nothing). The ridge follows whatever structure dominates, so it is
near 0 deg where axisymmetric waves do and takes the wakes' angle where they do, without
the strongest mode's restriction to the box's lattice of wavevectors; and the momentum
diagnostic net_force_max = max |sum m a| / sum m |a| of the gravity (blank if not stored).

    python workflow/scripts/selfgravity_summary.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out summary.csv \\
        --runs RUN.nc ... --analyses ANALYSIS.nc ...
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, write_csv_table  # noqa: E402

from ringsim.kernels.boundary import SHEAR_RATE  # noqa: E402
from ringsim.kernels.restitution import engine_to_physical_vc  # noqa: E402
from ringsim.overstability_analysis import mode_amplification  # noqa: E402
from ringsim.wakes import autocorrelation_pitch, wake_analysis  # noqa: E402

COLUMNS = [
    "rho",
    "radius",
    "n",
    "tau",
    "vc_ratio",
    "gravity",
    "size_distribution",
    "epsilon_law",
    "lx",
    "ly",
    "orbits",
    "lambda_cr",
    "Q_T",
    "growing",
    "dominant_k",
    "dominant_lambda_m",
    "growth_rate",
    "frequency",
    "mode_growth",
    "wake_lambda_m",
    "wake_pitch_deg",
    "wake_trailing",
    "nonaxisymmetric_ratio",
    "acf_pitch_deg",
    "acf_trailing",
    "acf_axis_ratio",
    "net_force_max",
]


def physical_vc_ratio(run: xr.Dataset, box: dict) -> float:
    """v_c / v_B in physical units (the engine's ratio is for a 1 m length unit)."""
    if "vc_ratio_physical" in run:
        return float(run["vc_ratio_physical"])
    return engine_to_physical_vc(box["vc_ratio"], float(run["radius_m"]), float(run["omega_s"]))


def final_offset(run: xr.Dataset, config: dict) -> float:
    """Shear offset of the final snapshot [r] (stored, or from the run's length)."""
    if "offset_final" in run:
        return float(run["offset_final"])
    lx, ly = float(run["lx"]), float(run["ly"])
    t = 2.0 * np.pi * (float(config["relax"]) + float(config["orbits"]))
    return (SHEAR_RATE * lx * t) % ly


def wakes(run: xr.Dataset, config: dict) -> tuple[dict, dict]:
    """The strongest-mode and the autocorrelation analyses of the final snapshot."""
    r = float(run["radius_m"])
    radius = run["radius_final"].values if "radius_final" in run else np.ones(run["x_final"].size)
    snapshot = (
        run["x_final"].values * r,
        run["y_final"].values * r,
        radius**3,
        float(run["lx_m"]),
        float(run["ly_m"]),
        final_offset(run, config) * r,
        float(run["lambda_cr_m"]),
    )
    return wake_analysis(*snapshot), autocorrelation_pitch(*snapshot)


def row(run: xr.Dataset, analysis: xr.Dataset) -> dict:
    """The summary row of one run and its onset analysis."""
    config = json.loads(run.attrs["config"])
    box = config["run"]["box"]
    k = int(analysis["dominant_k_orbit"].values[-1])
    j = int(np.nonzero(analysis["k"].values == k)[0][0])
    law = box["law"]
    w, acf = wakes(run, config)
    return {
        "rho": float(run["rho"]),
        "radius": float(run["radius_m"]),
        "n": int(run["n"]),
        "tau": float(run["tau"]),
        "vc_ratio": physical_vc_ratio(run, box) if law != "constant" else "",
        "gravity": run.attrs["gravity"],
        "size_distribution": run.attrs.get("size_distribution", "identical"),
        "epsilon_law": law if law != "constant" else f"constant {box['epsilon']:g}",
        "lx": float(run["lx_m"]),
        "ly": float(run["ly_m"]),
        "orbits": float(run["orbits"]),
        "lambda_cr": float(run["lambda_cr_m"]),
        "Q_T": float(analysis["Q_T_end"]),
        "growing": bool(int(analysis["growing"])),
        "dominant_k": k,
        "dominant_lambda_m": float(run["lx_m"]) / k,
        "growth_rate": float(analysis["rate_early"].values[j]),
        "frequency": float(analysis["frequency"].values[j]),
        "mode_growth": mode_amplification(analysis["amp_orbit"].values, j)["factor"],
        "wake_lambda_m": w["wavelength_m"],
        "wake_pitch_deg": w["pitch_deg"],
        "wake_trailing": bool(w["trailing"]),
        "nonaxisymmetric_ratio": w["nonaxisymmetric_ratio"],
        "acf_pitch_deg": acf["pitch_deg"],
        "acf_trailing": bool(acf["trailing"]),
        "acf_axis_ratio": acf["axis_ratio"],
        "net_force_max": float(run["gravity_net_force_max"])
        if "gravity_net_force_max" in run
        else "",
    }


def _fmt(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}" if np.isfinite(value) else ""
    return str(value)


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", nargs="+", required=True, help="ringsim selfgravity files")
    parser.add_argument("--analyses", nargs="+", required=True, help="their onset analyses")
    parser.add_argument("--out", required=True, help="summary CSV")
    parser.add_argument("--config", default="(unknown)")
    parser.add_argument("--label", default="")
    quality = parser.add_mutually_exclusive_group()
    quality.add_argument("--paper-quality", dest="paper_quality", action="store_true")
    quality.add_argument("--not-paper-quality", dest="paper_quality", action="store_false")
    args = parser.parse_args(argv)
    if len(args.runs) != len(args.analyses):
        parser.error("--runs and --analyses must pair up one to one")
    args.inputs = [*args.runs, *args.analyses]
    pairs = []
    for rp, ap in zip(args.runs, args.analyses, strict=True):
        with xr.open_dataset(rp) as r, xr.open_dataset(ap) as a:
            pairs.append((r.load(), a.load()))
    prov = Provenance(args, [r for r, _ in pairs])
    rows = sorted(
        (row(r, a) for r, a in pairs),
        key=lambda x: (
            x["gravity"],
            x["size_distribution"],
            x["rho"],
            x["tau"],
            str(x["vc_ratio"]),
        ),
    )
    write_csv_table(
        args.out,
        "Self-gravitating runs: one row per run (docs §6.2)",
        prov,
        COLUMNS,
        ([_fmt(r[c]) for c in COLUMNS] for r in rows),
    )
    print(f"wrote {args.out} ({len(rows)} runs)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
