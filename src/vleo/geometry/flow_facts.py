"""Facts of a closed body seen along a flow direction: its frontal (projected) area and its length. The DSMC's
and vleo.aero's reference area and length; `vleo.geometry.meshinfo.projected_area` is the y-z shadow (flow +x)
of the mesh sidecars."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from vleo.errors import VleoInputError
from vleo.geometry.convexity import is_convex

if TYPE_CHECKING:  # trimesh is imported where a function needs it: the DSMC's own path does without
    import trimesh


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
    from vleo.geometry.mesh_checks import far_offset

    v = np.asarray(mesh.vertices, float)
    verts = (v - far_offset(v)) @ rot.T  # translation invariant: a far body moved near the origin (float32 below)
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
