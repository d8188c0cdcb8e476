"""Self-gravitating runs (docs §6.2): the patch parameters, the gravity kicks in the
engine (momentum, vertical confinement, exact restart) and the command line."""

from __future__ import annotations

import math
import signal

import numpy as np
import pytest

from ringsim import cli, interrupts
from ringsim.experiments.overstability import run_overstability_full
from ringsim.experiments.selfgravity import patch_parameters, run_selfgravity

#: a 2 x 1 lambda_cr patch of r = 2 m particles (N = 763): seconds per orbit
TINY = dict(rho=225.0, lx_lambda=2.0, ly_lambda=1.0, relax=0.0, seed=3)


@pytest.mark.parametrize(
    "rho, radius, n_paper",
    [(225.0, 2.0, 15_100), (300.0, 1.5, 26_900), (360.0, 1.25, 38_700), (450.0, 1.0, 60_500)],
)
def test_patch_parameters_of_the_paper(rho, radius, n_paper):
    p = patch_parameters(rho)
    assert p["radius_m"] == pytest.approx(radius)
    assert p["sigma"] == pytest.approx(840.0)  # (4/3) rho r tau with r rho = 450
    assert p["mass_kg"] == pytest.approx(4.0 / 3.0 * math.pi * rho * radius**3)
    # lambda_cr = 4 pi^2 G sigma / Omega^2: 58.3 m in the paper, 58.5 m with G = 6.674e-11
    assert 58.0 < p["lambda_cr_m"] < 58.8
    assert p["lx_m"] == pytest.approx(10 * p["lambda_cr_m"])
    assert p["ly_m"] == pytest.approx(4 * p["lambda_cr_m"])
    # N = tau Lx Ly / (pi r^2): the paper's 583 m x 233 m box gives n_paper
    assert p["n"] == pytest.approx(n_paper * (p["lx_m"] * p["ly_m"]) / (583.0 * 233.0), rel=0.01)


def test_bad_patch_parameters_are_rejected():
    with pytest.raises(ValueError, match="must be > 0"):
        patch_parameters(-1.0)


@pytest.fixture(scope="module")
def tiny_runs():
    full, _ = run_selfgravity(**TINY, orbits=2.0)
    p = patch_parameters(225.0, lx_lambda=2.0, ly_lambda=1.0)
    kmax = full.sizes["k"]
    plain, _ = run_overstability_full(
        omegaz=1.0, tau=1.4, lx=p["lx"], ly=p["ly"], n=p["n"], relax=0.0, orbits=2.0,
        seed=3, kmax=kmax, seed_amplitude=float(full["seed_amplitude"]),
    )  # fmt: skip
    return full, plain


def test_gravity_conserves_momentum_and_confines_the_layer(tiny_runs):
    full, plain = tiny_runs
    assert int(full["overlap_count"]) == 0
    # mesh and pairs conserve momentum, impacts too: the box mean v_x stays at round-off
    assert np.max(np.abs(full["mean_vx"].values)) < 1e-10
    # the layer's own gravity pulls it together vertically (Omega_z = Omega otherwise)
    last = full["t"].values > 1.0
    h_grav = np.nanmean(full["H_zone"].values[last])
    h_plain = np.nanmean(plain["H_zone"].values[last])
    assert h_grav < 0.9 * h_plain, (h_grav, h_plain)
    # the physical parameters and Toomre's Q_T are recorded
    assert float(full["sigma"]) == pytest.approx(840.0)
    q = full["Q_T"].values
    assert np.all(np.isfinite(q)) and np.all(q > 0)
    c_r = full["c_r"].values
    expect = c_r * float(full["omega_s"]) / (math.pi * 6.674e-11 * float(full["sigma"]))
    np.testing.assert_allclose(q, expect, rtol=1e-12)
    assert full["x_final"].size == int(full["n"])


def test_bridges_scale_is_physical_for_every_particle_size(tiny_runs):
    """v_c = v_B = 0.077 mm/s whatever r: for r = 2 m the engine's ratio (per 1 m) halves."""
    import json

    from ringsim.kernels.restitution import V_BRIDGES, engine_to_physical_vc, engine_vc_ratio

    full, _ = tiny_runs
    box = json.loads(full.attrs["config"])["run"]["box"]
    assert box["vc_ratio"] == pytest.approx(0.5)
    assert float(full["vc_ratio_physical"]) == 1.0
    r_omega = float(full["radius_m"]) * float(full["omega_s"])  # m/s
    assert box["vc_ratio"] * V_BRIDGES * r_omega == pytest.approx(0.077e-3)
    assert engine_to_physical_vc(engine_vc_ratio(2.0, 1.25, 2e-4), 1.25, 2e-4) == 2.0


def test_size_distribution_run_records_each_size_bin(tmp_path):
    """A power-law patch: tau and sigma as asked, rms v_x per bin, small ones fastest."""
    ds, runner = run_selfgravity(
        **(TINY | dict(seed=5)), orbits=1.0, sizes=(0.5, 4.0, 3.0), size_snapshot_every=0.25
    )
    sim = runner.sim
    area = float(ds["lx_m"]) * float(ds["ly_m"])
    assert float(ds["tau"]) == pytest.approx(1.4, rel=1e-3)  # N is an integer
    assert math.pi * np.sum(sim.radius**2) / area == pytest.approx(1.4, rel=0.01)
    # sigma = (4/3) rho tau <r^3>/<r^2> = the mass of the particles per area
    mass = 4.0 / 3.0 * math.pi * 225.0 * np.sum(sim.radius**3)
    assert mass / area == pytest.approx(float(ds["sigma"]), rel=0.01)
    rms = ds["rms_vx_size_bin"].values
    assert rms.shape == (5, 6) and np.all(np.isfinite(rms))
    counts = ds["size_bin_count"].values
    assert counts.sum() == int(ds["n"]) and np.all(np.diff(counts) < 0)
    assert rms[-1, 0] > rms[-1, -1]  # the smallest particles have the largest dispersion
    assert ds.attrs["size_distribution"].startswith("power law q=3")
    assert "snap_vx" not in ds and "snap_offset" not in ds  # reduced to the per-bin series


def test_constant_eps_with_sizes_runs_without_inelastic_collapse():
    """eps_n = 0.1 and a size distribution: the elastic floor (v_B) keeps the
    event-driven engine going (with no floor it stalls within the first tenth orbit)."""
    ds, runner = run_selfgravity(
        **TINY, orbits=0.3, sizes=(0.5, 4.0, 3.0), law="constant", epsilon=0.1
    )
    assert int(ds["overlap_count"]) == 0
    assert runner.sim.cfg.box.v_elastic == pytest.approx(0.077e-3 / (1.0 * 1.945e-4))
    assert float(ds["elastic_below_vb"]) == 1.0


def test_contact_time_is_converted_and_recorded():
    """--contact-time is in seconds; the engine gets t_c Omega, the run records both."""
    ds, runner = run_selfgravity(
        **TINY, orbits=0.3, sizes=(0.5, 4.0, 3.0), law="constant", epsilon=0.1,
        contact_time_s=20.0,
    )  # fmt: skip
    assert runner.sim.cfg.box.contact_time == pytest.approx(20.0 * 1.945e-4, rel=1e-3)
    assert float(ds["contact_time_s"]) == 20.0
    assert 0.0 < float(ds["tc_elastic_fraction"]) < 1.0
    assert int(ds["overlap_count"]) == 0


def test_rms_per_size_bin_by_hand():
    from ringsim.experiments.selfgravity import rms_vx_per_size_bin

    radius = np.array([0.6, 0.7, 1.5, 3.0, 5.0])
    vx = np.array([[1.0, -3.0, 2.0, 0.5, -0.5]])
    rms, count = rms_vx_per_size_bin(vx, radius, np.array([0.5, 1.0, 2.0, 5.0]))
    np.testing.assert_array_equal(count, [2, 1, 2])
    np.testing.assert_allclose(rms[0], [math.sqrt(5.0), 2.0, 0.5])


def test_cli_size_and_cut_options_are_checked(tmp_path, capsys):
    out = tmp_path / "sg.nc"
    with pytest.raises(SystemExit, match="go together"):
        cli.main(["selfgravity", "--r-min", "0.5", "--orbits", "1", "--out", str(out)])
    with pytest.raises(SystemExit, match="not both"):
        cli.main(["selfgravity", "--rcut", "10", "--rcut-lambda", "0.5", "--out", str(out)])
    assert not out.exists()


def test_energy_budget_of_a_self_gravitating_run_closes(tiny_runs):
    """The run's energy diagnostic: after the seed, the change of the random energy is
    the shear's work plus the gravity kicks' work minus the dissipation (ringsim.energy),
    to a small fraction of the dissipation; the gravity does work on the random motions."""
    full, _ = tiny_runs
    dissipated = float(full["energy_dissipated"])
    assert dissipated > 0 and full["energy_dissipated"].attrs["units"] == "m2 s-2"
    assert abs(float(full["energy_budget_residual"])) < 5e-3
    assert float(full["energy_gravity"]) > 0.02 * dissipated  # the layer contracts, heats
    terms = ["energy_shear_local", "energy_shear_nonlocal", "energy_gravity"]
    balance = sum(float(full[t]) for t in terms) - dissipated - float(full["energy_change"])
    assert balance == pytest.approx(-float(full["energy_budget_residual"]) * dissipated)


def test_vertical_variant_differs_from_full(tiny_runs):
    full, _ = tiny_runs
    vertical, _ = run_selfgravity(**TINY, orbits=2.0, variant="vertical")
    assert vertical.attrs["gravity"] == "vertical"
    assert not np.array_equal(vertical["loc_sums"].values if "loc_sums" in vertical else
                              vertical["vx_zone"].values, full["vx_zone"].values)  # fmt: skip


def test_interrupted_run_resumes_bit_identically(tmp_path, monkeypatch):
    reference, _ = run_selfgravity(**TINY, orbits=0.5)
    ckpt = tmp_path / "sg.ckpt.npz"
    calls = {"n": 0}

    def stop_after_four():
        calls["n"] += 1
        return signal.SIGTERM if calls["n"] > 4 else None

    monkeypatch.setattr(interrupts, "stop_requested", stop_after_four)
    with pytest.raises(interrupts.RunInterrupted):
        run_selfgravity(**TINY, orbits=0.5, checkpoint=str(ckpt))
    assert ckpt.exists()
    monkeypatch.undo()
    resumed, runner = run_selfgravity(**TINY, orbits=0.5, checkpoint=str(ckpt))
    assert runner.resumed
    for name in ("vx_zone", "H_zone", "amp_k", "c_r", "x_final", "vx_final", "energy_gravity"):
        np.testing.assert_array_equal(resumed[name].values, reference[name].values, err_msg=name)


def test_cli_checks_the_box_against_the_cutoff(tmp_path, capsys):
    out = tmp_path / "sg.nc"
    argv = ["selfgravity", "--lx-lambda", "2", "--ly-lambda", "1", "--gravity", "cut"]
    rc = cli.main([*argv, "--orbits", "1", "--relax", "0", "--out", str(out)])
    assert rc == 2 and "rcut" in capsys.readouterr().err and not out.exists()


def test_cli_help_has_physical_options():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    text = sub.choices["selfgravity"].format_help()
    for option in ("--rho", "--r-rho", "--lx-lambda", "--gravity", "--seed-velocity-m-s"):
        assert option in text
    assert "--omegaz" not in text and "--n " not in text


def test_cli_hands_the_physical_options_to_the_run(tmp_path, monkeypatch):
    """The command (ringsim.cli.selfgravity) passes its options through to run_selfgravity,
    --contact-time in seconds included."""
    from ringsim.cli import selfgravity as command

    seen = {}

    def capture(**kwargs):
        seen.update(kwargs)
        raise ValueError("stop here")

    monkeypatch.setattr(command, "run_selfgravity", capture)
    argv = ["selfgravity", "--rho", "300", "--contact-time", "0.25", "--rcut-lambda", "0.5"]
    assert cli.main([*argv, "--law", "constant", "--out", str(tmp_path / "sg.nc")]) == 2
    assert seen["rho"] == 300 and seen["contact_time_s"] == 0.25 and seen["law"] == "constant"
    par = patch_parameters(300.0)
    assert seen["rcut"] == pytest.approx(0.5 * par["lambda_cr_m"])
    assert seen["checkpoint"] == f"{tmp_path / 'sg.nc'}.ckpt.npz"


# ----------------------------------------------------------------- linear theory
def _cold(c_sound2: float = 0.0):
    """Inviscid coefficients with pressure p = c^2 tau (Dp_Dtau = 1, isothermal)."""
    from ringsim.theory.linear import Coefficients

    fields = Coefficients.__dataclass_fields__
    values = {name: 0.0 for name in fields}
    values.update(tau=1.0, T=1.0, p=c_sound2, Dp_Dtau=1.0, omegaz_over_omega=3.6)
    return Coefficients(**{k: v for k, v in values.items() if k in fields})


@pytest.mark.parametrize("g, c2", [(0.0, 0.0), (0.6, 0.0), (0.6, 0.3), (2.0, 1.0)])
def test_self_gravity_term_gives_toomres_dispersion_relation(g, c2):
    """Cold/inviscid limit: s^2 = Omega^2 - g |k| + c^2 k^2 (g = 2 pi G sigma)."""
    from ringsim.theory.linear import eigenvalues

    k = np.array([0.1, 0.3, 0.7, 1.5])
    w = eigenvalues(_cold(c2), k, isothermal=True, self_gravity=g)
    s2 = 1.0 - g * np.abs(k) + c2 * k**2
    for i in range(k.size):
        # the epicyclic pair: omega = +-i s (s^2 > 0) or +-s_real (Jeans-unstable, s^2 < 0)
        pair = sorted(w[i], key=lambda z: -abs(z))[:2]
        squares = sorted(np.real(np.array(pair) ** 2))
        np.testing.assert_allclose(squares, [-s2[i], -s2[i]], atol=1e-9)


def test_self_gravity_lowers_the_long_wave_frequency():
    from ringsim.stability import (
        default_coefficients_path,
        growth_rate,
        interpolate,
        load_coefficients,
        self_gravity_term,
    )

    c = interpolate(load_coefficients(default_coefficients_path(), 3.6), 1.4)
    k = 2 * math.pi / 150.0
    _, f0 = growth_rate(c, k)
    _, f1 = growth_rate(c, k, self_gravity=self_gravity_term(29.25))
    assert f0 > 1.0 > f1  # above Omega without gravity, below with it (the paper's Fig. 3)
    with pytest.raises(ValueError, match="lambda-cr"):
        self_gravity_term(-1.0)


def test_the_checks_script_prints_valid_commands():
    """scripts/selfgravity-checks.sh (the README's self-gravity checks): every run it
    would start is a valid ``ringsim selfgravity`` command, in the paper's box but for the
    two box-shape checks."""
    import shlex
    import subprocess
    from pathlib import Path

    from ringsim.cli import build_parser

    repo = Path(__file__).resolve().parents[1]
    res = subprocess.run(
        ["bash", str(repo / "scripts" / "selfgravity-checks.sh"), "--print"],
        capture_output=True,
        text=True,
        check=True,
    )
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 19, lines
    parser = build_parser()
    gravity = []
    boxes = []
    for line in lines:
        argv = shlex.split(line)
        args = parser.parse_args(argv[argv.index("ringsim") + 1 :])
        boxes.append((args.lx_lambda, args.ly_lambda))
        gravity.append(args.gravity)
    assert boxes.count((10.0, 4.0)) == 17 and {(5.0, 8.0), (5.0, 4.0)} < set(boxes)
    assert gravity.count("full") == 16 and gravity.count("vertical") == 3
    assert sum("--snapshots 1" in ln for ln in lines) == 6
