"""2D satellite profile: geometry, Sentman's section coefficient B and the drag function D (paper Sec. 4).

Coordinates: flow (gas relative to the body) along +x, nose face at x = 0, the upper half-profile
y = f(x) >= 0. Front nodes x_0 = 0 .. x_n = L_front carry the optimised half-heights f_0 .. f_n
(f_0 is the flat nose face, the paper's f_1); for a tail, a straight line falling at tan(tail angle)
joins (L_front, f_n) to (L, f_end). A section of slope m = df/dx has the inward normal
(m, -1)/sqrt(1 + m^2), so its flow cosine is gamma = m / sqrt(1 + m^2): the nose face has gamma = 1,
a flat section gamma = 0, the shaded tail gamma < 0 and the base face gamma = -1.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.special import erf

from vleo import paper
from vleo.design.choices import GAS_MODELS
from vleo.design.layout import ProfileLayout
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.constants import R_GAS
from vleo.physics.sentman import sentman_coefficient_vector
from vleo.physics.surface import incident_momenta, momentum_accommodation
from vleo.walls import Surface

SECTION_MODELS = ("appendix_b", "piclas")  # B(gamma) from Sentman + Appendix B, or the DSMC's exact wall kernel
SQRT_PI = np.sqrt(np.pi)


# --- gas: which speed ratios B is evaluated at --------------------------------------------------------
@dataclass(frozen=True)
class GasFlow:
    """Speed ratios s_k and weights w_k (share of the dynamic pressure) at which B is summed."""

    speed_ratios: np.ndarray
    weights: np.ndarray
    tw_over_ti: float
    model: str

    @classmethod
    def from_atmosphere(cls, atm: Atmosphere, wall_temperature_K: float, model: str = "mixture",
                        molar_mass_kg_mol: float = paper.MOLAR_MASS_KG_MOL) -> GasFlow:
        """mixture: every species with its own s_k, weighted by rho_k / rho (forces add per species);
        single: one gas of molar mass M (the paper's Table 3 value M = 0.0174 kg/mol), weight 1."""
        tw_ti = wall_temperature_K / atm.temperature_K
        if model == "mixture":
            return cls(np.asarray(atm.speed_ratios, float), np.asarray(atm.mass_fractions, float), tw_ti, model)
        if model == "single":
            if not np.isfinite(molar_mass_kg_mol) or molar_mass_kg_mol <= 0:
                raise VleoInputError(f"molar mass must be > 0 kg/mol, got {molar_mass_kg_mol!r}")
            v_a = np.sqrt(2.0 * R_GAS * atm.temperature_K / molar_mass_kg_mol)  # v_a = sqrt(2RT/M)
            return cls(np.array([atm.velocity_m_s / v_a]), np.array([1.0]), tw_ti, model)
        raise VleoInputError(f"unknown gas model {model!r} (use one of {', '.join(GAS_MODELS)})")


# --- Sentman's B for one 2D section -------------------------------------------------------------------
def slope_to_gamma(slope):
    """gamma = m / sqrt(1 + m^2): cosine between the flow and the section's inward normal."""
    slope = np.asarray(slope, dtype=float)
    return slope / np.sqrt(1.0 + slope * slope)


def section_B_gamma(gamma, gas: GasFlow, surface: Surface, derivative: bool = False):
    """Paper's B (Eq. A.1 with eta = t = 0, force direction = flow direction), per unit section area,
    summed over the gas components with their weights; sigma, sigma' per section from Appendix B.

    The value comes from vleo.physics.sentman.sentman_coefficient_vector (the one home of Eq. A.1); with
    derivative=True also dB/dgamma (chain rule through P, Q, p_i, p_w, tau_i and Appendix B's sigma,
    sigma'), valid for -1 < gamma < 1.
    """
    gamma = np.atleast_1d(np.asarray(gamma, dtype=float))
    g2 = gamma[:, None]                                   # (sections, 1) against species (k,)
    s = gas.speed_ratios[None, :]
    eps = np.sqrt(np.clip(1.0 - g2 * g2, 0.0, None))
    sig, sig_p = momentum_accommodation(surface.alpha_t, surface.g, g2, eps, s, gas.tw_over_ti)
    n_in = np.stack([gamma, -np.sqrt(np.clip(1.0 - gamma**2, 0.0, None)), np.zeros_like(gamma)], axis=-1)
    c = sentman_coefficient_vector(n_in[:, None, :], np.array([1.0, 0.0, 0.0]), s, sig, sig_p, gas.tw_over_ti)
    B = c[..., 0] @ gas.weights
    if not derivative:
        return B
    return B, _dB_dgamma(g2, eps, s, sig, sig_p, gas, surface) @ gas.weights


def _dB_dgamma(g, eps, s, sig, sig_p, gas: GasFlow, surface: Surface):
    """d/dgamma of B = sigma P (1 - gamma^2) + gamma [(2 - sigma') p_i + sigma' p_w], per species."""
    a, gd, rt = surface.alpha_t, surface.g, np.sqrt(gas.tw_over_ti)
    tau_i, p_i, p_w = incident_momenta(g, eps, s, gas.tw_over_ti)
    E = np.exp(-(g * s) ** 2)
    Q = 1.0 + erf(g * s)
    P = g * Q + E / (s * SQRT_PI)
    dP = Q                                                # the exp terms cancel
    deps = -g / np.where(eps > 0, eps, np.inf)
    dtau = deps * P + eps * dP
    dp_i = P + g * Q + E / (s * SQRT_PI)
    dp_w = 0.5 * rt * SQRT_PI * Q / s
    I_i = np.sqrt(p_i**2 + tau_i**2)
    dI_i = (p_i * dp_i + tau_i * dtau) / I_i
    I_r = np.sqrt((1.0 - a) * I_i**2 + a * p_w**2)       # Appendix B, Eq. for I_r with I_w = p_w
    dI_r = ((1.0 - a) * I_i * dI_i + a * p_w * dp_w) / I_r
    R = I_r / I_i
    dR = (dI_r - R * dI_i) / I_i
    dsig = -(1.0 - gd) * dR
    den = p_i - p_w
    safe = np.abs(den) > 1e-14                            # same guard as momentum_accommodation
    dnum = dp_i - gd * dI_r - (1.0 - gd) * (dp_i * R + p_i * dR)
    dsig_p = np.where(safe, (dnum - sig_p * (dp_i - dp_w)) / np.where(safe, den, 1.0), 0.0)
    N = (2.0 - sig_p) * p_i + sig_p * p_w
    dN = -dsig_p * p_i + (2.0 - sig_p) * dp_i + dsig_p * p_w + sig_p * dp_w
    return dsig * P * (1 - g * g) + sig * (dP * (1 - g * g) - 2 * g * P) + N + g * dN


def section_drag_B(slope, gas: GasFlow, surface: Surface, derivative: bool = False, B_gamma=None):
    """B of sections of slope m = df/dx (per unit area); with derivative=True also dB/dm.

    B_gamma: the section model, a callable (gamma, derivative) -> B or (B, dB/dgamma); default
    `section_B_gamma` (Sentman with Appendix B) for `gas` and `surface`."""
    slope = np.atleast_1d(np.asarray(slope, dtype=float))
    gamma = slope_to_gamma(slope)
    if B_gamma is None:
        B_gamma = lambda gm, derivative=False: section_B_gamma(gm, gas, surface, derivative)  # noqa: E731
    if not derivative:
        return B_gamma(gamma)
    B, dBg = B_gamma(gamma, derivative=True)
    return B, dBg * (1.0 + slope * slope) ** -1.5      # dgamma/dm = (1 + m^2)^(-3/2)


def section_drag_per_length(slope, gas: GasFlow, surface: Surface, B_gamma=None):
    """h(m) = B(m) sqrt(1 + m^2): a section's B times its length per unit x, and dh/dm."""
    slope = np.atleast_1d(np.asarray(slope, dtype=float))
    B, dB = section_drag_B(slope, gas, surface, derivative=True, B_gamma=B_gamma)
    w = np.sqrt(1.0 + slope * slope)
    return B * w, dB * w + B * slope / w


# --- the drag functions -------------------------------------------------------------------------------
@dataclass(frozen=True)
class DragModel:
    """B at the nose (gamma = 1), base (gamma = -1), a flat section and the tail; h(m) for the front.

    section_model: where a section's B(gamma) comes from. "appendix_b" (default): Sentman with the paper's
    Appendix-B sigma, sigma' (`section_B_gamma`, over `gas`); "piclas": the DSMC's exact wall kernel
    (`vleo.design.section_piclas.PiclasSection`, tabulated once from `atmosphere`, all its species; `gas`
    is then unused). The geometry of every drag function is the same for both."""

    gas: GasFlow
    surface: Surface
    layout: ProfileLayout
    section_model: str = "appendix_b"
    atmosphere: Atmosphere | None = None

    def __post_init__(self):
        if self.section_model not in SECTION_MODELS:
            raise VleoInputError(f"unknown section model {self.section_model!r} "
                                 f"(use one of {', '.join(SECTION_MODELS)})")
        if self.section_model == "piclas" and self.atmosphere is None:
            raise VleoInputError("section model 'piclas' needs the atmosphere")

    @cached_property
    def B_gamma(self):
        """The section model: (gamma, derivative=False) -> B or (B, dB/dgamma), per unit area, on q."""
        if self.section_model == "piclas":
            from vleo.design.section_piclas import PiclasSection
            return PiclasSection(self.atmosphere, self.surface)
        gas, surface = self.gas, self.surface
        return lambda gamma, derivative=False: section_B_gamma(gamma, gas, surface, derivative)

    @cached_property
    def B_nose(self) -> float:
        return float(self.B_gamma(1.0)[0])

    @cached_property
    def B_base(self) -> float:
        return float(self.B_gamma(-1.0)[0])

    @cached_property
    def B_flat(self) -> float:
        return float(self.B_gamma(0.0)[0])

    @cached_property
    def h_tail(self) -> float:
        """B sqrt(1 + m^2) of the tail (shaded, gamma < 0; fixed slope, so a constant)."""
        return float(section_drag_B(self.layout.tail_slope, self.gas, self.surface, B_gamma=self.B_gamma)[0]
                     * np.sqrt(1.0 + self.layout.tail_slope**2))

    def paper_D(self, f_front, gradient: bool = False):
        """D = B f_1 + sum_i B sqrt(1 + ((f_i - f_{i-1})/dx)^2) dx  # paper Sec. 4.1, drag function D

        plus, for consistency, the shaded tail section and the base face (gamma = -1) at the end;
        both are nearly zero. Units: m (drag per unit depth of the half-profile / q). f_front: the
        n + 1 optimised half-heights. Returns D or (D, dD/df_front).
        """
        lay, f = self.layout, np.asarray(f_front, dtype=float)
        m = np.diff(f) / lay.dx
        h, dh = section_drag_per_length(m, self.gas, self.surface, self.B_gamma)
        f_end = f[-1] - lay.tail_drop_m
        D = self.B_nose * f[0] + h.sum() * lay.dx + self.h_tail * lay.tail_length_m + self.B_base * f_end
        if not gradient:
            return float(D)
        g = np.zeros_like(f)
        g[0] += self.B_nose
        g[:-1] -= dh
        g[1:] += dh
        g[-1] += self.B_base
        return float(D), g

    def body_D_revolved(self, f_front, gradient: bool = False):
        """Drag / q (Sentman, or the section model) of the revolved body (shape a), m^2: each conical frustum has the section's
        B over its lateral area pi (f_a + f_b) sqrt(dx^2 + df^2); nose and base are discs."""
        lay, f = self.layout, np.asarray(f_front, dtype=float)
        m = np.diff(f) / lay.dx
        h, dh = section_drag_per_length(m, self.gas, self.surface, self.B_gamma)
        s = f[:-1] + f[1:]
        f_end = f[-1] - lay.tail_drop_m
        D = (np.pi * self.B_nose * f[0] ** 2 + np.pi * lay.dx * (h * s).sum()
             + np.pi * self.h_tail * lay.tail_length_m * (f[-1] + f_end) + np.pi * self.B_base * f_end**2)
        if not gradient:
            return float(D)
        g = np.zeros_like(f)
        g[0] += 2 * np.pi * self.B_nose * f[0]
        g[:-1] += np.pi * (lay.dx * h - s * dh)
        g[1:] += np.pi * (lay.dx * h + s * dh)
        g[-1] += 2 * np.pi * self.h_tail * lay.tail_length_m + 2 * np.pi * self.B_base * f_end
        return float(D), g

    def body_D_square(self, f_front, gradient: bool = False):
        """Drag / q (section model) of the square extrusion (shape b), m^2: top and bottom are the 2D profile
        over the depth 2 f_max, the two flat side walls (gamma = 0) carry B_flat over 2 int f dx each."""
        lay, f = self.layout, np.asarray(f_front, dtype=float)
        D2, g2 = self.paper_D(f, gradient=True)
        f_end = f[-1] - lay.tail_drop_m
        area = lay.dx * (f.sum() - 0.5 * (f[0] + f[-1])) + 0.5 * lay.tail_length_m * (f[-1] + f_end)
        D = 4.0 * f[-1] * D2 + 4.0 * self.B_flat * area
        if not gradient:
            return float(D)
        ga = np.full_like(f, lay.dx)
        ga[0] = ga[-1] = 0.5 * lay.dx
        ga[-1] += lay.tail_length_m
        g = 4.0 * f[-1] * g2 + 4.0 * self.B_flat * ga
        g[-1] += 4.0 * D2
        return float(D), g


    def body_D_cut(self, f_front, gradient: bool = False):
        """Drag / q (section model) of shape (c), the extrusion cut by the cylinder r = f_max, m^2: per section the
        two flat faces |y| = f (width 4 sqrt(r^2 - f^2), B(m)) and the cylinder arcs (4 r asin(f/r),
        grazing, B(0)), written as (h(m) - B(0)) M + B(0) P with M the faces' and P the whole perimeter's
        section mean (vleo.design.volume.cut_section_means); nose and base faces are the cross-sections A(f)."""
        from vleo.design.volume import cut_cross_section, cut_section_means

        lay, f = self.layout, np.asarray(f_front, dtype=float)
        r, Bf = float(f[-1]), self.B_flat
        m = np.diff(f) / lay.dx
        h, dh = section_drag_per_length(m, self.gas, self.surface, self.B_gamma)
        M, Ma, Mb, Mr, P, Pa, Pb, Pr = cut_section_means(f[:-1], f[1:], r)
        f_end = f[-1] - lay.tail_drop_m
        A0, A_end = cut_cross_section(f[0], r), cut_cross_section(f_end, r)
        D = self.B_nose * A0 + self.B_base * A_end + lay.dx * np.sum((h - Bf) * M + Bf * P)
        if lay.has_tail:
            tM, tMa, tMb, tMr, tP, tPa, tPb, tPr = (float(v[0]) for v in
                                                   cut_section_means(np.array([r]), np.array([f_end]), r))
            D += lay.tail_length_m * ((self.h_tail - Bf) * tM + Bf * tP)
        if not gradient:
            return float(D)
        g = np.zeros_like(f)
        root0 = np.sqrt(max(r * r - min(f[0], r) ** 2, 0.0))
        g[0] += self.B_nose * 4.0 * root0
        g[-1] += self.B_nose * 4.0 * r * np.arcsin(min(f[0] / r, 1.0))
        re = np.sqrt(max(r * r - min(f_end, r) ** 2, 0.0))
        g[-1] += self.B_base * (4.0 * re + 4.0 * r * np.arcsin(min(f_end / r, 1.0)))
        g[:-1] += lay.dx * ((h - Bf) * Ma + Bf * Pa) - dh * M
        g[1:] += lay.dx * ((h - Bf) * Mb + Bf * Pb) + dh * M
        g[-1] += lay.dx * np.sum((h - Bf) * Mr + Bf * Pr)
        if lay.has_tail:
            g[-1] += lay.tail_length_m * ((self.h_tail - Bf) * (tMa + tMb + tMr) + Bf * (tPa + tPb + tPr))
        return float(D), g
