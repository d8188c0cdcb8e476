"""The accuracy-contract particle set and the error measures (issue 13).

A 200-particle layer in 583 m x 233 m with masses giving sigma = 840 kg m^-2,
z ~ N(0, 2.5 m), 50 particles in 25 close pairs 4.5-15 m apart; the errors are
rms |a - a_exact| / rms |a_exact| and, per particle, |a - a_exact| /
max(|a_exact,i|, 0.1 rms |a_exact|).
"""

from __future__ import annotations

import numpy as np

CONTRACT_LX = 583.0
CONTRACT_LY = 233.0
CONTRACT_SIGMA = 840.0
CONTRACT_N = 200
CONTRACT_PAIRS = 25


def contract_layer(seed: int = 1, n: int = CONTRACT_N) -> tuple[np.ndarray, np.ndarray]:
    """Positions (n, 3) [m] and masses (n,) [kg] of the contract's test layer."""
    rng = np.random.default_rng(seed)
    lx, ly = CONTRACT_LX, CONTRACT_LY
    pos = np.empty((n, 3))
    pos[:, 0] = rng.uniform(-0.5 * lx, 0.5 * lx, n)
    pos[:, 1] = rng.uniform(-0.5 * ly, 0.5 * ly, n)
    pos[:, 2] = rng.normal(0.0, 2.5, n)
    npairs = min(CONTRACT_PAIRS, n // 2)
    for k in range(npairs):
        i, j = 2 * k, 2 * k + 1
        d = rng.uniform(4.5, 15.0)
        phi = rng.uniform(0.0, 2.0 * np.pi)
        cz = rng.uniform(-0.3, 0.3)
        sz = np.sqrt(1.0 - cz * cz)
        pos[j] = pos[i] + d * np.array([sz * np.cos(phi), sz * np.sin(phi), cz])
    # back into the box (plain periodic wrap: the set is only a configuration)
    pos[:, 0] -= lx * np.floor(pos[:, 0] / lx + 0.5)
    pos[:, 1] -= ly * np.floor(pos[:, 1] / ly + 0.5)
    mass = np.full(n, CONTRACT_SIGMA * lx * ly / n)
    return pos, mass


def force_errors(acc: np.ndarray, exact: np.ndarray, mass: np.ndarray) -> dict[str, float]:
    """rms and worst relative errors and the relative momentum sum.

    Returns
    -------
    dict
        ``rms``: rms |a - a_exact| / rms |a_exact|; ``worst``: max_i |a_i - a_exact,i|
        / max(|a_exact,i|, 0.1 rms |a_exact|); ``momentum``: |sum m a| /
        sum m |a_exact|.
    """
    err = np.linalg.norm(acc - exact, axis=1)
    mag = np.linalg.norm(exact, axis=1)
    rms = np.sqrt(np.mean(mag**2))
    return {
        "rms": float(np.sqrt(np.mean(err**2)) / rms),
        "worst": float(np.max(err / np.maximum(mag, 0.1 * rms))),
        "momentum": float(np.linalg.norm((mass[:, None] * acc).sum(axis=0)) / np.sum(mass * mag)),
    }
