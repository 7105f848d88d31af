"""Facts about a body mesh (area, volume, projected frontal area, length, topology) and writing it
(binary STL in metres + JSON sidecar) atomically."""

from __future__ import annotations

import hashlib
from pathlib import Path

import manifold3d as m3d
import numpy as np
import trimesh

from vleo.errors import VleoInputError
from vleo.geometry.convexity import is_convex
from vleo.geometry.mesh_checks import far_offset
from vleo.io import atomic_path, write_json


def projected_area(mesh: trimesh.Trimesh) -> float:
    """Area (m^2) of the body's shadow on the y-z plane (flow along +x): the exact union of the projected
    triangles, computed by manifold3d's projection with the positive fill rule (holes, e.g. a ring's
    bore, stay open). Translation invariant: a body far from the origin is moved near it first
    (`vleo.geometry.mesh_checks.far_offset`; zero for the study's bodies)."""
    v = np.asarray(mesh.vertices, dtype=float)
    v = (v - far_offset(v))[:, [1, 2, 0]]  # a far body moved near the origin first (float32); (y, z, x): x becomes z
    man = m3d.Manifold(m3d.Mesh(vert_properties=v.astype(np.float32), tri_verts=mesh.faces.astype(np.uint32)))
    if man.status() != m3d.Error.NoError:
        raise VleoInputError(f"mesh is not a valid solid for projection: {man.status()}")
    shadow = m3d.CrossSection(man.project().to_polygons(), m3d.FillRule.Positive)
    return float(shadow.area())


def genus(mesh: trimesh.Trimesh) -> int:
    """Genus of a closed orientable surface from its Euler characteristic chi = 2 - 2 genus."""
    return int(round((2 - mesh.euler_number) / 2))


def mesh_info(mesh: trimesh.Trimesh, **extra) -> dict:
    """The sidecar facts: area_m2, volume_m3, a_ref_m2 (projected on y-z), length_m (x extent), x_min_m,
    n_faces, n_vertices, watertight, winding_consistent, genus, min_face_area_m2, plus `extra`."""
    bounds = np.asarray(mesh.bounds, dtype=float)
    info = {
        "area_m2": float(mesh.area),
        "volume_m3": float(mesh.volume),
        "a_ref_m2": projected_area(mesh),
        "length_m": float(bounds[1, 0] - bounds[0, 0]),
        "x_min_m": float(bounds[0, 0]),
        "y_extent_m": float(bounds[1, 1] - bounds[0, 1]),
        "z_extent_m": float(bounds[1, 2] - bounds[0, 2]),
        "n_faces": int(len(mesh.faces)),
        "n_vertices": int(len(mesh.vertices)),
        "watertight": bool(mesh.is_watertight),
        "winding_consistent": bool(mesh.is_winding_consistent),
        "genus": genus(mesh),
        "min_face_area_m2": float(mesh.area_faces.min()),
    }
    info.update(extra)
    return info


def sidecar_path(stl_path) -> Path:
    return Path(stl_path).with_suffix(".json")


def write_body(mesh: trimesh.Trimesh, stl_path, info: dict | None = None) -> dict:
    """Write `mesh` as binary STL (metres) and its facts as JSON beside it (same stem, .json).
    Refuses meshes that are not closed and outward-oriented, so no DSMC ever flies a leaky body."""
    if not (mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0):
        raise VleoInputError(f"refusing to write {stl_path}: mesh is not watertight and outward-oriented")
    info = dict(info) if info is not None else mesh_info(mesh)
    stl_path = Path(stl_path)
    info["stl"] = stl_path.name
    data = trimesh.exchange.stl.export_stl(mesh)
    info.update(stl_facts(data))
    with atomic_path(stl_path) as tmp:
        tmp.write_bytes(data)
    write_json(sidecar_path(stl_path), info)
    return info


def stl_facts(data: bytes) -> dict:
    """What the DSMC would otherwise work out from the STL itself: the file's sha256 and `hull_convex`, the
    DSMC's convex test (vleo.geometry.convexity) on the mesh as the file stores it (float32 vertices,
    merged as the DSMC's reader merges them). `vleo.geometry.mesh_io.read_dsmc_mesh` uses the flag only while the
    file's bytes still have that hash."""
    from vleo.geometry.closed_mesh import ClosedMesh, binary_stl_corners

    mesh = ClosedMesh.from_corners(binary_stl_corners(data))  # the mesh the DSMC reads, the test it runs on it
    return {"stl_sha256": hashlib.sha256(data).hexdigest(), "hull_convex": is_convex(mesh)}
