"""Analysis of large-box overstability runs (docs §6.1; files of ``ringsim overstability``).

Time is in orbits throughout (t = 2 pi / Omega per orbit); growth rates are returned
in units of Omega (s = d ln|A| / dt with t in 1/Omega) and as e-folding times in orbits;
frequencies are angular frequencies in units of Omega (omega / Omega = 1 for an
oscillation with a period of one orbit).

Errors: the least-squares standard errors assume independent residuals. Successive
0.05-orbit samples are correlated (oscillations near Omega, particle noise with a
correlation time of a fraction of an orbit), so the fits average the series over blocks
of ``block_orbits`` (default 1 orbit: one oscillation period, which also removes the
epicyclic modulation of |A_k|) before fitting; set ``block_orbits=None`` to fit every
sample.
"""

from __future__ import annotations

import math

import numpy as np

from ringsim.fitting import block_average, linear_fit_columns

TWO_PI = 2.0 * math.pi


def growth_rates(
    t_orbits,
    amp,
    t_min: float | None = None,
    t_max: float | None = None,
    block_orbits: float | None = 1.0,
) -> dict[str, np.ndarray]:
    """Exponential growth rate per column of ``amp`` (e.g. |A_k|, shape (n_t, n_k)).

    Least squares of ln amp against t over ``t_min <= t <= t_max`` (orbits), after
    averaging ln amp over blocks of ``block_orbits`` (module docstring).

    Returns
    -------
    dict with arrays (n_k,)
        ``rate`` and ``rate_err`` [Omega] (s in |A| ~ exp(s t), t in 1/Omega),
        ``rate_per_orbit`` and ``rate_per_orbit_err`` [1/orbit],
        ``efold_orbits`` and ``efold_orbits_err`` (1 / rate_per_orbit; negative = decay,
        inf where the rate is 0), ``ln_amp0`` (fitted ln amp at t = 0), ``n_points``.
    """
    t = np.asarray(t_orbits, dtype=float)
    y = np.asarray(amp, dtype=float)
    squeeze = y.ndim == 1
    if squeeze:
        y = y[:, None]
    sel = np.ones(t.size, bool)
    if t_min is not None:
        sel &= t >= t_min
    if t_max is not None:
        sel &= t <= t_max
    with np.errstate(divide="ignore"):
        ly = np.log(y[sel])
    tb, lyb = block_average(t[sel], ly, block_orbits)
    a, b, _, se_b = linear_fit_columns(tb, lyb)
    with np.errstate(divide="ignore", invalid="ignore"):
        efold = 1.0 / b
        efold_err = se_b / b**2
    out = {
        "rate": b / TWO_PI,
        "rate_err": se_b / TWO_PI,
        "rate_per_orbit": b,
        "rate_per_orbit_err": se_b,
        "efold_orbits": efold,
        "efold_orbits_err": efold_err,
        "ln_amp0": a,
        "n_points": np.full(b.shape, tb.size),
    }
    if squeeze:
        out = {k: v[0] for k, v in out.items()}
    return out


def dominant_k(amp, k=None) -> np.ndarray:
    """The wavenumber of the largest |A_k| at each time; amp (n_t, n_k), k default 1..n_k."""
    amp = np.asarray(amp)
    k = np.arange(1, amp.shape[-1] + 1) if k is None else np.asarray(k)
    return k[np.argmax(amp, axis=-1)]


def lomb_periodogram(t, y, freqs) -> np.ndarray:
    """Lomb normalized periodogram P(omega) of samples y(t) (Press et al., Numerical Recipes).

    ``t`` in orbits, ``freqs`` angular frequencies in units of Omega (phase omega 2 pi t).
    P = [ (sum (y-m) cos w(t-T))^2 / sum cos^2 w(t-T) + (sum (y-m) sin w(t-T))^2 /
    sum sin^2 w(t-T) ] / (2 var y), tan(2 w T) = sum sin 2wt / sum cos 2wt.
    For a pure sinusoid sampled well, the peak is ~ N/2 at its frequency; for white
    noise P is exponentially distributed with mean 1.
    """
    t = TWO_PI * np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    w = np.asarray(freqs, dtype=float)
    yc = y - y.mean()
    var = yc.var(ddof=1)
    if not var > 0:
        return np.zeros(w.shape)
    wt = np.outer(w, t)
    tau = 0.5 * np.arctan2(np.sin(2 * wt).sum(axis=1), np.cos(2 * wt).sum(axis=1))
    arg = wt - tau[:, None]
    c, s = np.cos(arg), np.sin(arg)
    cc = (c**2).sum(axis=1)
    ss = (s**2).sum(axis=1)
    pc = (c @ yc) ** 2 / np.where(cc > 0, cc, np.inf)
    ps = (s @ yc) ** 2 / np.where(ss > 0, ss, np.inf)
    return (pc + ps) / (2.0 * var)


def false_alarm_probability(power: float, n_samples: int) -> float:
    """Probability that noise gives a Lomb peak >= ``power`` (M ~ N independent freqs)."""
    return float(1.0 - (1.0 - math.exp(-power)) ** n_samples)


def oscillation_frequencies(
    t_orbits, series, freqs=None, t_min: float = 0.0, t_max: float = 20.0
) -> dict[str, np.ndarray]:
    """Peak Lomb frequency of each column of ``series`` (e.g. Re A_k, (n_t, n_k)).

    Uses ``t_min <= t <= t_max`` (default the first 20 orbits after the seed). ``freqs``
    default: 0.02 .. 3 Omega in steps of 0.002 Omega.

    Returns ``freq`` [Omega], ``power`` (normalized peak), ``fap`` (false-alarm
    probability of the peak) per column, and the full ``periodogram`` (n_freq, n_k).
    """
    t = np.asarray(t_orbits, dtype=float)
    y = np.asarray(series, dtype=float)
    if y.ndim == 1:
        y = y[:, None]
    freqs = np.arange(0.02, 3.0, 0.002) if freqs is None else np.asarray(freqs, dtype=float)
    sel = (t >= t_min) & (t <= t_max)
    pg = np.stack([lomb_periodogram(t[sel], y[sel, j], freqs) for j in range(y.shape[1])], 1)
    i = np.argmax(pg, axis=0)
    power = pg[i, np.arange(y.shape[1])]
    return {
        "freq": freqs[i],
        "power": power,
        "fap": np.array([false_alarm_probability(p, int(sel.sum())) for p in power]),
        "freqs": freqs,
        "periodogram": pg,
    }


def onset_decision(
    t_orbits,
    rms,
    t_start: float | None = None,
    n_sigma: float = 3.0,
    block_orbits: float | None = 1.0,
    min_growth: float = 0.05,
) -> dict:
    """Is the box rms <v_x^2>^(1/2) growing?

    Criterion: the least-squares growth rate of ln rms over the second half of the run
    (``t >= t_start``, default the midpoint between the first and last time), fitted
    to 1-orbit block means, exceeds ``n_sigma`` (default 3) standard errors above 0,
    *and* the fitted growth over that window, rate x duration, exceeds ``min_growth``
    (default 0.05, i.e. 5 % growth of the rms). The second condition keeps a
    statistically significant but negligible drift (e.g. an e-folding time of 10^4
    orbits in a 500-orbit run) from counting as overstability.
    The first half is skipped because the seed itself first decays (the seeded modes
    that are stable damp within a few orbits) and the layer readjusts.

    Returns ``growing`` (bool), ``rate`` and ``rate_err`` [Omega], ``efold_orbits``,
    ``significance`` (rate / rate_err), ``t_start`` and ``criterion`` (text).
    """
    t = np.asarray(t_orbits, dtype=float)
    if t_start is None:
        t_start = 0.5 * (t.min() + t.max())
    fit = growth_rates(t, np.asarray(rms, dtype=float), t_min=t_start, block_orbits=block_orbits)
    rate, err = float(fit["rate"]), float(fit["rate_err"])
    signif = rate / err if err > 0 else (math.inf if rate > 0 else 0.0)
    duration = TWO_PI * (float(np.max(t)) - t_start)  # in 1/Omega, like the rate
    growth = rate * duration
    return {
        "growing": bool(rate > 0 and signif > n_sigma and growth > min_growth),
        "growth_over_window": growth,
        "rate": rate,
        "rate_err": err,
        "efold_orbits": float(fit["efold_orbits"]),
        "significance": signif,
        "t_start": float(t_start),
        "criterion": f"least-squares d ln(rms v_x)/dt over t >= {t_start:g} orbits "
        f"({block_orbits} orbit blocks) > {n_sigma:g} standard errors above 0 and a "
        f"fitted growth of ln(rms v_x) over that window > {min_growth:g}",
    }


def mode_amplification(amp_orbit, column: int, baseline_orbits: int = 5) -> dict:
    """How far one mode rose above its seeded level: the saturation-blind spot's check.

    :func:`onset_decision` asks whether the rms is still growing in the second half of
    the run, so a wave that grew early and saturated (self-gravity: e-folding in ten
    orbits, flat afterwards) reads "not growing". This measures the rise itself.

    Parameters
    ----------
    amp_orbit : ndarray, shape (n_orbits, n_k)
        |A_k| averaged over each orbit after the seed.
    column : int
        The mode's column (e.g. the dominant k at the end).
    baseline_orbits : int
        The first orbits after the seed, whose mean is the reference level (the
        seed's amplitude, or the noise where that is larger); at most half the run.

    Returns
    -------
    dict
        ``factor``: the largest later orbit mean over the baseline mean; ``orbit``:
        its index; ``final_factor``: the last orbit's mean over the baseline mean
        (NaN and -1 for a run of less than two orbits).
    """
    a = np.asarray(amp_orbit, dtype=float)[:, column]
    if a.size < 2:
        return {"factor": math.nan, "orbit": -1, "final_factor": math.nan}
    # a short run (a test configuration): its first half is the baseline
    baseline_orbits = max(1, min(baseline_orbits, a.size // 2))
    base = float(a[:baseline_orbits].mean())
    later = a[baseline_orbits:]
    j = int(np.argmax(later))
    return {
        "factor": float(later[j] / base),
        "orbit": baseline_orbits + j,
        "final_factor": float(later[-1] / base),
    }


def analyse(ds, t_fit: tuple[float, float] | None = None, t_lomb: float = 20.0) -> dict:
    """Convenience summary of an ``overstability`` dataset (post-seed intervals only)."""
    t = ds["t"].values
    after = t > 0
    t, amp = t[after], ds["amp_k"].values[after]
    t0, t1 = t_fit if t_fit is not None else (0.5 * t.max(), t.max())
    rates = growth_rates(t, amp, t0, t1)
    osc = oscillation_frequencies(t, ds["re_k"].values[after], t_max=t_lomb)
    return {
        "k": ds["k"].values,
        "wavelength": ds["wavelength"].values,
        "growth": rates,
        "dominant_k": dominant_k(amp, ds["k"].values),
        "frequency": osc["freq"],
        "frequency_power": osc["power"],
        "onset": onset_decision(t, ds["rms_vx"].values[after]),
    }


# --------------------------------------------------------------------------- CLI
#: early fit window after the seed [orbits] (the linear phase, before saturation)
EARLY_WINDOW = (5.0, 50.0)


#: scalars copied from a self-gravitating run into its analysis
PHYSICAL_SCALARS = (
    "rho",
    "radius_m",
    "effective_radius_m",
    "vc_ratio_physical",
    "sigma",
    "lambda_cr_m",
    "lx_m",
    "ly_m",
    "omega_s",
    "rcut_m",
)


def analysis_dataset(ds, early: tuple[float, float] = EARLY_WINDOW, t_lomb: float = 20.0):
    """Small dataset summarising one ``ringsim overstability`` file (for the products).

    Growth rates per k over the early window (clipped to the run) and over the second
    half of the run; the Lomb frequency per k over the first ``t_lomb`` orbits; the
    dominant k and rms v_x per orbit; the onset decision (:func:`onset_decision`).
    """
    import xarray as xr

    from ringsim.io import add_variables

    t = ds["t"].values
    after = t > 0
    t, amp, rms = t[after], ds["amp_k"].values[after], ds["rms_vx"].values[after]
    t_end = float(t.max())
    e0, e1 = early[0], min(early[1], t_end)
    if e1 - e0 < 3.0:  # a short run: fit from its start
        e0 = 0.0
    fits = {"early": growth_rates(t, amp, e0, e1), "late": growth_rates(t, amp, 0.5 * t_end, t_end)}
    osc = oscillation_frequencies(t, ds["re_k"].values[after], t_max=min(t_lomb, t_end))
    onset = onset_decision(t, rms)
    per_orbit = max(1, int(round(1.0 / float(np.median(np.diff(t))))))
    n_orb = t.size // per_orbit
    amp_orbit = amp[: n_orb * per_orbit].reshape(n_orb, per_orbit, -1).mean(axis=1)
    rms_orbit = np.sqrt((rms[: n_orb * per_orbit] ** 2).reshape(n_orb, per_orbit).mean(axis=1))
    k = ds["k"].values
    out = xr.Dataset(
        coords={
            "k": ("k", k, {"units": "1", "long_name": "radial wavenumber index (L_x / lambda)"}),
            "wavelength": ("k", ds["wavelength"].values, {"units": "r", "long_name": "L_x / k"}),
            "orbit": (
                "orbit",
                (np.arange(n_orb) + 0.5) * per_orbit * float(np.median(np.diff(t))),
                {"units": "orbit", "long_name": "time after the seed (orbit midpoints)"},
            ),
        }
    )
    for name, fit in fits.items():
        for key, units, long_name in (
            ("rate", "Omega", "growth rate of |A_k|"),
            ("rate_err", "Omega", "standard error of the growth rate"),
            ("efold_orbits", "orbit", "e-folding time of |A_k| (negative: decay)"),
        ):
            out[f"{key}_{name}"] = (
                ("k",),
                np.asarray(fit[key], dtype=float),
                {"units": units, "long_name": f"{long_name} ({name} window)"},
            )
    out["frequency"] = (
        ("k",),
        osc["freq"],
        {"units": "Omega", "long_name": f"Lomb peak frequency of Re A_k, t <= {t_lomb:g} orbits"},
    )
    out["frequency_power"] = (("k",), osc["power"], {"units": "1", "long_name": "Lomb peak power"})
    out["frequency_fap"] = (
        ("k",),
        osc["fap"],
        {"units": "1", "long_name": "false-alarm probability of the Lomb peak"},
    )
    out["amp_orbit"] = (
        ("orbit", "k"),
        amp_orbit,
        {"units": "r Omega", "long_name": "|A_k| averaged over each orbit"},
    )
    out["rms_vx_orbit"] = (
        ("orbit",),
        rms_orbit,
        {"units": "r Omega", "long_name": "box rms v_x over each orbit"},
    )
    out["dominant_k_orbit"] = (
        ("orbit",),
        dominant_k(amp_orbit, k),
        {"units": "1", "long_name": "k of the largest orbit-mean |A_k|"},
    )
    windows = {"early": (e0, e1), "late": (0.5 * t_end, t_end)}
    scalars = {
        "omegaz": (float(ds["omegaz"]), "1", "Omega_z / Omega"),
        "tau": (float(ds["tau"]), "1", "realised optical depth"),
        "n": (int(ds["n"]), "1", "particles"),
        "lx": (float(ds.attrs["lx"]), "r", "radial box size"),
        "ly": (float(ds.attrs["ly"]), "r", "azimuthal box size"),
        "t_end": (t_end, "orbit", "orbits after the seed"),
        "growing": (int(onset["growing"]), "1", "onset decision: 1 growing, 0 not"),
        "rms_rate": (onset["rate"], "Omega", "growth rate of rms v_x (second half)"),
        "rms_rate_err": (onset["rate_err"], "Omega", "standard error of rms_rate"),
        "rms_significance": (onset["significance"], "1", "rms_rate / rms_rate_err"),
        "rms_growth_over_window": (
            onset["growth_over_window"],
            "1",
            "fitted growth of ln(rms v_x) over the second half",
        ),
        "overlap_count": (float(ds["overlap_count"]), "1", "overlapping pairs found"),
    }
    add_variables(out, scalars)
    # the physical parameters of a self-gravitating run (ringsim selfgravity), kept so that
    # products can speak in metres and m/s
    for name in PHYSICAL_SCALARS:
        if name in ds:
            out[name] = ((), float(ds[name]), dict(ds[name].attrs))
    if "Q_T" in ds:
        last = ds["t"].values > t_end - 1.0
        out["Q_T_end"] = (
            (),
            float(np.nanmean(ds["Q_T"].values[last])),
            {"units": "1", "long_name": "Toomre Q_T = c_r Omega/(pi G sigma), last orbit"},
        )
    for name, (w0, w1) in windows.items():
        out[f"window_{name}"] = (
            ("bound",),
            np.array([w0, w1]),
            {"units": "orbit", "long_name": f"{name} fit window after the seed"},
        )
    out.attrs = {
        "title": "ringsim overstability analysis",
        "onset_criterion": onset["criterion"],
        "source_git_commit": ds.attrs.get("git_commit", "unknown"),
        "source_config": ds.attrs.get("config", ""),
        "gravity": ds.attrs.get("gravity", "none"),
        "size_distribution": ds.attrs.get("size_distribution", "identical"),
    }
    return out
