"""Checks of a body mesh in metres: finite and large enough to be a satellite, closed (watertight, consistently
wound, outward), and a warning when its size is implausible. They accept a trimesh.Trimesh or a ClosedMesh
(vleo.geometry.closed_mesh) alike, and import no trimesh: the DSMC's own path does without it."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from vleo.errors import VleoInputError
from vleo.plausible import check_plausible

if TYPE_CHECKING:
    import trimesh

MIN_EXTENT_M = 1e-4  # below this a "satellite" is a unit error (or degenerate), not a body
PLAUSIBLE_EXTENT_M = (0.01, 50.0)


def check_finite_size(mesh: trimesh.Trimesh, name: str = "mesh") -> trimesh.Trimesh:
    """Reject non-finite vertices and bodies too small to be a satellite in metres (before closedness,
    so that these are not reported as "not closed")."""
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
    return mesh


def check_size(mesh: trimesh.Trimesh, name: str, warnings: list) -> float:
    """Warn (stderr and `warnings`) if the body's largest extent is outside the plausible range."""
    extent = float(np.ptp(np.asarray(mesh.vertices, float), axis=0).max())
    lo, hi = PLAUSIBLE_EXTENT_M
    check_plausible(warnings, f"{name} size", extent, lo, hi, "m", "meshes are read in metres; is it in mm or "
                    "another unit?")
    return extent


def check_closed(mesh: trimesh.Trimesh, name: str = "mesh") -> trimesh.Trimesh:
    """Reject meshes a particle could enter: open, inconsistently wound or inside-out ones."""
    check_finite_size(mesh, name)
    if not mesh.is_watertight:
        raise VleoInputError(f"{name} is not closed (watertight); the DSMC needs a closed surface")
    if not mesh.is_winding_consistent:
        raise VleoInputError(f"{name} has inconsistent triangle winding")
    if mesh.volume <= 0:
        raise VleoInputError(f"{name} has normals pointing inwards (volume {mesh.volume:.3g} m^3)")
    return mesh
