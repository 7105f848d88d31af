"""BVH closest hit against brute force, and watertightness: rays through vertices and edges never slip
through the mesh."""

import numpy as np
import trimesh
from numba import njit

from vleo.dsmc.bvh import build_bvh, closest_hit


@njit  # not cached: it inlines package kernels, and numba would not notice their changes
def _cast(o, d, skip, nodes, links, tris, order, stack_size):
    n = o.shape[0]
    t = np.empty(n)
    tri = np.empty(n, np.int64)
    stack = np.empty(stack_size, np.int64)
    stack_t = np.empty(stack_size)
    for i in range(n):
        t[i], tri[i] = closest_hit(o[i, 0], o[i, 1], o[i, 2], d[i, 0], d[i, 1], d[i, 2], np.inf, skip,
                                   nodes, links, tris, order, stack, stack_t)
    return t, tri


def cast(bvh, o, d, skip=-1):
    return _cast(o, d, skip, bvh.wide_rows, bvh.wide_codes, bvh.tris, bvh.tri_index, bvh.stack_size)


def brute_force(mesh, o, d):
    tri = mesh.triangles
    best = np.full(len(o), np.inf)
    for k in range(len(tri)):  # Moller-Trumbore, vectorised over rays
        e1, e2 = tri[k, 1] - tri[k, 0], tri[k, 2] - tri[k, 0]
        p = np.cross(d, e2)
        det = p @ e1
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            s = o - tri[k, 0]
            u = (s * p).sum(1) * inv
            q = np.cross(s, e1)
            v = (d * q).sum(1) * inv
            t = (q @ e2) * inv
        ok = (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0) & (np.abs(det) > 1e-300)
        best = np.where(ok & (t < best), t, best)
    return best


def test_closest_hit_matches_brute_force_and_tree_is_sound():
    rng = np.random.default_rng(0)
    mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    mesh = trimesh.util.concatenate([mesh, mesh.copy().apply_translation([2.5, 0.3, 0.0])])
    bvh = build_bvh(mesh.vertices, mesh.faces)
    assert sorted(bvh.tri_index) == list(range(len(mesh.faces)))
    assert bvh.count.max() <= 4 and bvh.depth() < 40
    o = rng.uniform(-3, 5, (3000, 3))
    d = rng.normal(size=(3000, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    t, tri = cast(bvh, o, d)
    ref = brute_force(mesh, o, d)
    hit = np.isfinite(ref)
    assert np.array_equal(tri >= 0, hit)
    assert np.allclose(t[hit], ref[hit], rtol=1e-10, atol=1e-12)


def test_rays_parallel_to_box_faces_match_brute_force():
    """Rays with one or two zero direction components take the general slab test (the others choose their
    entry planes once per ray): both paths must find brute force's hits, along +-x, +-y, +-z and in the
    coordinate planes, from origins inside and outside the spheres' boxes."""
    rng = np.random.default_rng(5)
    mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    mesh = trimesh.util.concatenate([mesh, mesh.copy().apply_translation([2.5, 0.3, 0.0])])
    bvh = build_bvh(mesh.vertices, mesh.faces)
    n = 20000
    o = rng.uniform(-3, 5, (n, 3))
    d = rng.normal(size=(n, 3))
    zero = rng.integers(0, 3, size=(n, 2))
    half = np.arange(n // 2)
    d[half, zero[half, 0]] = 0.0  # one zero component
    rest = np.arange(n // 2, n)
    d[rest, zero[rest, 0]] = 0.0  # two (or, when both picks agree, one)
    d[rest, zero[rest, 1]] = 0.0
    d /= np.linalg.norm(d, axis=1)[:, None]
    t, tri = cast(bvh, o, d)
    ref = brute_force(mesh, o, d)
    hit = np.isfinite(ref)
    assert hit.sum() > 1000 and np.array_equal(tri >= 0, hit)
    assert np.allclose(t[hit], ref[hit], rtol=1e-10, atol=1e-12)


def test_watertight_rays_through_vertices_and_edges_hit():
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    bvh = build_bvh(mesh.vertices, mesh.faces)
    targets = np.vstack([mesh.vertices, mesh.vertices[mesh.edges_unique].mean(axis=1)])
    rng = np.random.default_rng(1)
    # from outside towards each vertex and edge midpoint, from directions well inside the body's local cone
    # (a ray that only grazes a convex vertex may legitimately miss)
    out = targets + 3.0 * (targets + 0.1 * rng.normal(size=targets.shape))
    d = targets - out
    d /= np.linalg.norm(d, axis=1)[:, None]
    t, tri = cast(bvh, out, d)
    assert (tri >= 0).all()
    # from the centre through every vertex and edge midpoint: every ray leaves through the surface
    d = targets / np.linalg.norm(targets, axis=1)[:, None]
    t, tri = cast(bvh, np.zeros_like(d), d)
    assert (tri >= 0).all()


def test_deep_tree_builds_and_traverses():
    """Triangles at x = 3^k: each SAH split can only peel off the outermost few, so the tree is ~n/3
    deep, deeper than the build's initial 128-entry work stack (it grows) and than STACK_SIZE (the
    traversal stack is sized from the depth)."""
    n = 600
    x = 3.0 ** np.arange(n)
    zero, one = np.zeros(n), np.ones(n)
    v = np.concatenate([np.stack([x, zero, zero], 1), np.stack([x, one, zero], 1), np.stack([x, zero, one], 1)])
    f = np.stack([np.arange(n), n + np.arange(n), 2 * n + np.arange(n)], 1)
    bvh = build_bvh(v, f)
    # the wide tree takes about three binary levels of this chain per row; the stack three entries per wide level
    assert bvh.depth() > 128 and bvh.wide_levels > 64 and bvh.stack_size == 3 * bvh.wide_levels + 1
    assert sorted(bvh.tri_index) == list(range(n))
    # rays along -x from beyond the last triangle: the nearest hit is the outermost triangle
    o = np.array([[2.0 * x[-1], 0.2, 0.2], [0.5 * x[-1], 0.3, 0.1]])
    d = np.array([[-1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    _, tri = cast(bvh, o, d)
    assert list(bvh.tri_index[tri]) == [n - 1, n - 2]


def _trees(mesh):
    """The same mesh under differently shaped trees: leaves of 1, 4 (split always), the default SAH
    termination, and one leaf holding every triangle (an exhaustive search with the same triangle test)."""
    v, f, n = mesh.vertices, mesh.faces, len(mesh.faces)
    return [build_bvh(v, f, leaf_size=1, max_leaf=1), build_bvh(v, f, leaf_size=4, max_leaf=4), build_bvh(v, f),
            build_bvh(v, f, leaf_size=n, max_leaf=n)]


def _faces(bvh, tri):
    return np.where(tri >= 0, bvh.tri_index[np.maximum(tri, 0)], -1)


def test_first_hit_is_the_same_for_every_tree_shape():
    """Random rays on two spheres: every tree gives bit for bit the exhaustive search's (t, face), and the
    hits agree with an independent Moller-Trumbore brute force."""
    rng = np.random.default_rng(2)
    mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    mesh = trimesh.util.concatenate([mesh, mesh.copy().apply_translation([2.5, 0.3, 0.0])])
    o = rng.uniform(-3, 5, (2000, 3))
    d = rng.normal(size=(2000, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    results = []
    for bvh in _trees(mesh):
        t, tri = cast(bvh, o, d)
        results.append((t, _faces(bvh, tri)))
    for t, face in results[:-1]:
        assert np.array_equal(t, results[-1][0]) and np.array_equal(face, results[-1][1])
    ref = brute_force(mesh, o, d)
    hit = np.isfinite(ref)
    assert np.array_equal(results[-1][1] >= 0, hit)
    assert np.allclose(results[-1][0][hit], ref[hit], rtol=1e-10, atol=1e-12)


def test_ties_go_to_the_smallest_face_number_whatever_the_tree():
    """A flat grid of triangles at z = 0 on integer vertices, rays straight down through its vertices and
    edge midpoints: several triangles are hit at exactly the same t. The hit is the smallest face number
    among them for every tree shape; with the face order reversed (`order` = -face) the same rays find
    another triangle at the same t, so the ties are real."""
    k = 6
    xs, ys = np.meshgrid(np.arange(k + 1.0), np.arange(k + 1.0), indexing="ij")
    v = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], 1)
    idx = np.arange(v.shape[0]).reshape(k + 1, k + 1)
    f = []
    for i in range(k):
        for j in range(k):
            a, b, c, e = idx[i, j], idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]
            f += [[a, b, c], [a, c, e]]
    rng = np.random.default_rng(3)
    f = np.array(f)[rng.permutation(2 * k * k)]  # face numbers unrelated to position
    mesh = trimesh.Trimesh(v, f, process=False)
    pts = np.array([[i, j] for i in range(1, k) for j in range(1, k)], float)
    pts = np.vstack([pts, pts + [0.5, 0.0], pts + [0.0, 0.5], pts + [0.5, 0.5]])
    o = np.column_stack([pts, np.full(len(pts), 2.0)])
    d = np.tile([0.0, 0.0, -1.0], (len(pts), 1))
    first = None
    for bvh in _trees(mesh):
        t, tri = cast(bvh, o, d)
        face = _faces(bvh, tri)
        t_rev, tri_rev = _cast(o, d, -1, bvh.wide_rows, bvh.wide_codes, bvh.tris, -bvh.tri_index, bvh.stack_size)
        face_rev = _faces(bvh, tri_rev)
        assert (face >= 0).all() and np.array_equal(t, t_rev)
        assert (face <= face_rev).all() and (face < face_rev).sum() >= len(pts) // 2
        if first is None:
            first = (t, face)
        assert np.array_equal(t, first[0]) and np.array_equal(face, first[1])


def test_every_node_box_contains_its_subtree():
    """Every node's box (`Bvh.nodes`, with `first`/`count`: the build's description of the tree, from which the
    traversal's child rows are packed) contains its children's boxes and its leaf triangles: a ray can only
    reach a triangle through boxes that hold it."""
    mesh = trimesh.creation.icosphere(subdivisions=3)
    bvh = build_bvh(mesh.vertices, mesh.faces)
    nodes = bvh.nodes
    tri = bvh.tris.reshape(-1, 3, 3)
    for node in range(bvh.n_nodes):
        lo, hi, f, c = nodes[node, :3], nodes[node, 3:6], bvh.first[node], bvh.count[node]
        if c > 0:
            inside = tri[f:f + c]
        else:
            inside = np.concatenate([nodes[f:f + 2, :3], nodes[f:f + 2, 3:6]])[:, None, :]
        assert (inside >= lo).all() and (inside <= hi).all(), node


def test_wide_rows_hold_each_childs_box_rounded_outwards_and_its_code():
    """The traversal's 4-wide float32 rows (`pack_wide_rows`): each row holds up to four children's boxes as
    planes, never smaller than the float64 ones (a ray that reaches a triangle always opens its boxes), within one
    float32 step of them, and codes that lead to the same child (a row) or leaf (first, count); every binary node
    but the root is some row's child exactly once or was collapsed into a row, every inner child has its own row,
    unused children are empty boxes, and a row of a binary node holds its subtree's nodes only (its children's
    boxes inside its own). On this sphere the wide tree has about half the binary tree's levels."""
    from vleo.dsmc.bvh import CODES, LEAF_CODE, PLANES_HI, ROW_WIDTH, _collapse, pack_wide_rows

    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.37).apply_translation([0.3, -0.1, 2.0])
    bvh = build_bvh(mesh.vertices, mesh.faces)
    rows, codes, levels = pack_wide_rows(bvh.nodes, bvh.first, bvh.count)
    assert rows.ctypes.data % 128 == 0 and rows.shape[1] == ROW_WIDTH and codes.base is not None
    inner = np.nonzero(bvh.count == 0)[0]
    lo, hi = bvh.nodes[:, :3], bvh.nodes[:, 3:]
    kids, row_node, levels2 = _collapse(bvh.first, bvh.count, bvh.nodes)
    assert levels2 == levels and row_node[0] == 0
    assert levels <= (bvh.depth() + 1) // 2 + 2  # a wide level spans about two binary ones here
    row_of = {int(n): r for r, n in enumerate(row_node)}
    held = kids[kids >= 0]
    # one row for the root and for every inner binary node that a row holds as a child (the others are collapsed)
    assert sorted(row_of) == sorted([0] + [int(n) for n in held if bvh.count[n] == 0])
    seen = []
    for r in range(rows.shape[0]):
        for j in range(4):
            box = np.array([rows[r, 4 * a + j] for a in range(3)] + [rows[r, PLANES_HI + 4 * a + j] for a in range(3)],
                           np.float64)
            node = kids[r, j]
            if node < 0:
                assert (box[:3] == np.inf).all() and (box[3:] == -np.inf).all()  # empty
                continue
            seen.append(node)
            assert (box[:3] <= lo[node]).all() and (box[3:] >= hi[node]).all()
            assert np.allclose(box[:3], lo[node], rtol=2.4e-7, atol=0)
            assert np.allclose(box[3:], hi[node], rtol=2.4e-7, atol=0)
            # inside the row's own binary node
            assert (lo[node] >= lo[row_node[r]]).all() and (hi[node] <= hi[row_node[r]]).all()
            code = codes[r, CODES + j]
            if bvh.count[node] > 0:
                q = -code - 1
                assert code < 0 and q // LEAF_CODE == bvh.first[node] and q % LEAF_CODE == bvh.count[node]
            else:
                assert code == row_of[node]
    # every binary node but the root is the child of exactly one row, or was collapsed into one (a collapsed node's
    # children are in the same row): the rows hold the whole tree, each leaf once
    collapsed = set(int(n) for n in inner) - set(row_of) - {0}
    assert sorted(seen + sorted(collapsed)) == list(range(1, bvh.n_nodes))
    assert all(bvh.first[n] in seen or bvh.first[n] in collapsed for n in collapsed)


def test_leaf_root_is_the_only_child_of_row_zero():
    """A mesh small enough for a single leaf: row 0 holds it as its one child, and rays still find their hits."""
    mesh = trimesh.creation.box()
    bvh = build_bvh(mesh.vertices, mesh.faces, leaf_size=12)
    assert bvh.n_nodes == 1 and bvh.wide_rows.shape[0] == 1
    o = np.array([[-2.0, 0.1, 0.2], [0.0, 0.0, 3.0], [3.0, 3.0, 3.0]])
    d = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
    t, tri = cast(bvh, o, d)
    assert np.allclose(t[:2], [1.5, 2.5]) and (tri[:2] >= 0).all() and tri[2] == -1


def test_cast_rays_stores_each_ray_s_closest_hit_at_its_offset():
    """`cast_rays` (the parallel kernels' block loop) gives `closest_hit`'s (t, triangle) of rays k0..k1-1,
    stored from r0 on, and leaves the rest of the output alone."""
    from vleo.dsmc.bvh import cast_rays

    rng = np.random.default_rng(3)
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    bvh = build_bvh(mesh.vertices, mesh.faces)
    o = rng.uniform(-2, 2, (500, 3))
    d = rng.normal(size=(500, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    t_ref, tri_ref = cast(bvh, o, d)
    assert 50 < (tri_ref >= 0).sum() < 450  # both hits and misses
    rays = np.ascontiguousarray(np.hstack([o, d]))
    k0, k1, r0 = 100, 400, 7
    t_out, tri_out = np.full(320, -5.0), np.full(320, -5, np.int64)
    stack, stack_t = np.empty(bvh.stack_size, np.int64), np.empty(bvh.stack_size)
    cast_rays(rays, k0, k1, t_out, tri_out, r0, bvh.wide_rows, bvh.wide_codes, bvh.tris, bvh.tri_index, stack,
              stack_t)
    assert np.array_equal(t_out[r0:r0 + k1 - k0], t_ref[k0:k1])
    assert np.array_equal(tri_out[r0:r0 + k1 - k0], tri_ref[k0:k1])
    assert (t_out[:r0] == -5.0).all() and (t_out[r0 + k1 - k0:] == -5.0).all()
    assert (tri_out[:r0] == -5).all() and (tri_out[r0 + k1 - k0:] == -5).all()
