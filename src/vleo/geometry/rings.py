"""Ring bodies (1), (2), (3) for specular surfaces: parametrisation, the two-mirror design rule, the
solution for the body length L and volume V, an exact 2D specular ray check and the mesh.

Meridional half-section (see docs/geometry.md for the derivation):
  outer wall  r = R (a cylinder, parallel to the flow), knife edges at x = 0 and x = L;
  inner wall  converging cone R -> r_t over l_c = (R - r_t) / tan(theta), a tube r = r_t of length l_t,
              a diverging cone r_t -> R over l_c (mirror image), so L = 2 l_c + l_t.
In the meridional plane the converging wall on one side and the diverging wall on the opposite side are
parallel lines, so two specular reflections restore any ray's direction; tube walls only flip its sign.
Design rules (t = tan theta, T = tan 2 theta, rho = r_t / R):
  every axial ray that enters the bore meets exactly one converging and one diverging wall:
  ring (1), (3):  rho = (1 + t^2) / (3 - t^2)                 [no second hit on the converging walls and
                                                                every ray leaving the tube is caught]
  ring (2):       (l_c + l_t) T = R + r_t                      [rays cross the tube without touching it]
The free parameter left by L, V and the rule is fixed by minimising the x-momentum the mirrors exchange,
A_annulus * sin^2(theta) (ring 2), or by the number of tube crossings (ring 3).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import trimesh
from scipy.optimize import brentq, minimize_scalar

from ..errors import VleoInputError
from .bodies import LENGTH_M, VOLUME_M3, MeshResolution, _revolve

RING_KINDS = (1, 2, 3)
PAPER_RING2_A_REF_M2 = 1.13e-2  # paper Table "ring geometry (2)": reference column only


@dataclass(frozen=True)
class RingDesign:
    """Ring parameters (SI; angle in degrees). Knife-edged: the bore radius at both ends equals R."""

    kind: int
    mirror_angle_deg: float
    outer_radius_m: float
    throat_radius_m: float
    tube_length_m: float
    objective: str = ""

    def __post_init__(self):
        if self.kind not in RING_KINDS:
            raise VleoInputError(f"ring kind must be 1, 2 or 3, got {self.kind!r}")
        if not 0.0 < self.mirror_angle_deg < 45.0:
            raise VleoInputError(f"mirror angle must be in (0, 45) deg, got {self.mirror_angle_deg!r}")
        if not 0.0 < self.throat_radius_m < self.outer_radius_m:
            raise VleoInputError(
                f"need 0 < throat radius < outer radius, got r_t={self.throat_radius_m!r}, "
                f"R={self.outer_radius_m!r}")
        if not self.tube_length_m >= 0.0:
            raise VleoInputError(f"tube length must be >= 0 m, got {self.tube_length_m!r}")

    @property
    def theta(self) -> float:
        return np.radians(self.mirror_angle_deg)

    @property
    def cone_length_m(self) -> float:
        return (self.outer_radius_m - self.throat_radius_m) / np.tan(self.theta)  # l_c = (R - r_t)/tan(theta)

    @property
    def length_m(self) -> float:
        return 2.0 * self.cone_length_m + self.tube_length_m  # L = 2 l_c + l_t

    @property
    def volume_m3(self) -> float:
        return float(ring_volume(self.outer_radius_m, self.throat_radius_m, self.cone_length_m,
                                 self.tube_length_m))

    @property
    def a_ref_annulus_m2(self) -> float:
        """Projected frontal area of the solid (what the mesh's a_ref_m2 measures)."""
        return np.pi * (self.outer_radius_m**2 - self.throat_radius_m**2)

    @property
    def a_ref_disc_m2(self) -> float:
        """Area inside the outer rim (bore included), the other possible reading of the paper's A_ref."""
        return np.pi * self.outer_radius_m**2

    @property
    def mirror_x_momentum_m2(self) -> float:
        """A_annulus sin^2(theta): x-momentum flux each mirror exchanges per unit (2 rho V^2) in the
        hyperthermal limit; the drag of an imperfect cancellation scales with it."""
        return self.a_ref_annulus_m2 * np.sin(self.theta) ** 2

    def contour(self) -> tuple[np.ndarray, np.ndarray]:
        """Inner wall (bore) polyline x, r from the leading edge to the trailing edge."""
        lc, lt = self.cone_length_m, self.tube_length_m
        x = np.array([0.0, lc, lc + lt, 2 * lc + lt])
        r = np.array([self.outer_radius_m, self.throat_radius_m, self.throat_radius_m, self.outer_radius_m])
        if lt == 0.0:
            x, r = x[[0, 1, 3]], r[[0, 1, 3]]
        return x, r

    def as_dict(self) -> dict:
        d = asdict(self)
        d.update(cone_length_m=self.cone_length_m, length_m=self.length_m, volume_m3=self.volume_m3,
                 a_ref_annulus_m2=self.a_ref_annulus_m2, a_ref_disc_m2=self.a_ref_disc_m2,
                 mirror_x_momentum_m2=self.mirror_x_momentum_m2)
        return d


def ring_volume(R, r_t, l_c, l_t):
    """Solid volume: outer cylinder minus bore (two frusta and a tube)
    # V = pi R^2 (2 l_c + l_t) - [2 pi l_c (R^2 + R r_t + r_t^2)/3 + pi r_t^2 l_t]"""
    return (np.pi * R**2 * (2 * l_c + l_t)
            - (2.0 * np.pi * l_c * (R**2 + R * r_t + r_t**2) / 3.0 + np.pi * r_t**2 * l_t))


def throat_ratio_caught(t: float) -> float:
    """rho = r_t / R for which every ray leaving the converging section or tube meets the opposite
    diverging wall and no ray meets a converging wall twice  # rho = (1 + t^2)/(3 - t^2)"""
    return (1.0 + t * t) / (3.0 - t * t)


def _ring13(theta, L, crossings):
    """Rings (1), (3) at mirror angle theta: R, r_t, l_t from L (ring 3: l_t = crossings * 2 r_t / tan 2theta)."""
    t, T = np.tan(theta), np.tan(2 * theta)
    rho = throat_ratio_caught(t)
    R = L / (2 * (1 - rho) / t + 2 * crossings * rho / T)
    return R, rho * R, crossings * 2 * rho * R / T


def _ring2_at(theta, L, V):
    """Ring (2) at mirror angle theta: every (R, r_t, l_t) with the exact-two-reflection rule, l_t >= 0 and
    volume V. The family folds: below an angle there is none, above it two branches (thin and thick)."""
    t, T = np.tan(theta), np.tan(2 * theta)
    q = T / t

    def parts(R):
        r_t = (R * (1 + q) - L * T) / (q - 1)  # from (L - l_c) T = R + r_t, l_c = (R - r_t)/t
        l_c = (R - r_t) / t
        return r_t, l_c, L - 2 * l_c

    def excess(R):
        r_t, l_c, l_t = parts(R)
        return ring_volume(R, r_t, l_c, l_t) - V

    Rs = np.geomspace(1e-3 * L, 10 * L, 4000)
    r_t, _, l_t = parts(Rs)
    ok = (r_t > 0) & (r_t < Rs) & (l_t >= 0)
    g = np.where(ok, ring_volume(Rs, r_t, (Rs - r_t) / t, l_t) - V, np.nan)
    idx = np.where(ok[:-1] & ok[1:] & (np.sign(g[:-1]) != np.sign(g[1:])))[0]
    out = []
    for i in idx:
        R = brentq(excess, Rs[i], Rs[i + 1], xtol=1e-15, rtol=1e-13)
        r_t, _, l_t = parts(R)
        out.append((R, r_t, max(l_t, 0.0)))
    return out


def ring_design(kind: int, length_m: float = LENGTH_M, volume_m3: float = VOLUME_M3, tube_crossings: float = 3.0,
                objective: str = "mirror_momentum", mirror_angle_deg: float | None = None) -> RingDesign:
    """Solve the ring of `kind` for length L and volume V.

    kind 1: converging + diverging cones, rho rule; 2 unknowns (theta, R), fully determined.
    kind 2: cones + tube crossed without reflection; free theta chosen to minimise `objective`
            ("mirror_momentum": A_annulus sin^2 theta, the default; "frontal_area": A_annulus), or given
            as `mirror_angle_deg`.
    kind 3: cones + tube with `tube_crossings` ray crossings (several reflections), rho rule.
    """
    if kind not in RING_KINDS:
        raise VleoInputError(f"ring kind must be 1, 2 or 3, got {kind!r}")
    if not (np.isfinite(length_m) and length_m > 0 and np.isfinite(volume_m3) and volume_m3 > 0):
        raise VleoInputError(f"need L > 0 and V > 0, got L={length_m!r}, V={volume_m3!r}")
    L, V = float(length_m), float(volume_m3)
    if kind in (1, 3):
        crossings = 0.0 if kind == 1 else float(tube_crossings)
        if kind == 3 and not crossings > 0:
            raise VleoInputError(f"ring 3 needs tube_crossings > 0, got {tube_crossings!r}")

        def excess(theta):
            R, r_t, l_t = _ring13(theta, L, crossings)
            return ring_volume(R, r_t, (R - r_t) / np.tan(theta), l_t) - V

        lo, hi = np.radians(0.01), np.radians(44.99)
        if excess(lo) * excess(hi) > 0:
            raise VleoInputError(f"no ring {kind} with L={L} m holds V={V} m^3")
        theta = brentq(excess, lo, hi, xtol=1e-14)
        R, r_t, l_t = _ring13(theta, L, crossings)
        return RingDesign(kind, float(np.degrees(theta)), float(R), float(r_t), float(l_t), "rho rule")
    # ring 2: one free parameter left; scan the mirror angle over both branches, then refine
    scores = {"mirror_momentum": lambda d: d.mirror_x_momentum_m2, "frontal_area": lambda d: d.a_ref_annulus_m2}
    if objective not in scores:
        raise VleoInputError(f"unknown ring objective {objective!r} (use {', '.join(scores)})")

    def design(theta):
        designs = [RingDesign(2, float(np.degrees(theta)), float(R), float(r_t), float(l_t), objective)
                   for R, r_t, l_t in _ring2_at(theta, L, V)]
        return min(designs, key=scores[objective]) if designs else None

    if mirror_angle_deg is not None:
        d = design(np.radians(mirror_angle_deg))
        if d is None:
            raise VleoInputError(f"no ring 2 with mirror angle {mirror_angle_deg!r} deg meets L={L}, V={V}")
        return d

    def cost(theta):
        d = design(theta)
        return np.inf if d is None else scores[objective](d)

    grid = np.radians(np.linspace(1.0, 40.0, 157))
    costs = np.array([cost(th) for th in grid])
    if not np.isfinite(costs).any():
        raise VleoInputError(f"no ring 2 with L={L} m holds V={V} m^3")
    i = int(np.nanargmin(costs))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    res = minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-8})
    best = res.x if res.fun <= costs[i] else grid[i]
    return design(best)


def trace_meridional_rays(design: RingDesign, n_rays: int = 401, max_hits: int = 200, paths: bool = False):
    """Exact specular tracing of axial rays (+x) in the meridional plane through the bore (both walls).

    Returns (y0, n_reflections, final_direction (n, 2)) and, with `paths`, each ray's polyline (ending
    at x = 1.1 L). Rays start just upstream at heights spread evenly over (-R, R), never at a corner."""
    x, r = design.contour()
    a = np.array([[x[i], s * r[i]] for s in (1.0, -1.0) for i in range(len(x) - 1)])
    b = np.array([[x[i + 1], s * r[i + 1]] for s in (1.0, -1.0) for i in range(len(x) - 1)])
    e = b - a
    normals = np.column_stack([-e[:, 1], e[:, 0]]) / np.hypot(e[:, 0], e[:, 1])[:, None]
    L, R = x[-1], design.outer_radius_m
    y0 = R * ((np.arange(n_rays) + 0.5) / n_rays * 2.0 - 1.0)
    hits = np.zeros(n_rays, int)
    final = np.zeros((n_rays, 2))
    polylines = []
    for k, y in enumerate(y0):
        p, d = np.array([-1e-3 * L, y]), np.array([1.0, 0.0])
        pts = [p]
        for _ in range(max_hits):
            # p + t d = a + u e  (Cramer's rule per wall segment)
            den = d[1] * e[:, 0] - d[0] * e[:, 1]
            w = a - p
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (w[:, 1] * e[:, 0] - w[:, 0] * e[:, 1]) / den
                u = (d[0] * w[:, 1] - d[1] * w[:, 0]) / den
            valid = (np.abs(den) > 1e-300) & (t > 1e-12 * L) & (u >= -1e-12) & (u <= 1 + 1e-12)
            if not valid.any():
                break
            j = np.where(valid)[0][np.argmin(t[valid])]
            p = p + t[j] * d
            d = d - 2.0 * (d @ normals[j]) * normals[j]
            hits[k] += 1
            pts.append(p)
        final[k] = d
        if paths:
            pts.append(p + d * max(1.1 * L - p[0], 0.0) / max(d[0], 1e-12))
            polylines.append(np.array(pts))
    return (y0, hits, final, polylines) if paths else (y0, hits, final)


def ring_mesh(design: RingDesign, resolution: MeshResolution = MeshResolution()) -> trimesh.Trimesh:
    """Closed annular solid (genus 1) of the ring, axis x, leading edge at x = 0."""
    x, r = design.contour()
    if resolution.n_along > 1:
        t = np.linspace(0.0, 1.0, resolution.n_along + 1)[:-1]
        x = np.append((x[:-1, None] + np.diff(x)[:, None] * t).ravel(), x[-1])
        r = np.append((r[:-1, None] + np.diff(r)[:, None] * t).ravel(), r[-1])
    # the bore from the leading to the trailing edge; the outline closes back along the outer wall r = R
    return _revolve(r, x, resolution.n_around)
