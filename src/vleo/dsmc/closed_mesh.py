"""The DSMC's mesh reader: a binary STL as a `ClosedMesh` (vleo.geometry.closed_mesh: numpy only, bit for bit
the mesh of the trimesh route), with the convexity recorded beside it when it still matches the file."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vleo.geometry.closed_mesh import (  # noqa: F401 - re-exported: the DSMC's mesh types and readers
    MERGE_DIGITS,
    ClosedMesh,
    binary_stl_corners,
    merge_vertices,
    read_binary_stl,
)
from vleo.geometry.convexity import recorded_convexity


def read_dsmc_mesh(path):
    """The DSMC's mesh of `path`: a ClosedMesh for a binary STL (no trimesh import), else what
    `vleo.dsmc.mesh.load_mesh` returns; closed and checked either way (VleoInputError otherwise)."""
    from vleo.dsmc.mesh import check_closed, check_finite_size, load_mesh

    path = Path(path)
    data = path.read_bytes() if path.suffix.lower() == ".stl" and path.is_file() else b""
    soup = binary_stl_corners(data)
    if soup is None:
        return load_mesh(path)  # other formats, ASCII or malformed STL: trimesh's reader and its messages
    name = repr(str(path))
    raw = ClosedMesh(soup, np.arange(len(soup), dtype=np.int64).reshape((-1, 3)))
    check_finite_size(raw, name)  # before merging, as load_mesh: NaNs and unit errors named as such
    mesh = check_closed(ClosedMesh.from_corners(soup), name)
    mesh.hull_convex = recorded_convexity(path, data)
    return mesh
