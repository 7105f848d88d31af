"""Meshes as CAD and visualisation tools export them: a triangle soup taken apart into shells, cleaned and
classified, for the DSMC and the panel model (docs/user_bodies.md, *What is accepted*).

`intake(mesh, name)` is the route of every mesh that `vleo.geometry.mesh_checks.check_closed` refuses for its
topology (open edges, several shells, edges of more than two triangles, duplicate or degenerate triangles,
inconsistent or inward winding, no volume). A mesh that passes check_closed never comes here, so every body the
study made before keeps its exact arrays and numbers. The steps:

1. vertices closer than MERGE_REL times the bounding-box diagonal are one (a tolerance relative to the body's size:
   a file in millimetres is cleaned as the same file in metres);
2. degenerate triangles (two corners merged, or area <= DEGENERATE_REL_AREA times the squared diagonal) and
   duplicate triangles (the same three vertices, in either winding) are dropped and counted;
3. shells: triangles joined across edges shared by exactly two triangles (a non-manifold edge, such as two tubes
   touching along a line, separates the shells that meet there);
4. a shell whose every edge is shared by two of its own triangles running opposite ways once its winding is made
   consistent (flips propagated across its edges), and that encloses volume, is closed: it is turned so that its
   signed volume is positive (whatever the input winding) and bounds a solid; a closed, orientable shell without
   volume is flat (a sheet given with both its sides); any other shell is an open sheet, a two-sided wall;
5. volume and centre of mass come from the closed shells only: their union through manifold3d where their
   bounding boxes overlap, else (or where the union fails, stated in the report) their sum.

The cleaned mesh is a trimesh.Trimesh in the input's triangle order (less the dropped ones) carrying its report
(`intake_report`) and its per-triangle two-sided flags (`two_sided_flags`: 1 for a sheet's triangle)."""

from __future__ import annotations

import numpy as np

from vleo.errors import VleoInputError
from vleo.geometry.mesh_checks import DEGENERATE_REL_AREA, ZERO_VOLUME_REL, check_finite_size

MERGE_REL = 1e-7  # vertices closer than this fraction of the bounding-box diagonal are one vertex
# two-sided flags per triangle: 0 a closed shell's (one-sided, outward), SHEET an open sheet's (one triangle, both
# sides), FLAT a flat closed shell's (zero volume: both sides given as triangles of their own; reached from behind
# where the two sides coincide, it reflects on the side the molecule comes from, as a sheet does)
SHEET, FLAT = 1, 2
_REPORT_KEY = "vleo_intake"
_FLAGS_KEY = "vleo_two_sided"


def intake_report(mesh) -> dict | None:
    """The report of a mesh made by `intake`, else None."""
    meta = getattr(mesh, "metadata", None)
    return meta.get(_REPORT_KEY) if isinstance(meta, dict) else None


def two_sided_flags(mesh) -> np.ndarray:
    """Per triangle (mesh face order) int8: SHEET (1) for an open sheet's triangle (a two-sided wall), FLAT (2) for a
    flat closed shell's (both sides given), 0 for a closed shell's."""
    meta = getattr(mesh, "metadata", None)
    flags = meta.get(_FLAGS_KEY) if isinstance(meta, dict) else None
    if flags is None or len(flags) != len(mesh.faces):
        return np.zeros(len(mesh.faces), np.int8)
    return np.asarray(flags, np.int8)


def is_single_solid(mesh) -> bool:
    """True unless the mesh came through `intake` as more (or other) than one closed shell: one closed manifold,
    what manifold3d and the convex test take as they are."""
    report = intake_report(mesh)
    return report is None or (report["closed_shells"] == 1 and report["open_shells"] == 0
                              and report["flat_shells"] == 0 and report["non_manifold_edges"] == 0)


def body_center_mass(mesh) -> np.ndarray:
    """The body's centre of mass (uniform density over its closed shells; the area centroid of a body of sheets
    only), m."""
    report = intake_report(mesh)
    if report is not None:
        return np.asarray(report["center_mass_m"], float)
    return np.asarray(mesh.center_mass if mesh.is_volume else mesh.centroid, float)


def _merge(corners: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, faces) of a soup's corners (3n, 3): corners within `tol` of each other (chains included) are one
    vertex, with its first corner's coordinates, numbered in order of first occurrence."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = len(corners)
    pairs = cKDTree(corners).query_pairs(tol, output_type="ndarray") if tol > 0 else np.zeros((0, 2), int)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    _, first = np.unique(label, return_index=True)  # first corner of each label (labels are 0..k-1)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return corners[first[order]], rank[label].reshape((-1, 3))


def _edge_table(faces: np.ndarray):
    """Per directed face edge (3F): its unique-edge id, and per unique edge the number of triangles on it."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape((-1, 2)), axis=1).astype(np.int64)
    key = edges[:, 0] * (int(faces.max()) + 1) + edges[:, 1]  # one integer per edge: a 1D sort, not rows
    _, inverse, counts = np.unique(key, return_inverse=True, return_counts=True)
    return inverse.reshape(-1), counts


def _first_of_rows(rows: np.ndarray) -> np.ndarray:
    """Index of the first occurrence of each distinct row of an (n, 3) integer array."""
    order = np.lexsort((rows[:, 2], rows[:, 1], rows[:, 0]))
    r = rows[order]
    head = np.r_[True, (r[1:] != r[:-1]).any(axis=1)]
    group = np.cumsum(head) - 1
    first = np.full(int(group[-1]) + 1 if len(group) else 0, len(rows), np.int64)
    np.minimum.at(first, group, order)
    return first


def _shells(faces: np.ndarray, edge_id: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Shell label per triangle: triangles joined across edges of exactly two triangles."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(faces)
    face_of = np.repeat(np.arange(n), 3)
    manifold = counts[edge_id] == 2
    eid, fid = edge_id[manifold], face_of[manifold]
    by = np.argsort(eid, kind="stable")
    a, b = fid[by][0::2], fid[by][1::2]  # each manifold edge's two triangles
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    return connected_components(graph, directed=False)[1]


def _orient(vertices, faces, label, edge_id, counts, n_shells):
    """Each shell wound consistently and outward, without a per-triangle Python loop: flip parities propagated
    over a spanning forest of the manifold edges (a virtual root joins the shells), then each shell turned so that
    its signed volume is positive. Returns (faces, flipped per triangle, closed per shell, turned per shell,
    signed volume per shell, centre of mass per shell)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import breadth_first_order

    n = len(faces)
    face_of = np.repeat(np.arange(n), 3)
    d = faces[:, [0, 1, 1, 2, 2, 0]].reshape((-1, 2))
    slots = np.flatnonzero(counts[edge_id] == 2)
    slots = slots[np.argsort(edge_id[slots], kind="stable")]
    sa, sb = slots[0::2], slots[1::2]
    fa, fb = face_of[sa], face_of[sb]
    differ = (d[sa, 0] == d[sb, 0]).astype(np.int8)  # the edge runs the same way in both: one of them must flip
    firsts = np.searchsorted(label[np.argsort(label, kind="stable")], np.arange(n_shells))
    first_face = np.argsort(label, kind="stable")[firsts]
    root = n
    rows = np.r_[fa, np.full(n_shells, root)]
    cols = np.r_[fb, first_face]
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n + 1, n + 1)).tocsr()
    _, pred = breadth_first_order(graph, root, directed=False, return_predecessors=True)
    pred = np.where(pred < 0, root, pred)
    pred[root] = root
    key_of = np.minimum(fa, fb).astype(np.int64) * (n + 1) + np.maximum(fa, fb)
    order = np.argsort(key_of)
    keys, rel = key_of[order], differ[order]
    node = np.arange(n)
    q = np.minimum(node, pred[:n]).astype(np.int64) * (n + 1) + np.maximum(node, pred[:n])
    at = np.clip(np.searchsorted(keys, q), 0, max(len(keys) - 1, 0))
    parity = np.zeros(n + 1, np.int8)
    if len(keys):
        parity[:n] = np.where((pred[:n] != root) & (keys[at] == q), rel[at], 0)
    anc = pred.copy()
    while (anc != root).any():  # pointer jumping: parity of the path to the root, log(depth) steps
        parity ^= parity[anc]
        anc = anc[anc]
    flip = parity[:n].astype(bool)
    out = faces.copy()
    out[flip] = out[flip][:, ::-1]

    # closed: every edge of a shell has exactly two of the shell's triangles on it, and they run opposite ways
    d = out[:, [0, 1, 1, 2, 2, 0]].reshape((-1, 2))
    edge_id = _edge_table(out)[0]  # a reversed triangle's corner slots hold other edges
    k2 = edge_id.astype(np.int64) * n_shells + label[face_of]
    order = np.argsort(k2, kind="stable")
    k_sorted = k2[order]
    head = np.r_[True, k_sorted[1:] != k_sorted[:-1]]
    group_start = np.flatnonzero(head)
    size = np.diff(np.r_[group_start, len(k2)])
    closed = np.ones(n_shells, bool)
    closed[label[face_of[order[group_start[size != 2]]]]] = False
    two = group_start[size == 2]
    a, b = order[two], order[two + 1]
    closed[label[face_of[a[d[a, 0] != d[b, 1]]]]] = False  # the same way twice: not orientable

    lo = vertices.min(axis=0)
    t = vertices[out] - (lo + vertices.max(axis=0)) / 2.0  # about the box centre: less cancellation
    v6 = np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2]))
    volume = np.bincount(label, v6, minlength=n_shells) / 6.0
    turn = closed & (volume < 0)
    volume[turn] = -volume[turn]
    out[turn[label]] = out[turn[label]][:, ::-1]
    flip ^= turn[label]
    sign = np.where(turn[label], -1.0, 1.0)
    moment = np.stack([np.bincount(label, sign * v6 * t[:, :, k].sum(axis=1), minlength=n_shells) for k in range(3)],
                      axis=1) / 24.0
    with np.errstate(divide="ignore", invalid="ignore"):
        cm = moment / volume[:, None] + (lo + vertices.max(axis=0)) / 2.0
    return out, flip, closed, turn, volume, cm


def _overlapping(lo: np.ndarray, hi: np.ndarray) -> bool:
    """Whether any two of these bounding boxes (k, 3) overlap (in blocks: k^2 comparisons without k^2 memory)."""
    for i in range(0, len(lo), 1000):
        hit = (lo[i:i + 1000, None, :] <= hi[None, :, :]).all(axis=2) & (lo[None, :, :] <= hi[i:i + 1000, None, :]).all(axis=2)
        rows, cols = np.nonzero(hit)
        if ((rows + i) != cols).any():
            return True
    return False


def _union(vertices, faces, label, solids, volume, cm, lo, hi) -> tuple[float, np.ndarray, str]:
    """Volume, centre of mass and the method of the solid that the closed shells `solids` bound."""
    vols = volume[solids]
    total = (float(vols.sum()), (vols[:, None] * cm[solids]).sum(axis=0) / vols.sum())
    if len(solids) == 1:
        return total[0], total[1], "one closed shell"
    if not _overlapping(lo[solids], hi[solids]):
        return total[0], total[1], f"sum of {len(solids)} disjoint closed shells"
    try:
        import manifold3d
        import trimesh

        parts = []
        for s in solids:
            used, local = np.unique(faces[label == s], return_inverse=True)
            parts.append(manifold3d.Manifold(manifold3d.Mesh(vert_properties=np.asarray(vertices[used], np.float32),
                                                             tri_verts=np.asarray(local.reshape((-1, 3)), np.uint32))))
        bad = [p.status() for p in parts if p.status() != manifold3d.Error.NoError]
        if bad:
            raise ValueError(str(bad[0]))
        u = manifold3d.Manifold.batch_boolean(parts, manifold3d.OpType.Add)
        m = u.to_mesh()
        um = trimesh.Trimesh(np.asarray(m.vert_properties[:, :3], float), np.asarray(m.tri_verts, np.int64),
                             process=False)
        return float(u.volume()), np.asarray(um.center_mass, float), \
            f"union of {len(solids)} closed shells, some overlapping (manifold3d)"
    except Exception as exc:  # manifold3d refuses some inputs (self-intersecting shells): say so, keep the sum
        return total[0], total[1], (f"sum of {len(solids)} closed shells whose bounding boxes overlap: the union "
                                    f"failed ({exc}), overlaps are counted twice")


def intake(mesh, name: str = "mesh"):
    """The cleaned, classified mesh of `mesh` (anything with vertices and faces): a trimesh.Trimesh with its report
    (intake_report) and two-sided flags (two_sided_flags). VleoInputError when nothing with area is left."""
    import trimesh

    check_finite_size(mesh, name)
    corners = np.asarray(mesh.vertices, float)[np.asarray(mesh.faces, np.int64)].reshape((-1, 3))
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    diag = float(np.linalg.norm(hi - lo))
    tol = MERGE_REL * diag
    vertices, faces = _merge(corners, tol)
    n_read = len(faces)

    tri = vertices[faces]
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1) / 2.0
    repeated = (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 0] == faces[:, 2])
    degenerate = repeated | ~(area > DEGENERATE_REL_AREA * diag**2)
    keep = ~degenerate
    first = _first_of_rows(np.sort(faces, axis=1))
    duplicate = np.ones(n_read, bool)
    duplicate[first] = False
    duplicate &= keep
    keep &= ~duplicate
    faces = faces[keep]
    if len(faces) == 0:
        raise VleoInputError(f"{name}: all its {n_read} triangles are degenerate (zero area) or duplicates")

    edge_id, counts = _edge_table(faces)
    label = _shells(faces, edge_id, counts)
    n_shells = int(label.max()) + 1
    oriented, flip, closed_topo, _, volume, cm = _orient(vertices, faces, label, edge_id, counts, n_shells)
    box_volume = float(np.prod(hi - lo))
    solid = closed_topo & (volume > ZERO_VOLUME_REL * box_volume)
    flat = closed_topo & ~solid  # closed, orientable, no volume: a sheet given with both its sides
    two_sided = np.where(solid[label], 0, np.where(flat[label], FLAT, SHEET)).astype(np.int8)
    sheet = two_sided == SHEET
    faces = np.where(sheet[:, None], faces, oriented)  # a sheet's triangles as they came (their side is moot)
    flip &= ~sheet
    # a shell came inside out when most of its triangles had to be flipped (`turned` follows the search's first
    # triangle, an arbitrary one)
    inside_out = 2 * np.bincount(label, flip, minlength=n_shells) > np.bincount(label, minlength=n_shells)
    flipped, inverted = int(flip.sum()), int((inside_out & (solid | flat)).sum())
    solids = np.flatnonzero(solid)
    tri_lo, tri_hi = vertices[faces].min(axis=1), vertices[faces].max(axis=1)
    shell_lo = np.full((n_shells, 3), np.inf)
    shell_hi = np.full((n_shells, 3), -np.inf)
    np.minimum.at(shell_lo, label, tri_lo)
    np.maximum.at(shell_hi, label, tri_hi)

    out = trimesh.Trimesh(vertices, faces, process=False)
    out.remove_unreferenced_vertices()
    sheet_area = float(out.area_faces[two_sided == SHEET].sum())
    flat_area = float(out.area_faces[two_sided == FLAT].sum())
    edge_id, counts = _edge_table(np.asarray(out.faces))
    if len(solids):
        volume, cm, method = _union(vertices, faces, label, solids, volume, cm, shell_lo, shell_hi)
    else:
        volume, cm, method = 0.0, np.asarray(out.centroid, float), "no closed shell: no volume"
        if sheet_area + flat_area > 0:
            w = out.area_faces * (two_sided != 0)
            cm = (out.triangles_center * w[:, None]).sum(axis=0) / w.sum()
    report = {
        "triangles_read": int(len(mesh.faces)), "triangles": int(len(out.faces)),
        "merge_tolerance_m": tol, "vertices": int(len(out.vertices)),
        "degenerate_removed": int(degenerate.sum()), "duplicates_removed": int(duplicate.sum()),
        "shells": n_shells, "closed_shells": len(solids),
        "open_shells": int(len(np.unique(label[two_sided == SHEET]))),
        "open_edges": int((counts == 1).sum()), "non_manifold_edges": int((counts > 2).sum()),
        "triangles_flipped": flipped, "shells_turned_outward": inverted,
        "flat_shells": int(len(np.unique(label[two_sided == FLAT]))),
        "two_sided_triangles": int((two_sided != 0).sum()), "sheet_area_m2": sheet_area, "flat_area_m2": flat_area,
        "closed_area_m2": float(out.area_faces[two_sided == 0].sum()),
        "wetted_area_m2": float(out.area_faces[two_sided == 0].sum() + flat_area + 2.0 * sheet_area),
        "volume_m3": float(volume), "volume_method": method, "center_mass_m": [float(c) for c in cm],
    }
    out.metadata[_REPORT_KEY] = report
    out.metadata[_FLAGS_KEY] = two_sided
    return out


def doubled_sheets(mesh):
    """The panel model's mesh: a sheet's every triangle beside its reversed twin (one panel per side, each facing
    the flow on its side), closed shells as they are. Returns mesh as given when it has no sheet."""
    import trimesh

    flags = two_sided_flags(mesh) == SHEET  # a flat shell has its two sides already
    if not flags.any():
        return mesh
    faces = np.asarray(mesh.faces)
    out = trimesh.Trimesh(np.asarray(mesh.vertices), np.vstack([faces, faces[flags][:, ::-1]]), process=False)
    out.metadata.update(mesh.metadata)
    out.metadata[_FLAGS_KEY] = np.r_[two_sided_flags(mesh), np.ones(int(flags.sum()), np.int8)]
    return out


def accept_body(mesh, name: str = "mesh"):
    """The mesh every command flies: `mesh` itself when it is one closed outward shell
    (vleo.geometry.mesh_checks.check_closed: bit for bit what it was), else its `intake`. Refuses (VleoInputError)
    what no cleaning makes a body: no triangles, non-finite vertices, a size that must be a unit error."""
    from vleo.geometry.mesh_checks import check_closed

    if intake_report(mesh) is not None:
        return mesh
    try:
        return check_closed(mesh, name)
    except VleoInputError:
        check_finite_size(mesh, name)  # these refusals stand; a topology one sends the mesh to intake
    return intake(mesh, name)


def intake_note(mesh, name: str) -> str | None:
    """One line on what `intake` did to a command's mesh (None for a mesh taken as it was)."""
    r = intake_report(mesh)
    if r is None:
        return None
    return (f"{name} cleaned (vleo mesh check says more): {r['shells']} shells ({r['closed_shells']} closed, "
            f"{r['open_shells']} open sheets and {r['flat_shells']} flat shells flown two-sided), "
            f"{r['duplicates_removed']} duplicate and {r['degenerate_removed']} degenerate triangles removed, "
            f"{r['triangles_flipped']} flipped; volume {r['volume_m3']:.6g} m^3 ({r['volume_method']})")


def add_mesh_record(meta: dict, mesh, name: str, command: str) -> None:
    """The cleaning of a command's mesh in its output JSON (`mesh_intake`, `mesh_units`: keys added only when the
    mesh was cleaned or read in a unit other than metres, so that other outputs keep their keys) and on stderr."""
    import sys

    note = intake_note(mesh, name)
    if note is not None:
        print(f"vleo {command}: note: {note}", file=sys.stderr)
        meta["mesh_intake"] = intake_report(mesh)
    units = getattr(mesh, "metadata", {}).get("vleo_units", "m") if hasattr(mesh, "metadata") else "m"
    if units != "m":
        meta["mesh_units"] = units
