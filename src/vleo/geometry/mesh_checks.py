"""Checks of a body mesh in metres, shared by every reader of a body (`vleo dsmc`, `vleo aero`, `vleo stability`,
`vleo decay`'s meshes, the DSMC and panel-model libraries and the study's `custom_bodies`): triangles present,
finite coordinates, a size that a satellite in metres can have, closed (watertight, consistently wound, outward),
triangles with area and a body with volume, and a warning when its size is implausible (a file in millimetres).
They accept a trimesh.Trimesh or a ClosedMesh (vleo.geometry.closed_mesh) alike, and import no trimesh: the DSMC's
own path does without it.

Every tolerance is relative to the body's size (its bounding-box diagonal or extent), none in absolute metres, so a
body translated far from the origin is judged as at the origin (docs/user_bodies.md, *Checks*)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from vleo.errors import VleoInputError
from vleo.plausible import check_plausible

if TYPE_CHECKING:
    import trimesh

MIN_EXTENT_M = 1e-4  # below this a "satellite" is a unit error (or degenerate), not a body
MAX_EXTENT_M = 1e5  # above this (100 km) a "satellite" is a unit error (micrometres, or a file of coordinates)
PLAUSIBLE_EXTENT_M = (0.01, 50.0)
DEGENERATE_REL_AREA = 1e-14  # triangle area / (bounding-box diagonal)^2 below which a triangle is degenerate
ZERO_VOLUME_REL = 1e-9  # volume / bounding-box volume below which the body encloses no volume
# float32 (STL) resolves a coordinate x to 2^-24 |x|: coarser than this fraction of the body's size, the file
# cannot hold the body where it lies (the message then says so, besides "not closed")
FLOAT32_REL_RESOLUTION = 1e-3


def _fmt_point(p) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in p) + ") m"


def extent_m(mesh) -> float:
    """The body's largest bounding-box extent, m."""
    return float(np.ptp(np.asarray(mesh.vertices, float), axis=0).max())


def check_finite_size(mesh: trimesh.Trimesh, name: str = "mesh") -> trimesh.Trimesh:
    """Reject meshes without triangles, non-finite vertices and bodies too small or too large to be a satellite in
    metres (before closedness, so that these are not reported as "not closed")."""
    if len(mesh.faces) == 0:
        raise VleoInputError(f"{name} has no triangles")
    v = np.asarray(mesh.vertices, float)
    bad = ~np.isfinite(v).all(axis=1)
    if bad.any():
        raise VleoInputError(f"{name} has {int(bad.sum())} vertices with non-finite (NaN or inf) coordinates")
    extent = float(np.ptp(v, axis=0).max())
    if not extent >= MIN_EXTENT_M:
        raise VleoInputError(f"{name} is {extent:.3g} m across, below {MIN_EXTENT_M:g} m: a degenerate mesh or "
                             "one not in metres (the DSMC reads metres)")
    if extent > MAX_EXTENT_M:
        raise VleoInputError(f"{name} is {extent:.3g} m across, above {MAX_EXTENT_M:g} m: not a satellite in "
                             "metres (a file in millimetres or micrometres? meshes are read in metres)")
    return mesh


def check_size(mesh: trimesh.Trimesh, name: str, warnings: list) -> float:
    """Warn (stderr and `warnings`) if the body's largest extent is outside the plausible range (above it: likely
    millimetres)."""
    extent = extent_m(mesh)
    lo, hi = PLAUSIBLE_EXTENT_M
    check_plausible(warnings, f"{name} size", extent, lo, hi, "m", "meshes are read in metres; is it in mm or "
                    "another unit?")
    return extent


UNIT_CHOICES = ("auto", "m", "cm", "mm")  # --units of every command that reads a mesh
UNIT_DIVISORS = {"m": 1.0, "cm": 100.0, "mm": 1000.0}  # file units per metre (divided: correctly rounded)


def detect_units(extent: float) -> str:
    """The unit of a file whose largest extent is `extent` (file units): metres when that is a plausible
    satellite size (PLAUSIBLE_EXTENT_M), else millimetres when that makes it one, else metres. Centimetres are
    never guessed: every size plausible in cm is plausible in m or mm too (give --units cm)."""
    lo, hi = PLAUSIBLE_EXTENT_M
    if not lo <= extent <= hi and lo <= extent / UNIT_DIVISORS["mm"] <= hi:
        return "mm"
    return "m"


def resolve_units(vertices, units: str, name: str, warnings: list | None = None) -> str:
    """The unit a mesh is read in for `--units` (auto|m|cm|mm; `units:` of custom_bodies): `auto` detects it
    (detect_units) and, when that is not metres, says so (stderr and `warnings`) as check_size warns."""
    import sys

    if units not in UNIT_CHOICES:
        raise VleoInputError(f"--units must be one of {', '.join(UNIT_CHOICES)}, got {units!r}")
    if units != "auto":
        return units
    v = np.asarray(vertices, float)
    if len(v) == 0 or not np.isfinite(v).all():
        return "m"  # the finite-size check names what is wrong
    extent = float(np.ptp(v, axis=0).max())
    unit = detect_units(extent)
    if unit != "m":
        lo, hi = PLAUSIBLE_EXTENT_M
        msg = (f"warning: {name} size {extent:.6g} is outside the plausible {lo:g}-{hi:g} m: read as {unit} "
               f"(--units auto; give --units m to read metres)")
        print(msg, file=sys.stderr)
        if warnings is not None:
            warnings.append(msg)
    return unit


def in_metres(vertices, unit: str) -> np.ndarray:
    """Vertices in file units `unit` -> metres (divided by UNIT_DIVISORS: a mm file's 1000 is exactly 1 m)."""
    v = np.asarray(vertices, float)
    return v if unit == "m" else v / UNIT_DIVISORS[unit]


def _far_hint(mesh) -> str:
    """A note for a "not closed" message when the body lies so far from the origin that STL's float32 coordinates
    cannot resolve it there (empty otherwise)."""
    v = np.asarray(mesh.vertices, float)
    reach = float(np.abs(v).max())
    extent = float(np.ptp(v, axis=0).max())
    if reach * 2.0**-24 <= FLOAT32_REL_RESOLUTION * extent:
        return ""
    return (f"; it lies {reach:.3g} m from the origin, {reach / extent:.3g} times its size, where an STL's float32 "
            f"coordinates are {reach * 2.0**-24:.3g} m apart: move it near the origin (or use OBJ/PLY)")


def check_triangles(mesh, name: str = "mesh") -> None:
    """Reject degenerate (zero-area) triangles, relative to the body's size: area <= DEGENERATE_REL_AREA times the
    squared bounding-box diagonal (the rule of the study's custom_bodies, vleo.geometry.user_mesh)."""
    v = np.asarray(mesh.vertices, float)
    diag2 = float(np.sum(np.ptp(v, axis=0) ** 2))
    areas = np.asarray(mesh.area_faces, float)
    degenerate = ~(areas > DEGENERATE_REL_AREA * diag2)
    if degenerate.any():
        first = int(np.flatnonzero(degenerate)[0])
        centre = np.asarray(mesh.vertices, float)[np.asarray(mesh.faces)[first]].mean(axis=0)
        what = "all its" if degenerate.all() else str(int(degenerate.sum())) + " of its"
        raise VleoInputError(f"{name}: {what} {len(areas)} triangles are degenerate (zero area), the first at "
                             f"{_fmt_point(centre)}; remove them in the CAD/mesh tool and export again")


def check_closed(mesh: trimesh.Trimesh, name: str = "mesh") -> trimesh.Trimesh:
    """Reject meshes a particle could enter: open, inconsistently wound or inside-out ones; degenerate triangles
    and bodies without volume (flat or doubled surfaces)."""
    check_finite_size(mesh, name)
    if not mesh.is_watertight:
        raise VleoInputError(f"{name} is not closed (watertight); the DSMC needs a closed surface{_far_hint(mesh)}")
    if not mesh.is_winding_consistent:
        raise VleoInputError(f"{name} has inconsistent triangle winding")
    check_triangles(mesh, name)
    volume = float(mesh.volume)
    if volume <= 0:
        raise VleoInputError(f"{name} has normals pointing inwards (volume {volume:.3g} m^3)")
    box = float(np.prod(np.ptp(np.asarray(mesh.vertices, float), axis=0)))
    if not volume > ZERO_VOLUME_REL * box:
        raise VleoInputError(f"{name} encloses no volume ({volume:.3g} m^3, {volume / box:.3g} of its bounding "
                             "box): a flat or doubled surface is not a body")
    return mesh


FAR_SIZES = 100.0  # a body whose bounding-box centre lies farther than this many body sizes from the origin is "far"


def far_offset(vertices) -> np.ndarray:
    """A translation that brings a far body near the origin, for the computations that go through float32 (the
    frontal-area projection of manifold3d, Embree) and lose a far body's shape: per axis, the bounding-box centre
    where it lies more than FAR_SIZES body sizes from the origin, else 0. Zero for every body of the study (nose at
    x = 0, centred in y and z: its centre is half a length from the origin), whose numbers therefore stay as
    they were."""
    v = np.asarray(vertices, float)
    lo, hi = v.min(axis=0), v.max(axis=0)
    centre = (lo + hi) / 2.0
    size = float((hi - lo).max())
    return np.where(np.abs(centre) > FAR_SIZES * size, centre, 0.0)
