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
    from vleo.geometry.intake import is_single_solid

    if not is_single_solid(mesh):
        return shadow_area(mesh, u)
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


def shadow_area(mesh, direction) -> float:
    """Area of the union of the triangles' shadows on a plane normal to `direction`: the projected area of any
    triangle set (open sheets seen edge-on or face-on, several shells, overlaps counted once), exact to manifold3d's
    2D clipping (float64 in the plane; each shadow turned counter-clockwise, joined by the non-zero rule)."""
    import manifold3d
    import trimesh

    from vleo.geometry.mesh_checks import far_offset

    u = np.asarray(direction, float) / np.linalg.norm(direction)
    rot = trimesh.geometry.align_vectors(u, [0.0, 0.0, 1.0])[:3, :3]
    v = np.asarray(mesh.vertices, float)
    tri = ((v - far_offset(v)) @ rot.T)[np.asarray(mesh.faces)][:, :, :2]
    tri = tri - tri.reshape((-1, 2)).mean(axis=0)
    scale = float(np.abs(tri).max()) or 1.0
    tri = tri / scale  # clipped at unit size: manifold3d's 2D precision is relative to O(1) coordinates
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    signed = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    tri = tri[np.abs(signed) > 1e-14]  # edge-on triangles cast no shadow
    cw = (tri[:, 1, 0] - tri[:, 0, 0]) * (tri[:, 2, 1] - tri[:, 0, 1]) \
        - (tri[:, 1, 1] - tri[:, 0, 1]) * (tri[:, 2, 0] - tri[:, 0, 0]) < 0
    tri[cw] = tri[cw][:, ::-1]
    if len(tri) == 0:
        return 0.0
    cs = manifold3d.CrossSection([np.ascontiguousarray(t) for t in tri], manifold3d.FillRule.NonZero)
    return float(cs.area()) * scale**2


def body_length(mesh: trimesh.Trimesh, direction) -> float:
    """Extent of the body along the flow, m (the characteristic length of the Knudsen number)."""
    u = np.asarray(direction, float) / np.linalg.norm(direction)
    x = mesh.vertices @ u
    return float(x.max() - x.min())
