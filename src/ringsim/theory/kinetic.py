"""Dense-gas kinetic theories of the transport coefficients (docs §5.6).

Ratios κ/ν and ζ/ν against the volume filling factor φ for: Enskog dense elastic hard
spheres (Chapman & Cowling 1970), Lun, Savage, Jeffrey & Chepurniy (1984), the
reconstructed Jenkins & Richman (1985) form and Garzó & Dufty (1999), as docs §5.6
(``docs/measurements.md``) states them; each function says which form it implements and
how far it is verified. Fig. 17 plots them beside the measured ratios. The Carnahan–
Starling contact value g0 is the pair distribution of every theory here.
"""

from __future__ import annotations

import math

import numpy as np

#: converged dilute hard-sphere lambda0/eta0 for q = -lambda grad T, T = <c^2>/3
#: (= (15/4) * 1.025 / 1.016 to rounding; notes section 0)
LAMBDA0_OVER_ETA0_CONVERGED = 3.784
#: first-Sonine dilute lambda0/eta0 (notes section 0)
LAMBDA0_OVER_ETA0_SONINE1 = 15.0 / 4.0


def g0_carnahan_starling(phi):
    """Contact value of the pair distribution, g0 = (1 - phi/2) / (1 - phi)^3.

    Carnahan-Starling (notes section 0; docs §5.6). It does not diverge at random close
    packing, so curves beyond phi ~ 0.5 are only indicative (notes section 5).
    """
    phi = np.asarray(phi, float)
    return (1.0 - 0.5 * phi) / (1.0 - phi) ** 3


def enskog_ratios(phi) -> dict[str, np.ndarray]:
    """Enskog dense elastic hard spheres (Chapman & Cowling 1970, section 16.5).

    Status: coefficients DERIVED (notes section 1: re-derived from the e = 1 limit of the
    Lun et al. / Garzo-Dufty expressions and rescaled to the converged dilute values;
    they reproduce the quoted 0.7614, 1.002 and 0.7574). With y = 4 phi g0 (Carnahan-
    Starling g0) and the converged dilute eta0, lambda0 (docs §5.6):

        eta/eta0       = 4 phi (1/y + 0.8 + 0.7614 y)
        xi/eta0        = 1.002 * 4 phi * y                 (bulk viscosity)
        lambda/lambda0 = 4 phi (1/y + 1.2 + 0.7574 y)

    so zeta/nu = xi/eta and kappa/nu = 3.784 (lambda/lambda0)/(eta/eta0). The 3.784 is
    lambda0/eta0 for q = -lambda grad T with T = <c^2>/3, the convention of the
    simulation's kappa (q = -kappa tau d_x T, T = (1/3) tr <cc>, q_l = (tau/2) <c^2 c_x>;
    ``ringsim.transport``), so kappa/nu = lambda/eta with no extra factor.
    Limits: kappa/nu -> 3.784 and zeta/nu -> 0 for phi -> 0.
    """
    phi = np.asarray(phi, float)
    y = 4.0 * phi * g0_carnahan_starling(phi)
    with np.errstate(divide="ignore", invalid="ignore"):
        eta = 1.0 / y + 0.8 + 0.7614 * y  # common factor 4 phi dropped
        xi = 1.002 * y
        lam = 1.0 / y + 1.2 + 0.7574 * y
        return {"kappa_over_nu": LAMBDA0_OVER_ETA0_CONVERGED * lam / eta, "zeta_over_nu": xi / eta}


def _c0_family(phi, e, d_eta, d_kappa) -> dict[str, np.ndarray]:
    """The unified c* = 0 kinetic-theory family of notes section 4 (ratios to eta0, lambda0).

        mu/eta0        = (1 + 1.6 er x)(1 + 1.6 er (3 er - 2) x) / (g0 D_eta)
                         + (768/(25 pi)) er phi x
        kappa/lambda0  = (1 + 2.4 er x)(1 + 2.4 er^2 (4 er - 3) x) / (g0 D_kappa)
                         + (512/(25 pi)) er phi x
        zeta/eta0      = (256/(5 pi)) er phi x

    with er = (1 + e)/2, x = phi g0; dilute first-Sonine lambda0/eta0 = 15/4.
    """
    phi = np.asarray(phi, float)
    g0 = g0_carnahan_starling(phi)
    x = phi * g0
    er = 0.5 * (1.0 + e)
    mu = (1 + 1.6 * er * x) * (1 + 1.6 * er * (3 * er - 2) * x) / (g0 * d_eta)
    mu = mu + 768.0 / (25.0 * math.pi) * er * phi * x
    kap = (1 + 2.4 * er * x) * (1 + 2.4 * er**2 * (4 * er - 3) * x) / (g0 * d_kappa)
    kap = kap + 512.0 / (25.0 * math.pi) * er * phi * x
    zeta = 256.0 / (5.0 * math.pi) * er * phi * x
    return {"kappa_over_nu": LAMBDA0_OVER_ETA0_SONINE1 * kap / mu, "zeta_over_nu": zeta / mu}


def lun1984_ratios(phi, e: float) -> dict[str, np.ndarray]:
    """Lun, Savage, Jeffrey & Chepurniy (1984), inelastic dense hard spheres.

    Status: VERIFIED (notes section 2: read in MFIX ``calc_mu_s.f``, ``gt_pde_lun``,
    with MFIX's adjustable (2 + alpha)/3 set to 1 as in the original theory; the unified
    row of section 4 equals the MFIX expressions to round-off). D_eta = er (2 - er),
    D_kappa = er (41 - 33 er)/8, er = (1 + e)/2; no cooling-rate terms. First-Sonine
    dilute normalisation (kappa/nu -> 3.75 at e = 1, phi -> 0).
    """
    er = 0.5 * (1.0 + e)
    return _c0_family(phi, e, er * (2.0 - er), er * (41.0 - 33.0 * er) / 8.0)


def jenkins_richman1985_ratios(phi, e: float) -> dict[str, np.ndarray]:
    """Jenkins & Richman (1985), Grad 13-moment theory for inelastic disks/spheres.

    Status: RECONSTRUCTED (notes section 4: the JR85 paper could not be read; the quoted
    shear-viscosity form is Garzo-Dufty at c* = 0 and exactly Enskog at e = 1, the
    matching conductivity is GD99 at c* = 0 and was not checked against JR85).
    D_eta = (13 + 12 e - e^2)/24, D_kappa = (1 + e)(9 + 7 e)/32 in the unified family,
    bulk viscosity as Lun et al. First-Sonine dilute normalisation.
    """
    return _c0_family(phi, e, (13.0 + 12.0 * e - e * e) / 24.0, (1.0 + e) * (9.0 + 7.0 * e) / 32.0)


def garzo_dufty1999_ratios(phi, e: float) -> dict[str, np.ndarray]:
    """Garzo & Dufty (1999, PRE 59, 5895): inelastic Enskog, first Sonine about the HCS.

    Status: VERIFIED (notes section 3: read line by line in MFIX ``calc_mu_s.f``,
    ``gt_pde_gd``; the paper itself was not read). Reduced quantities (chi = g0):

        c*    = 32 (1-e)(1-2e^2) / (81 - 17e + 30 e^2 (1-e))
        zeta0 = (5/12) chi (1-e^2)(1 + 3c*/32)
        nu_eta= chi (1 - (1-e)^2/4)(1 - c*/64)
        gamma = (128/(5 pi)) phi^2 chi (1+e)(1 - c*/32)           (bulk viscosity/eta0)
        eta_k = [1 - (2/5)(1+e)(1-3e) phi chi] / (nu_eta - zeta0/2)
        eta   = eta_k [1 + (4/5) phi chi (1+e)] + (3/5) gamma     (shear viscosity/eta0)
        p*    = 1 + 2 (1+e) phi chi
        nu_k  = (chi/3)(1+e)[1 + (33/16)(1-e) + (19-3e) c*/1024]
        kap_k = (2/3)[1 + (1+p*) c*/2 + (3/5) phi chi (1+e)^2
                       (2e - 1 + ((1+e)/2 - 5/(3(1+e))) c*)] / (nu_k - 2 zeta0)
        kap   = kap_k [1 + (6/5) phi chi (1+e)] + (256/25)(phi^2/pi) chi (1+e)(1 + 7c*/32)

    (kap = thermal conductivity / lambda0). kappa/nu = (15/4) kap/eta, zeta/nu =
    gamma/eta. Reduces to first-Sonine Enskog at e = 1 (notes, DERIVED).
    """
    phi = np.asarray(phi, float)
    chi = g0_carnahan_starling(phi)
    x = phi * chi
    cs = 32.0 * (1 - e) * (1 - 2 * e * e) / (81.0 - 17.0 * e + 30.0 * e * e * (1 - e))
    zeta0 = 5.0 / 12.0 * chi * (1 - e * e) * (1 + 3 * cs / 32)
    nu_eta = chi * (1 - (1 - e) ** 2 / 4) * (1 - cs / 64)
    gamma = 128.0 / (5.0 * math.pi) * phi**2 * chi * (1 + e) * (1 - cs / 32)
    eta_k = (1 - 0.4 * (1 + e) * (1 - 3 * e) * x) / (nu_eta - zeta0 / 2)
    eta = eta_k * (1 + 0.8 * x * (1 + e)) + 0.6 * gamma
    p_star = 1 + 2 * (1 + e) * x
    nu_k = chi / 3 * (1 + e) * (1 + 33.0 / 16.0 * (1 - e) + (19 - 3 * e) * cs / 1024)
    bracket = 2 * e - 1 + ((1 + e) / 2 - 5.0 / (3.0 * (1 + e))) * cs
    kap_k = (2.0 / 3.0) * (1 + 0.5 * (1 + p_star) * cs + 0.6 * x * (1 + e) ** 2 * bracket)
    kap_k = kap_k / (nu_k - 2 * zeta0)
    kap = kap_k * (1 + 1.2 * x * (1 + e)) + 256.0 / 25.0 * phi**2 / math.pi * chi * (1 + e) * (
        1 + 7 * cs / 32
    )
    return {"kappa_over_nu": LAMBDA0_OVER_ETA0_SONINE1 * kap / eta, "zeta_over_nu": gamma / eta}


#: dissipative theories for Fig. 17: (ratio function, legend name, notes status)
DISSIPATIVE_THEORIES = {
    "gd99": (garzo_dufty1999_ratios, "Garzó & Dufty 1999", "VERIFIED"),
    "jr85": (jenkins_richman1985_ratios, "Jenkins & Richman 1985", "RECONSTRUCTED"),
    "lun84": (lun1984_ratios, "Lun et al. 1984", "VERIFIED"),
}
