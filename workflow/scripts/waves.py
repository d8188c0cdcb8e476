"""Animation of the overstable axisymmetric waves of a large-box run (waves.gif).

From a ``ringsim overstability --snapshots EVERY`` run: each frame shows the top view of
the box (every particle at its x, y, coloured by its radial velocity v_x) above the
radial profile of the zone-mean radial velocity v_x(x) (the run's 0.05-orbit interval
nearest the snapshot, with the particles' own v_x as dots), on a common x axis. The
frame title gives the time since the seed; the footer the config, label and commits.
Writes a GIF (Pillow) and, with ``--out-html``, a page holding it (the form in which
Snakemake's report shows an animation).
"""

from __future__ import annotations

import base64
import html
import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _common as common  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = common.base_parser(__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output GIF")
    parser.add_argument("--out-html", help="HTML page holding the GIF (for the report)")
    parser.add_argument("--fps", type=float, default=8.0, help="frames per second")
    parser.add_argument("--dpi", type=float, default=90.0, help="resolution of the frames")
    parser.add_argument("--max-frames", type=int, default=120, help="at most this many frames")
    args = parser.parse_args(argv)
    common.setup_matplotlib()
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    (run,) = args.inputs
    ds = xr.open_dataset(run)
    if "snap_x" not in ds:
        raise SystemExit(f"{run} has no snapshots (run ringsim overstability with --snapshots)")
    prov = common.Provenance(args, [ds])
    lx, ly = float(ds["lx"]), float(ds["ly"])
    t_snap = ds["snap_t"].values
    step = max(1, int(np.ceil(t_snap.size / args.max_frames)))
    frames = np.arange(0, t_snap.size, step)
    x = ds["snap_x"].values
    y = ds["snap_y"].values
    vx = ds["snap_vx"].values
    t_int = ds["t"].values
    x_zone = ds["x_zone"].values
    vx_zone = ds["vx_zone"].values
    vmax = float(np.nanmax(np.abs(vx_zone[t_int > 0]))) if np.any(t_int > 0) else 1.0
    vmax = max(vmax, 1e-3) * 1.2
    vscale = float(np.nanpercentile(np.abs(vx), 95)) or 1.0

    aspect = min(0.5, max(ly / lx, 0.04))
    fig, (top, prof) = plt.subplots(
        2, 1, figsize=(8.0, 4.6), sharex=True, gridspec_kw={"height_ratios": [1.4, 2.0]}
    )
    scat = top.scatter(x[0], y[0], c=vx[0], s=4, cmap="coolwarm", vmin=-vscale, vmax=vscale)
    top.set_xlim(-lx / 2, lx / 2)
    top.set_ylim(-ly / 2, ly / 2)
    top.set_ylabel("y [r]")
    if aspect * lx >= ly:
        top.set_aspect("auto")
    (line,) = prof.plot(x_zone, vx_zone[0], color="k", lw=1.5, label="zone mean v_x")
    dots = prof.scatter(x[0], vx[0], s=1, color="0.6", alpha=0.5, label="particles")
    prof.axhline(0.0, color="0.8", lw=0.8)
    prof.set_ylim(-vmax, vmax)
    prof.set_xlabel("x [r]")
    prof.set_ylabel("v_x [r Omega]")
    prof.legend(loc="upper right", fontsize=8)
    title = fig.suptitle("")
    common.finish(fig, prov, [], rect=(0, 0.06, 1, 0.95))
    fig.colorbar(scat, ax=[top, prof], label="particle v_x [r Omega]", pad=0.01, fraction=0.03)

    def draw(j: int):
        i = frames[j]
        k = int(np.argmin(np.abs(t_int - t_snap[i])))
        scat.set_offsets(np.column_stack([x[i], y[i]]))
        scat.set_array(vx[i])
        line.set_ydata(vx_zone[k])
        dots.set_offsets(np.column_stack([x[i], vx[i]]))
        title.set_text(
            f"Omega_z/Omega = {float(ds['omegaz']):g}, tau = {float(ds['tau']):.3g}, "
            f"L_x = {lx:g} r: t = {t_snap[i]:.2f} orbits after the seed"
        )
        return scat, line, dots, title

    anim = FuncAnimation(fig, draw, frames=len(frames), blit=False)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.stem}.tmp{out.suffix}")
    anim.save(tmp, writer=PillowWriter(fps=args.fps), dpi=args.dpi)
    tmp.replace(out)
    print(f"wrote {out}: {len(frames)} frames, {out.stat().st_size / 1e6:.1f} MB")
    if args.out_html:
        data = base64.b64encode(out.read_bytes()).decode()
        page = Path(args.out_html)
        page.parent.mkdir(parents=True, exist_ok=True)
        caption = html.escape(" | ".join(prov.lines()[:2]))
        page.write_text(
            "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>waves</title></head>"
            "<body style='margin:0;background:#fff'>"
            f"<img id='waves' alt='overstable waves' style='max-width:100%' "
            f"src='data:image/gif;base64,{data}'>"
            f"<p style='font:12px sans-serif'>{caption}</p></body></html>\n"
        )
        print(f"wrote {page}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
