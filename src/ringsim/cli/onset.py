"""``ringsim onset``: analyse one large-box run (:mod:`ringsim.overstability_analysis`)."""

from __future__ import annotations

from pathlib import Path

from ringsim.cli.formatting import add_command
from ringsim.io import read_netcdf, write_netcdf
from ringsim.overstability_analysis import analysis_dataset
from ringsim.provenance import provenance

SUMMARY = "analyse a large-box overstability run: growth rates, frequencies, onset"
DESCRIPTION = (
    "Read a ringsim overstability file and write a small netCDF summary: growth "
    "rate and e-folding time of |A_k| per k in an early window (5-50 orbits after "
    "the seed) and over the second half of the run, the Lomb peak frequency per k "
    "(first 20 orbits), orbit means of |A_k| and rms v_x, the dominant k per orbit "
    "and the onset decision (rms v_x growing by more than 3 standard errors over the "
    "second half)."
)


def register(sub) -> None:
    p = add_command(sub, "onset", SUMMARY, DESCRIPTION, _main)
    p.add_argument("run", help="ringsim overstability output (netCDF)")
    p.add_argument("--out", required=True, help="analysis netCDF (written atomically)")
    p.add_argument("--lomb-orbits", type=float, default=20.0, help="orbits for the Lomb fit")


def _main(args) -> int:
    if not Path(args.run).is_file():
        raise FileNotFoundError(f"run file not found: {args.run}")
    ds = read_netcdf(args.run)
    out = analysis_dataset(ds, t_lomb=args.lomb_orbits)
    out.attrs.update(provenance({"analysed": str(args.run)}, int(ds["seed"])))
    write_netcdf(out, args.out)
    k_dom = int(out["dominant_k_orbit"].values[-1])
    print(
        f"[ringsim] {args.run}: tau = {float(out['tau']):.3g}, omegaz = "
        f"{float(out['omegaz']):g}: {'GROWING' if int(out['growing']) else 'not growing'} "
        f"(rms rate {float(out['rms_rate']):+.4f} +- {float(out['rms_rate_err']):.4f} Omega), "
        f"dominant k at the end = {k_dom} -> {args.out}"
    )
    return 0
