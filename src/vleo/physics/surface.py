"""Gas-surface interaction parameters and the paper's momentum accommodation coefficients (Appendix B)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vleo import paper
from vleo.errors import VleoInputError


@dataclass(frozen=True)
class Surface:
    """PICLas-style wall: energy accommodation alpha_T and diffuse fraction g, both in [0, 1]."""

    model: ClassVar[str] = "maxwell"  # the wall-model name of the DSMC / panel model (not a field)
    alpha_t: float
    g: float
    wall_temperature_K: float = paper.WALL_TEMPERATURE_K

    def __post_init__(self):
        for name in ("alpha_t", "g"):
            v = getattr(self, name)
            if not np.isfinite(v) or not 0.0 <= v <= 1.0:
                raise VleoInputError(f"{name} must be in [0, 1], got {v!r}")
        if not np.isfinite(self.wall_temperature_K) or self.wall_temperature_K <= 0:
            raise VleoInputError(f"wall temperature must be > 0 K, got {self.wall_temperature_K!r}")


@dataclass(frozen=True)
class CllSurface:
    """Cercignani-Lampis-Lord wall (docs/cll.md): normal energy accommodation alpha_n and tangential
    momentum accommodation sigma_t, both in [0, 1]. (1, 1) is the diffuse wall at T_w, (0, 0) specular."""

    model: ClassVar[str] = "cll"
    alpha_n: float
    sigma_t: float
    wall_temperature_K: float = paper.WALL_TEMPERATURE_K

    def __post_init__(self):
        for name in ("alpha_n", "sigma_t"):
            v = getattr(self, name)
            if not np.isfinite(v) or not 0.0 <= v <= 1.0:
                raise VleoInputError(f"{name} must be in [0, 1], got {v!r}")
        if not np.isfinite(self.wall_temperature_K) or self.wall_temperature_K <= 0:
            raise VleoInputError(f"wall temperature must be > 0 K, got {self.wall_temperature_K!r}")


WALL_MODELS = ("maxwell", "cll")


def make_surface(wall_model: str = "maxwell", alpha_t=None, g=None, alpha_n=None, sigma_t=None,
                 wall_temperature_K: float = paper.WALL_TEMPERATURE_K, names=None):
    """Surface (maxwell: alpha_t and g) or CllSurface (cll: alpha_n and sigma_t) from loose values.

    The coefficients of the other model must be None; `names` maps a coefficient to the name used in
    messages (e.g. {"alpha_n": "--alpha-n"}). VleoInputError for an unknown model, a missing or a mixed
    coefficient, or a value outside [0, 1]."""
    names = {k: names.get(k, k) if names else k for k in ("wall_model", "alpha_t", "g", "alpha_n", "sigma_t")}
    if wall_model not in WALL_MODELS:
        raise VleoInputError(f"{names['wall_model']} must be maxwell or cll, got {wall_model!r}")
    given = {"alpha_t": alpha_t, "g": g, "alpha_n": alpha_n, "sigma_t": sigma_t}
    own, other = (("alpha_t", "g"), ("alpha_n", "sigma_t")) if wall_model == "maxwell" else \
        (("alpha_n", "sigma_t"), ("alpha_t", "g"))
    for k in other:
        if given[k] is not None:
            raise VleoInputError(f"{names[k]} {given[k]!r} belongs to the "
                                 f"{'cll' if wall_model == 'maxwell' else 'maxwell'} wall, not to "
                                 f"{names['wall_model']} {wall_model}")
    for k in own:
        v = given[k]
        if v is None:
            raise VleoInputError(f"{names[k]} is required with {names['wall_model']} {wall_model}")
        try:
            ok = np.isfinite(float(v)) and 0.0 <= float(v) <= 1.0
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise VleoInputError(f"{names[k]} must be in [0, 1], got {v!r}")
    if wall_model == "maxwell":
        return Surface(float(alpha_t), float(g), wall_temperature_K)
    return CllSurface(float(alpha_n), float(sigma_t), wall_temperature_K)


def _flux_terms(gamma, s):
    """P = gamma(1+erf(gamma s)) + exp(-gamma^2 s^2)/(s sqrt(pi)) and Q = 1 + erf(gamma s)."""
    from vleo.physics.erf import erf  # scipy's bits; imported here so that `Surface` costs no scipy or numba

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
