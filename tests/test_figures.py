"""What the figures draw, inspected on the Matplotlib objects (Agg backend, synthetic data).

- Figs. 6, 11, 12 show the published Table I values as artists labelled
  "Salo et al. (2001)" whose data are the published numbers;
- Fig. 13(a)'s legend lists exactly the drawn artists;
- the beta_cr figure: a title, mathtext legends, theory curves inside the axes, smooth in
  tau, and a statement that the runs' rates and the theory's are different quantities.
"""

from __future__ import annotations

import csv
import io
import math
import re

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from test_products import PUBLISHED, load_script, steady_files  # noqa: E402, F401

from ringsim.theory import linear  # noqa: E402

SALO = "Salo et al. (2001)"


def published_csv() -> dict[float, dict[str, np.ndarray]]:
    """The published Table I read here independently: Omega_z -> column -> values by tau."""
    text = "".join(ln for ln in PUBLISHED.read_text().splitlines(True) if ln[:1] != "#")
    rows: dict[float, list[dict[str, float]]] = {}
    for r in csv.DictReader(io.StringIO(text)):
        vals = {k: float(v) for k, v in r.items()}
        rows.setdefault(vals["omegaz_over_omega"], []).append(vals)
    out = {}
    for oz, items in rows.items():
        items.sort(key=lambda r: r["tau"])
        out[oz] = {k: np.array([r[k] for r in items]) for k in items[0]}
    return out


def salo_lines(ax) -> list[Line2D]:
    return [ln for ln in ax.get_lines() if SALO in str(ln.get_label())]


def legend_texts(fig) -> list[str]:
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    return [t.get_text() for leg in legends for t in leg.get_texts()]


def steady_dataset(steady_files):  # noqa: F811
    common = load_script("_common")
    return common.load_steady(list(steady_files.values()))


def published_tables():
    return load_script("_coefficients").read_published(PUBLISHED)


def assert_same_points(line: Line2D, x, y) -> None:
    np.testing.assert_allclose(np.asarray(line.get_xdata(), float), x, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(line.get_ydata(), float), y, rtol=1e-12)


def _fig(result):
    return result[0] if isinstance(result, tuple) else result


# --------------------------------------------------------------------------- Figs. 6, 11, 12
def test_fig06_shows_published_viscous_gain(steady_files):  # noqa: F811
    fig06 = load_script("fig06")
    fig = _fig(fig06.figure(steady_dataset(steady_files), published_tables()))
    pub = published_csv()
    # columns: Omega_z/Omega = 1.0, 2.0, 3.6 (sorted); 2.0 is not published
    top = [ax for ax in fig.axes if ax.get_title()]
    titles = [ax.get_title() for ax in top]
    found = 0
    for ax, title in zip(top, titles, strict=True):
        lines = salo_lines(ax)
        oz = next((o for o in pub if f"= {o:.1f}$" in title), None)
        if oz is None:
            assert not lines, title
            continue
        assert len(lines) == 1, title
        assert_same_points(lines[0], pub[oz]["tau"], 2 * np.pi * 2.25 * pub[oz]["nu"])
        assert lines[0].get_linestyle() == "None"  # markers only
        found += 1
    assert found == 2
    assert sum(SALO in t for t in legend_texts(fig)) == 1


def test_fig11_shows_published_columns(steady_files):  # noqa: F811
    fig11 = load_script("fig11")
    fig, _top = fig11.figure(steady_dataset(steady_files), published_tables())
    pub = published_csv()
    axes = np.array(fig.axes).reshape(2, 3)
    panels = {
        (0, 0): ("tau", lambda c: c["T"]),
        (0, 1): ("tau", lambda c: c["p"] / c["tau"]),
        (0, 2): ("tau", lambda c: c["nu"]),
        (1, 0): ("tau", lambda c: c["wc_over_omega"]),
        (1, 1): ("wc_over_omega", lambda c: c["p"] / c["tau"]),
        (1, 2): ("wc_over_omega", lambda c: c["nu"]),
    }
    for (i, j), (xname, yfun) in panels.items():
        lines = salo_lines(axes[i, j])
        assert len(lines) == 2, (i, j)  # Omega_z/Omega = 1.0 and 3.6
        for line in lines:
            oz = 1.0 if "1.0" in line.get_label() else 3.6
            assert_same_points(line, pub[oz][xname], yfun(pub[oz]))
    texts = legend_texts(fig)
    assert sum(t.startswith(SALO) for t in texts) == 2


def test_fig12_shows_published_rms_dispersion(steady_files):  # noqa: F811
    fig12 = load_script("fig12")
    ds = steady_dataset(steady_files)
    fig, _top = fig12.figure(ds, published_tables())
    pub = published_csv()
    axes = np.array(fig.axes).reshape(2, 3)
    for row, xname in ((0, "tau"), (1, "wc_over_omega")):
        lines = salo_lines(axes[row, 0])
        assert len(lines) == 2
        for line in lines:
            oz = 1.0 if "1.0$" in line.get_label() else 3.6
            assert_same_points(line, pub[oz][xname], np.sqrt(pub[oz]["T"]))
    assert sum(t.startswith(SALO) for t in legend_texts(fig)) == 2
    # the simulation's rms dispersion sqrt(T) is drawn next to it, one line per Omega_z
    lines = [ln for ln in axes[0, 0].get_lines() if ln.get_linestyle() == "-."]
    assert len(lines) == ds.sizes["omegaz"]
    for ln, oz in zip(lines, ds.omegaz.values, strict=True):
        np.testing.assert_allclose(ln.get_xdata(), ds.tau.values)
        np.testing.assert_allclose(ln.get_ydata(), np.sqrt(ds["T"].sel(omegaz=oz).values))


# --------------------------------------------------------------------------- Fig. 13
def gathered(local_kappa: bool = True) -> xr.Dataset:
    tau = np.array([0.25, 0.5, 1.0])
    ds = xr.Dataset(coords={"omegaz": [3.6], "tau": tau})
    for q, scale in (("nu", 1.0), ("zeta", 3.0), ("kappa", 6.0)):
        for suffix, f in (("", 1.0), ("_local", 0.4), ("_nonlocal", 0.6)):
            if q == "kappa" and suffix == "_local" and not local_kappa:
                continue
            v = scale * f * (1 + tau)[None, :]
            ds[f"{q}{suffix}"] = (("omegaz", "tau"), v)
            ds[f"{q}{suffix}_err"] = (("omegaz", "tau"), 0.01 * v)
    return ds


def drawn_labels(ax) -> list[str]:
    artists = list(ax.containers) + list(ax.get_lines())
    return [str(a.get_label()) for a in artists if not str(a.get_label()).startswith("_")]


@pytest.mark.parametrize("local_kappa", [True, False])
def test_fig13_legends_list_exactly_what_is_drawn(local_kappa):
    fig13 = load_script("fig13")
    pub = load_script("_coefficients").published_for(published_tables(), 3.6)
    fig = fig13.figure(gathered(local_kappa), 3.6, pub, "smoothed")
    ax_parts, ax_tot = fig.axes[:2]
    texts = [t.get_text() for t in ax_parts.get_legend().get_texts()]
    assert sorted(texts) == sorted(drawn_labels(ax_parts))
    assert len(texts) == (6 if local_kappa else 5)
    # each entry's artist is drawn in the style its text names (no solid lines in (a))
    by_label = {str(c.get_label()): c for c in ax_parts.containers}
    for text in texts:
        style = by_label[text][0].get_linestyle()
        assert style == ("--" if "nonlocal" in text else ":"), text
    tot = [t.get_text() for t in ax_tot.get_legend().get_texts()]
    assert [t for t in tot if "Table I" not in t] == drawn_labels(ax_tot)


# --------------------------------------------------------------------------- beta_cr
LX, KMAX = 310.0, 30


def analysis(tau: float, growing: bool, rate_scale: float) -> xr.Dataset:
    k = np.arange(1, KMAX + 1)
    lam = LX / k
    rate = rate_scale * np.exp(-(((np.log(lam) - np.log(100.0)) / 0.7) ** 2)) - 2e-4
    ds = xr.Dataset(
        {
            "wavelength": (("k",), lam),
            "rate_early": (("k",), rate),
            "rate_err_early": (("k",), np.full(k.size, 1e-4)),
            "rate_late": (("k",), rate),
            "rate_err_late": (("k",), np.full(k.size, 1e-4)),
            "tau": tau,
            "omegaz": 3.6,
            "lx": LX,
            "growing": int(growing),
            "rms_rate": 0.5 * rate_scale,
            "rms_rate_err": 1e-4,
            "t_end": 100.0,
            "ly": 20.0,
            "rms_vx_orbit": (("orbit",), 2.0 * np.exp(0.5 * rate_scale * np.arange(100))),
        },
        coords={"k": k, "orbit": np.arange(100) + 0.5},
    )
    return ds


def survey_runs() -> list[xr.Dataset]:
    return [
        analysis(0.6, False, 1e-4),
        analysis(0.8, False, 3e-4),
        analysis(1.0, True, 3e-3),
        analysis(1.2, True, 5e-3),
    ]


def betacr_figure():
    betacr = load_script("betacr")
    ov = load_script("_overstability")
    runs = survey_runs()
    table = linear.load_coefficients(PUBLISHED, 3.6)
    groups = {3.6: runs}
    results = {3.6: {"lx": LX, "kmax": KMAX, "bracket": ov.onset_bracket(runs)}}
    tables = {3.6: {"own": table, "published": table}}
    fig, rect = betacr.figure(groups, results, tables)
    return fig, rect, table


@pytest.fixture(scope="module")
def betacr_fig():
    return betacr_figure()


def _outside_math(text: str) -> str:
    return re.sub(r"\$[^$]*\$", "", text)


def test_betacr_title_and_mathtext_legends(betacr_fig):
    fig, rect, _ = betacr_fig
    assert fig._suptitle is not None and r"\beta_{\rm cr}" in fig._suptitle.get_text()
    texts = legend_texts(fig)
    assert any(r"$\zeta=\nu$" in t for t in texts)
    assert any(r"$\tau = " in t for t in texts)
    for t in texts:
        plain = _outside_math(t)
        assert "zeta =" not in t and "tau =" not in plain, t
        assert not re.search(r"\b(zeta|tau|nu|kappa)\b", plain), t
    assert 0 < rect[1] < rect[3] < 1


def test_betacr_says_runs_and_theory_rates_differ(betacr_fig):
    fig, _, _ = betacr_fig
    text = " ".join(t.get_text() for t in fig.texts).replace("\n", " ")
    assert "NOT the same quantity" in text
    assert "rms $v_x$" in text and "fastest" in text
    for t in fig.texts:  # wrapped lines never split a $...$ expression
        for line in t.get_text().splitlines():
            assert line.count("$") % 2 == 0, line


def test_betacr_tau_panels_contain_the_theory_curves(betacr_fig):
    fig, _, table = betacr_fig
    ax = fig.axes[1]
    theory = [ln for ln in ax.get_lines() if str(ln.get_label()).startswith("(")]
    assert len(theory) == 6  # (i)-(iii), own and published coefficients
    lo, hi = ax.get_ylim()
    xlo, xhi = ax.get_xlim()
    for ln in theory:
        x, y = np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)
        assert x.size >= 200  # a fine tau grid
        assert x.min() == pytest.approx(min(r.tau for r in table))
        assert x.max() == pytest.approx(max(r.tau for r in table))
        ok = np.isfinite(y)
        assert ok.all()
        assert lo <= y.min() and y.max() <= hi, ln.get_label()
        assert xlo <= x.min() and x.max() <= xhi


def test_betacr_wavelength_panels_clip_only_deliberately(betacr_fig):
    fig, _, _ = betacr_fig
    ax = fig.axes[0]
    lo, hi = ax.get_ylim()
    curves = [ln for ln in ax.get_lines() if ln.get_linestyle() == "-" and len(ln.get_xdata()) > 50]
    assert curves
    clipped = 0
    for ln in curves:
        y = np.asarray(ln.get_ydata(), float)
        assert y.max() <= hi  # the maxima (the interesting part) are inside
        clipped += int(y.min() < lo)
    markers = [ln for ln in ax.get_lines() if ln.get_marker() == "v"]
    assert len(markers) == clipped  # every curve that leaves the bottom is marked
    if clipped:
        assert any("leaves the axis" in t.get_text() for t in ax.texts)


def test_onset_figure_title_and_mathtext_legends():
    onset = load_script("onset")
    fig = onset.figure({3.6: survey_runs()})
    assert fig._suptitle is not None and fig._suptitle.get_text()
    texts = legend_texts(fig)
    assert any(r"$\tau = 0.6$" in t for t in texts)
    for t in texts:
        plain = _outside_math(t)
        assert not re.search(r"\b(tau|v_x|A_k)\b", plain), t
    assert fig.axes[1].get_xlabel() == r"optical depth $\tau$"


def test_smooth_interpolation_has_no_kinks_at_the_table_rows():
    ov = load_script("_overstability")
    table = linear.load_coefficients(PUBLISHED, 3.6)
    taus = [r.tau for r in table]
    for r in table:  # reproduces the rows
        c = ov.smooth_interpolate(table, r.tau)
        for name in ("nu", "p", "T", "kappa", "beta", "Dnu_DT"):
            assert getattr(c, name) == pytest.approx(getattr(r, name), rel=1e-9, abs=1e-12)
    h = 1e-6
    for t in taus[1:-1]:  # one-sided slopes agree at the interior rows (continuous derivative)
        for name in ("nu", "zeta", "kappa", "Dp_Dtau"):

            def f(x, name=name):
                return getattr(ov.smooth_interpolate(table, x), name)

            left = (f(t) - f(t - h)) / h
            right = (f(t + h) - f(t)) / h
            assert left == pytest.approx(right, rel=2e-2, abs=1e-3), (name, t)
    # the linear interpolation of the tables does have a kink there
    lin = [linear.interpolate(table, x).kappa for x in (0.5 - h, 0.5, 0.5 + h)]
    assert not math.isclose((lin[1] - lin[0]) / h, (lin[2] - lin[1]) / h, rel_tol=0.1)
    with pytest.raises(ValueError):
        ov.smooth_interpolate(table, 3.0)


# --------------------------------------------------------------------------- Figs. 2c, 3
def all_texts(fig) -> list[str]:
    """Titles, axis labels, legend entries and free texts of a figure."""
    out = legend_texts(fig) + [t.get_text() for t in fig.texts]
    if fig._suptitle is not None:
        out.append(fig._suptitle.get_text())
    for ax in fig.axes:
        out += [ax.get_xlabel(), ax.get_ylabel(), ax.get_title(), ax.get_title("left")]
        out += [t.get_text() for t in ax.texts]
    return [t for t in out if t]


PLAIN_SYMBOL = re.compile(r"\b(tau|zeta|nu|kappa|Omega_z|v_x|A_k)\b|\[r\]|\d r\b")


def assert_symbols_in_mathtext(fig) -> None:
    for text in all_texts(fig):
        assert not PLAIN_SYMBOL.search(_outside_math(text)), text


def test_fig02c_units_and_symbols_in_mathtext():
    fig02c = load_script("fig02c")
    t = 99.0 + 0.05 * np.arange(21)
    x = np.linspace(-290, 290, 30)
    wave = np.sin(2 * np.pi * x / 120)[None, :] * np.cos(2 * np.pi * t)[:, None]
    ds = xr.Dataset(
        {
            "tau_zone": (("t", "x"), 1.4 + 0.5 * wave),
            "H_zone": (("t", "x"), 2.5 + wave),
            "vx_zone": (("t", "x"), 10 * wave),
            "vy_zone": (("t", "x"), 5 * wave),
            "x_zone": (("x",), x),
            "omegaz": 3.6,
            "tau": 1.4,
        },
        coords={"t": t},
        attrs={"lx": 583.0, "ly": 20.0},
    )
    fig = fig02c.figure(ds)
    assert fig.axes[-1].get_xlabel() == r"radial position $x$  [$r$]"
    assert_symbols_in_mathtext(fig)


@pytest.mark.parametrize("covered", [True, False])
def test_fig03_units_and_symbols_in_mathtext(covered):
    fig03 = load_script("fig03")
    lx, k = 1166.0, np.arange(1, 31)
    lam = lx / k
    d = xr.Dataset(
        {
            "wavelength": (("k",), lam),
            "frequency": (("k",), 1 + 300 / lam**1.5),
            "frequency_fap": (("k",), np.where(k < 25, 1e-4, 0.5)),
            "omegaz": 3.6,
            "tau": 1.4 if covered else 3.0,
            "lx": lx,
            "t_end": 40.0,
        },
        coords={"k": k},
    )
    table = linear.load_coefficients(PUBLISHED, 3.6)
    fig = fig03.figure(d, [("ringsim", table, "-"), ("SSS01", None, "--")])
    ax = fig.axes[0]
    assert ax.get_xlabel() == r"wavelength $\lambda = L_x/k$  [$r$]"
    labels = [
        t.get_text() for t in ax.get_xticklabels(minor=False) + ax.get_xticklabels(minor=True)
    ]
    assert not any("times" in lab or "^" in lab for lab in labels)  # plain numbers
    assert len(ax.get_lines()) > (2 if covered else 0)
    assert_symbols_in_mathtext(fig)
    assert any("outside its table" in t.get_text() for t in ax.texts) != covered


def test_fig04b_units_and_symbols_in_mathtext():
    runs = []
    for oz, scale in ((3.6, 5e-3), (1.0, 1e-4)):
        d = analysis(1.4, oz == 3.6, scale)
        d["omegaz"] = oz
        d["dominant_k_orbit"] = (("orbit",), np.full(d.sizes["orbit"], 4))
        runs.append(d)
    fig = load_script("fig04b").figure(runs)
    assert r"$L_x \times L_y$ = 310 $r$ $\times$ 20 $r$" in fig.axes[0].get_title()
    assert any("$k$ = 4" in t for t in legend_texts(fig))
    assert_symbols_in_mathtext(fig)


def test_onset_and_betacr_symbols_in_mathtext(betacr_fig):
    assert_symbols_in_mathtext(betacr_fig[0])
    assert_symbols_in_mathtext(load_script("onset").figure({3.6: survey_runs()}))


def test_betacr_bands_are_drawn_around_the_own_theory_curves():
    """With sampled own coefficients the tau panel shades a band per theory variant; the
    band's data are the sampled predictions' 16th-84th percentiles, and with the errors
    of the published table taken as 5 % the central curve lies inside the band."""
    from dataclasses import replace

    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    from ringsim.theory import uncertainty

    betacr = load_script("betacr")
    ov = load_script("_overstability")
    runs = survey_runs()
    table = linear.load_coefficients(PUBLISHED, 3.6)
    names = ("p", "T", "nu", "zeta", "kappa", "Dp_Dtau", "beta", "Dp_DT", "Dnu_DT", "E_T")
    errors = [replace(r, **{f: 0.05 * abs(getattr(r, f)) for f in names}) for r in table]
    samples = uncertainty.sample_tables(table, errors, 12, seed=4)
    info = {"lx": LX, "kmax": KMAX, "bracket": ov.onset_bracket(runs), "samples": samples}
    fig, _ = betacr.figure({3.6: runs}, {3.6: info}, {3.6: {"own": table, "published": table}})
    ax = fig.axes[1]
    bands = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(bands) >= 3  # (i)-(iii); the runs' bracket is a patch, not a collection
    grid, lo, hi = betacr.tau_curve_band(samples, LX, KMAX, False, False)
    central = betacr.theory_vs_tau(table, LX, KMAX, False, False, n=grid.size)[1]
    inside = np.isfinite(lo) & (lo <= central + 1e-12) & (central <= hi + 1e-12)
    assert inside.mean() > 0.8
    plt.close(fig)
