"""Self-gravity solver (issue 13): reference, mesh + pairs accuracy, symmetries, CLI."""

from __future__ import annotations

import math
import os
import stat
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ringsim.gravity import (
    G_SI,
    SelfGravity,
    engine_acceleration,
    exact_accelerations,
    lambda_cr,
    particle_parameters,
    resolve_settings,
    toomre_q,
)
from ringsim.gravity.checks import (
    CONTRACT_LX,
    CONTRACT_LY,
    CONTRACT_SIGMA,
    contract_layer,
    force_errors,
)
from ringsim.gravity.ewald import ewald_accelerations, reciprocal_vectors
from ringsim.gravity.pairs import kernel_polynomial
from ringsim.gravity.special import erfcx, sheet_kernels, short_range_factor
from ringsim.kernels.hill import propagate

LX, LY = CONTRACT_LX, CONTRACT_LY


def default_solver(sigma: float = CONTRACT_SIGMA, **kw) -> SelfGravity:
    return SelfGravity.from_settings(LX, LY, resolve_settings(LX, LY, sigma), **kw)


# --------------------------------------------------------------------------- helpers


def test_physical_helpers():
    # docs §6.2: lambda_cr = 58.3 m for sigma = 840 kg/m^2 (58.5 with G = 6.674e-11)
    assert lambda_cr(840.0) == pytest.approx(58.3, rel=5e-3)
    par = particle_parameters(225.0, 1.4, 450.0, 583.0, 233.0)
    assert par["radius"] == pytest.approx(2.0)
    assert par["sigma"] == pytest.approx(840.0)
    assert par["mass"] == pytest.approx(4 / 3 * math.pi * 225.0 * 8.0)
    assert par["n"] == pytest.approx(15_100, rel=5e-3)
    for rho, n in ((300.0, 26_900), (360.0, 38_700), (450.0, 60_500)):
        assert particle_parameters(rho, 1.4, 450.0, 583.0, 233.0)["n"] == pytest.approx(n, rel=5e-3)
    # Eq. (3) form c_r Omega / (pi G sigma)
    assert toomre_q(1e-3, 840.0, 2e-4) == pytest.approx(1e-3 * 2e-4 / (math.pi * G_SI * 840.0))


def test_special_functions():
    from scipy.special import erf, erfc
    from scipy.special import erfcx as sp_erfcx

    for x in (0.0, 0.3, 3.0, 25.9, 26.1, 80.0, 1e3):
        assert erfcx(x) == pytest.approx(sp_erfcx(x), rel=1e-12)
    for u in (0.0, 0.4, 2.0, 5.0):
        assert short_range_factor(u) == pytest.approx(
            erfc(u) + 2 * u / math.sqrt(math.pi) * math.exp(-u * u), rel=1e-13
        )
    # K = 0 limits and the Newtonian thin-sheet limit as r_s -> 0
    p, d = sheet_kernels(0.0, 1.3, 0.7)
    assert p == pytest.approx(2.0) and d == pytest.approx(-2 * erf(1.3 / 1.4))
    k, zeta = 0.8, 1.1
    p, d = sheet_kernels(k, zeta, 1e-4)
    assert p == pytest.approx(2 * math.exp(-k * zeta), rel=1e-6)
    assert d == pytest.approx(-2 * math.exp(-k * zeta), rel=1e-6)


# --------------------------------------------------------------------------- reference


def test_ewald_reference_value_and_split_independence():
    """A worked example (docs/gravity.md §9) (G = m = 1)."""
    pos = np.array([[0.31, -0.22, 0.13], [0.0, 0.0, 0.0]])
    m = np.array([0.0, 1.0])
    a = [ewald_accelerations(pos, m, 2.0, 1.0, 0.37, 1.0, re)[0] for re in (0.1, 0.15, 0.25, 0.4)]
    np.testing.assert_allclose(a[0], [-5.05373, 2.55177, -2.558406], atol=2e-5)
    for b in a[1:]:
        np.testing.assert_allclose(b, a[0], rtol=1e-12, atol=1e-12)
    # the offset enters only modulo L_y
    c = ewald_accelerations(pos, m, 2.0, 1.0, 0.37 - 3.0, 1.0)[0]
    np.testing.assert_allclose(c, a[0], rtol=1e-11)


def brute_image_sum(d, lx, ly, offset, radius):
    """Newtonian field of one unit source's images within a disc, plus the z tail."""
    pmax = int(radius / lx) + 2
    p = np.arange(-pmax, pmax + 1)
    qmax = int(radius / ly) + pmax + 3
    q = np.arange(-qmax, qmax + 1)
    pp, qq = np.meshgrid(p, q, indexing="ij")
    nx = pp * lx
    ny = -pp * offset + qq * ly
    keep = nx**2 + ny**2 < radius**2
    rx, ry, rz = d[0] - nx[keep], d[1] - ny[keep], np.full(keep.sum(), d[2])
    r3 = (rx**2 + ry**2 + rz**2) ** 1.5
    f = -np.array([np.sum(rx / r3), np.sum(ry / r3), np.sum(rz / r3)])
    # the sheet beyond the disc: -2 pi zeta / (A sqrt(R^2 + zeta^2))
    f[2] -= 2 * math.pi * d[2] / (lx * ly * math.sqrt(radius**2 + d[2] ** 2))
    return f


def test_ewald_equals_brute_image_sum():
    d = np.array([0.31, -0.22, 0.13])
    pos = np.array([d, [0.0, 0.0, 0.0]])
    ew = ewald_accelerations(pos, np.array([0.0, 1.0]), 2.0, 1.0, 0.37, 1.0)[0]
    f1 = brute_image_sum(d, 2.0, 1.0, 0.37, 100.0)
    f2 = brute_image_sum(d, 2.0, 1.0, 0.37, 200.0)
    # the in-plane disc sum converges like 1/R: Richardson-extrapolate it
    extrapolated = 2 * f2 - f1
    np.testing.assert_allclose(extrapolated[:2], ew[:2], rtol=2e-4)
    assert f2[2] == pytest.approx(ew[2], rel=1e-5)
    assert abs(f2[0] - ew[0]) > 1e-3  # the truncated sum alone is not converged


def test_reciprocal_vectors_are_the_dual_lattice():
    k = reciprocal_vectors(583.0, 233.0, 41.0, 0.5)
    a1 = np.array([583.0, -41.0])
    a2 = np.array([0.0, 233.0])
    for v in (a1, a2):
        ph = k @ v / (2 * math.pi)
        np.testing.assert_allclose(ph, np.round(ph), atol=1e-9)


# --------------------------------------------------------------------------- mesh + pairs


@pytest.mark.parametrize("offset_frac", [0.0, 0.3, 0.4999, -0.21])
def test_accuracy_contract_200_particles(offset_frac):
    """Issue 13: rms error <= 1 %, each particle <= 5 % of max(|a_i|, 0.1 rms), sum m a = 0."""
    pos, m = contract_layer(1)
    solver = default_solver(m.sum() / (LX * LY))
    off = offset_frac * LY
    e = force_errors(solver.accelerations(pos, m, off), exact_accelerations(pos, m, LX, LY, off), m)
    assert e["rms"] <= 0.01
    assert e["worst"] <= 0.05
    assert e["momentum"] < 1e-14


def test_paper_setting_misses_the_contract_with_cic():
    """The paper's 256x64x8 grid with pairs within lambda_cr/5 and a plain CIC split."""
    pos, m = contract_layer(1)
    st = resolve_settings(LX, LY, CONTRACT_SIGMA, grid=(256, 64, 8), rcut=lambda_cr(840.0) / 5)
    solver = SelfGravity(LX, LY, st.grid, st.rcut / 5.5, st.rcut, order=2, zorder=2)
    off = 0.3 * LY
    e = force_errors(solver.accelerations(pos, m, off), exact_accelerations(pos, m, LX, LY, off), m)
    assert e["rms"] > 0.01 or e["worst"] > 0.05
    assert e["momentum"] < 1e-14


def test_pair_force_against_ewald():
    """One pair at separations from 0.5 m to 100 m, random orientations and offsets."""
    rng = np.random.default_rng(5)
    solver = default_solver(840.0)
    worst = 0.0
    for sep in (0.5, 2.0, 4.0, 8.0, 14.0, 20.0, 40.0, 100.0):
        for _ in range(3):
            u = rng.normal(size=3)
            u[2] *= 0.2
            u /= np.linalg.norm(u)
            a = rng.uniform([-LX / 2, -LY / 2, -2], [LX / 2, LY / 2, 2])
            pos = np.array([a, a + sep * u])
            m = np.array([1e7, 1e7])
            off = rng.uniform(-LY, LY)
            acc = solver.accelerations(pos, m, off)
            ref = exact_accelerations(pos, m, LX, LY, off)
            err = np.linalg.norm(acc - ref, axis=1) / np.linalg.norm(ref, axis=1)
            worst = max(worst, err.max())
            np.testing.assert_allclose(acc.sum(axis=0), 0.0, atol=1e-14 * np.abs(acc).max())
    assert worst < 5e-3


def uniform_sheet(nx=80, ny=32, sigma=840.0):
    xs = (np.arange(nx) + 0.5) / nx * LX - LX / 2
    ys = (np.arange(ny) + 0.5) / ny * LY - LY / 2
    xx, yy = np.meshgrid(xs, ys, indexing="ij")
    pos = np.column_stack([xx.ravel(), yy.ravel(), np.zeros(nx * ny)])
    return pos, np.full(nx * ny, sigma * LX * LY / (nx * ny))


def test_gauss_law_uniform_sheet():
    pos, m = uniform_sheet()
    probes = np.array([[12.3, -40.1, 10.0], [-200.7, 77.7, -10.0], [3.0, 3.0, 25.0]])
    pos = np.vstack([pos, probes])
    m = np.concatenate([m, np.full(3, 1e-6)])
    sigma = m.sum() / (LX * LY)
    acc = default_solver(sigma).accelerations(pos, m, 0.37 * LY)[-3:]
    expect = -2 * math.pi * G_SI * sigma * np.sign(probes[:, 2])
    np.testing.assert_allclose(acc[:, 2], expect, rtol=3e-3)
    assert np.all(np.abs(acc[:, :2]) < 3e-3 * abs(expect[0]))


def test_translation_and_origin_invariance():
    pos, m = contract_layer(2)
    solver = default_solver(m.sum() / (LX * LY))
    off = 0.23 * LY
    a0 = solver.accelerations(pos, m, off)
    scale = np.sqrt(np.mean(np.sum(a0**2, axis=1)))
    for shift in ([13.7, 0.0, 0.0], [0.0, -51.3, 0.0], [301.1, 97.3, 4.0], [-0.5 * LX, 0, 0]):
        # a rigid shift of the whole image lattice; particles are wrapped back with the
        # boundary module's images, so the shifted set crosses the sheared edges
        a1 = solver.accelerations(pos + np.array(shift), m, off)
        rms = np.sqrt(np.mean(np.sum((a1 - a0) ** 2, axis=1))) / scale
        assert rms < 3e-3, shift


def test_shear_offset_wrap_continuity():
    pos, m = contract_layer(3)
    solver = default_solver(m.sum() / (LX * LY))
    for d in (0.17 * LY, -0.42 * LY):
        a = solver.accelerations(pos, m, d)
        for k in (-2, -1, 1, 3):
            np.testing.assert_allclose(
                solver.accelerations(pos, m, d + k * LY), a, rtol=1e-9, atol=1e-12 * abs(a).max()
            )
    eps = 1e-7 * LY
    scale = None
    for edge in (0.5 * LY, -0.5 * LY):
        before = solver.accelerations(pos, m, edge - eps)
        after = solver.accelerations(pos, m, edge + eps)
        scale = np.sqrt(np.mean(np.sum(before**2, axis=1)))
        diff = np.sqrt(np.mean(np.sum((after - before) ** 2, axis=1))) / scale
        assert diff < 1e-3
    # the two sides of the wrap use different grids (s = +-L_y / 2 L_x): not trivially equal
    assert diff > 0.0


def test_momentum_conservation_all_variants():
    rng = np.random.default_rng(7)
    pos, _ = contract_layer(4)
    m = rng.uniform(0.5, 2.0, pos.shape[0]) * 5e5
    for variant in ("full", "cut", "vertical"):
        st = resolve_settings(LX, LY, m.sum() / (LX * LY), variant=variant)
        solver = SelfGravity.from_settings(LX, LY, st, variant=variant)
        acc = solver.accelerations(pos, m, 0.41 * LY)
        total = np.abs((m[:, None] * acc).sum(axis=0))
        assert np.all(total < 1e-14 * np.sum(m[:, None] * np.abs(acc)))


def _brute_pairs(pos, m, lx, ly, off, rcut, rs=None):
    """Pair sum by brute force: nearest image within r_cut, exact S(r / 2 r_s) (S = 1,
    plain Newton, without ``rs``)."""
    ref = np.zeros_like(pos)
    for i in range(len(m)):
        d = pos[i] - pos
        nimg = np.round(d[:, 0] / lx)
        d[:, 0] -= nimg * lx
        d[:, 1] += nimg * off
        d[:, 1] -= ly * np.round(d[:, 1] / ly)
        r = np.linalg.norm(d, axis=1)
        sel = (r > 0) & (r < rcut)
        s = np.array([1.0 if rs is None else short_range_factor(x / (2 * rs)) for x in r[sel]])
        ref[i] = -(G_SI * (m[sel] * s)[:, None] * d[sel] / r[sel, None] ** 3).sum(axis=0)
    return ref


@pytest.mark.parametrize("rcut", [40.0, 0.5 * min(LX, LY)])
def test_vertical_and_cut_variants(rcut):
    pos, m = contract_layer(5)
    off = 0.12 * LY
    sigma = m.sum() / (LX * LY)
    full = default_solver(sigma).accelerations(pos, m, off)
    vert = default_solver(sigma, variant="vertical").accelerations(pos, m, off)
    assert np.all(vert[:, :2] == 0.0)
    np.testing.assert_array_equal(vert[:, 2], full[:, 2])
    # cut: plain Newton from the nearest image within r_cut (up to half the box), nothing
    # else
    cut = SelfGravity(LX, LY, (0, 0, 0), rcut, rcut, variant="cut").accelerations(pos, m, off)
    ref = _brute_pairs(pos, m, LX, LY, off, rcut)
    np.testing.assert_allclose(cut, ref, rtol=1e-9, atol=1e-12 * abs(ref).max())


@pytest.mark.parametrize(("lx", "ly", "rcut"), [(LX, LY, 14.6), (120.0, 31.0, 15.5)])
def test_pair_part_against_brute_force(lx, ly, rcut):
    """The SIMD pair search finds every pair once, across both wraps, with exact S.

    (120 m x 31 m with r_cut = L_y / 2: the reach covers whole azimuthal columns.)
    """
    rng = np.random.default_rng(3)
    n = 400
    pos = np.column_stack(
        [rng.uniform(-lx / 2, lx / 2, n), rng.uniform(-ly / 2, ly / 2, n), rng.normal(0, 2, n)]
    )
    m = rng.uniform(0.5, 2.0, n) * 5e5
    for off in (0.0, 0.37 * ly, 0.9999 * ly):
        solver = SelfGravity(lx, ly, (16, 16, 8), rcut / 4.5, rcut)
        acc = solver.pair_accelerations(solver.in_box(pos, off), m, off)
        ref = _brute_pairs(solver.in_box(pos, off), m, lx, ly, off, rcut, rcut / 4.5)
        np.testing.assert_allclose(acc, ref, rtol=0, atol=1e-11 * np.abs(ref).max())


@pytest.mark.parametrize("variant", ["full", "cut"])
def test_pair_sum_split_over_threads_is_the_same_sum(variant):
    """threads > 1 splits the query particles into ranges with private accumulators:
    the same pairs and forces to round-off, momentum still conserved, deterministic."""
    lx, ly = 120.0, 31.0
    rng = np.random.default_rng(8)
    n = 600
    pos = np.column_stack(
        [rng.uniform(-lx / 2, lx / 2, n), rng.uniform(-ly / 2, ly / 2, n), rng.normal(0, 2, n)]
    )
    m = rng.uniform(0.5, 2.0, n) * 5e5
    rcut = 15.5 if variant == "cut" else 12.0
    off = 0.61 * ly

    def solve(threads):
        solver = SelfGravity(
            lx, ly, (16, 16, 8), rcut / 4.5, rcut, variant=variant, threads=threads
        )
        acc = solver.pair_accelerations(solver.in_box(pos, off), m, off)
        return acc, solver.last_pairs

    one, pairs_one = solve(1)
    for threads in (2, 3, 7):
        acc, pairs = solve(threads)
        assert pairs == pairs_one > 0
        np.testing.assert_allclose(acc, one, rtol=0, atol=1e-13 * np.abs(one).max())
        net = np.abs((m[:, None] * acc).sum(axis=0)).max() / (m[:, None] * np.abs(acc)).sum()
        assert net < 1e-14
        again, _ = solve(threads)
        np.testing.assert_array_equal(again, acc)


def test_pair_kernel_polynomial():
    """G S / r^3 = G (1 / r^3 - Q(v)): the fit meets S to 1e-12 at the split ratios in
    use and refuses ratios it cannot fit."""
    for ratio in (4.5, 5.5):
        rcut = 14.6
        poly = np.array(kernel_polynomial(rcut, rcut / ratio, False))
        r = np.linspace(1e-3, rcut, 3001)
        q = np.polynomial.polynomial.polyval(2 * r**2 / rcut**2 - 1, poly)
        s_fit = 1 - r**3 * q
        s_true = np.array([short_range_factor(x * ratio / (2 * rcut)) for x in r])
        assert np.max(np.abs(s_fit - s_true)) < 1e-12
    assert kernel_polynomial(10.0, 10.0, True) == (0.0,) * len(poly)
    with pytest.raises(ValueError, match="r_cut / r_s"):
        kernel_polynomial(12.0, 1.0, False)


def test_settings_defaults():
    st = resolve_settings(LX, LY, CONTRACT_SIGMA)
    lam = lambda_cr(CONTRACT_SIGMA)
    assert st.rcut == pytest.approx(lam / 4)
    assert max(LX / st.grid[0], LY / st.grid[1]) <= st.rs / 1.25 + 1e-12
    assert resolve_settings(LX, LY, CONTRACT_SIGMA, variant="cut").rcut == pytest.approx(lam)
    with pytest.raises(ValueError, match="rcut"):
        SelfGravity(LX, LY, (64, 32, 8), 3.0, 0.6 * LY)
    with pytest.raises(ValueError, match="grid"):
        SelfGravity(LX, LY, (63, 32, 8), 3.0, 15.0)


# --------------------------------------------------------------------------- Hill orbit


def test_two_particle_hill_orbit():
    """A planar close encounter of two bodies in Hill's equations in the shearing box.

    Kick-drift-kick: exact Hill flight (kernels.hill.propagate, time unit 1/Omega)
    between kicks by the solver's accelerations; reference: the same two bodies under
    the exact slab-Ewald force (shear offset 1.5 Omega L_x t) integrated by DOP853 at
    rtol 1e-10.  The pair ends ~100 m apart, where the periodic images matter: an
    isolated two-body reference differs from both by > 1 %.
    """
    omega = 1.945e-4
    rh = 5.0  # Hill radius of the pair [m]
    mtot = 3 * omega**2 * rh**3 / G_SI
    m = np.array([0.5 * mtot, 0.5 * mtot])
    solver = default_solver()  # the production settings of the sigma = 840 runs
    rel0 = np.array([6.0, 40.0, 0.0, 0.0, -1.5 * 6.0, 0.0])  # [m], [m Omega]
    t_end = 2 * 40.0 / (1.5 * 6.0)
    state0 = np.zeros((2, 6))
    state0[1] = rel0
    state0[:, 0] -= 0.5 * rel0[0]
    state0[:, 1] -= 0.5 * rel0[1]
    state0[:, 4] = -1.5 * state0[:, 0]

    def offset(t):
        return (1.5 * LX * t) % LY  # 1.5 Omega L_x t, t in 1/Omega

    def rhs(t, y):
        st = y.reshape(2, 6)
        acc = ewald_accelerations(st[:, :3], m, LX, LY, offset(t), G_SI) / omega**2
        out = np.empty((2, 6))
        out[:, :3] = st[:, 3:]
        out[:, 3] = 2 * st[:, 4] + 3 * st[:, 0] + acc[:, 0]
        out[:, 4] = -2 * st[:, 3] + acc[:, 1]
        out[:, 5] = -st[:, 2] + acc[:, 2]
        return out.ravel()

    sol = solve_ivp(
        rhs, (0, t_end), state0.ravel(), method="DOP853", rtol=1e-10, atol=1e-10, dense_output=True
    )
    ref = sol.y[:, -1].reshape(2, 6)
    ref_rel = ref[1, :2] - ref[0, :2]
    tt = np.linspace(0, t_end, 400)
    sep = sol.sol(tt).reshape(2, 6, -1)
    assert np.min(np.linalg.norm(sep[1, :2] - sep[0, :2], axis=0)) < 3 * rh  # an encounter

    state = state0.copy()
    nsteps = 400
    h = t_end / nsteps

    def kick(st, t, dt):
        st[:, 3:] += dt * solver.accelerations(st[:, :3], m, offset(t)) / omega**2

    kick(state, 0.0, 0.5 * h)
    for k in range(nsteps):
        for i in range(2):
            state[i] = propagate(*state[i], h, 1.0)
        kick(state, (k + 1) * h, h if k < nsteps - 1 else 0.5 * h)
    rel = state[1, :2] - state[0, :2]
    err = np.linalg.norm(rel - ref_rel) / np.linalg.norm(ref_rel)
    assert err < 2e-3

    # an isolated two-body Hill integration ends elsewhere: the images are resolved
    mu = G_SI * mtot / omega**2

    def rhs_isolated(t, y):
        x, yy, z, u, v, w = y
        r3 = (x * x + yy * yy + z * z) ** 1.5
        return [u, v, w, 2 * v + 3 * x - mu * x / r3, -2 * u - mu * yy / r3, -z - mu * z / r3]

    iso = solve_ivp(rhs_isolated, (0, t_end), rel0, method="DOP853", rtol=1e-10, atol=1e-10)
    assert np.linalg.norm(iso.y[:2, -1] - ref_rel) > 5 * err * np.linalg.norm(ref_rel)


def test_engine_callback_units():
    """engine_acceleration converts engine units (r, 1/Omega, r = 1 masses) and back."""

    class FakeSim:
        mass = np.ones(200)

    length, rho, omega = 2.0, 225.0, 1.945e-4
    pos, _ = contract_layer(6)
    m_kg = 4 / 3 * math.pi * rho * length**3
    solver = default_solver()
    cb = engine_acceleration(solver, FakeSim(), length, rho, omega)
    t = 0.7
    state = np.zeros((200, 6))
    state[:, :3] = pos / length
    got = cb(t, state) * length * omega**2
    offset = (1.5 * LX * t) % LY  # 1.5 Omega L_x t in metres with t in 1/Omega
    want = solver.accelerations(pos, np.full(200, m_kg), offset)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14 * abs(want).max())


# --------------------------------------------------------------------------- CLI


def run_cli(*args, cwd):
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    return subprocess.run(
        [sys.executable, "-m", "ringsim", "forces", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_cli_forces_matches_the_api_and_rejects_bad_input(tmp_path):
    pos, m = contract_layer(8, n=60)
    src = tmp_path / "pos.csv"
    with open(src, "w") as fh:
        fh.write("m,x,y,z\n")  # columns in any order
        for p, mm in zip(pos, m, strict=True):
            fh.write(f"{mm:.17g},{p[0]:.17g},{p[1]:.17g},{p[2]:.17g}\n")
    common = ["--lx", str(LX), "--ly", str(LY), "--shear-offset", "101.5"]
    out = tmp_path / "forces.csv"
    res = run_cli(str(src), *common, "--out", str(out), cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    got = np.loadtxt(out, delimiter=",", skiprows=1)
    assert open(out).readline().strip() == "ax,ay,az"
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o644
    st = resolve_settings(LX, LY, m.sum() / (LX * LY))
    want = SelfGravity.from_settings(LX, LY, st).accelerations(pos, m, 101.5)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14 * abs(want).max())
    ew = tmp_path / "ewald.csv"
    res = run_cli(str(src), *common, "--method", "ewald", "--out", str(ew), cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    ref = np.loadtxt(ew, delimiter=",", skiprows=1)
    assert force_errors(got, ref, m)["rms"] < 0.01
    vert = tmp_path / "vertical.csv"
    res = run_cli(str(src), *common, "--variant", "vertical", "--out", str(vert), cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    v = np.loadtxt(vert, delimiter=",", skiprows=1)
    assert np.all(v[:, :2] == 0.0)
    np.testing.assert_allclose(v[:, 2], got[:, 2], rtol=1e-12, atol=1e-14 * abs(got).max())

    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,m\n1,2,3\n")
    cases = [
        ([str(bad), *common], "missing column(s) z"),
        ([str(src), "--lx", "0", "--ly", "233", "--shear-offset", "0"], "--lx"),
        ([str(src), "--lx", "583", "--ly", "-1", "--shear-offset", "0"], "--ly"),
        ([str(src), *common, "--grid", "256x64"], "--grid"),
        ([str(src), *common, "--grid", "255x64x8"], "--grid"),
        ([str(src), *common, "--rcut", "120"], "--rcut"),
        ([str(tmp_path / "nope.csv"), *common], "no such file"),
    ]
    for args, msg in cases:
        target = tmp_path / "never.csv"
        res = run_cli(*args, "--out", str(target), cwd=tmp_path)
        assert res.returncode == 2, (args, res.stderr)
        assert msg in res.stderr, (msg, res.stderr)
        assert len(res.stderr.strip().splitlines()) == 1, res.stderr
        assert not target.exists()


# --------------------------------------------------------------------------- engine


#: wavelength band edges of the density spectrum [lambda_cr]
BANDS = np.array([4.0, 2.0, 1.5, 1.2, 1.0, 0.85, 0.7, 0.55, 0.45, 0.35])


def _density_spectrum(state, side, offset, lam, ng=32):
    """Density power summed per wavelength band (BANDS, in lambda_cr), and mode counts.

    Binned on the sheared grid (x, eta = y + s x), which is exactly periodic, with the
    physical wavenumber K = (kappa_x + s kappa_y, kappa_y).
    """
    s = (offset - side * math.floor(offset / side + 0.5)) / side
    eta = state[:, 1] + s * state[:, 0]
    eta -= side * np.floor(eta / side + 0.5)
    lim = [-side / 2, side / 2]
    h, _, _ = np.histogram2d(state[:, 0], eta, bins=ng, range=[lim, lim])
    p = (np.abs(np.fft.fft2(h / h.mean() - 1.0)) ** 2).ravel()
    kap = 2 * np.pi * np.fft.fftfreq(ng, side / ng)
    kx, ky = np.meshgrid(kap, kap, indexing="ij")
    k = np.hypot(kx + s * ky, ky).ravel()
    band = np.digitize(k, 2 * np.pi / (BANDS * lam))
    bands = range(1, len(BANDS))
    return np.array(
        [[p[(band == b) & (k > 0)].sum(), np.sum((band == b) & (k > 0))] for b in bands]
    )


@pytest.mark.slow
def test_wakes_at_the_toomre_wavelength():
    """Engine + gravity kicks: a Q ~ 1 layer (rho = 900 kg/m^3, r = 1 m, tau = 0.5) in a
    3 lambda_cr box forms wakes.  Averaged over orbits 2-6, the density power peaks in
    a wavelength band within 0.7-2 lambda_cr (the box allows only a few modes there, and
    the wakes' spectrum is broad), is > 20x that of the same box without gravity, and
    falls below 0.3 of the peak at 0.4 lambda_cr."""
    from ringsim.config import BoxConfig, RunConfig
    from ringsim.engine import Simulation

    rho, tau = 900.0, 0.5
    sigma = 4 / 3 * rho * tau
    lam = lambda_cr(sigma)
    side = 3 * lam
    n = int(round(tau * side * side / math.pi))
    centres = np.sqrt(BANDS[:-1] * BANDS[1:])
    spectra = {}
    for gravity in (True, False):
        # without gravity Omega_z/Omega = 3.6 mimics the vertical pull, as in the paper
        box = BoxConfig(omegaz=1.0 if gravity else 3.6, tau=tau, n=n, lx=side, ly=side)
        cfg = RunConfig(box, seed=3, frames_per_orbit=200)
        sim = Simulation(cfg)
        if gravity:
            solver = SelfGravity.from_settings(side, side, resolve_settings(side, side, sigma))
            sim.acceleration = engine_acceleration(solver, sim, 1.0, rho)
        acc = []
        for k in range(24):  # 6 orbits, spectra over the last 4
            for _ in range(cfg.frames_per_orbit // 4):
                sim.step_frame()
            if k >= 8:
                acc.append(_density_spectrum(sim.state, side, sim.offset, lam))
        assert sim.max_overlap_depth < 1e-9
        total = np.sum(acc, axis=0)
        spectra[gravity] = total[:, 0] / total[:, 1]
    peak = int(np.argmax(spectra[True]))
    assert 0.7 < centres[peak] < 2.0, (centres, spectra)
    assert spectra[True][peak] > 20 * spectra[False][peak], (centres, spectra)
    assert spectra[True][-1] < 0.3 * spectra[True][peak], (centres, spectra)


def test_accuracy_contract_thick_layer_adds_planes():
    """A layer with z rms 6 m: the default planes multiply and the contract still holds."""
    pos, m = contract_layer(9)
    pos[:, 2] *= 6.0 / 2.5
    solver = default_solver(m.sum() / (LX * LY))
    assert solver.mesh.planes(pos[:, 2])[3] > solver.mesh.grid[2]
    off = 0.4999 * LY
    e = force_errors(solver.accelerations(pos, m, off), exact_accelerations(pos, m, LX, LY, off), m)
    assert e["rms"] <= 0.01 and e["worst"] <= 0.05


def test_positions_far_outside_the_box_are_refused():
    pos, m = contract_layer(1, n=10)
    solver = default_solver()
    pos[3, 0] += 2.2 * LX
    with pytest.raises(ValueError, match="within one box"):
        solver.accelerations(pos, m, 0.0)


PAIR_SUM_SCRIPT = """
import sys
import numpy as np
from ringsim.gravity.pairs import kernel_polynomial, pair_accelerations
rng = np.random.default_rng(3)
n, lx, ly, rcut = 3000, 300.0, 120.0, 12.0
pos = np.column_stack(
    [rng.uniform(-lx / 2, lx / 2, n), rng.uniform(-ly / 2, ly / 2, n), rng.normal(0, 2, n)]
)
out = np.zeros((n, 3))
poly = kernel_polynomial(rcut, rcut / 4.5, False)
for threads in (1, 2):
    pair_accelerations(pos, np.full(n, 1e6), lx, ly, 37.0, rcut, 6.674e-11, poly, out, threads)
np.save(sys.argv[1], out)
"""


def test_pair_sum_is_the_same_compiled_or_loaded_from_the_cache(tmp_path):
    """The fastmath pair kernels give the same bits in the process that compiles them
    and in one that loads them from numba's cache (called from another compiled
    function they did not: two runs of one command then parted after ~0.15 orbit)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "NUMBA_NUM_THREADS": "2"}
    script = tmp_path / "pairs.py"
    script.write_text(PAIR_SUM_SCRIPT)
    results = []
    for run in ("compiles", "loads"):
        out = tmp_path / f"{run}.npy"
        subprocess.run([sys.executable, str(script), str(out)], env=env, check=True)
        results.append(np.load(out))
    assert any((tmp_path / "cache").rglob("*.nbc"))  # the second run had a cache to load
    assert np.array_equal(results[0], results[1])
