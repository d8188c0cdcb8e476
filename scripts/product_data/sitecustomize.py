"""Dump the plotted data of every saved matplotlib figure (for scripts/compare_products.py).

Put this folder on PYTHONPATH and set RINGSIM_FIGURE_DATA=1: every ``Figure.savefig(path)``
also writes ``path.data.json`` (``_common.save``'s temporary name mapped to the final
one) with, per axes, the data of its lines, collections, patches, images and texts, the
limits, scales and axis labels. Figure-level texts (the provenance footer) are left out.
Nothing happens without the variable.
"""

from __future__ import annotations

import json
import os
import re

if os.environ.get("RINGSIM_FIGURE_DATA"):
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np
    from matplotlib.figure import Figure

    def _arr(a):
        a = np.ma.filled(np.ma.asarray(a, dtype=float), np.nan)
        return [None if not np.isfinite(v) else float(v) for v in a.ravel()]

    def _axes_data(ax) -> dict:
        out = {"lines": [], "collections": [], "patches": [], "images": [], "texts": []}
        for line in ax.get_lines():
            out["lines"].append({"x": _arr(line.get_xdata()), "y": _arr(line.get_ydata())})
        for coll in ax.collections:
            item = {"offsets": _arr(coll.get_offsets())}
            if hasattr(coll, "get_segments"):
                item["segments"] = [_arr(s) for s in coll.get_segments()]
            elif hasattr(coll, "get_paths"):
                item["paths"] = [_arr(p.vertices) for p in coll.get_paths()]
            arr = coll.get_array()
            if arr is not None:
                item["array"] = _arr(arr)
            out["collections"].append(item)
        for patch in ax.patches:
            out["patches"].append(
                _arr(patch.get_path().transformed(patch.get_patch_transform()).vertices)
            )
        for im in ax.images:
            out["images"].append(_arr(im.get_array()))
        for text in ax.texts:
            out["texts"].append(text.get_text())
        out["xlim"] = _arr(ax.get_xlim())
        out["ylim"] = _arr(ax.get_ylim())
        out["xscale"], out["yscale"] = ax.get_xscale(), ax.get_yscale()
        out["labels"] = [ax.get_xlabel(), ax.get_ylabel(), ax.get_title()]
        return out

    _savefig = Figure.savefig

    def savefig(self, fname, *args, **kwargs):
        result = _savefig(self, fname, *args, **kwargs)
        if isinstance(fname, (str, os.PathLike)):
            data = {"axes": [_axes_data(ax) for ax in self.axes]}
            head, name = os.path.split(os.fspath(fname))
            # _common.save writes ".NAME.tmp.EXT" and renames it: name the data after NAME.EXT
            m = re.fullmatch(r"\.(.*)\.tmp(\.\w+)", name)
            if m:
                name = m.group(1) + m.group(2)
            with open(os.path.join(head, f"{name}.data.json"), "w") as fh:
                json.dump(data, fh)
        return result

    Figure.savefig = savefig
