"""The paper's momentum accommodation coefficients sigma, sigma' of a Maxwell wall (alpha_T, g) (Appendix B).

The wall laws themselves (their parameters, panel stress and DSMC re-emission) are in `vleo.walls`."""

from __future__ import annotations

import numpy as np


def _flux_terms(gamma, s):
    """P = gamma(1+erf(gamma s)) + exp(-gamma^2 s^2)/(s sqrt(pi)) and Q = 1 + erf(gamma s)."""
    from vleo.physics.erf import (
        erf,  # scipy's bits; imported here so that importing this module costs no scipy or numba
    )

    gs = gamma * s
    q = 1.0 + erf(gs)
    p = gamma * q + np.exp(-gs * gs) / (s * np.sqrt(np.pi))
    return p, q


def incident_momenta(gamma, epsilon, s, tw_over_ti):
    """tau_i, p_i, p_w of Sentman's Eqs. (21), (28)  # paper Appendix B, last three equations"""
    gamma = np.asarray(gamma, dtype=float)
    P, Q = _flux_terms(gamma, s)
    tau_i = epsilon * P
    p_i = gamma * P + Q / (2.0 * s**2)
    p_w = 0.5 * np.sqrt(tw_over_ti) * (gamma * np.sqrt(np.pi) / s * Q + np.exp(-(gamma * s) ** 2) / s**2)
    return tau_i, p_i, p_w


def momentum_accommodation(alpha_t, g, gamma, epsilon, s, tw_over_ti):
    """sigma, sigma' from alpha_T and g  # paper Appendix B (Eqs. for sigma and sigma')

    gamma, epsilon: direction cosines of the flow with the inward normal and the in-plane tangent.
    Where p_i = p_w (sigma' undefined: no net normal exchange) sigma' is set to 1.
    """
    tau_i, p_i, p_w = incident_momenta(gamma, epsilon, s, tw_over_ti)
    i_i = np.sqrt(p_i**2 + tau_i**2)
    i_w = p_w
    i_r = np.sqrt(np.maximum(i_i**2 - alpha_t * (i_i**2 - i_w**2), 0.0))
    ratio = np.divide(i_r, i_i, out=np.ones_like(i_i), where=i_i > 0)
    sigma = 1.0 - (1.0 - g) * ratio
    den = p_i - p_w
    num = p_i - (g * i_r + (1.0 - g) * p_i * ratio)
    safe = np.abs(den) > 1e-14
    sigma_p = np.divide(num, den, out=np.ones_like(num), where=safe)
    return sigma, sigma_p
