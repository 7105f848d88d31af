"""Free-form 3D body optimisation with the exact panel model (issue 14, docs/freeform.md).

The body is a convex polytope with fixed outward unit normals n_k and free support values h_k,
P(h) = {p : n_k . p <= h_k} (vleo.design.freeform_geometry). Convex by construction, so the exact panel
model of the DSMC's wall (vleo.aero, PICLas Maxwell model) has no shading and is exact for it. Since the
normals are fixed, the drag per unit area of face k is a constant c_k of the surface and atmosphere
(averaged over an attitude set for a robust design), and

    D(h) = sum_k c_k A_k(h),   grad D = H c,   grad V = A                        # H: volume Hessian, Eq. (1)

all exact. Constraints: volume (equality), length, payload envelope, tail (linear in h). Optimiser: SLSQP,
multi-start, best feasible result returned.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field, fields

import numpy as np
from scipy.optimize import brentq, minimize
from threadpoolctl import threadpool_limits

from vleo import paper
from vleo.design.freeform_geometry import SYMMETRIES, normal_set, polytope, polytope_mesh, symmetry_groups
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction
from vleo.walls import Surface

MIN_HALF_WIDTH_M = 1e-3  # every body contains a 1 mm ball at its mid-length point: never empty or flat
MIN_TAIL_END_M = 1e-3  # the tail must not close to an edge (as vleo.design.optimise's min_end_height_m)
CHAMFER = 0.02  # start points cut every inactive plane 2 % of the radius into the body: all faces present
FEASIBILITY_TOL = 1e-7


# Products on the optimiser's path go through einsum (plain C loops), not BLAS: a threaded BLAS sums in a
# thread-count dependent order, and SLSQP amplifies 1e-16 differences into other iterates (measured:
# 1 vs 2 OpenBLAS threads gave optima 3e-9 apart after different iteration counts). Same seed, same numbers.
def mv(A, x) -> np.ndarray:
    return np.einsum("ij,j->i", A, x)


def dot(a, b) -> float:
    return float(np.einsum("i,i->", a, b))
POLISH_CUT = 0.005  # relative constraint violation accepted at an optimum


@dataclass
class FreeformSpec:
    """What to optimise. length_m None: no length limit (used for the Wulff-shape check)."""

    length_m: float | None = paper.LENGTH_M
    volume_m3: float = paper.VOLUME_M3
    n_polar: int = 6  # polar intervals per hemisphere: rings at 90 i / n_polar degrees from the nose axis
    n_azimuth: int = 16  # normals per ring
    symmetry: str = "mirror"  # axisymmetric | quad | mirror | none
    tail_fraction: float = 0.0  # rear fraction of L that is an 8 deg tail (0: free rear)
    tail_angle_deg: float = paper.TAIL_ANGLE_DEG
    payload: dict | None = None  # {"box": [lx, ly, lz]} or {"cylinder": [length, radius]}, m, centred
    chi_max_deg: float = 0.0  # attitude average: chi in [0, chi_max] ...
    sideslip_max_deg: float = 0.0  # ... times sideslip in [0, sideslip_max]
    n_attitudes: int = 5  # samples per averaged angle
    starts: int = 3
    seed: int = 0
    max_radius_m: float | None = None  # lateral envelope: every side plane within this distance of the axis

    def __post_init__(self):
        self.validate()

    @classmethod
    def from_config(cls, cfg: dict | None) -> FreeformSpec:
        """From a config mapping (keys as the fields); unknown keys and bad values raise VleoInputError."""
        cfg = dict(cfg or {})
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(cfg) - names)
        if unknown:
            raise VleoInputError(f"unknown freeform option(s) {', '.join(map(repr, unknown))} "
                                 f"(use {', '.join(sorted(names))})")
        return cls(**cfg)

    def to_dict(self) -> dict:
        return asdict(self)

    def validate(self) -> None:
        def number(name, lo=None, hi=None, lo_open=False, hi_open=False, integer=False):
            v = getattr(self, name)
            ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and np.isfinite(v)
            if ok and integer:
                ok = float(v) == int(v)
            if ok and lo is not None:
                ok = v > lo if lo_open else v >= lo
            if ok and hi is not None:
                ok = v < hi if hi_open else v <= hi
            if not ok:
                rng = f"{'(' if lo_open else '['}{lo}, {hi}{')' if hi_open else ']'}"
                raise VleoInputError(f"freeform {name} must be {'an integer' if integer else 'a number'} in "
                                     f"{rng}, got {v!r}")
            return v

        if self.length_m is not None:
            number("length_m", 0.0, None, lo_open=True)
        number("volume_m3", 0.0, None, lo_open=True)
        number("n_polar", 2, 64, integer=True)
        number("n_azimuth", 4, 256, integer=True)
        if self.symmetry not in SYMMETRIES:
            raise VleoInputError(f"unknown freeform symmetry {self.symmetry!r} (use one of "
                                 f"{', '.join(map(repr, SYMMETRIES))})")
        if self.symmetry == "quad" and self.n_azimuth % 4:
            raise VleoInputError(f"symmetry 'quad' needs n_azimuth a multiple of 4, got {self.n_azimuth}")
        if self.symmetry == "mirror" and self.n_azimuth % 2:
            raise VleoInputError(f"symmetry 'mirror' needs an even n_azimuth, got {self.n_azimuth}")
        number("tail_fraction", 0.0, 1.0, hi_open=True)
        number("tail_angle_deg", 0.0, 90.0, lo_open=True, hi_open=True)
        number("chi_max_deg", 0.0, 90.0, hi_open=True)
        number("sideslip_max_deg", 0.0, 90.0, hi_open=True)
        number("n_attitudes", 1, 100, integer=True)
        number("starts", 1, 100, integer=True)
        number("seed", 0, None, integer=True)
        if self.max_radius_m is not None:
            number("max_radius_m", 0.0, None, lo_open=True)
            if self.length_m is not None and np.pi * self.max_radius_m ** 2 * self.length_m <= self.volume_m3:
                raise VleoInputError(f"freeform max_radius_m = {self.max_radius_m:g} m: the cylinder of that "
                                     f"radius and length {self.length_m:g} m holds less than the volume "
                                     f"{self.volume_m3:g} m^3")
        if self.tail_fraction > 0 and self.length_m is None:
            raise VleoInputError("a freeform tail needs a length (length_m), got length_m = None")
        self.payload_kind()  # checks the payload

    def payload_kind(self):
        """(kind, sizes) of the payload, or None; checks sizes, fit in L and volume below V."""
        if self.payload is None:
            return None
        if not isinstance(self.payload, dict) or len(self.payload) != 1:
            raise VleoInputError(f"freeform payload must be {{box: [lx, ly, lz]}} or {{cylinder: [length, radius]}}, "
                                 f"got {self.payload!r}")
        (kind, sizes), = self.payload.items()
        want = {"box": 3, "cylinder": 2}
        if kind not in want:
            raise VleoInputError(f"unknown payload shape {kind!r} (use 'box' or 'cylinder')")
        try:
            s = np.array(sizes, dtype=float)
        except (TypeError, ValueError):
            raise VleoInputError(f"payload {kind} sizes must be numbers, got {sizes!r}") from None
        if s.shape != (want[kind],):
            raise VleoInputError(f"payload {kind} needs {want[kind]} sizes, got {sizes!r}")
        if not np.all(np.isfinite(s)) or np.any(s <= 0):
            raise VleoInputError(f"payload {kind} sizes must be > 0 m, got {sizes!r}")
        if self.length_m is not None and s[0] > self.length_m:
            raise VleoInputError(f"payload {kind} length {s[0]:.4g} m exceeds the body length {self.length_m:.4g} m")
        vol = float(np.prod(s)) if kind == "box" else float(np.pi * s[1] ** 2 * s[0])
        if vol >= self.volume_m3:
            raise VleoInputError(f"payload {kind} {sizes!r} has volume {vol:.4g} m^3, not below the body volume "
                                 f"{self.volume_m3:.4g} m^3: it cannot fit")
        return kind, s


def payload_support(kind_sizes, normals) -> np.ndarray:
    """Support function of the centred payload (axis x) in each normal, m."""
    if kind_sizes is None:
        return np.zeros(len(normals))
    kind, s = kind_sizes
    if kind == "box":
        return 0.5 * np.abs(normals) @ s
    return 0.5 * s[0] * np.abs(normals[:, 0]) + s[1] * np.hypot(normals[:, 1], normals[:, 2])


def drag_per_area(normals, atm: Atmosphere, surface: Surface, chi_deg=(0.0,), sideslip_deg=(0.0,),
                  section=None) -> np.ndarray:
    """c_k: drag per unit area (N/m^2) of a flat, fully lit panel with outward normal n_k under the PICLas
    wall, the mean over every (chi, sideslip) pair. Drag per area on q is the section coefficient
    B(gamma) of vleo.design.section_piclas (the panel model's own tables), gamma = -u . n."""
    from vleo.design.section_piclas import PiclasSection

    section = section or PiclasSection(atm, surface)
    c = np.zeros(len(normals))
    pairs = [(a, b) for a in chi_deg for b in sideslip_deg]
    for a, b in pairs:
        c += section(-(normals @ flow_direction(a, b)))
    return section.q_Pa * c / len(pairs)


def attitude_samples(spec: FreeformSpec):
    chi = np.linspace(0.0, spec.chi_max_deg, spec.n_attitudes) if spec.chi_max_deg > 0 else np.zeros(1)
    beta = np.linspace(0.0, spec.sideslip_max_deg, spec.n_attitudes) if spec.sideslip_max_deg > 0 else np.zeros(1)
    return chi, beta


@dataclass
class Problem:
    """Normals, symmetry groups and the linear constraints in h: A_eq h = b_eq, A_in h >= b_in."""

    normals: np.ndarray
    polar_deg: np.ndarray
    azimuth: np.ndarray
    groups: np.ndarray
    A_eq: np.ndarray
    b_eq: np.ndarray
    A_in: np.ndarray
    b_in: np.ndarray
    tail: bool

    @property
    def n_groups(self) -> int:
        return int(self.groups.max()) + 1

    def expand(self, z) -> np.ndarray:
        return np.asarray(z)[self.groups]

    def reduce_grad(self, g) -> np.ndarray:
        out = np.zeros(self.n_groups)
        np.add.at(out, self.groups, g)
        return out

    def reduce_rows(self, A) -> np.ndarray:
        out = np.zeros((A.shape[0], self.n_groups))
        for k, gk in enumerate(self.groups):
            out[:, gk] += A[:, k]
        return out

    def violation(self, h) -> float:
        """Largest linear-constraint violation, m."""
        v = [0.0]
        if len(self.b_eq):
            v.append(float(np.max(np.abs(mv(self.A_eq, h) - self.b_eq))))
        if len(self.b_in):
            v.append(float(np.max(self.b_in - mv(self.A_in, h))))
        return max(v)


def build_problem(spec: FreeformSpec) -> Problem:
    """The normal set and the linear constraints of `spec` (docs/freeform.md, "Constraints")."""
    tail = spec.tail_fraction > 0
    normals, pol, az = normal_set(int(spec.n_polar), int(spec.n_azimuth), spec.tail_angle_deg if tail else None)
    groups = symmetry_groups(normals, spec.symmetry, int(spec.n_azimuth))
    K = len(normals)
    i_nose, i_base = 0, 1
    eq, beq, ineq, bin_ = [], [], [], []

    def row(entries):
        r = np.zeros(K)
        for k, v in entries:
            r[k] += v
        return r

    eq.append(row([(i_nose, 1.0)]))  # gauge: the nose plane is x = 0 (drag and volume are translation-free)
    beq.append(0.0)
    if spec.length_m is not None:
        if tail:  # the tail is placed relative to L: the body is exactly L long
            eq.append(row([(i_base, 1.0)]))
            beq.append(spec.length_m)
        else:  # x extent h_base + h_nose <= L
            ineq.append(row([(i_base, -1.0)]))
            bin_.append(-spec.length_m)
    # containment of the payload (and of a 1 mm ball) centred at mid-length x_c = h_base / 2:
    # h_k - n_kx h_base / 2 >= sigma_payload(n_k)
    sup = np.maximum(payload_support(spec.payload_kind(), normals), MIN_HALF_WIDTH_M)
    for k in range(K):
        if k in (i_nose, i_base):
            r = row([(i_base, 0.5)])  # h_base/2 >= sup (nose: h_nose + h_base/2 >= sup, h_nose = 0)
        else:
            r = row([(k, 1.0), (i_base, -0.5 * normals[k, 0])])
        ineq.append(r)
        bin_.append(sup[k])
    if spec.max_radius_m is not None:
        # lateral envelope: P lies in every half-space, so h_side <= R puts it inside the side-ring prism of
        # inradius R (a cylinder of radius R / cos(180 deg / n_azimuth) at most)
        for k in np.nonzero(np.abs(pol - 90.0) < 1e-9)[0]:
            ineq.append(row([(k, -1.0)]))
            bin_.append(-spec.max_radius_m)
    if tail:
        L = spec.length_m
        x0 = (1.0 - spec.tail_fraction) * L
        t = np.radians(spec.tail_angle_deg)
        side = {int(j): k for k, (p, j) in enumerate(zip(pol, az)) if abs(p - 90.0) < 1e-9}
        for k, (p, j) in enumerate(zip(pol, az)):
            if abs(p - 90.0 - spec.tail_angle_deg) < 1e-9:
                # the tail plane of azimuth j goes through the side plane's line at x0:
                # h_tail = x0 sin(t) + h_side cos(t); behind x0 every side steps in by tan(t) per metre
                eq.append(row([(k, 1.0), (side[int(j)], -np.cos(t))]))
                beq.append(x0 * np.sin(t))
            elif 0.0 < p < 90.0:
                # no windward face reaches behind x0: plane k holds the side line of its azimuth at x0,
                # h_k >= n_kx x0 + sin(theta_k) h_side (sufficient for the whole section at x0)
                ineq.append(row([(k, 1.0), (side[int(j)], -np.sin(np.radians(p)))]))
                bin_.append(normals[k, 0] * x0)
            elif abs(p - 90.0) < 1e-9:
                ineq.append(row([(k, 1.0)]))  # the tail's end section stays open: side - f L tan(t) >= 1 mm
                bin_.append(MIN_TAIL_END_M + spec.tail_fraction * L * np.tan(t))
    as_arr = lambda rows: np.array(rows) if rows else np.zeros((0, K))  # noqa: E731
    return Problem(normals, pol, az, groups, as_arr(eq), np.array(beq), as_arr(ineq), np.array(bin_), tail)


# --- start points --------------------------------------------------------------------------------------

def _support(vertices, normals):
    return np.max(vertices @ normals.T, axis=0)


def _finish(prob: Problem, spec: FreeformSpec, h) -> np.ndarray:
    """Make h a start that keeps the linear constraints where it can: nose at 0, planes raised off the
    payload (and the 1 mm ball), the tail planes from the side planes (equalities), windward planes behind
    the tail's start line; then the group means (symmetry). Returns z."""
    n = prob.normals
    h = np.array(h, float)
    h[0] = 0.0
    length = h[1]
    sup = np.maximum(payload_support(spec.payload_kind(), n), MIN_HALF_WIDTH_M)
    lower = sup + n[:, 0] * 0.5 * length
    h[2:] = np.maximum(h[2:], lower[2:])
    if prob.tail:
        t = np.radians(spec.tail_angle_deg)
        x0 = (1.0 - spec.tail_fraction) * spec.length_m
        side = np.abs(prob.polar_deg - 90.0) < 1e-9
        side_of = {int(prob.azimuth[k]): k for k in np.nonzero(side)[0]}
        h[side] = np.maximum(h[side], MIN_TAIL_END_M + spec.tail_fraction * spec.length_m * np.tan(t))
        for k in range(2, len(n)):
            s_k = side_of[int(prob.azimuth[k])]
            if prob.polar_deg[k] > 90.0 + 1e-9:
                h[k] = x0 * np.sin(t) + h[s_k] * np.cos(t)
            elif prob.polar_deg[k] < 90.0 - 1e-9:
                h[k] = max(h[k], n[k, 0] * x0 + np.sin(np.radians(prob.polar_deg[k])) * h[s_k])
    return np.bincount(prob.groups, weights=h) / np.bincount(prob.groups)


def _complete(prob: Problem, spec: FreeformSpec, h_side, length, chamfer):
    """The prism of the side ring h_side from x = 0 to `length`, every other plane at the prism's support
    minus `chamfer` x its mean side support (so that every face is present), then _finish."""
    n = prob.normals
    h = np.full(len(n), 10.0 * length)
    side = np.abs(prob.polar_deg - 90.0) < 1e-9
    h[0], h[1] = 0.0, length
    h[side] = h_side
    keep = np.r_[0, 1, np.nonzero(side)[0]]
    prism = polytope(n[keep], h[keep])
    rest = ~side
    rest[:2] = False
    h[rest] = _support(prism.vertices, n[rest]) - chamfer * float(np.mean(h_side))
    return _finish(prob, spec, h)


_PROFILE_CACHE: dict = {}


def revolved_profile(spec: FreeformSpec, atm, surface, tail_pct: float | None = None):
    """(x, f) of the best revolved design so far: vleo.design.optimise's shape (a) with the `piclas`
    objective (the 3D body's drag under the same panel model) at the spec's V, L, tail and surface."""
    from vleo.design.optimise import optimise_profile

    tail_pct = 100.0 * spec.tail_fraction if tail_pct is None else tail_pct
    atm = atm or Atmosphere.paper_350km()
    key = (repr(atm.as_table()), surface, float(tail_pct), spec.volume_m3, spec.length_m, spec.tail_angle_deg)
    if key not in _PROFILE_CACHE:  # a few seconds each; resolution studies reuse them
        res = optimise_profile("a", tail_pct, surface, atm, volume_m3=spec.volume_m3, length_m=spec.length_m,
                               objective="piclas", tail_angle_deg=spec.tail_angle_deg)
        _PROFILE_CACHE[key] = (np.asarray(res.x, float), np.asarray(res.f, float))
    return _PROFILE_CACHE[key]


def _revolved_h(prob: Problem, x, f, r):
    """Support values of the body of revolution of the profile (x, r f) (circumscribing polytope):
    h(n) = max_i n_x x_i + |n_perp| r f_i."""
    n = prob.normals
    return np.max(np.outer(x, n[:, 0]) + np.outer(r * f, np.hypot(n[:, 1], n[:, 2])), axis=0)


def start_points(prob: Problem, spec: FreeformSpec, rng, profiles=None) -> list:
    """(name, z) pairs: the revolved designs of `profiles` ({name: (x, f)}) if given, the slightly chamfered cylinder
    (prism), the square box where the symmetry allows it, then random perturbations of the cylinder;
    each scaled in cross-section to the volume."""
    L = spec.length_m if spec.length_m is not None else 3.0 * spec.volume_m3 ** (1.0 / 3.0)
    side = np.abs(prob.polar_deg - 90.0) < 1e-9
    phi = 2.0 * np.pi * prob.azimuth[side] / spec.n_azimuth
    out = []
    for name, (x, f) in (profiles or {}).items():
        out.append((name, _fit_volume(prob, spec, lambda r, x=x, f=f: _finish(prob, spec, _revolved_h(prob, x, f, r)),
                                      lo=0.2, hi=2.0)))
    shapes = [("cylinder", np.ones(side.sum()))]
    if spec.symmetry != "axisymmetric":
        shapes.append(("box", np.abs(np.cos(phi)) + np.abs(np.sin(phi))))
    for name, shape in shapes:
        out.append((name, _fit_volume(prob, spec, lambda r, s=shape: _complete(prob, spec, r * s, L, CHAMFER))))
    k = 0
    while len(out) < spec.starts:
        k += 1
        noise = 1.0 + 0.15 * rng.standard_normal(prob.n_groups)

        def make(r, noise=noise):
            z = _complete(prob, spec, r * np.ones(side.sum()), L, CHAMFER)
            free = np.ones(prob.n_groups, bool)
            free[prob.groups[:2]] = False  # nose gauge and length stay
            z[free] = z[free] * noise[free]
            return _finish(prob, spec, prob.expand(z))

        out.append((f"random{k}", _fit_volume(prob, spec, make)))
    return out[:spec.starts]


def _fit_volume(prob, spec, make, lo=1e-3, hi=0.05):
    """make(r) -> z; the r that gives the spec's volume (root in the lateral scale r)."""
    def excess(r):
        return polytope(prob.normals, prob.expand(make(r))).volume_m3 - spec.volume_m3

    while excess(hi) < 0:
        hi *= 2.0
        if hi > 1e3:
            raise VleoInputError("cannot build a start body of the requested volume")
    try:
        if excess(lo) > 0:
            return make(lo)  # the payload alone exceeds the volume: start there, the optimiser reports it
        r = brentq(excess, lo, hi, xtol=1e-12, rtol=1e-12)
    except ValueError:
        r = hi
    return make(r)


def cylinder_h(prob: Problem, spec: FreeformSpec) -> np.ndarray:
    """The reference cylinder in this parametrisation: the prism of the side ring (no chamfers, no tail)
    with the spec's V and L."""
    L = spec.length_m if spec.length_m is not None else 3.0 * spec.volume_m3 ** (1.0 / 3.0)
    side = np.abs(prob.polar_deg - 90.0) < 1e-9
    # polygon area with inradius r: n r^2 tan(pi / n)
    r = np.sqrt(spec.volume_m3 / L / (spec.n_azimuth * np.tan(np.pi / spec.n_azimuth)))
    h = np.full(len(prob.normals), 10.0 * L)
    h[0], h[1] = 0.0, L
    h[side] = r
    prism = polytope(prob.normals[np.r_[0, 1, np.nonzero(side)[0]]], h[np.r_[0, 1, np.nonzero(side)[0]]])
    rest = ~side
    rest[:2] = False
    h[rest] = _support(prism.vertices, prob.normals[rest]) + 1e-6 * r  # touching, not cutting
    return h


# --- the optimisation ----------------------------------------------------------------------------------

@dataclass
class FreeformResult:
    spec: dict
    alpha_t: float
    g: float
    wall_temperature_K: float
    normals: np.ndarray
    h: np.ndarray
    c_N_m2: np.ndarray  # drag per area of each face (attitude mean)
    drag_N: float  # panel-model drag of the optimum (attitude mean if an attitude range is given)
    volume_m3: float
    length_m: float
    frontal_area_m2: float
    n_faces: int
    cylinder_drag_N: float  # the reference cylinder (prism of the side ring, V, L) in the same measure
    starts: list = field(default_factory=list)  # one dict per start
    wall_s: float = 0.0
    converged: bool = False

    @property
    def drag_vs_cylinder_pct(self) -> float:
        return 100.0 * (self.drag_N / self.cylinder_drag_N - 1.0)

    def polytope(self):
        return polytope(self.normals, self.h)

    def mesh(self):
        return polytope_mesh(self.polytope())

    def metrics(self) -> dict:
        return {"drag_N": self.drag_N, "cylinder_drag_N": self.cylinder_drag_N,
                "drag_vs_cylinder_pct": self.drag_vs_cylinder_pct, "volume_m3": self.volume_m3,
                "length_m": self.length_m, "frontal_area_m2": self.frontal_area_m2, "n_faces": self.n_faces,
                "converged": self.converged, "wall_s": self.wall_s}

    def to_json(self) -> dict:
        return {"spec": self.spec, "alpha_t": self.alpha_t, "g": self.g,
                "wall_temperature_K": self.wall_temperature_K, "normals": self.normals.tolist(),
                "h": self.h.tolist(), "c_N_m2": self.c_N_m2.tolist(), "metrics": self.metrics(),
                "starts": self.starts}

    @classmethod
    def from_json(cls, d: dict) -> FreeformResult:
        m = d["metrics"]
        return cls(spec=d["spec"], alpha_t=d["alpha_t"], g=d["g"], wall_temperature_K=d["wall_temperature_K"],
                   normals=np.array(d["normals"], float), h=np.array(d["h"], float),
                   c_N_m2=np.array(d["c_N_m2"], float), drag_N=m["drag_N"], volume_m3=m["volume_m3"],
                   length_m=m["length_m"], frontal_area_m2=m["frontal_area_m2"], n_faces=m["n_faces"],
                   cylinder_drag_N=m["cylinder_drag_N"], starts=list(d.get("starts", [])), wall_s=m["wall_s"],
                   converged=m["converged"])


class _Evaluator:
    """D, V and their gradients in the reduced variables z (units of the length scale), cached per z."""

    def __init__(self, prob: Problem, c, scale, d_ref, v_ref):
        self.prob, self.c, self.scale, self.d_ref, self.v_ref = prob, c, scale, d_ref, v_ref
        self._key, self._val = None, None

    def _eval(self, x):
        key = x.tobytes()
        if key != self._key:
            h = self.prob.expand(x * self.scale)
            hint = np.array([0.5 * h[1], 0.0, 0.0])
            poly = polytope(self.prob.normals, h, hint)
            H = poly.hessian()
            self._val = (poly, H)
            self._key = key
        return self._val

    def drag(self, x):
        poly, _ = self._eval(x)
        return dot(self.c, poly.areas) / self.d_ref

    def drag_grad(self, x):
        poly, H = self._eval(x)
        return self.prob.reduce_grad(mv(H, self.c)) * self.scale / self.d_ref

    def volume(self, x):
        poly, _ = self._eval(x)
        return poly.volume_m3 / self.v_ref - 1.0

    def volume_grad(self, x):
        poly, _ = self._eval(x)
        return self.prob.reduce_grad(poly.areas) * self.scale / self.v_ref


def _solve(prob, ev, z0, scale, maxiter):
    Aeq = prob.reduce_rows(prob.A_eq) * scale
    Ain = prob.reduce_rows(prob.A_in) * scale
    cons = [{"type": "eq", "fun": ev.volume, "jac": ev.volume_grad}]
    if len(prob.b_eq):
        cons.append({"type": "eq", "fun": lambda x: (mv(Aeq, x) - prob.b_eq) / scale, "jac": lambda x: Aeq / scale})
    if len(prob.b_in):
        cons.append({"type": "ineq", "fun": lambda x: (mv(Ain, x) - prob.b_in) / scale, "jac": lambda x: Ain / scale})
    with threadpool_limits(limits=1):  # SLSQP's LAPACK on one thread: same numbers whatever the BLAS threads
        return minimize(ev.drag, z0 / scale, jac=ev.drag_grad, constraints=cons, method="SLSQP",
                        options={"maxiter": maxiter, "ftol": 1e-12})


def _reactivate(prob: Problem, z, scale):
    """Cut every absent face (a plane above the body, or touching it) back into the body by POLISH_CUT x
    the length scale where the linear constraints allow it. An absent face has zero first derivatives (its
    area grows quadratically with the cut), so a gradient method cannot bring it back by itself."""
    h = prob.expand(z)
    poly = polytope(prob.normals, h)
    sup = _support(poly.vertices, prob.normals)
    in_eq = np.any(prob.A_eq != 0.0, axis=0)
    hk = h.copy()
    absent = ~poly.active & ~in_eq
    hk[absent] = sup[absent] - POLISH_CUT * scale
    # keep the linear inequalities: raise the cut planes again where a row is violated (rows with one
    # free plane; the others stay as they were)
    for _ in range(3):
        viol = prob.b_in - mv(prob.A_in, hk)
        bad = np.nonzero(viol > 0.0)[0]
        if not len(bad):
            break
        for r in bad:
            cols = np.nonzero(prob.A_in[r])[0]
            own = [k for k in cols if absent[k] and prob.A_in[r, k] > 0]
            if own:
                k = own[0]
                hk[k] += viol[r] / prob.A_in[r, k]
    zz = np.bincount(prob.groups, weights=hk) / np.bincount(prob.groups)
    return zz, int(absent.sum())


def _solve_polished(prob, ev, z0, scale, maxiter, rounds):
    """SLSQP, then up to `rounds` times: bring the absent faces back (_reactivate) and solve again, as long
    as the drag drops by more than 1e-9 relative."""
    res = _solve(prob, ev, z0, scale, maxiter)
    z = res.x * scale
    poly = polytope(prob.normals, prob.expand(z))
    drag, nit, done = dot(ev.c, poly.areas), int(res.nit), 0
    for _ in range(rounds):
        zc, n_absent = _reactivate(prob, z, scale)
        if n_absent == 0:
            break
        r2 = _solve(prob, ev, zc, scale, maxiter)
        z2 = r2.x * scale
        h2 = prob.expand(z2)
        p2 = polytope(prob.normals, h2)
        d2 = dot(ev.c, p2.areas)
        ok = prob.violation(h2) / scale < FEASIBILITY_TOL and abs(p2.volume_m3 / ev.v_ref - 1) < FEASIBILITY_TOL
        nit += int(r2.nit)
        if not ok or d2 >= drag * (1.0 - 1e-9):
            break
        z, poly, drag, res, done = z2, p2, d2, r2, done + 1
    return z, drag, poly, nit, done, res


def optimise_freeform(spec: FreeformSpec, atmosphere: Atmosphere | None = None, surface: Surface | None = None,
                      maxiter: int = 400, polish_rounds: int = 6, coefficients=None,
                      revolved_start: bool = True) -> FreeformResult:
    """Minimise the panel-model drag of a convex polytope body under `spec`'s constraints (multi-start).

    coefficients: drag per area of every normal of build_problem(spec) to use instead of the panel
    model's (for checks against closed forms, e.g. the Wulff shape).
    revolved_start: the first start is the circumscribed polytope of the best revolved design so far
    (vleo.design.optimise, shape a, objective piclas, same V, L, tail, surface), scaled to V: the
    free-form result is then never worse than that design in this parametrisation."""
    if not isinstance(spec, FreeformSpec):
        spec = FreeformSpec.from_config(spec)
    if surface is None or not isinstance(surface, Surface):
        raise VleoInputError(f"optimise_freeform needs a Maxwell Surface(alpha_t, g), got {surface!r}")
    atm = atmosphere or Atmosphere.paper_350km()
    t0 = time.perf_counter()
    prob = build_problem(spec)
    chi, beta = attitude_samples(spec)
    c = drag_per_area(prob.normals, atm, surface, chi, beta) if coefficients is None else np.asarray(coefficients, float)
    scale = spec.volume_m3 ** (1.0 / 3.0)
    h_cyl = cylinder_h(prob, spec)
    cyl = polytope(prob.normals, h_cyl)
    d_cyl = dot(c, cyl.areas)
    ev = _Evaluator(prob, c, scale, d_cyl, spec.volume_m3)
    rng = np.random.default_rng(int(spec.seed))
    rows, best = [], None
    profiles = {}
    if revolved_start and spec.length_m is not None:
        # the best revolved designs so far: with the spec's tail, or, for a free rear, without a tail and
        # with the paper's 25 % tail (the rear rings can follow its 8 deg slope)
        for pct in ([100.0 * spec.tail_fraction] if prob.tail else [0.0, 25.0])[:spec.starts]:
            profiles[f"revolved-t{pct:g}"] = revolved_profile(spec, atm, surface, pct)
    for name, z0 in start_points(prob, spec, rng, profiles):
        t1 = time.perf_counter()
        start_drag = dot(c, polytope(prob.normals, prob.expand(z0)).areas)
        try:
            z, drag, poly, nit, polished, res = _solve_polished(prob, ev, z0, scale, maxiter, polish_rounds)
            h = prob.expand(z)
            viol = max(prob.violation(h) / scale, abs(poly.volume_m3 / spec.volume_m3 - 1.0))
            row = {"start": name, "start_drag_N": start_drag, "drag_N": drag, "success": bool(res.success), "nit": nit,
                   "polish_rounds": polished, "message": str(res.message), "max_violation": viol,
                   "wall_s": time.perf_counter() - t1}
        except VleoInputError as exc:  # the iterate left the feasible region and lost its interior
            row = {"start": name, "start_drag_N": start_drag, "drag_N": float("nan"), "success": False, "nit": 0,
                   "polish_rounds": 0,
                   "message": str(exc), "max_violation": float("inf"), "wall_s": time.perf_counter() - t1}
            h = None
        rows.append(row)
        feasible = row["max_violation"] < FEASIBILITY_TOL
        if h is not None and feasible and (best is None or drag < best[0]):
            best = (drag, h, poly, row["success"])
    if best is None:
        worst = min(r["max_violation"] for r in rows)
        raise VleoInputError(f"no feasible free-form body found for V = {spec.volume_m3:g} m^3, L = "
                             f"{spec.length_m} m, tail_fraction = {spec.tail_fraction:g}, payload = "
                             f"{spec.payload!r} (smallest relative constraint violation {worst:.3g})")
    drag, h, poly, ok = best
    return FreeformResult(spec=spec.to_dict(), alpha_t=float(surface.alpha_t), g=float(surface.g),
                          wall_temperature_K=float(surface.wall_temperature_K), normals=prob.normals, h=h,
                          c_N_m2=c, drag_N=drag, volume_m3=poly.volume_m3, length_m=float(np.ptp(poly.vertices[:, 0])),
                          frontal_area_m2=poly.projected_area([1.0, 0.0, 0.0]), n_faces=int(poly.active.sum()),
                          cylinder_drag_N=d_cyl, starts=rows, wall_s=time.perf_counter() - t0, converged=bool(ok))
