"""Gravity wakes in a snapshot: the surface density's Fourier modes in the sheared box.

At a time whose shear offset is D, the image of a particle at (x, y) lies at
(x + L_x, y - D), so the surface density is periodic in x only at fixed sheared azimuth
eta = y + (D / L_x) x. Its 2-D FFT in (x, eta) has modes exp(i (k_x x + k_y eta)), whose
physical wavevector is K = (k_x + (D / L_x) k_y, k_y) -- the same mapping the gravity
mesh uses (docs/gravity.md). A mode with K_y = 0 is axisymmetric (a radial wave); one
with K_y != 0 is an inclined structure whose crests make the angle
atan(|K_y| / |K_x|) with the azimuthal direction and trail (the outer side lags, as the
Keplerian shear makes every structure do) when K_x K_y > 0.

The strongest mode's pitch can only take the angles that the box's wavevector lattice
(and the snapshot's shear offset) allow: in a 4 lambda_cr-wide box a lambda_cr wake at
offset 0 has 14 deg or 30 deg, nothing between. :func:`autocorrelation_pitch` measures
the orientation of the density's autocorrelation instead (the elongated central peak that
wakes give, as Salo et al. 2004 measured wake pitch angles), which averages over every
mode and takes any value.
"""

from __future__ import annotations

import math

import numpy as np


def _sheared_histogram(x, y, mass, lx, ly, offset, cell) -> np.ndarray:
    """Mass per cell on the (x, eta = y + (D / L_x) x) grid, shape (nx, ny), periodic."""
    nx = max(4, int(round(lx / cell)))
    ny = max(4, int(round(ly / cell)))
    eta = y + (offset / lx) * x
    eta = eta - ly * np.floor(eta / ly + 0.5)
    hist, _, _ = np.histogram2d(
        x, eta, bins=[nx, ny], range=[[-0.5 * lx, 0.5 * lx], [-0.5 * ly, 0.5 * ly]], weights=mass
    )
    return hist


def sheared_modes(
    x: np.ndarray, y: np.ndarray, mass: np.ndarray, lx: float, ly: float, offset: float, cell: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Power of the surface-density modes of one snapshot.

    Parameters
    ----------
    x, y : ndarray, shape (N,)
        Positions in the box [m], x in [-L_x/2, L_x/2), y in [-L_y/2, L_y/2).
    mass : ndarray, shape (N,)
        Masses (any unit).
    lx, ly, offset : float
        Box sides and shear offset D of the snapshot [m].
    cell : float
        Wanted cell size [m] (rounded so that the cells tile the box).

    Returns
    -------
    (kx, ky, power) : ndarrays, shape (nx, ny // 2 + 1)
        Physical wavevector components [rad m^-1] and |FFT|^2 of the mass per cell,
        normalised by (total mass)^2; only k_y >= 0 (the others are complex conjugates).
    """
    hist = _sheared_histogram(x, y, mass, lx, ly, offset, cell)
    nx, ny = hist.shape
    shear = offset / lx
    power = np.abs(np.fft.rfft2(hist)) ** 2 / float(np.sum(mass)) ** 2
    kx = 2.0 * math.pi * np.fft.fftfreq(nx, lx / nx)
    ky = 2.0 * math.pi * np.fft.rfftfreq(ny, ly / ny)
    kx_phys = kx[:, None] + shear * ky[None, :]
    ky_phys = np.broadcast_to(ky[None, :], kx_phys.shape)
    return kx_phys, np.array(ky_phys), power


def wake_analysis(
    x: np.ndarray,
    y: np.ndarray,
    mass: np.ndarray,
    lx: float,
    ly: float,
    offset: float,
    lambda_cr: float,
    band: tuple[float, float] = (0.3, 3.0),
) -> dict:
    """The strongest inclined (wake) mode and the wake share of the power in a band.

    Parameters
    ----------
    x, y, mass, lx, ly, offset
        As :func:`sheared_modes` [m].
    lambda_cr : float
        Toomre's critical wavelength [m]; cells are lambda_cr / 16.
    band : (float, float)
        Wavelengths counted, in lambda_cr.

    Returns
    -------
    dict
        ``wavelength_m`` (2 pi / |K| of the strongest non-axisymmetric mode in the band),
        ``pitch_deg`` (its crests' angle from the azimuthal direction), ``trailing``
        (bool), ``nonaxisymmetric_ratio`` (power in non-axisymmetric modes / power in
        axisymmetric modes, both within the band; both signs of K counted).
    """
    kx, ky, power = sheared_modes(x, y, mass, lx, ly, offset, lambda_cr / 16.0)
    kmod = np.hypot(kx, ky)
    with np.errstate(divide="ignore"):
        wavelength = np.where(kmod > 0, 2.0 * math.pi / kmod, np.inf)
    inside = (wavelength >= band[0] * lambda_cr) & (wavelength <= band[1] * lambda_cr)
    axi = inside & (ky == 0.0)
    nonaxi = inside & (ky > 0.0)
    if not nonaxi.any():
        raise ValueError(f"no non-axisymmetric mode between {band} lambda_cr in this box")
    j = np.argmax(np.where(nonaxi, power, -1.0))
    kxj, kyj = float(kx.flat[j]), float(ky.flat[j])
    axi_power = float(np.sum(power[axi]))
    return {
        "wavelength_m": float(wavelength.flat[j]),
        "pitch_deg": math.degrees(math.atan2(abs(kyj), abs(kxj))),
        "trailing": kxj * kyj > 0.0,
        "nonaxisymmetric_ratio": 2.0 * float(np.sum(power[nonaxi])) / axi_power
        if axi_power > 0
        else math.inf,
    }


def autocorrelation_pitch(
    x: np.ndarray,
    y: np.ndarray,
    mass: np.ndarray,
    lx: float,
    ly: float,
    offset: float,
    lambda_cr: float,
    radius: float = 0.5,
) -> dict:
    """Wake orientation from the surface density's autocorrelation.

    The autocorrelation C(Delta x, Delta y) of the density contrast is computed on the
    sheared grid (a lag (Delta x, Delta eta) there is the physical lag
    (Delta x, Delta eta - (D / L_x) Delta x)). Wakes make its central peak a ridge along
    their crests; the principal axes of the positive C within ``radius`` lambda_cr of zero
    lag (zero lag itself, which holds the shot noise, left out) give the ridge's direction.

    Parameters
    ----------
    x, y, mass, lx, ly, offset
        As :func:`sheared_modes` [m].
    lambda_cr : float
        Toomre's critical wavelength [m]; cells are lambda_cr / 16.
    radius : float
        Lags used, in lambda_cr (0.5: the central ridge of lambda_cr wakes, whose
        neighbouring troughs are at half a wavelength).

    Returns
    -------
    dict
        ``pitch_deg`` (the ridge's angle from the azimuthal direction, 0-90),
        ``trailing`` (bool: the ridge's outer end lags, dy/dx < 0) and ``axis_ratio``
        (ratio of the principal second moments, >= 1; near 1 there is no preferred
        direction and the pitch means nothing).
    """
    hist = _sheared_histogram(x, y, mass, lx, ly, offset, lambda_cr / 16.0)
    nx, ny = hist.shape
    contrast = hist / hist.mean() - 1.0
    acf = np.fft.irfft2(np.abs(np.fft.rfft2(contrast)) ** 2, s=contrast.shape)
    dx = np.fft.fftfreq(nx, 1.0 / lx)[:, None]  # lags wrapped to [-L/2, L/2)
    deta = np.fft.fftfreq(ny, 1.0 / ly)[None, :]
    dy = deta - (offset / lx) * dx
    dy = dy - ly * np.floor(dy / ly + 0.5)
    dx = np.broadcast_to(dx, dy.shape)
    use = (np.hypot(dx, dy) <= radius * lambda_cr) & (acf > 0.0)
    use[0, 0] = False
    w = np.where(use, acf, 0.0)
    mxx, mxy, myy = (
        float(np.sum(w * dx * dx)),
        float(np.sum(w * dx * dy)),
        float(np.sum(w * dy * dy)),
    )
    # major axis at angle phi from the radial direction
    phi = 0.5 * math.atan2(2.0 * mxy, mxx - myy)
    half_trace = 0.5 * (mxx + myy)
    root = math.hypot(0.5 * (mxx - myy), mxy)
    major, minor = half_trace + root, half_trace - root
    return {
        "pitch_deg": 90.0 - abs(math.degrees(phi)),
        "trailing": mxy < 0.0,
        "axis_ratio": major / minor if minor > 0 else math.inf,
    }


#: what :func:`wake_history` gives per snapshot (besides ``t_orbit``)
HISTORY_KEYS = (
    "mode_lambda_m",
    "mode_pitch_deg",
    "mode_trailing",
    "nonaxisymmetric_ratio",
    "acf_pitch_deg",
    "acf_trailing",
    "acf_axis_ratio",
)


def wake_history(run) -> dict[str, np.ndarray]:
    """Both wake analyses at every stored snapshot of a self-gravity run.

    Wakes are transient: they form, shear out and re-form within an orbit or two, so one
    snapshot's pitch and wavelength scatter (by about 4 deg and 0.25 lambda_cr for the
    strongest mode at rho = 450). The snapshots of ``ringsim selfgravity --snapshots``
    give their time history and so a mean with a standard error.

    Parameters
    ----------
    run : xarray.Dataset
        A ``ringsim selfgravity`` run of identical particles with snapshots (``snap_x``,
        ``snap_y`` [r], ``snap_offset`` [r], coordinate ``snap_t`` [orbits since the
        seed]) and its ``radius_m``, ``lx_m``, ``ly_m``, ``lambda_cr_m``.

    Returns
    -------
    dict of ndarray, each of shape (S,)
        ``t_orbit``; the strongest inclined mode (:func:`wake_analysis`):
        ``mode_lambda_m``, ``mode_pitch_deg``, ``mode_trailing``,
        ``nonaxisymmetric_ratio``; the autocorrelation ridge
        (:func:`autocorrelation_pitch`): ``acf_pitch_deg``, ``acf_trailing``,
        ``acf_axis_ratio``.
    """
    for name in ("snap_x", "snap_y", "snap_offset"):
        if name not in run:
            raise ValueError(
                f"the run has no {name}: run ringsim selfgravity with --snapshots EVERY"
            )
    r = float(run["radius_m"])
    lx, ly, lam = float(run["lx_m"]), float(run["ly_m"]), float(run["lambda_cr_m"])
    xs = run["snap_x"].values
    ys = run["snap_y"].values
    offsets = run["snap_offset"].values
    mass = np.ones(xs.shape[1])
    keys = HISTORY_KEYS
    out = {key: np.empty(xs.shape[0]) for key in keys}
    for s in range(xs.shape[0]):
        x = xs[s].astype(float) * r
        y = ys[s].astype(float) * r
        snapshot = (x, y, mass, lx, ly, float(offsets[s]) * r, lam)
        mode = wake_analysis(*snapshot)
        acf = autocorrelation_pitch(*snapshot)
        values = (
            mode["wavelength_m"],
            mode["pitch_deg"],
            mode["trailing"],
            mode["nonaxisymmetric_ratio"],
            acf["pitch_deg"],
            acf["trailing"],
            acf["axis_ratio"],
        )
        for key, value in zip(keys, values, strict=True):
            out[key][s] = float(value)
    out["t_orbit"] = np.asarray(run["snap_t"].values, dtype=float)
    return out


def time_mean(values: np.ndarray, t: np.ndarray, after: float) -> tuple[float, float, float]:
    """Mean, its standard error and the standard deviation of ``values`` at t >= after.

    The standard error treats the snapshots as independent, which holds for snapshots an
    orbit or more apart (a wake lives about an orbit); closer ones understate it.
    """
    sel = np.asarray(values, float)[np.asarray(t) >= after]
    sel = sel[np.isfinite(sel)]
    if sel.size == 0:
        return math.nan, math.nan, math.nan
    if sel.size == 1:
        return float(sel[0]), math.nan, math.nan
    sd = float(np.std(sel, ddof=1))
    return float(np.mean(sel)), sd / math.sqrt(sel.size), sd
