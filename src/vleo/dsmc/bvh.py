"""Bounding-volume hierarchy over a triangle mesh (flat node arrays, binned SAH build) and a watertight
closest-hit ray query (Woop, Benthin & Wald, JCGT 2013)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from vleo.dsmc.records import BvhArrays

LEAF_SIZE = 4  # a node with more triangles than this is split if the SAH says a split pays ...
MAX_LEAF = 12  # ... and always above this many
# SAH cost of visiting an inner node (two box tests) in units of one triangle test; a node becomes a leaf
# when testing its m triangles costs no more than TRAVERSAL_COST + the best split's expected tests
TRAVERSAL_COST = 2.0
_NBINS = 16  # SAH bins per axis
# traversal scratch per thread: node ids and entry distances. A closest-hit query keeps at most one
# deferred sibling per level, so a tree of depth d needs d - 1 entries; kernels take
# max(STACK_SIZE, depth) (`Bvh.stack_size`), so no tree can overflow it (a balanced tree over 1e9
# triangles has depth ~30)
STACK_SIZE = 64


# The traversal's layout (`pack_child_rows`): one 64-byte row per inner node holding both children's boxes in
# float32, rounded outwards, and their links as int32: columns 0-5 the left child's box (lo xyz, hi xyz), 6-11
# the right one's, then (read as int32) 12/13 the left/right child's row (>= 0) or, for a leaf, -(first + 1),
# and 14/15 the leaf's triangle count. A visit reads one cache line for both boxes (the float64 rows took two
# lines, one per child) and the tree takes a quarter of the memory, which matters once it outgrows the caches
# (82k triangles: 1.7 MB against 3.4 MB). The boxes only grow by the rounding, so the traversal may open a box
# it would have skipped but never skips one it needed: the closest hit, found by the same triangle test, is the
# same. Row 0 is a virtual root whose left child is the tree's root and whose right child is empty.
CHILD_ROW_WIDTH = 16
C_LEFT, C_RIGHT, C_LEFT_COUNT, C_RIGHT_COUNT = 12, 13, 14, 15
LEAF_CODE = 2**31  # a stack entry (int64) packs a leaf as -(first * LEAF_CODE + count) - 1 (int32 fields)


def _aligned_f32_rows(n_rows: int) -> np.ndarray:
    raw = np.zeros(n_rows * CHILD_ROW_WIDTH * 4 + 64, np.uint8)
    off = (-raw.ctypes.data) % 64
    return raw[off:off + n_rows * CHILD_ROW_WIDTH * 4].view(np.float32).reshape(n_rows, CHILD_ROW_WIDTH)


def _f32_out(x: np.ndarray, down: bool) -> np.ndarray:
    """x rounded to float32 away from the box's inside: down for lower corners, up for upper ones (beyond
    float32's range: +-inf or its largest finite value, still outside the box)."""
    with np.errstate(over="ignore"):
        y = x.astype(np.float32)
    if down:
        m = y.astype(np.float64) > x
        y[m] = np.nextafter(y[m], np.float32(-np.inf))
    else:
        m = y.astype(np.float64) < x
        y[m] = np.nextafter(y[m], np.float32(np.inf))
    return y


def pack_child_rows(nodes: np.ndarray, first: np.ndarray, count: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rows float32 (K, 16), the same memory as int32) of the binary tree `nodes`/`first`/`count` (Bvh): the
    traversal's layout (see CHILD_ROW_WIDTH), row 0 the virtual root, then one row per inner node."""
    if len(first) >= 2**31 - 1:
        raise ValueError(f"{len(first)} BVH nodes do not fit the traversal's int32 links")
    inner = np.nonzero(count == 0)[0]
    row_of = np.full(len(first), -1, np.int64)
    row_of[inner] = np.arange(1, len(inner) + 1)
    rows = _aligned_f32_rows(len(inner) + 1)
    ints = rows.view(np.int32)
    # the virtual root: left child the tree's root, right child an empty box (lo = +inf > hi = -inf)
    rows[0, 0:3], rows[0, 3:6] = _f32_out(nodes[0, :3], True), _f32_out(nodes[0, 3:], False)
    rows[0, 6:9], rows[0, 9:12] = np.inf, -np.inf
    ints[0, C_LEFT] = row_of[0] if count[0] == 0 else -first[0] - 1
    ints[0, C_LEFT_COUNT] = count[0]
    ints[0, C_RIGHT], ints[0, C_RIGHT_COUNT] = 0, 0  # never reached: its box is empty
    r = row_of[inner]
    for side, off in ((0, 0), (1, 6)):
        ch = first[inner] + side
        rows[r, off:off + 3] = _f32_out(nodes[ch, :3], True)
        rows[r, off + 3:off + 6] = _f32_out(nodes[ch, 3:], False)
        leaf = count[ch] > 0
        ints[r, C_LEFT + side] = np.where(leaf, -first[ch] - 1, row_of[ch])
        ints[r, C_LEFT_COUNT + side] = np.where(leaf, count[ch], 0)
    return rows, ints


@dataclass
class Bvh:
    """Nodes: `nodes` (M, 6) boxes, lo xyz then hi xyz; `first`, `count`: a leaf holds triangles
    first..first+count-1 (in BVH order), an inner node (count = 0) has children first and first + 1;
    the traversal reads the same tree as `child_rows`/`child_links` (`pack_child_rows`). Triangles in BVH order:
    `tris` (T, 9) packed vertices v0, v1, v2, `normal` the outward unit normals, and `tri_index` maps them
    back to the mesh's face numbers. `levels`: depth of the tree (the root alone: 1)."""

    first: np.ndarray
    count: np.ndarray
    normal: np.ndarray
    tri_index: np.ndarray
    nodes: np.ndarray
    tris: np.ndarray
    levels: int
    child_rows: np.ndarray = None
    child_links: np.ndarray = None

    def __post_init__(self):
        if self.child_rows is None:
            self.child_rows, self.child_links = pack_child_rows(self.nodes, self.first, self.count)

    @property
    def n_nodes(self) -> int:
        return len(self.first)

    @property
    def stack_size(self) -> int:
        """Traversal stack entries a closest-hit query on this tree needs (with headroom)."""
        return max(STACK_SIZE, self.levels + 1)  # + 1: the virtual root

    def depth(self) -> int:
        return self.levels

    def arrays(self) -> BvhArrays:
        """The tree as the tracing kernel's record."""
        return BvhArrays(self.child_rows, self.child_links, self.tris, self.normal, self.tri_index, self.stack_size)


@njit(cache=True)
def _area(lo, hi):
    dx, dy, dz = hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]
    if dx < 0.0:
        return 0.0
    return 2.0 * (dx * dy + dy * dz + dz * dx)


@njit(cache=True)
def _build(tmin, tmax, cent, leaf_size, max_leaf, trav_cost):
    n = tmin.shape[0]
    idx = np.arange(n)
    max_nodes = 2 * n + 1
    bmin = np.empty((max_nodes, 3))
    bmax = np.empty((max_nodes, 3))
    first = np.zeros(max_nodes, np.int64)
    count = np.zeros(max_nodes, np.int64)
    # work stack of (node, index range, depth): a split pops one entry and pushes two, so it holds at most
    # depth + 1 entries; it starts at 128 and doubles when full (an unbalanced SAH tree can be deep)
    st_node = np.empty(128, np.int64)
    st_lo = np.empty(128, np.int64)
    st_hi = np.empty(128, np.int64)
    st_depth = np.empty(128, np.int64)
    st_node[0], st_lo[0], st_hi[0], st_depth[0] = 0, 0, n, 1
    sp = 1
    n_nodes = 1
    levels = 1
    bin_lo = np.empty((_NBINS, 3))
    bin_hi = np.empty((_NBINS, 3))
    bin_n = np.empty(_NBINS, np.int64)
    lo_acc = np.empty(3)
    hi_acc = np.empty(3)
    right_area = np.empty(_NBINS)
    right_n = np.empty(_NBINS, np.int64)
    while sp > 0:
        sp -= 1
        node, lo, hi, level = st_node[sp], st_lo[sp], st_hi[sp], st_depth[sp]
        levels = max(levels, level)
        # node box and centroid box
        cmin = np.full(3, np.inf)
        cmax = np.full(3, -np.inf)
        for k in range(3):
            bmin[node, k] = np.inf
            bmax[node, k] = -np.inf
        for j in range(lo, hi):
            t = idx[j]
            for k in range(3):
                bmin[node, k] = min(bmin[node, k], tmin[t, k])
                bmax[node, k] = max(bmax[node, k], tmax[t, k])
                cmin[k] = min(cmin[k], cent[t, k])
                cmax[k] = max(cmax[k], cent[t, k])
        m = hi - lo
        if m <= leaf_size:
            first[node], count[node] = lo, m
            continue
        best_cost, best_axis, best_split = np.inf, -1, -1
        for axis in range(3):
            extent = cmax[axis] - cmin[axis]
            if extent <= 0.0:
                continue
            for b in range(_NBINS):
                bin_n[b] = 0
                for k in range(3):
                    bin_lo[b, k] = np.inf
                    bin_hi[b, k] = -np.inf
            scale = _NBINS / extent
            for j in range(lo, hi):
                t = idx[j]
                b = min(int((cent[t, axis] - cmin[axis]) * scale), _NBINS - 1)
                bin_n[b] += 1
                for k in range(3):
                    bin_lo[b, k] = min(bin_lo[b, k], tmin[t, k])
                    bin_hi[b, k] = max(bin_hi[b, k], tmax[t, k])
            # sweep from the right: area and count of bins b..NBINS-1
            for k in range(3):
                lo_acc[k], hi_acc[k] = np.inf, -np.inf
            cnt = 0
            for b in range(_NBINS - 1, 0, -1):
                cnt += bin_n[b]
                for k in range(3):
                    lo_acc[k] = min(lo_acc[k], bin_lo[b, k])
                    hi_acc[k] = max(hi_acc[k], bin_hi[b, k])
                right_area[b] = _area(lo_acc, hi_acc) if cnt > 0 else 0.0
                right_n[b] = cnt
            for k in range(3):
                lo_acc[k], hi_acc[k] = np.inf, -np.inf
            cnt = 0
            for b in range(0, _NBINS - 1):
                cnt += bin_n[b]
                for k in range(3):
                    lo_acc[k] = min(lo_acc[k], bin_lo[b, k])
                    hi_acc[k] = max(hi_acc[k], bin_hi[b, k])
                if cnt == 0 or right_n[b + 1] == 0:
                    continue
                cost = _area(lo_acc, hi_acc) * cnt + right_area[b + 1] * right_n[b + 1]
                if cost < best_cost:
                    best_cost, best_axis, best_split = cost, axis, b + 1
        # SAH termination: a leaf when its tests cost no more than traversing the best split
        if best_axis >= 0 and m <= max_leaf:
            a_node = _area(bmin[node], bmax[node])
            if m * a_node <= trav_cost * a_node + best_cost:
                first[node], count[node] = lo, m
                continue
        mid = lo
        if best_axis >= 0:
            extent = cmax[best_axis] - cmin[best_axis]
            scale = _NBINS / extent
            i, j = lo, hi - 1
            while i <= j:
                b = min(int((cent[idx[i], best_axis] - cmin[best_axis]) * scale), _NBINS - 1)
                if b < best_split:
                    i += 1
                else:
                    idx[i], idx[j] = idx[j], idx[i]
                    j -= 1
            mid = i
        if mid == lo or mid == hi:
            if best_axis < 0 and m <= 64:  # coincident centroids: nothing separates them
                first[node], count[node] = lo, m
                continue
            mid = lo + m // 2  # degenerate split: halve the index range
        left = n_nodes
        n_nodes += 2
        first[node], count[node] = left, 0
        if sp + 2 > st_node.shape[0]:
            st_node, st_lo, st_hi, st_depth = (_doubled(st_node), _doubled(st_lo), _doubled(st_hi),
                                               _doubled(st_depth))
        st_node[sp], st_lo[sp], st_hi[sp], st_depth[sp] = left + 1, mid, hi, level + 1
        st_node[sp + 1], st_lo[sp + 1], st_hi[sp + 1], st_depth[sp + 1] = left, lo, mid, level + 1
        sp += 2
    return (bmin[:n_nodes].copy(), bmax[:n_nodes].copy(), first[:n_nodes].copy(), count[:n_nodes].copy(), idx,
            levels)


@njit(cache=True)
def _doubled(a):
    """`a` copied into an array twice as long (the build stack's growth)."""
    out = np.empty(2 * a.shape[0], a.dtype)
    out[:a.shape[0]] = a
    return out


def build_bvh(vertices, faces, leaf_size: int = LEAF_SIZE, max_leaf: int = MAX_LEAF,
              traversal_cost: float = TRAVERSAL_COST) -> Bvh:
    """SAH BVH over triangles `faces` (int, (T, 3)) of `vertices` ((V, 3), metres): nodes of more than
    `leaf_size` triangles split where the binned SAH says it pays, nodes of more than `max_leaf` always."""
    vertices = np.ascontiguousarray(vertices, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    tri = vertices[faces]
    tmin, tmax = tri.min(axis=1), tri.max(axis=1)
    cent = tri.mean(axis=1)
    bmin, bmax, first, count, order, levels = _build(tmin, tmax, cent, leaf_size, max(leaf_size, max_leaf), float(traversal_cost))
    tri = tri[order]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(cross, axis=1)
    normal = cross / np.where(norm > 0, norm, 1.0)[:, None]
    c = np.ascontiguousarray
    return Bvh(first, count, c(normal), order, c(np.hstack([bmin, bmax])), c(tri.reshape(-1, 9)), int(levels))


@njit(cache=True, inline="always")
def _axis(o, inv, flat, lo, hi, tn, tf):
    """Narrow (tn, tf) by one slab; a ray parallel to it (flat) stays inside iff lo <= o <= hi."""
    if flat:
        if o < lo or o > hi:
            return 1.0, 0.0
        return tn, tf
    t0 = (lo - o) * inv
    t1 = (hi - o) * inv
    if t0 > t1:
        t0, t1 = t1, t0
    return max(tn, t0), min(tf, t1)


@njit(cache=True, inline="always")
def _safe_inv(x):
    if x == 0.0:
        return 0.0  # unused: the slab test treats this axis as parallel
    return 1.0 / x


@njit(cache=True, inline="always")
def _pick(k, x, y, z):
    """Component k of (x, y, z) with selects (cheaper than indexing a tuple at run time)."""
    return x if k == 0 else (y if k == 1 else z)


@njit(cache=True, inline="always")
def _child_box(ox, oy, oz, ix, iy, iz, fx, fy, fz, flat, nx, ny, nz, rows, r, off, tmax):
    """Entry distance of the ray into the float32 box at columns off..off+5 of child row r (`pack_child_rows`),
    or inf when it misses within [0, tmax]. A ray with no zero direction component uses the entry planes
    (nx, ny, nz: lo or hi column per axis) chosen once per ray, so no compare-and-swap per box; the products
    are `_axis`'s, which a ray with a zero component takes. The float32 corners are exact in float64."""
    if flat:
        tn, tf = _axis(ox, ix, fx, np.float64(rows[r, off]), np.float64(rows[r, off + 3]), 0.0, tmax)
        tn, tf = _axis(oy, iy, fy, np.float64(rows[r, off + 1]), np.float64(rows[r, off + 4]), tn, tf)
        tn, tf = _axis(oz, iz, fz, np.float64(rows[r, off + 2]), np.float64(rows[r, off + 5]), tn, tf)
    else:
        tn = max(max(0.0, (np.float64(rows[r, off + nx]) - ox) * ix),
                 max((np.float64(rows[r, off + ny]) - oy) * iy, (np.float64(rows[r, off + nz]) - oz) * iz))
        tf = min(min(tmax, (np.float64(rows[r, off + (nx + 3) % 6]) - ox) * ix),
                 min((np.float64(rows[r, off + (ny + 3) % 6]) - oy) * iy,
                     (np.float64(rows[r, off + (nz + 3) % 6]) - oz) * iz))
    if tn <= tf * (1.0 + 2.4e-15) + 1e-300:
        return tn
    return np.inf


# error_model="numpy": divisions skip Python's zero check (no divisor here can be zero: det == 0 is
# rejected before dividing, and the dominant component of a unit direction is >= 1/sqrt(3))
@njit(cache=True, error_model="numpy")
def closest_hit(ox, oy, oz, dx, dy, dz, tmax, skip, rows, links, tris, order, stack, stack_t):
    """Nearest triangle hit by the ray o + t d, 0 < t < tmax, ignoring triangle `skip` (the one the ray
    leaves from). Watertight: a ray through a shared edge or vertex hits at least one of its triangles.
    Ties (triangles at exactly the same t, e.g. a ray through a shared edge) go to the smallest mesh face
    number `order[tri]`, so the answer depends neither on the tree's shape nor on the order it is walked.
    rows, links: the child rows (`pack_child_rows`: both children's float32 boxes, then their links read
    through the int32 view `links`); tris: (T, 9) vertices in BVH order; stack, stack_t: scratch (child codes:
    a row >= 0 or a leaf -(first * LEAF_CODE + count) - 1, and their entry distances). Returns (t, triangle in
    BVH order or -1)."""
    ix, iy, iz = _safe_inv(dx), _safe_inv(dy), _safe_inv(dz)
    fx, fy, fz = dx == 0.0, dy == 0.0, dz == 0.0
    flat = fx or fy or fz  # a ray parallel to a slab takes `_axis`'s general test
    nx, ny, nz = (0 if dx > 0.0 else 3), (1 if dy > 0.0 else 4), (2 if dz > 0.0 else 5)  # entry planes
    # ray-dependent shear of the watertight test: z along the dominant direction component
    ax, ay, az = abs(dx), abs(dy), abs(dz)
    if ax >= ay and ax >= az:
        kz = 0
    elif ay >= az:
        kz = 1
    else:
        kz = 2
    kx = (kz + 1) % 3
    ky = (kx + 1) % 3
    dkz = _pick(kz, dx, dy, dz)
    if dkz < 0.0:
        kx, ky = ky, kx
    sx, sy, sz = _pick(kx, dx, dy, dz) / dkz, _pick(ky, dx, dy, dz) / dkz, 1.0 / dkz
    okx, oky, okz = _pick(kx, ox, oy, oz), _pick(ky, ox, oy, oz), _pick(kz, ox, oy, oz)

    best_t, best = tmax, -1
    sp = 0
    ref, cnt = 0, 0  # the virtual root row
    while True:
        if ref < 0:  # a leaf: triangles f .. f + cnt - 1
            f = -ref - 1
            for tri in range(f, f + cnt):
                if tri == skip:
                    continue
                a_z = tris[tri, kz] - okz
                b_z = tris[tri, 3 + kz] - okz
                c_z = tris[tri, 6 + kz] - okz
                a_x = tris[tri, kx] - okx - sx * a_z
                a_y = tris[tri, ky] - oky - sy * a_z
                b_x = tris[tri, 3 + kx] - okx - sx * b_z
                b_y = tris[tri, 3 + ky] - oky - sy * b_z
                c_x = tris[tri, 6 + kx] - okx - sx * c_z
                c_y = tris[tri, 6 + ky] - oky - sy * c_z
                u = c_x * b_y - c_y * b_x
                v = a_x * c_y - a_y * c_x
                w = b_x * a_y - b_y * a_x
                if (u < 0.0 or v < 0.0 or w < 0.0) and (u > 0.0 or v > 0.0 or w > 0.0):
                    continue
                det = u + v + w
                if det == 0.0:
                    continue
                t = (u * a_z + v * b_z + w * c_z) * sz / det
                if t > 0.0 and (t < best_t or (t == best_t and best >= 0 and order[tri] < order[best])):
                    best_t, best = t, tri
        else:
            tl = _child_box(ox, oy, oz, ix, iy, iz, fx, fy, fz, flat, nx, ny, nz, rows, ref, 0, best_t)
            tr = _child_box(ox, oy, oz, ix, iy, iz, fx, fy, fz, flat, nx, ny, nz, rows, ref, 6, best_t)
            lref, rref = links[ref, C_LEFT], links[ref, C_RIGHT]
            lcnt, rcnt = links[ref, C_LEFT_COUNT], links[ref, C_RIGHT_COUNT]
            if tl < np.inf:
                if tr < np.inf:  # visit the nearer child first, keep the other with its entry distance
                    if tr < tl:
                        lref, rref, lcnt, rcnt, tl, tr = rref, lref, rcnt, lcnt, tr, tl
                    stack[sp] = rref if rref >= 0 else -(np.int64(-rref - 1) * LEAF_CODE + rcnt) - 1
                    stack_t[sp] = tr
                    sp += 1
                ref, cnt = lref, lcnt
                continue
            if tr < np.inf:
                ref, cnt = rref, rcnt
                continue
        # pop until a child that can still hold a nearer (or, for the tie rule, an equally near) hit
        while True:
            if sp == 0:
                return best_t, best
            sp -= 1
            if stack_t[sp] <= best_t:
                code = stack[sp]
                if code >= 0:
                    ref, cnt = code, 0
                else:
                    q = -code - 1
                    ref, cnt = -(q // LEAF_CODE) - 1, q % LEAF_CODE
                break
