"""Closed-form pieces of the PICLas wall kernel: half-range moments of the incoming normal velocity and the
mean re-emission speed factor. Everything is in units of the species' thermal speed c = sqrt(2kT/m)."""

from __future__ import annotations

import numpy as np
from scipy.special import erfc, erfcx

SQRT_PI = float(np.sqrt(np.pi))


def half_range_moments(a, order: int = 3) -> np.ndarray:
    """I_n(a) = pi^(-1/2) int_0^inf x^n exp(-(x - a)^2) dx for n = 0..order, stacked on axis 0.

    x = v_n'/c is the speed towards the wall, a = V cos(theta)/c the drift towards it. I_1 is the number
    flux per n_inf c, I_2 the normal momentum flux per n_inf m c^2, I_3 the normal energy-flux moment.
    Recurrence from integrating by parts: I_n = a I_(n-1) + (n-1)/2 I_(n-2)   # half-range Gaussian moments
    For a < 0 the recurrence cancels: relative error ~ a^(2n) 1e-16 (3e-11 for I_3 at a = -8, where the
    moments are ~1e-32 of those of the facing side and do not matter).
    """
    a = np.asarray(a, dtype=float)
    out = np.empty((order + 1,) + a.shape)
    out[0] = 0.5 * erfc(-a)  # = (1 + erf a)/2 without its cancellation for a << 0
    if order >= 1:
        out[1] = np.exp(-a * a) / (2.0 * SQRT_PI) + a * out[0]
    for n in range(2, order + 1):
        out[n] = a * out[n - 1] + 0.5 * (n - 1) * out[n - 2]
    return out


def gamma2_sqrt_mean(lam):
    """H(lam) = E_G[sqrt(lam + G)], G ~ Gamma(2, 1), lam >= 0.

    = e^lam [Gamma(5/2, lam) - lam Gamma(3/2, lam)] = 3/2 sqrt(lam) + (3/2 - lam) sqrt(pi)/2 erfcx(sqrt(lam))
    H(0) = Gamma(5/2)/Gamma(2) = 3 sqrt(pi)/4; H(lam) -> sqrt(lam) + 1/sqrt(lam) for lam -> inf.
    """
    lam = np.asarray(lam, dtype=float)
    r = np.sqrt(lam)
    return 1.5 * r + (1.5 - lam) * 0.5 * SQRT_PI * erfcx(r)


def reemission_speed(energy, alpha_t: float, r_wall: float):
    """S(E)/c = E_G sqrt((1 - alpha_T) E + alpha_T r^2 G), E = |v_in|^2/c^2, r = c_w/c  # PICLas diffuse speed

    The wall sample's |w|^2 = c_w^2 G with G ~ Gamma(2, 1) (Rayleigh tangential + flux-weighted normal
    speed), and the kept direction is independent of G, so the mean outgoing normal momentum of a diffuse
    hit is (2/3) m S (mean cosine of the cosine law: 2/3)."""
    energy = np.asarray(energy, dtype=float)
    if alpha_t == 0.0:
        return np.sqrt(energy)
    b = alpha_t * r_wall * r_wall
    return np.sqrt(b) * gamma2_sqrt_mean((1.0 - alpha_t) * energy / b)
