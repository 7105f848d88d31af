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
# the answer kept in a trimesh.Trimesh's own cache, which trimesh empties whenever the vertices or faces change
_CACHE_KEY = "vleo_hull_convex"


def is_convex(tm: trimesh.Trimesh) -> bool:
    """Closed mesh bounds a convex body: one genus-0 shell whose convex hull adds at most CONVEX_TOL of its
    volume.

    A volume test, not a per-edge one: STL's float32 vertices dent a fine revolved body's flat facets by
    ~1e-8 of its size, while a fine ring's bore is concave by only ~1e-6 of its size per edge, so no edge
    tolerance separates the two (trimesh's is_convex calls a 768-section ring(2) convex, and the DSMC's
    convex shortcut would then drop that ring's multiple reflections). The hull of a ring adds ~100 % of
    its volume; the study's designs measure <= 1.3e-8.

    A mesh read from a study STL may carry the answer already (recorded by the mesh step for exactly these bytes:
    `hull_convex` of a ClosedMesh from vleo.geometry.mesh_io.read_dsmc_mesh, `remember_convexity` for a trimesh.Trimesh from
    vleo.geometry.mesh_io.load_mesh), and a trimesh.Trimesh keeps the answer once worked out: then it is returned without
    the hull."""
    known = getattr(tm, "hull_convex", None)
    cache = _trimesh_cache(tm)
    if known is None and cache is not None:
        known = cache[_CACHE_KEY]
    if known is not None:
        return bool(known)
    convex = _convex_by_hull(tm)
    remember_convexity(tm, convex)
    return convex


def _convex_by_hull(tm) -> bool:
    if tm.euler_number != 2 or not tm.is_watertight:
        return False
    volume = float(tm.volume)
    if volume <= 0.0:
        return False
    return bool(convex_hull_volume(tm) - volume <= CONVEX_TOL * volume)


def _trimesh_cache(mesh):
    """A trimesh.Trimesh's cache (trimesh.caching.Cache: drops its entries when the mesh's arrays change), else
    None (a ClosedMesh: read-only arrays, the recorded answer in its `hull_convex`)."""
    cache = getattr(mesh, "_cache", None)
    return cache if hasattr(cache, "verify") else None


def remember_convexity(mesh, convex: bool | None) -> None:
    """Keep `is_convex`'s answer for a trimesh.Trimesh, in trimesh's own cache of that mesh: the aero models ask
    twice per mesh (the model's convexity, then the frontal area), and scipy's hull costs ~0.05-0.1 s each time on
    a study body. The entry is gone as soon as the mesh changes. A ClosedMesh keeps only what was recorded
    beside its STL (`hull_convex`)."""
    cache = _trimesh_cache(mesh)
    if convex is not None and cache is not None:
        cache[_CACHE_KEY] = bool(convex)


def recorded_convexity(path, data: bytes) -> bool | None:
    """`hull_convex` of the mesh step's JSON beside the STL `path` (vleo.geometry.meshinfo.stl_facts), when that
    JSON names the sha256 of `data`, the file's bytes; else None (the reader then runs the test itself: scipy's
    qhull, ~0.05-0.2 s)."""
    import hashlib
    import json
    from pathlib import Path

    side = Path(path).with_suffix(".json")
    try:
        facts = json.loads(side.read_text()) if side.is_file() else {}
    except (OSError, ValueError):
        return None
    convex = facts.get("hull_convex") if isinstance(facts, dict) else None
    if not isinstance(convex, bool) or facts.get("stl_sha256") != hashlib.sha256(data).hexdigest():
        return None
    return convex


def convex_hull_volume(mesh) -> float:
    """Volume of the mesh's convex hull: trimesh's for a Trimesh; for a ClosedMesh the same qhull call
    (scipy's ConvexHull with trimesh's options) and the hull's triangles coned to an interior point, in the
    input's coordinates (qhull's own volume is of the QbB-scaled points). benchmarks/identity/mesh_equality.py
    compares the two on every study mesh."""
    if hasattr(mesh, "convex_hull"):  # a trimesh.Trimesh (no vleo.dsmc import here: it would load numba)
        return float(mesh.convex_hull.volume)
    from scipy.spatial import ConvexHull

    pts = np.asarray(mesh.vertices, np.float64)
    hull = ConvexHull(pts, qhull_options="QbB Pp Qt")
    centre = pts[hull.vertices].mean(axis=0)  # inside the hull: every facet's cone has the same sign
    a, b, c = (pts[hull.simplices[:, i]] - centre for i in range(3))
    return float(np.abs(np.einsum("ij,ij->i", a, np.cross(b, c))).sum() / 6.0)


def with_recorded_convexity(mesh, path):
    """`mesh` (a trimesh.Trimesh read from `path`) with the convexity the mesh step recorded beside a study STL,
    when the record names this file's bytes (`recorded_convexity`): the aero and decay steps then skip the hull."""
    from pathlib import Path

    path = Path(path)
    if path.suffix.lower() == ".stl":
        remember_convexity(mesh, recorded_convexity(path, path.read_bytes()))
    return mesh
