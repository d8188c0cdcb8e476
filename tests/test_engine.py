"""Engine-level tests: no overlaps, conservation, box-origin and frame-length
independence, exact restart, determinism, input validation."""

import math

import numpy as np
import pytest

from ringsim.config import BoxConfig, RunConfig
from ringsim.engine import Simulation, initial_state
from ringsim.kernels.boundary import wrap_state
from ringsim.kernels.frame import N_COLL, N_DIAG, Box, Lists, advance_frame
from ringsim.kernels.layout import COLL_EPS, DIAG_IMPACTS, DIAG_SPLITS, DIAG_TC_ELASTIC


def make(tau=1.0, omegaz=3.6, n=300, seed=1, fpo=100, **kw):
    return RunConfig(
        box=BoxConfig(omegaz=omegaz, tau=tau, n=n, **kw), seed=seed, frames_per_orbit=fpo
    )


def settled(cfg, intervals=40):
    sim = Simulation(cfg)
    sim.run_intervals(intervals)
    return sim


def all_pair_min_gap(sim):
    """Smallest surface gap over all pairs, images included (brute force)."""
    x = sim.state[:, :3]
    best = math.inf
    for n in (-1, 0, 1):
        img = x.copy()
        img[:, 0] += n * sim.lx
        img[:, 1] -= n * sim.offset
        d = img[None, :, :] - x[:, None, :]
        d[..., 1] -= sim.ly * np.floor(d[..., 1] / sim.ly + 0.5)
        r = np.sqrt((d**2).sum(axis=-1))
        if n == 0:
            np.fill_diagonal(r, np.inf)
        best = min(best, float(r.min()) - 2.0)
    return best


@pytest.mark.parametrize("omegaz,tau", [(3.6, 2.0), (1.0, 1.0), (3.6, 5.0)])
def test_no_overlaps_and_no_missed_impacts(omegaz, tau):
    sim = settled(make(tau=tau, omegaz=omegaz, n=250), intervals=60)
    assert sim.n_impacts > 1000
    assert sim.diag[0] == 0  # pairs found overlapping at any frame start
    assert sim.max_overlap_depth < 1e-9
    assert all_pair_min_gap(sim) > -1e-9


def test_frame_conserves_momentum_and_canonical_y_momentum():
    sim = settled(make(tau=1.5), intervals=20)
    ref = sim.state.copy()
    before = ref.copy()
    coll = np.zeros((20, N_COLL))
    diag = np.zeros(N_DIAG)
    h = sim.cfg.frame_length
    status = advance_frame(
        ref,
        sim.radius,
        sim.mass,
        Box(sim.lx, sim.ly, sim.offset, 3.6),
        2 * h,
        sim.law_id,
        sim.law_params,
        sim.last_impact.copy(),
        Lists(sim._nb, sim._nbimg, sim._nbcount),
        coll,
        diag,
        sim._work,
    )
    assert status == 0
    assert diag[2] > 100
    # free flight conserves sum (v_y + 2x) exactly; impacts conserve momentum:
    # over a frame (no wrapping) the sum must not change
    py0 = np.sum(before[:, 4] + 2 * before[:, 0])
    py1 = np.sum(ref[:, 4] + 2 * ref[:, 0])
    assert abs(py1 - py0) < 1e-9 * len(ref)
    # and the same frame without impacts would change nothing else: x-momentum obeys
    # d/dt sum(u) = sum(2 v + 3 x), compare with the free-flight prediction
    from ringsim.kernels.hill import propagate

    free = np.array([propagate(*s, 2 * h, 3.6) for s in before])
    assert abs(np.sum(ref[:, 3]) - np.sum(free[:, 3])) < 1e-9 * len(ref)


def test_energy_balance_and_table_values_short_run():
    sim = settled(make(tau=0.5, omegaz=3.6, n=400), intervals=20 * 6)
    from ringsim.measure import steady_state

    res = steady_state(
        np.array(sim.loc), np.array(sim.coll), 400, sim.tau, 2 * math.pi / 20, 20 * 2, 20
    )
    gamma, nu = res["gamma_sim"][0], res["nu"][0]
    assert abs(gamma / (2.25 * sim.tau * nu) - 1.0) < 0.02
    assert abs(res["wc_over_omega"][0] / 4.53 - 1.0) < 0.05  # Table I, Omega_z = 3.6


def shifted_copy(cfg, a, b):
    """Initial state translated by (a, b): x -> x + a (with the shear boost), y -> y + b."""
    state, radius, mass = initial_state(cfg)
    s2 = state.copy()
    s2[:, 0] += a
    s2[:, 4] -= 1.5 * a
    s2[:, 1] += b
    return state, s2, radius, mass


def test_results_independent_of_box_origin():
    cfg = make(tau=1.0, n=300)
    state, s2, radius, mass = shifted_copy(cfg, 7.3, -4.1)
    sim_a = Simulation(cfg, state, radius, mass)
    sim_b = Simulation(cfg, s2, radius, mass)
    frames = 12  # short: the dynamics is chaotic, roundoff grows exponentially
    for _ in range(frames):
        sim_a.step_frame()
        sim_b.step_frame()
    assert sim_a.n_impacts == sim_b.n_impacts > 50
    t = sim_a.time
    # map b back: undo the translation, which has drifted with the shear flow
    back = sim_b.state_by_id()
    back[:, 0] -= 7.3
    back[:, 1] -= -4.1 - 1.5 * 7.3 * t
    back[:, 4] += 1.5 * 7.3
    wrap_state(back, sim_a.lx, sim_a.ly, sim_a.offset)
    d = back - sim_a.state_by_id()
    d[:, 1] -= sim_a.ly * np.round(d[:, 1] / sim_a.ly)
    assert np.max(np.abs(d)) < 1e-8


def test_frame_length_does_not_change_the_trajectory():
    cfg_a = make(tau=1.0, n=300, fpo=40)
    cfg_b = make(tau=1.0, n=300, fpo=200)
    a = Simulation(cfg_a)
    b = Simulation(cfg_b, *initial_state(cfg_a))
    a.run_intervals(2)  # 0.1 orbit
    b.run_intervals(2)
    assert a.n_impacts == b.n_impacts > 100
    # contacts are located to 1e-10 r; chaos amplifies that, a mis-timed impact would not
    assert np.max(np.abs(a.state_by_id() - b.state_by_id())) < 1e-6


@pytest.mark.parametrize(
    "kw",
    [{}, {"law": "constant", "epsilon": 0.1, "contact_time": 0.05}],
    ids=["bridges", "constant+tc"],
)
def test_exact_restart_is_bit_identical(tmp_path, kw):
    from ringsim.io import load_checkpoint, save_checkpoint

    cfg = make(tau=1.0, n=200, **kw)
    full = Simulation(cfg)
    full.run_intervals(30)
    part = Simulation(cfg)
    part.run_intervals(13)
    save_checkpoint(tmp_path / "c.npz", part.snapshot(), {"cfg": cfg.to_dict()})
    del part
    arrays, meta = load_checkpoint(tmp_path / "c.npz")
    resumed = Simulation.from_snapshot(cfg, arrays)
    resumed.run_intervals(17)
    assert np.array_equal(full.state, resumed.state)
    assert np.array_equal(np.array(full.loc), np.array(resumed.loc))
    assert np.array_equal(np.array(full.coll), np.array(resumed.coll))
    assert np.array_equal(full.diag, resumed.diag)
    assert np.array_equal(full.last_impact, resumed.last_impact)
    assert np.array_equal(full.energy, resumed.energy) and len(full.energy) == 30


def test_contact_time_model_makes_repeated_impacts_elastic():
    """TC model: an impact is elastic iff a partner had an impact less than t_c before."""
    cfg = make(tau=1.5, n=300, law="constant", epsilon=0.1, contact_time=0.05)
    sim = settled(cfg, 20)
    n_imp = sim.diag[DIAG_IMPACTS]
    n_tc = sim.diag[DIAG_TC_ELASTIC]
    assert 0 < n_tc < n_imp
    # the kernels record eps_n per impact: exactly 0.1 for the others, 1 for these
    eps_sum = sum(float(c[:, COLL_EPS].sum()) for c in sim.coll)
    assert eps_sum == pytest.approx(0.1 * (n_imp - n_tc) + n_tc, rel=1e-12)
    # last impact times: within the run, at or before now
    seen = np.isfinite(sim.last_impact)
    assert seen.sum() > 250
    assert np.all(sim.last_impact[seen] <= 0.0)
    assert np.all(sim.last_impact[seen] > -sim.time)
    # without t_c, nothing is made elastic
    off = settled(make(tau=1.5, n=300), 5)
    assert off.diag[DIAG_TC_ELASTIC] == 0


def test_contact_time_longer_than_the_run_leaves_one_dissipative_impact_each():
    """With t_c beyond the run, only impacts of two particles without any earlier impact
    dissipate: each particle takes part in at most one, so there are at most N/2."""
    cfg = make(tau=1.0, n=300, law="constant", epsilon=0.1, contact_time=1e6)
    sim = settled(cfg, 10)
    dissipative = sim.diag[DIAG_IMPACTS] - sim.diag[DIAG_TC_ELASTIC]
    assert sim.diag[DIAG_IMPACTS] > 2000
    assert 0 < dissipative <= 150


def test_determinism_for_a_seed():
    a = settled(make(seed=4, n=200), 10)
    b = settled(make(seed=4, n=200), 10)
    c = settled(make(seed=5, n=200), 10)
    assert np.array_equal(a.state, b.state)
    assert not np.array_equal(a.state, c.state)


def test_nan_stops_the_run():
    sim = Simulation(make(n=200))
    sim.state[3, 3] = np.nan
    with pytest.raises(FloatingPointError, match="non-finite"):
        sim.step_frame()
    sim = Simulation(make(n=200))
    sim.state[3, 3] = np.nan
    with pytest.raises(FloatingPointError, match="non-finite"):
        sim.run_intervals(1)  # the one-call path of runs without external forces


def _frame_by_frame(sim, frames):
    for _ in range(frames):
        sim.step_frame()


@pytest.mark.parametrize("capacity,hot", [(24, 0.0), (3, 0.0), (24, 400.0)])
def test_one_kernel_call_per_interval_is_the_frame_by_frame_loop(capacity, hot):
    """run_intervals without external forces runs the frames of an interval in one kernel
    call (kernels.frame.run_frames); it must give the frame-by-frame loop bit for bit,
    also when a frame has to be redone with longer lists (capacity 3) or in halves (a
    particle too fast for the frame, hot)."""
    runs = []
    for one_call in (True, False):
        sim = Simulation(make(tau=1.0, n=300))
        sim._capacity = capacity
        sim._alloc_lists()
        sim.state[7, 3] += hot  # r Omega: several box sides per frame
        if one_call:
            sim.run_intervals(3)
        else:
            _frame_by_frame(sim, 3 * sim.cfg.frames_per_interval)
        runs.append(sim)
    a, b = runs
    assert a.n_impacts > 500
    assert np.array_equal(a.state, b.state)
    assert np.array_equal(a.diag, b.diag)
    assert a.offset == b.offset and a.frame == b.frame
    assert a.samples == b.samples
    for x, y in zip(a.loc + a.coll, b.loc + b.coll, strict=True):
        assert np.array_equal(x, y)
    if capacity < 24:
        assert a._capacity > capacity  # the lists had to grow
    if hot:
        assert a.diag[DIAG_SPLITS] > 0  # and a frame was split


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"tau": 0.0}, "tau must be > 0, got 0.0"),
        ({"tau": -1.0}, "tau must be > 0, got -1.0"),
        ({"omegaz": 0.5}, r"omegaz \(Omega_z/Omega\) must be >= 1, got 0.5"),
        ({"law": "foo"}, "unknown law 'foo'"),
        ({"n": 20, "tau": 5.0}, "n = 20 is too small for tau = 5.0"),
        ({"vc_ratio": -1.0}, "vc_ratio must be > 0, got -1.0"),
    ],
)
def test_bad_box_configs_are_rejected(kwargs, match):
    with pytest.raises(ValueError, match=match):
        BoxConfig(**kwargs)


def test_bad_run_configs_are_rejected():
    with pytest.raises(ValueError, match="frames_per_orbit must be"):
        RunConfig(box=BoxConfig(), frames_per_orbit=30)
    with pytest.raises(ValueError, match="seed must be >= 0"):
        RunConfig(box=BoxConfig(), seed=-3)


def test_centre_of_mass_modes_are_absent_and_stay_absent():
    """Impacts conserve momentum, so the centre-of-mass epicycle and vertical oscillation
    are exact invariants: the initial state has none and the run must keep it so."""
    sim = settled(make(tau=1.0, n=300), intervals=40)
    c = sim.state[:, 3:].copy()
    c[:, 1] += 1.5 * sim.state[:, 0]
    assert np.max(np.abs(c.mean(axis=0))) < 1e-10
    assert abs(sim.state[:, 2].mean()) < 1e-10


@pytest.mark.parametrize(("n", "tau"), [(400, 1.0), (10_000, 1.5)])
def test_prefetching_does_not_change_the_trajectory(monkeypatch, n, tau):
    """The event loop's prefetch hints (on by default from PREFETCH_MIN_N particles) are
    hints only: with and without them every particle ends bit for bit the same."""
    import ringsim.engine as engine
    from ringsim.kernels.frame import PREFETCH_MIN_N, frame_work

    assert (n >= PREFETCH_MIN_N) == frame_work(n, 4).prefetch
    cfg = RunConfig(box=BoxConfig(omegaz=3.6, tau=tau, n=n), seed=4, frames_per_orbit=100)
    runs = {}
    for on in (False, True):
        monkeypatch.setattr(
            engine, "frame_work", lambda *a, on=on, **kw: frame_work(*a, prefetch=on, **kw)
        )
        sim = Simulation(cfg)
        assert sim._work.prefetch is on
        sim.run_intervals(2 if n > 1000 else 20)
        runs[on] = sim
    assert runs[True].n_impacts == runs[False].n_impacts > 0
    np.testing.assert_array_equal(runs[True].state_by_id(), runs[False].state_by_id())


def test_prefetch_row_is_a_hint_that_reads_nothing_wrong():
    """prefetch_row compiles for 1-D, 2-D and strided rows, in kernels without numba's
    runtime, and leaves every value as it was."""
    from ringsim.kernels.jit import no_refcount
    from ringsim.kernels.prefetch import prefetch_row

    @no_refcount
    def touch(a2, a1, idx):
        for i in idx:
            prefetch_row(a2, i)
            prefetch_row(a2[:, 5], i)
            prefetch_row(a1, i)
        return a2.sum() + a1.sum()

    rng = np.random.default_rng(0)
    a2 = rng.normal(size=(50, 6))
    a1 = np.arange(50, dtype=np.int8)
    before = (a2.copy(), a1.copy())
    assert touch(a2, a1, rng.permutation(50)) == a2.sum() + a1.sum()
    np.testing.assert_array_equal(a2, before[0])
    np.testing.assert_array_equal(a1, before[1])


@pytest.mark.parametrize(("tau", "omegaz"), [(0.5, 3.6), (1.0, 3.6), (1.5, 1.0)])
def test_random_energy_budget_closes(tau, omegaz):
    """E(b) - E(a-1) = shear work (local + nonlocal) + kick work - dissipation
    (ringsim.energy) in a layer settling from its hot start, where every term is large:
    only the sampled local term is not exact, so the residual is tiny; dropping any
    one term would leave at least 5 % of the dissipation open."""
    from ringsim.energy import energy_budget

    cfg = RunConfig(box=BoxConfig(omegaz=omegaz, tau=tau, n=400), seed=3, frames_per_orbit=100)
    sim = Simulation(cfg)
    sim.run_intervals(40)
    b = energy_budget(sim, 1)
    assert b["kick_work"] == 0.0 and b["intervals"] == 39
    assert abs(b["relative_residual"]) < 5e-3, b
    for term in ("energy_change", "shear_work_local", "shear_work_nonlocal"):
        assert abs(b[term]) > 0.05 * b["dissipation"], (term, b)
    with pytest.raises(ValueError, match="intervals"):
        energy_budget(sim, 0)


def test_kick_work_enters_the_energy_budget_exactly():
    """An external force (kicks at frame boundaries) changes the random energy by exactly
    the recorded kick work: a restoring radial and vertical pull with a heating term
    closes the budget as well as the force-free run does."""
    from ringsim.energy import energy_budget

    rng = np.random.default_rng(7)

    def acceleration(t, state):
        push = 8.0 * rng.normal(size=(state.shape[0], 3))  # random heating
        return push - 0.05 * state[:, :3] * np.array([1.0, 0.0, 1.0])

    cfg = RunConfig(box=BoxConfig(omegaz=3.6, tau=1.0, n=400), seed=5, frames_per_orbit=100)
    sim = Simulation(cfg, acceleration=acceleration)
    sim.run_intervals(30)
    b = energy_budget(sim, 2)
    assert b["kick_work"] > 0.05 * b["dissipation"], b
    assert abs(b["relative_residual"]) < 5e-3, b
    # the kick work is what closes it
    assert abs((b["residual"] + b["kick_work"]) / b["dissipation"]) > 0.05


def test_energy_budget_after_resuming_an_older_checkpoint():
    """A checkpoint written before the energy budget existed resumes (exactly), with the
    budget unknown (NaN) over intervals before the resume and exact after it."""
    from ringsim.energy import energy_budget

    rng = np.random.default_rng(2)
    cfg = make(tau=1.0, n=200)

    def acceleration(t, state):
        return 4.0 * rng.normal(size=(state.shape[0], 3))

    sim = Simulation(cfg, acceleration=acceleration)
    sim.run_intervals(6)
    snap = {
        k: v for k, v in sim.snapshot().items() if k not in ("energy", "kick_work", "kick_work_at")
    }
    resumed = Simulation.from_snapshot(cfg, snap, acceleration=acceleration)
    resumed.run_intervals(20)
    assert np.all(np.isnan(resumed.energy[:6])) and np.all(np.isfinite(resumed.energy[6:]))
    assert math.isnan(energy_budget(resumed, 3)["relative_residual"])
    after = energy_budget(resumed, 7)
    assert after["kick_work"] > 0.05 * after["dissipation"]
    assert abs(after["relative_residual"]) < 5e-3, after
