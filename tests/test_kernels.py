"""Unit tests of the Numba kernels: orbit, kicks, impacts, restitution, prediction, heap."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ringsim.kernels.boundary import advance_offset, image_shift, minimal_image, wrap_state
from ringsim.kernels.heap import heap_build, heap_update
from ringsim.kernels.hill import acceleration_bound, kick_reference_shift, propagate
from ringsim.kernels.impact import resolve_impact
from ringsim.kernels.predict import predict_contact_time
from ringsim.kernels.restitution import V_BRIDGES, law_parameters, restitution_coefficient


def hill_rhs(omegaz):
    def rhs(t, s):
        x, y, z, u, v, w = s
        return [u, v, w, 2 * v + 3 * x, -2 * u, -(omegaz**2) * z]

    return rhs


@pytest.mark.parametrize("omegaz", [1.0, 2.0, 3.6])
def test_closed_form_orbit_matches_numerical_integration(omegaz):
    rng = np.random.default_rng(3)
    for _ in range(5):
        s0 = rng.normal(scale=[5, 5, 2, 2, 2, 2])
        for t in (1e-4, 0.37, 2.0, 25.0):
            ref = solve_ivp(hill_rhs(omegaz), (0, t), s0, method="DOP853", rtol=1e-12, atol=1e-12)
            got = np.array(propagate(*s0, t, omegaz))
            assert np.allclose(got, ref.y[:, -1], rtol=0, atol=1e-8 * (1 + t)), (
                t,
                got,
                ref.y[:, -1],
            )


def test_propagation_composes_and_reverses():
    s0 = np.array([1.3, -0.4, 0.7, 0.2, -2.1, 0.5])
    a = np.array(propagate(*propagate(*s0, 0.3, 3.6), 0.45, 3.6))
    b = np.array(propagate(*s0, 0.75, 3.6))
    assert np.allclose(a, b, atol=1e-13)
    back = np.array(propagate(*propagate(*s0, 0.2, 3.6), -0.2, 3.6))
    assert np.allclose(back, s0, atol=1e-13)


def test_kick_reference_shift_equals_velocity_change_at_time_s():
    ref = np.array([0.5, 1.0, -0.3, 0.1, -0.9, 0.4])
    dv = np.array([0.3, -0.2, 0.05])
    s = 0.021
    shifted = ref + np.array(kick_reference_shift(*dv, s, 3.6))
    a = np.array(propagate(*shifted, s, 3.6))
    b = np.array(propagate(*ref, s, 3.6))
    b[3:] += dv
    assert np.allclose(a, b, atol=1e-14)


def test_acceleration_bound_holds_along_orbit():
    rng = np.random.default_rng(5)
    for _ in range(20):
        s0 = rng.normal(scale=[3, 3, 3, 2, 2, 2])
        amax = acceleration_bound(s0[0], s0[3], s0[4], s0[2], s0[5], 3.6)
        for t in np.linspace(0, 10, 200):
            x, y, z, u, v, w = propagate(*s0, t, 3.6)
            acc = math.sqrt((2 * v + 3 * x) ** 2 + (2 * u) ** 2 + (3.6**2 * z) ** 2)
            assert acc <= amax * (1 + 1e-12)


def test_image_geometry_and_wrapping():
    lx, ly = 30.0, 20.0
    off = advance_offset(0.0, lx, ly, 1.0)
    assert math.isclose(off, (1.5 * lx) % ly)
    dx, dy, dv = image_shift(1, lx, off)
    assert (dx, dy, dv) == (lx, -off, -1.5 * lx)
    assert minimal_image(11.0, ly) == -9.0
    state = np.array([[15.5, 3.0, 0.0, 0.1, -1.5 * 15.5, 0.0], [-15.2, -9.9, 1.0, 0.0, 22.8, 0.0]])
    orig = state.copy()
    wrap_state(state, lx, ly, off)
    assert np.all(np.abs(state[:, 0]) <= lx / 2) and np.all(np.abs(state[:, 1]) <= ly / 2)
    # the wrapped particle is the n = -1 image of the original: same random velocity
    assert math.isclose(state[0, 4] + 1.5 * state[0, 0], orig[0, 4] + 1.5 * orig[0, 0])
    assert math.isclose(minimal_image(state[0, 1] - (orig[0, 1] + off), ly), 0.0, abs_tol=1e-12)


@pytest.mark.parametrize("m1,m2", [(1.0, 1.0), (1.0, 8.0)])
def test_impact_conserves_momentum_and_applies_restitution(m1, m2):
    rng = np.random.default_rng(7)
    for _ in range(20):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        v1, v2 = rng.normal(size=3), rng.normal(size=3)
        g = v2 - v1
        gn = g @ n
        if gn > 0:
            n, gn = -n, -gn
        eps = rng.uniform(0.1, 1.0)
        out = resolve_impact(*n, gn, eps, m1, m2)
        dv1, dv2, eloss = np.array(out[:3]), np.array(out[3:6]), out[6]
        assert np.allclose(m1 * dv1 + m2 * dv2, 0.0, atol=1e-14)
        g2 = (v2 + dv2) - (v1 + dv1)
        assert math.isclose(g2 @ n, -eps * gn, rel_tol=1e-12)
        assert np.allclose(g2 - (g2 @ n) * n, g - gn * n, atol=1e-13)  # frictionless
        e_before = 0.5 * (m1 * v1 @ v1 + m2 * v2 @ v2)
        e_after = 0.5 * (m1 * (v1 + dv1) @ (v1 + dv1) + m2 * (v2 + dv2) @ (v2 + dv2))
        mu = m1 * m2 / (m1 + m2)
        assert math.isclose(e_before - e_after, mu * eloss, rel_tol=1e-9, abs_tol=1e-14)


def test_restitution_laws():
    law, p = law_parameters("bridges", vc_ratio=2.0)
    vc = 2.0 * V_BRIDGES
    assert math.isclose(V_BRIDGES, 0.3959, rel_tol=1e-3)
    assert restitution_coefficient(law, p, 0.5 * vc, 0.0) == 1.0
    assert math.isclose(restitution_coefficient(law, p, 4 * vc, 0.0), 4**-0.234)
    law, p = law_parameters("constant", epsilon=0.25)
    assert restitution_coefficient(law, p, 3.0, 1.0) == 0.25
    assert restitution_coefficient(law, p, 1e-12, 1.0) == 0.25  # no floor by default
    law, p = law_parameters("constant", epsilon=0.25, v_elastic=0.04)
    assert restitution_coefficient(law, p, 0.05, 1.0) == 0.25
    assert restitution_coefficient(law, p, 0.03, 1.0) == 1.0  # elastic below v_elastic
    law, p = law_parameters("bridges_x", vc_ratio=1.0, amplitude=0.2, lx=40.0)
    v = 3.0
    e0 = restitution_coefficient(law, p, v, 0.0)  # v_c = 1.2 v_B at x = 0
    e1 = restitution_coefficient(law, p, v, 20.0)  # v_c = 0.8 v_B at the edge
    assert math.isclose(e0, (v / (1.2 * V_BRIDGES)) ** -0.234)
    assert math.isclose(e1, (v / (0.8 * V_BRIDGES)) ** -0.234)
    with pytest.raises(ValueError, match="unknown restitution law 'foo'"):
        law_parameters("foo")


def _first_contact_bruteforce(rel, sigma, s_max, omegaz, steps=200000):
    # dense sampling of the closed-form separation (docs §1), vectorised
    t = np.linspace(0.0, s_max, steps)
    x0, y0, z0, u0, v0, w0 = rel
    x = 4 * x0 + 2 * v0 + u0 * np.sin(t) - (3 * x0 + 2 * v0) * np.cos(t)
    y = y0 - 2 * u0 + 2 * u0 * np.cos(t) + (6 * x0 + 4 * v0) * np.sin(t) - (6 * x0 + 3 * v0) * t
    z = z0 * np.cos(omegaz * t) + w0 / omegaz * np.sin(omegaz * t)
    d = np.sqrt(x * x + y * y + z * z)
    ts = t
    hit = np.nonzero(d <= sigma)[0]
    return ts[hit[0]] if hit.size else math.inf


def test_predicted_contact_is_the_first_contact():
    rng = np.random.default_rng(11)
    diag = np.zeros(9)
    found = 0
    for _ in range(300):
        rel = np.concatenate([rng.normal(scale=[2.5, 2.5, 1.5]), rng.normal(scale=2.0, size=3)])
        d0 = np.linalg.norm(rel[:3])
        if d0 <= 2.0:
            continue
        s_max = 0.5
        t = predict_contact_time(*rel, 2.0, 0.0, s_max, 1.0, 0.0, 1.0, 0.0, 3.6, diag)
        ref = _first_contact_bruteforce(rel, 2.0, s_max, 3.6, steps=20001)
        if math.isinf(ref):
            # no sampled contact: the predictor may only find a grazing one
            if not math.isinf(t):
                d = np.linalg.norm(propagate(*rel, t, 3.6)[:3])
                assert abs(d - 2.0) < 1e-8
            continue
        found += 1
        assert t <= ref + 1e-12  # never steps past a contact
        assert ref - t < s_max / 20000 + 1e-9
        d = np.linalg.norm(propagate(*rel, t, 3.6)[:3])
        assert 2.0 - 1e-12 <= d < 2.0 + 1e-9
    assert found > 10


def test_receding_pair_curving_back_is_found():
    # two particles side by side at contact, separating slowly vertically while the
    # vertical tide pulls them back together: the contact must be found again
    rel = np.array([0.0, 0.0, 2.0 + 1e-12, 0.0, 0.0, 0.05])
    diag = np.zeros(9)
    t = predict_contact_time(*rel, 2.0, 0.0, 5.0, 1.0, 0.0, 1.0, 0.0, 3.6, diag)
    # z(t) = 2 cos(wt) + (0.05/w) sin(wt) returns to 2 at t = 2 atan(0.05 / (2 w)) / w
    w = 3.6
    expected = 2 * math.atan2(0.05 / w, 2.0) / w
    assert math.isclose(t, expected, rel_tol=1e-6)


def test_heap_orders_events():
    rng = np.random.default_rng(2)
    key = rng.uniform(size=200)
    key[::7] = math.inf
    heap = np.empty(200, dtype=np.int64)
    where = np.empty(200, dtype=np.int64)
    heap_build(heap, where, key)
    for _ in range(500):
        i = rng.integers(200)
        key[i] = rng.uniform() if rng.uniform() < 0.9 else math.inf
        heap_update(heap, where, key, i)
        assert key[heap[0]] == key.min()
        assert np.all(heap[where] == np.arange(200))


def test_event_queue_orders_events_by_time_then_id():
    from ringsim.kernels.heap import queue_build, queue_update

    rng = np.random.default_rng(3)
    n = 203
    key = rng.uniform(size=n)
    key[::7] = math.inf
    key[::11] = 0.5  # ties
    qtime, qid, where = np.empty(n), np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    queue_build(qtime, qid, where, key)
    for _ in range(2000):
        first = min(range(n), key=lambda i: (key[i], i))
        assert qid[0] == first and qtime[0] == key[first]
        assert np.all(qid[where] == np.arange(n)) and np.all(qtime[where] == key)
        i = int(rng.integers(n))
        key[i] = rng.choice([rng.uniform(), math.inf, 0.5])
        queue_update(qtime, qid, where, i, key[i])


def test_contact_time_rule():
    from ringsim.kernels.restitution import law_parameters, within_contact_time

    _, off = law_parameters("constant", epsilon=0.1)
    assert not within_contact_time(off, 1.0, 1.0, 1.0)  # t_c = 0: never
    _, p = law_parameters("constant", epsilon=0.1, contact_time=0.5)
    assert within_contact_time(p, 1.0, 0.7, -math.inf)  # i's last impact 0.3 ago
    assert within_contact_time(p, 1.0, -math.inf, 0.6)  # j's
    assert not within_contact_time(p, 1.0, 0.5, 0.2)  # both exactly t_c or longer ago
    assert not within_contact_time(p, 1.0, -math.inf, -math.inf)  # no earlier impacts
    with pytest.raises(ValueError, match="contact_time"):
        law_parameters("bridges", contact_time=-1.0)
