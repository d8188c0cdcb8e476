"""Regression against a stored small baseline (tests/data/baseline_steady.json).

The dynamics is chaotic, so after many impacts roundoff differences (another CPU,
another compiler) grow to O(1) in individual trajectories: the long-run scalars are
compared with a statistical tolerance, the first 0.05 orbit exactly. The baseline's
settings are given explicitly (not taken from the defaults): the first interval was
stored with 200 frames per orbit (RunConfig's default then), the steady scalars with
100 (run_steady's default then and now).
"""

import json
from pathlib import Path

import pytest

from ringsim.config import BoxConfig, RunConfig
from ringsim.engine import Simulation
from ringsim.experiments.steady import run_steady

BASELINE = json.loads((Path(__file__).parent / "data" / "baseline_steady.json").read_text())


def test_first_interval_reproduces_the_baseline_exactly():
    sim = Simulation(
        RunConfig(box=BoxConfig(omegaz=3.6, tau=0.5, n=300), seed=7, frames_per_orbit=200)
    )
    sim.run_intervals(1)
    assert sim.n_impacts == BASELINE["impacts_first_interval"]


def test_steady_scalars_match_the_baseline():
    ds = run_steady(3.6, 0.5, 300, 3.0, 1.0, seed=7, frames_per_orbit=100, block_orbits=1.0)
    for name in ["T", "p", "nu", "wc_over_omega", "gamma_sim", "pl_over_p", "c1", "c2", "c3"]:
        assert float(ds[name]) == pytest.approx(BASELINE[name], rel=0.03), name
