"""Mesh input for the DSMC: closed (watertight, consistently wound) triangle meshes only."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from vleo.errors import VleoInputError

if TYPE_CHECKING:  # trimesh is imported where a function needs it: the DSMC's own path does without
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
    from vleo.preflight import check_plausible

    extent = float(np.ptp(np.asarray(mesh.vertices, float), axis=0).max())
    lo, hi = PLAUSIBLE_EXTENT_M
    check_plausible(warnings, f"{name} size", extent, lo, hi, "m", "meshes are read in metres; is it in mm or "
                    "another unit?")
    return extent


# Peak memory of `vleo dsmc` beyond the interpreter and numba (measured, docs/dsmc.md "Memory"): bytes per
# triangle of the mesh (trimesh caches, BVH, per-slot tallies, per-triangle outputs) plus a fixed part.
BYTES_PER_TRIANGLE = 900
BASE_BYTES = 400 * 2**20


def memory_estimate_bytes(n_triangles: int) -> int:
    return int(BASE_BYTES + BYTES_PER_TRIANGLE * int(n_triangles))


def available_memory_bytes() -> int | None:
    """MemAvailable (Linux) or None where unknown."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(n_triangles: int, name: str = "mesh", available: int | None = None) -> int:
    """Refuse (VleoInputError) a mesh whose DSMC would not fit in the available memory."""
    need = memory_estimate_bytes(n_triangles)
    avail = available_memory_bytes() if available is None else available
    if avail is not None and need > avail:
        raise VleoInputError(
            f"{name} has {n_triangles} triangles: the DSMC needs about {need / 2**30:.2f} GiB "
            f"({BYTES_PER_TRIANGLE * 1e6 / 2**30:.2f} GiB per million triangles + {BASE_BYTES / 2**30:.2f} GiB), "
            f"but only {avail / 2**30:.2f} GiB is available; decimate the mesh or use a larger machine")
    return need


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


def load_mesh(path) -> trimesh.Trimesh:
    """Read a mesh file (STL, OBJ, PLY, ...) in metres and check that it is closed."""
    import trimesh

    path = Path(path)
    if not path.is_file():
        raise VleoInputError(f"mesh file {str(path)!r} does not exist")
    try:
        mesh = trimesh.load_mesh(path, process=False)
        if isinstance(mesh, trimesh.Scene):
            mesh = mesh.to_mesh()
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise VleoInputError(f"cannot read mesh {str(path)!r}: {exc}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise VleoInputError(f"no triangles could be read from {str(path)!r}: not an STL, OBJ or PLY mesh "
                             "(or an empty one)")
    check_finite_size(mesh, repr(str(path)))  # before merging vertices: NaNs and unit errors named as such
    mesh.process(validate=False)  # what load_mesh(process=True) does
    return with_recorded_convexity(check_closed(mesh, repr(str(path))), path)


def as_trimesh(mesh) -> trimesh.Trimesh:
    """A trimesh.Trimesh of a Trimesh, a ClosedMesh, a path or (vertices, faces)."""
    import trimesh

    from vleo.dsmc.closed_mesh import ClosedMesh

    if isinstance(mesh, trimesh.Trimesh):
        return mesh
    if isinstance(mesh, ClosedMesh):
        return mesh.to_trimesh()
    if isinstance(mesh, (str, Path)):
        return load_mesh(mesh)
    vertices, faces = mesh
    return trimesh.Trimesh(np.asarray(vertices, float), np.asarray(faces, int), process=True)


def as_dsmc_mesh(mesh):
    """The DSMC's mesh: a ClosedMesh or trimesh.Trimesh as given, else as_trimesh (no trimesh import for a
    ClosedMesh, see vleo.dsmc.closed_mesh)."""
    from vleo.dsmc.closed_mesh import ClosedMesh

    tm_module = sys.modules.get("trimesh")  # not imported: then `mesh` cannot be a Trimesh
    if isinstance(mesh, ClosedMesh) or (tm_module is not None and isinstance(mesh, tm_module.Trimesh)):
        return mesh
    return as_trimesh(mesh)


# the DSMC's convex test lives with the mesh facts (the mesh steps record it in each body's JSON)
from vleo.geometry.convexity import (  # noqa: E402,F401
    CONVEX_TOL,
    convex_hull_volume,
    is_convex,
    with_recorded_convexity,
)


def projected_area(mesh: trimesh.Trimesh, direction) -> float:
    """Area of the mesh's shadow on a plane normal to `direction` (frontal area for the free stream)."""
    u = np.asarray(direction, float) / np.linalg.norm(direction)
    facing = np.clip(-(mesh.face_normals @ u), 0.0, None) @ mesh.area_faces
    if is_convex(mesh):
        return float(facing)  # exact: every ray meets one front face
    import manifold3d
    import trimesh

    # rotate the flow direction onto z and take the exact 2D union of the projected triangles
    rot = trimesh.geometry.align_vectors(u, [0.0, 0.0, 1.0])[:3, :3]
    verts = mesh.vertices @ rot.T
    m = manifold3d.Manifold(manifold3d.Mesh(vert_properties=np.asarray(verts, np.float32),
                                            tri_verts=np.asarray(mesh.faces, np.uint32)))
    if m.status() != manifold3d.Error.NoError:
        raise VleoInputError(f"cannot project the mesh for its frontal area: {m.status()}")
    return float(m.project().area())


def body_length(mesh: trimesh.Trimesh, direction) -> float:
    """Extent of the body along the flow, m (the characteristic length of the Knudsen number)."""
    u = np.asarray(direction, float) / np.linalg.norm(direction)
    x = mesh.vertices @ u
    return float(x.max() - x.min())
