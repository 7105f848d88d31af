"""3D bodies from 2D profiles: reference cylinder, shapes (a) revolved, (b) square extrusion, (c) extrusion
intersected with a cylinder. Built with manifold3d (revolve, extrude, boolean intersection), returned as
trimesh meshes; flow along +x, nose at x = 0, metres.

Faceting correction: a circle of radius r drawn as an N-gon with vertices on r loses the fraction
1 - N sin(2 pi/N) / (2 pi) of its area. Every round section is therefore drawn with its vertices at
k r, k = sqrt(2 pi / (N sin(2 pi / N))), the N-gon of the circle's area: volumes and frontal areas of
revolved bodies are then exact at any N instead of converging as 1/N^2.
"""

from __future__ import annotations

import manifold3d as m3d
import numpy as np
import trimesh

from vleo import paper
from vleo.design.profile_io import SHAPES, validate_profile
from vleo.errors import VleoInputError
from vleo.geometry.resolution import MeshResolution

SLIVER_TOLERANCE_M = 1e-8
DEFAULT_RESOLUTION = MeshResolution()  # frozen: one shared default


def equal_area_scale(sections: int) -> float:
    """k such that the regular N-gon with circumradius k r has the area pi r^2."""
    a = 2.0 * np.pi / sections
    return float(np.sqrt(a / np.sin(a)))


def _refine(x, f, k: int):
    if k == 1:
        return x, f
    t = np.linspace(0.0, 1.0, k + 1)[:-1]
    xs = (x[:-1, None] + np.diff(x)[:, None] * t).ravel()
    fs = (f[:-1, None] + np.diff(f)[:, None] * t).ravel()
    return np.append(xs, x[-1]), np.append(fs, f[-1])


def _to_trimesh(man: m3d.Manifold, axis_from_z: bool) -> trimesh.Trimesh:
    """manifold -> trimesh; with axis_from_z the manifold's z axis becomes x via the cyclic (proper)
    permutation (X, Y, Z) -> (Y, Z, X), which keeps the outward orientation."""
    if man.status() != m3d.Error.NoError:
        raise VleoInputError(f"mesh construction failed: {man.status()}")
    mesh = man.to_mesh64() if hasattr(man, "to_mesh64") else man.to_mesh()
    v = np.asarray(mesh.vert_properties, dtype=float)[:, :3]
    faces = np.asarray(mesh.tri_verts, dtype=np.int64)
    if axis_from_z:
        v = v[:, [2, 0, 1]]
    tm = trimesh.Trimesh(v, faces, process=True)
    if not tm.is_watertight or not tm.is_winding_consistent or tm.volume <= 0:
        raise VleoInputError("mesh construction produced a non-watertight or inverted mesh")
    return tm


def _counter_clockwise(pts: np.ndarray) -> np.ndarray:
    """The CrossSection's positive fill rule keeps only counter-clockwise outlines: orient them so."""
    x, y = pts[:, 0], pts[:, 1]
    signed = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    return pts if signed > 0 else pts[::-1]


def _revolve(radius, axial, sections: int) -> trimesh.Trimesh:
    """Revolve the closed meridional outline (radius, axial) about the x axis (equal-area N-gons)."""
    k = equal_area_scale(sections)
    pts = np.column_stack([np.asarray(radius, float) * k, np.asarray(axial, float)])
    keep = np.ones(len(pts), bool)
    keep[1:] = np.any(np.abs(np.diff(pts, axis=0)) > 0, axis=1)  # drop repeated points (pointed ends)
    pts = _counter_clockwise(pts[keep])
    man = m3d.Manifold.revolve(m3d.CrossSection([pts]), sections)
    return _to_trimesh(man, axis_from_z=True)


def reference_cylinder(length_m: float = paper.LENGTH_M, volume_m3: float = paper.VOLUME_M3, radius_m: float | None = None,
                       resolution: MeshResolution = DEFAULT_RESOLUTION) -> trimesh.Trimesh:
    """The paper's reference body: a flat-ended cylinder, r = sqrt(V / (pi L)) unless `radius_m` is given
    (the paper's r = 0.05 m variant: paper.REFERENCE_RADIUS_M)."""
    if not (np.isfinite(length_m) and length_m > 0):
        raise VleoInputError(f"length must be > 0 m, got {length_m!r}")
    if radius_m is None:
        if not (np.isfinite(volume_m3) and volume_m3 > 0):
            raise VleoInputError(f"volume must be > 0 m^3, got {volume_m3!r}")
        radius_m = np.sqrt(volume_m3 / (np.pi * length_m))  # V = pi r^2 L
    if not (np.isfinite(radius_m) and radius_m > 0):
        raise VleoInputError(f"radius must be > 0 m, got {radius_m!r}")
    return revolve_profile([0.0, length_m], [radius_m, radius_m], resolution)


def revolve_profile(x, f, resolution: MeshResolution = DEFAULT_RESOLUTION) -> trimesh.Trimesh:
    """Shape (a): the profile revolved about the x axis (f is the radius); flat nose and back discs."""
    x, f = validate_profile(x, f)
    x, f = _refine(x, f, resolution.n_along)
    radius = np.concatenate([[0.0], f, [0.0]])
    axial = np.concatenate([[x[0]], x, [x[-1]]])
    return _revolve(radius, axial, resolution.n_around)


def _profile_outline(x, f) -> np.ndarray:
    """Closed 2D outline |y| <= f(x) in the x-y plane, counter-clockwise."""
    lower = np.column_stack([x, -f])
    upper = np.column_stack([x[::-1], f[::-1]])
    pts = np.vstack([lower, upper])
    keep = np.ones(len(pts), bool)
    keep[1:] = np.any(np.abs(np.diff(pts, axis=0)) > 0, axis=1)
    if np.allclose(pts[0], pts[-1]):
        keep[-1] = False
    return pts[keep]


def _extrusion(x, f, resolution: MeshResolution) -> m3d.Manifold:
    x, f = validate_profile(x, f)
    x, f = _refine(x, f, resolution.n_along)
    depth = f.max()
    cs = m3d.CrossSection([_counter_clockwise(_profile_outline(x, f))])
    return m3d.Manifold.extrude(cs, 2.0 * depth).translate((0.0, 0.0, -depth))


def extrude_square(x, f, resolution: MeshResolution = DEFAULT_RESOLUTION) -> trimesh.Trimesh:
    """Shape (b): the outline |y| <= f(x) extruded over |z| <= f_max (square frontal section 2f_max x 2f_max,
    so V = 4 f_max int f dx as in the paper's V_b)."""
    return _to_trimesh(_extrusion(x, f, resolution), axis_from_z=False)


def extrude_cylinder(x, f, resolution: MeshResolution = DEFAULT_RESOLUTION) -> trimesh.Trimesh:
    """Shape (c): the extrusion of (b) intersected with the cylinder y^2 + z^2 <= f_max^2 about x."""
    x, f = validate_profile(x, f)
    slab = _extrusion(x, f, resolution)
    n = resolution.n_around
    r = f.max() * equal_area_scale(n)
    pad = 0.01 * (x[-1] - x[0])  # cylinder overhangs both ends: no coplanar faces in the boolean
    cyl = m3d.Manifold.cylinder(x[-1] - x[0] + 2 * pad, r, r, n)
    # a half-facet twist so that a flat facet, not a vertex sticking out by (k-1) r, faces the slab walls
    # at y = +-f_max; then the cylinder's z axis is turned onto x.
    cyl = cyl.rotate((0.0, 0.0, 180.0 / n)).rotate((0.0, 90.0, 0.0)).translate((x[0] - pad, 0.0, 0.0))
    # where a slab wall y = f(x) passes within nanometres of a cylinder edge the boolean leaves sliver
    # triangles; collapsing edges shorter than 10 nm (surfaces move < 1e-8 m) removes them.
    return _to_trimesh((slab ^ cyl).simplify(SLIVER_TOLERANCE_M), axis_from_z=False)


def body_from_profile(x, f, shape: str, resolution: MeshResolution = DEFAULT_RESOLUTION) -> trimesh.Trimesh:
    """Dispatch on the paper's 3D shape: 'a' revolve, 'b' square extrusion, 'c' extrusion cut by a cylinder."""
    builders = {"a": revolve_profile, "b": extrude_square, "c": extrude_cylinder}
    if shape not in SHAPES:
        raise VleoInputError(f"unknown shape {shape!r} (use a, b or c)")
    return builders[shape](x, f, resolution)
