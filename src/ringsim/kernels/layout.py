"""Column layouts of the raw sums and of the diagnostic counters, each defined once.

Every index used by a kernel to write a raw sum, and the name under which the
datasets publish that column, live here:

- ``loc[zone, LOC_*]``: frame-end samples of particle quantities
  (:mod:`ringsim.kernels.sampling`);
- ``coll[zone, COLL_*]``: sums over impacts, binned by the contact midpoint
  (:mod:`ringsim.kernels.frame`);
- ``diag[DIAG_*]``: run diagnostics accumulated by the engine.

A block of k columns starting at index ``X`` is named in :data:`LOC_COLUMNS` /
:data:`COLL_COLUMNS` in the same order as the kernels fill it.
"""

from __future__ import annotations

# ---- local (frame-end) sums: loc[zone, :] ---------------------------------------------
LOC_COUNT = 0  # number of particle samples
LOC_AREA = 1  # sum of pi r_i^2 (for the zone optical depth)
LOC_C = 2  # 3 columns: sum c_x, c_y, c_z
LOC_CC = 5  # 6 columns: sum c_x c_x, c_y c_y, c_z c_z, c_x c_y, c_x c_z, c_y c_z
LOC_C2C = 11  # 3 columns: sum |c|^2 c_x, |c|^2 c_y, |c|^2 c_z
LOC_Z = 14  # sum z
LOC_Z2 = 15  # sum z^2
LOC_MASS = 16  # sum m_i / mean mass (mass-weighted counts)
LOC_ZCZ = 17  # sum z c_z (exchange of kinetic and vertical potential energy)
LOC_Z2CX = 18  # sum z^2 c_x (radial transport of vertical potential energy)
N_LOC = 19

LOC_COLUMNS = [
    "count",
    "area",
    "c_x",
    "c_y",
    "c_z",
    "cc_xx",
    "cc_yy",
    "cc_zz",
    "cc_xy",
    "cc_xz",
    "cc_yz",
    "c2c_x",
    "c2c_y",
    "c2c_z",
    "z",
    "z2",
    "mass",
    "z_cz",
    "z2_cx",
]

# ---- collisional sums: coll[zone, :] ---------------------------------------------------
COLL_IMPACTS = 0
COLL_PNL = 1  # 9 columns: sum R_a dv2_b (a, b in x, y, z; row-major)
COLL_ELOSS = 10  # sum of the energy lost per unit mean mass
COLL_QNL = 11  # 3 columns: sum R_a dE^s_2 (transported energy)
COLL_EPS = 14  # sum of eps_n (mean restitution coefficient)
N_COLL = 15

COLL_COLUMNS = [
    "impacts",
    "pnl_xx",
    "pnl_xy",
    "pnl_xz",
    "pnl_yx",
    "pnl_yy",
    "pnl_yz",
    "pnl_zx",
    "pnl_zy",
    "pnl_zz",
    "e_loss",
    "qnl_x",
    "qnl_y",
    "qnl_z",
    "eps_sum",
]

# ---- diagnostic counters: diag[:] ------------------------------------------------------
DIAG_OVERLAP_PAIRS = 0  # pairs found overlapping at frame starts
DIAG_MAX_OVERLAP = 1  # deepest of those overlaps [r]
DIAG_IMPACTS = 2  # impacts
DIAG_STALE = 3  # popped events whose partner had changed orbit (re-predicted)
DIAG_ROOT_ITER = 4  # root-finder steps, rejections included
DIAG_RECHECK = 5  # events where the root finder stopped short of contact
DIAG_EXTENSIONS = 6  # neighbour-list extensions after impacts
DIAG_PREDICTIONS = 7  # per-particle re-predictions in the event loop
DIAG_MAX_IMPACT_DEPTH = 8  # deepest overlap at an impact [r]
DIAG_SPLITS = 9  # frames split in two (particles too fast for the box)
DIAG_TC_ELASTIC = 10  # impacts made elastic by the contact-time (TC) model
N_DIAG = 11

DIAG_NAMES = [
    "overlap_pairs",
    "max_overlap_depth_frames",
    "n_impacts",
    "stale_events",
    "root_iterations",
    "rechecks",
    "list_extensions",
    "predictions",
    "max_impact_depth",
    "frame_splits",
    "tc_elastic_impacts",
]

assert len(LOC_COLUMNS) == N_LOC
assert len(COLL_COLUMNS) == N_COLL
assert len(DIAG_NAMES) == N_DIAG
