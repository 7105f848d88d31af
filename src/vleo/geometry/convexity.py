"""Is a closed triangle mesh convex? The DSMC's test (its convex shortcut drops the multiple-reflection
search) and vleo.aero's, in one place.

The mesh steps evaluate it on each body's STL as written (float32 vertices, as the DSMC reads them) and
record it in the body's JSON (`hull_convex`), so that a DSMC job need not import scipy's qhull for it
(~0.2 s of a job's start, docs/speed.md)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import trimesh

CONVEX_TOL = 1e-6  # largest relative volume the convex hull may add to a body that counts as convex


def is_convex(tm: trimesh.Trimesh) -> bool:
    """Closed mesh bounds a convex body: one genus-0 shell whose convex hull adds at most CONVEX_TOL of its
    volume.

    A volume test, not a per-edge one: STL's float32 vertices dent a fine revolved body's flat facets by
    ~1e-8 of its size, while a fine ring's bore is concave by only ~1e-6 of its size per edge, so no edge
    tolerance separates the two (trimesh's is_convex calls a 768-section ring(2) convex, and the DSMC's
    convex shortcut would then drop that ring's multiple reflections). The hull of a ring adds ~100 % of
    its volume; the study's designs measure <= 1.3e-8.

    A mesh read by vleo.dsmc.read_dsmc_mesh may carry the answer already (`hull_convex`, recorded by the
    mesh step for exactly these bytes): then it is returned without the hull."""
    known = getattr(tm, "hull_convex", None)
    if known is not None:
        return bool(known)
    if tm.euler_number != 2 or not tm.is_watertight:
        return False
    volume = float(tm.volume)
    if volume <= 0.0:
        return False
    return bool(convex_hull_volume(tm) - volume <= CONVEX_TOL * volume)


def convex_hull_volume(mesh) -> float:
    """Volume of the mesh's convex hull: trimesh's for a Trimesh; for a ClosedMesh the same qhull call
    (scipy's ConvexHull with trimesh's options) and the hull's triangles coned to an interior point, in the
    input's coordinates (qhull's own volume is of the QbB-scaled points). benchmarks/mesh_equality.py
    compares the two on every study mesh."""
    if hasattr(mesh, "convex_hull"):  # a trimesh.Trimesh (no vleo.dsmc import here: it would load numba)
        return float(mesh.convex_hull.volume)
    from scipy.spatial import ConvexHull

    pts = np.asarray(mesh.vertices, np.float64)
    hull = ConvexHull(pts, qhull_options="QbB Pp Qt")
    centre = pts[hull.vertices].mean(axis=0)  # inside the hull: every facet's cone has the same sign
    a, b, c = (pts[hull.simplices[:, i]] - centre for i in range(3))
    return float(np.abs(np.einsum("ij,ij->i", a, np.cross(b, c))).sum() / 6.0)
