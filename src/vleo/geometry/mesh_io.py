"""Reading body meshes (metres), closed and checked: `load_mesh` (trimesh: STL, OBJ, PLY, ...) and
`read_dsmc_mesh`, the DSMC's reader (a binary STL as a `ClosedMesh`, vleo.geometry.closed_mesh: numpy only, bit
for bit the mesh of the trimesh route), each with the convexity recorded beside the file when it still matches
it; and `as_trimesh` / `as_dsmc_mesh`, a mesh from whatever a caller holds (Trimesh, ClosedMesh, path, arrays)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from vleo.errors import VleoInputError
from vleo.geometry.closed_mesh import ClosedMesh, binary_stl_corners
from vleo.geometry.convexity import recorded_convexity, with_recorded_convexity
from vleo.geometry.intake import accept_body
from vleo.geometry.mesh_checks import check_finite_size, in_metres, resolve_units

if TYPE_CHECKING:  # trimesh is imported where a function needs it: the DSMC's own path does without
    import trimesh


def read_mesh_file(path) -> trimesh.Trimesh:
    """The triangles of a mesh file (STL, OBJ, PLY, ... as trimesh reads them; a scene's meshes joined) as they
    stand in the file, nothing merged or cleaned. VleoInputError naming the file when it is missing, unreadable or
    holds no triangles (the messages of every command)."""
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
    return mesh


def load_mesh(path, units: str = "m", warnings: list | None = None) -> trimesh.Trimesh:
    """Read a mesh file (STL, OBJ, PLY, ...) in metres: a closed outward shell as it is, anything else (open sheets,
    several shells, duplicates, any winding) through vleo.geometry.intake (`accept_body`). `units`: the file's unit
    (auto|m|cm|mm, vleo.geometry.mesh_checks.resolve_units; auto's guess, when not metres, warned and kept in
    `warnings`); the mesh is returned in metres, its unit in `metadata["vleo_units"]`."""
    path = Path(path)
    mesh = read_mesh_file(path)
    unit = resolve_units(mesh.vertices, units, f"mesh {str(path)!r}", warnings)
    if unit != "m":
        mesh.vertices = in_metres(mesh.vertices, unit)
    check_finite_size(mesh, repr(str(path)))  # before merging vertices: NaNs and unit errors named as such
    mesh.process(validate=False)  # what load_mesh(process=True) does
    mesh = with_recorded_convexity(accept_body(mesh, repr(str(path))), path)
    mesh.metadata["vleo_units"] = unit
    return mesh


def read_dsmc_mesh(path):
    """The DSMC's mesh of `path`: a ClosedMesh for a binary STL (no trimesh import), else what `load_mesh`
    returns; checked either way (VleoInputError otherwise), a mesh other than one closed shell cleaned by
    vleo.geometry.intake."""
    path = Path(path)
    data = path.read_bytes() if path.suffix.lower() == ".stl" and path.is_file() else b""
    soup = binary_stl_corners(data)
    if soup is None:
        return load_mesh(path)  # other formats, ASCII or malformed STL: trimesh's reader and its messages
    name = repr(str(path))
    raw = ClosedMesh(soup, np.arange(len(soup), dtype=np.int64).reshape((-1, 3)))
    check_finite_size(raw, name)  # before merging, as load_mesh: NaNs and unit errors named as such
    mesh = accept_body(ClosedMesh.from_corners(soup), name)
    if isinstance(mesh, ClosedMesh):
        mesh.hull_convex = recorded_convexity(path, data)
    return mesh


def read_command_mesh(path, units: str = "m", warnings: list | None = None, dsmc: bool = False):
    """A command's mesh: read in `units` (`load_mesh`; with `dsmc` and metres, `read_dsmc_mesh`'s trimesh-free
    reader), then its size checked as every command checks it (`check_size`: a likely-millimetre file warned on
    stderr and in `warnings`)."""
    from vleo.geometry.mesh_checks import check_size

    mesh = read_dsmc_mesh(path) if dsmc and units == "m" else load_mesh(path, units, warnings)
    check_size(mesh, f"mesh {str(path)!r}", warnings)
    return mesh


def as_trimesh(mesh) -> trimesh.Trimesh:
    """A trimesh.Trimesh of a Trimesh, a ClosedMesh, a path or (vertices, faces)."""
    import trimesh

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
    ClosedMesh, see vleo.geometry.closed_mesh)."""
    tm_module = sys.modules.get("trimesh")  # not imported: then `mesh` cannot be a Trimesh
    if isinstance(mesh, ClosedMesh) or (tm_module is not None and isinstance(mesh, tm_module.Trimesh)):
        return mesh
    return as_trimesh(mesh)
