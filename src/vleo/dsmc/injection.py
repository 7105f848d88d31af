"""Free-stream injection through all six faces of a box around the body.

A drifting Maxwellian gas (drift V, most probable thermal speed c = sqrt(2kT/m)) crosses a face with
inward unit normal n_in at the one-sided number flux per area
    Phi = n c (exp(-a^2) + sqrt(pi) a (1 + erf a)) / (2 sqrt(pi)),  a = V.n_in / c   # docs/design.md, injection
and the crossing molecules have the normal velocity density ~ v_n exp(-(v_n - V.n_in)^2 / c^2), v_n > 0,
the tangential components Gaussian (variance c^2/2) around the drift's tangential part.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from vleo.physics.erf import erf  # scipy.special.erf's bits without importing scipy (~0.3 s per job)
from vleo.rng import next_uniform

# Faces of the box: (axis, side). side = 0 is the min face (inward normal +axis), 1 the max face.
FACES = ((0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1))


@dataclass(frozen=True)
class InjectionBox:
    """Axis-aligned box, metres. Every particle starts on its surface and ends when it leaves it."""

    lo: np.ndarray
    hi: np.ndarray

    @classmethod
    def around(cls, vertices, margin_m: float = 0.0, rel_pad: float = 1e-6) -> InjectionBox:
        lo, hi = np.min(vertices, axis=0), np.max(vertices, axis=0)
        pad = margin_m + rel_pad * float(np.max(hi - lo))  # tight, yet strictly outside the body
        return cls(lo - pad, hi + pad)

    def face_area(self, face: int) -> float:
        axis = FACES[face][0]
        ext = self.hi - self.lo
        return float(np.prod(np.delete(ext, axis)))

    def inward_normal(self, face: int) -> np.ndarray:
        axis, side = FACES[face]
        n = np.zeros(3)
        n[axis] = 1.0 if side == 0 else -1.0
        return n


def one_sided_flux(n, c, a):
    """Number flux per area, 1/(m^2 s)  # docs/design.md: n c (e^(-a^2) + sqrt(pi) a (1 + erf a)) / (2 sqrt(pi))"""
    a = np.asarray(a, dtype=float)
    return n * c * (np.exp(-a * a) + np.sqrt(np.pi) * a * (1.0 + erf(a))) / (2.0 * np.sqrt(np.pi))


def face_fluxes(box: InjectionBox, velocity, number_densities, thermal_speeds, faces=range(6)):
    """Molecules per second entering through each face, (species, 6); faces not listed get 0."""
    velocity = np.asarray(velocity, dtype=float)
    out = np.zeros((len(number_densities), 6))
    for f in faces:
        a = velocity @ box.inward_normal(f) / np.asarray(thermal_speeds)
        out[:, f] = one_sided_flux(np.asarray(number_densities), np.asarray(thermal_speeds), a) * box.face_area(f)
    return out


def allocate(flux, n_per_batch: int) -> np.ndarray:
    """Particles per (species, face) group in one batch, proportional to flux (largest remainder).

    Every group with flux gets at least one particle, so no flux is dropped and the estimator
    weight = flux / count stays unbiased."""
    flux = np.asarray(flux, dtype=float)
    flat = flux.ravel()
    live = flat > 0
    n_live = int(live.sum())
    if n_per_batch < n_live:
        raise ValueError(f"need at least {n_live} particles per batch, got {n_per_batch}")
    alloc = np.zeros(flat.size, np.int64)
    alloc[live] = 1
    rest = n_per_batch - n_live
    share = flat / flat.sum() * rest
    base = np.floor(share).astype(np.int64)
    alloc += base
    left = rest - int(base.sum())
    if left > 0:
        order = np.argsort(-(share - base), kind="stable")
        alloc[order[:left]] += 1
    return alloc.reshape(flux.shape)


@njit(cache=True, inline="always")
def place_on_axes(axis, a, b, c):
    """(x, y, z) from the components along axis, axis + 1, axis + 2 (cyclic)."""
    if axis == 0:
        return a, b, c
    if axis == 1:
        return c, a, b
    return b, c, a


@njit(cache=True, inline="always")
def inject_particle(inj, face, c, state):
    """A free-stream molecule of thermal speed c entering the box `inj` (records.Injection) through
    `face` (FACES order): position uniform on the face, normal velocity from the flux-weighted
    drifting distribution, tangential components Gaussian around the drift. Returns
    (px, py, pz, vx, vy, vz, state); the draws (normal speed, Gaussian pair, two face coordinates) are
    taken in this fixed order, so a particle's stream alone fixes where and how it enters."""
    return inject_in_cell(inj.box_lo, inj.box_hi, inj.drift, face, c, 0.0, 1.0, state)


@njit(cache=True, inline="always")
def inject_in_cell(lo, hi, drift, face, c, q0, q1, state):
    """`inject_particle` on the face `face` of the box [lo, hi] with the tangential thermal speed in a
    band: [lo, hi] is the whole injection box, or (stratified injection) the box of one cell of a face, whose
    extent along the face's normal axis is the injection box's, so the particle starts on the injection box's
    face, uniform over the cell; the Box-Muller uniform u1 of the tangential pair is drawn uniform on
    (q0, q1) (the whole (0, 1): q0 = 0, q1 = 1, bit-identical to an unstratified draw), i.e. the tangential
    thermal speed |v_t - V_t| = c sqrt(-ln u1) in the band of probability q1 - q0 (variance.py)."""
    a = flux_normal_drift(drift, face, c)
    w_gauss, w_ray = flux_normal_weights(a)
    return inject_in_cell_w(lo, hi, drift, face, c, q0, q1, a, w_gauss, w_ray, state)


@njit(cache=True, inline="always")
def inject_in_cell_w(lo, hi, drift, face, c, q0, q1, a, w_gauss, w_ray, state):
    """`inject_in_cell` given the face's normal drift a = `flux_normal_drift(drift, face, c)` and its sampler
    weights `flux_normal_weights(a)`, which the tracing kernels compute once per (species, face) group."""
    axis = face // 2
    min_face = face % 2 == 0  # inward normal +axis
    a1 = (axis + 1) % 3
    a2 = (axis + 2) % 3
    sig = c * np.sqrt(0.5)
    x, state = sample_flux_normal_w(a, w_gauss, w_ray, state)
    sgn = 1.0 if min_face else -1.0
    z1, z2, state = _normal_band(q0, q1, state)
    u1, state = next_uniform(state)
    u2, state = next_uniform(state)
    vx, vy, vz = place_on_axes(axis, sgn * x * c, drift[a1] + sig * z1, drift[a2] + sig * z2)
    px, py, pz = place_on_axes(axis, lo[axis] if min_face else hi[axis],
                               lo[a1] + u1 * (hi[a1] - lo[a1]), lo[a2] + u2 * (hi[a2] - lo[a2]))
    return px, py, pz, vx, vy, vz, state


@njit(cache=True)
def _normal(state):
    """Standard normal pair by Box-Muller, and the advanced counter."""
    u1, state = next_uniform(state)
    u2, state = next_uniform(state)
    r = np.sqrt(-2.0 * np.log(u1))
    return r * np.cos(2.0 * np.pi * u2), r * np.sin(2.0 * np.pi * u2), state


@njit(cache=True, inline="always")
def _normal_band(q0, q1, state):
    """`_normal` with its radius uniform u1 taken on (q0, q1): q0 + (q1 - q0) u1 (= u1 for (0, 1))."""
    u1, state = next_uniform(state)
    u2, state = next_uniform(state)
    u1 = q0 + (q1 - q0) * u1
    r = np.sqrt(-2.0 * np.log(u1))
    return r * np.cos(2.0 * np.pi * u2), r * np.sin(2.0 * np.pi * u2), state


@njit(cache=True, inline="always")
def flux_normal_drift(drift, face, c):
    """a: the inward drift component through `face` (FACES order) in units of the thermal speed c."""
    sgn = 1.0 if face % 2 == 0 else -1.0
    return sgn * drift[face // 2] / c


@njit(cache=True, inline="always")
def flux_normal_weights(a):
    """The mixture weights of `sample_flux_normal`'s envelope for a >= 0 (Gaussian, two-sided Rayleigh); unused
    (0, 0) for a < 0."""
    if a >= 0.0:
        return a * np.sqrt(np.pi) * 0.5 * (1.0 + math.erf(a)), 1.0 - 0.5 * np.exp(-a * a)
    return 0.0, 0.0


@njit(cache=True)
def sample_flux_normal(a, state):
    """x > 0 with density ~ x exp(-(x - a)^2): the normal speed (in units of c) of molecules crossing
    a face whose inward drift component is a*c. Exact rejection sampling, any a."""
    w_gauss, w_ray = flux_normal_weights(a)
    return sample_flux_normal_w(a, w_gauss, w_ray, state)


@njit(cache=True, inline="always")
def sample_flux_normal_w(a, w_gauss, w_ray, state):
    """`sample_flux_normal` given its weights `flux_normal_weights(a)` (computed once per group, not per draw)."""
    if a >= 0.0:
        # envelope (a + |y|) exp(-y^2), y = x - a > -a: mixture of a Gaussian and a two-sided Rayleigh
        while True:
            u, state = next_uniform(state)
            if u * (w_gauss + w_ray) < w_gauss:
                while True:
                    z, _, state = _normal(state)
                    y = z * np.sqrt(0.5)
                    if y > -a:
                        break
            else:
                while True:
                    u1, state = next_uniform(state)
                    u2, state = next_uniform(state)
                    y = np.sqrt(-np.log(u1))
                    if u2 < 0.5:
                        y = -y
                    if y > -a:
                        break
            x = a + y
            u, state = next_uniform(state)
            if u * (a + abs(y)) <= x:
                return x, state
    b = -a
    if b < 0.5:
        while True:  # Rayleigh x exp(-x^2) proposal, accept with exp(-2 b x - b^2) / exp(-b^2)
            u1, state = next_uniform(state)
            u2, state = next_uniform(state)
            x = np.sqrt(-np.log(u1))
            if u2 <= np.exp(-2.0 * b * x):
                return x, state
    while True:  # Gamma(2, 2b) proposal x exp(-2 b x), accept with exp(-x^2)
        u1, state = next_uniform(state)
        u2, state = next_uniform(state)
        u3, state = next_uniform(state)
        x = -(np.log(u1) + np.log(u2)) / (2.0 * b)
        if u3 <= np.exp(-x * x):
            return x, state
