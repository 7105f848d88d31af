"""Bounding-volume hierarchy over a triangle mesh (flat node arrays, binned SAH build) and a watertight
closest-hit ray query (Woop, Benthin & Wald, JCGT 2013)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from vleo.dsmc import simd
from vleo.dsmc.kernel_records import BvhArrays

LEAF_SIZE = 4  # a node with more triangles than this is split if the SAH says a split pays ...
MAX_LEAF = 12  # ... and always above this many
# SAH cost of visiting an inner node (two box tests) in units of one triangle test; a node becomes a leaf
# when testing its m triangles costs no more than TRAVERSAL_COST + the best split's expected tests
TRAVERSAL_COST = 2.0
_NBINS = 16  # SAH bins per axis
# traversal scratch per thread: child codes and entry distances. A closest-hit query defers at most three
# children per wide level, so a wide tree of d levels needs 3 d entries; kernels take max(STACK_SIZE, 3 d + 1)
# (`Bvh.stack_size`), so no tree can overflow it (a balanced tree over 1e9 triangles has ~15 wide levels)
STACK_SIZE = 64


# The traversal's layout (`pack_wide_rows`): a 4-wide tree collapsed from the binary SAH tree, one 128-byte row
# per wide node (two cache lines) holding its up to four children's boxes in float32, rounded outwards, as
# planes: columns 0-3 the children's lower x, 4-7 lower y, 8-11 lower z, 12-23 the upper x, y, z likewise
# (`simd.box4_entry` loads each axis's four entry and four exit planes as one vector each), then, read as int64
# (`codes`), columns 12-15 the children's codes: a row >= 0, or a leaf -(first * LEAF_CODE + count) - 1. An
# unused child is an empty box (lower +inf, upper -inf) no ray enters. A binary node's wide row takes its two
# children, then replaces the inner child of largest surface area by its two children until there are four (or
# none is left), so a wide level spans about two binary ones: half the serial chain of node visits, and one
# vector test of four boxes per visit instead of two scalar tests per binary node. The boxes only grow by the
# rounding, so the traversal may open a box it would have skipped but never skips one it needed: the closest
# hit, found by the same triangle test and tie rule, is the same. Row 0 is the root (a leaf root is row 0's only
# child).
WIDE = 4
ROW_WIDTH = simd.ROW_WIDTH
PLANES_HI = simd.PLANES_HI
CODES = 12  # first int64 column of the children's codes
LEAF_CODE = 2**31  # a code packs a leaf as -(first * LEAF_CODE + count) - 1


def _aligned_f32_rows(n_rows: int) -> np.ndarray:
    raw = np.zeros(n_rows * ROW_WIDTH * 4 + 128, np.uint8)
    off = (-raw.ctypes.data) % 128
    return raw[off:off + n_rows * ROW_WIDTH * 4].view(np.float32).reshape(n_rows, ROW_WIDTH)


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


@njit(cache=True)
def _collapse(first, count, nodes):
    """The wide tree's rows as binary node ids (R, WIDE) (-1: unused), each row's binary node, and the number
    of wide levels. Rows in breadth-first order; row 0 the root."""
    n = first.shape[0]
    kids = np.full((n, WIDE), -1, np.int64)
    row_node = np.empty(n, np.int64)
    row_level = np.empty(n, np.int64)
    row_node[0], row_level[0] = 0, 1
    n_rows, head, levels = 1, 0, 1
    while head < n_rows:
        r, node = head, row_node[head]
        head += 1
        levels = max(levels, row_level[r])
        if count[node] > 0:  # a leaf root: the row's only child
            kids[r, 0] = node
            continue
        kids[r, 0], kids[r, 1] = first[node], first[node] + 1
        m = 2
        while m < WIDE:
            pick, best = -1, -1.0
            for j in range(m):
                k = kids[r, j]
                if count[k] == 0:
                    area = _area(nodes[k, :3], nodes[k, 3:])  # the build's SAH area
                    if area > best:
                        pick, best = j, area
            if pick < 0:
                break
            k = kids[r, pick]
            for j in range(m, pick + 1, -1):  # make room after `pick` for its right child
                kids[r, j] = kids[r, j - 1]
            kids[r, pick], kids[r, pick + 1] = first[k], first[k] + 1
            m += 1
        for j in range(m):
            k = kids[r, j]
            if count[k] == 0:
                row_node[n_rows], row_level[n_rows] = k, row_level[r] + 1
                n_rows += 1
    return kids[:n_rows].copy(), row_node[:n_rows].copy(), levels


def pack_wide_rows(nodes: np.ndarray, first: np.ndarray, count: np.ndarray):
    """(rows float32 (R, ROW_WIDTH), the same memory as int64 `codes` (R, ROW_WIDTH / 2), wide levels) of the binary
    tree `nodes`/`first`/`count` (Bvh): the traversal's 4-wide layout (see WIDE)."""
    if len(first) >= 2**31 - 1:
        raise ValueError(f"{len(first)} BVH nodes do not fit the traversal's int32 leaf fields")
    lo, hi = nodes[:, :3], nodes[:, 3:]
    kids, row_node, levels = _collapse(first, count, nodes)
    n_rows = len(row_node)
    rows = _aligned_f32_rows(n_rows)
    codes = rows.view(np.int64)
    rows[:, :PLANES_HI] = np.inf  # unused children: empty boxes
    rows[:, PLANES_HI:2 * PLANES_HI] = -np.inf
    codes[:, CODES:] = 0
    row_of = np.full(len(first), -1, np.int64)
    row_of[row_node] = np.arange(n_rows)
    lo32, hi32 = _f32_out(lo, True), _f32_out(hi, False)
    for j in range(WIDE):
        r = np.nonzero(kids[:, j] >= 0)[0]
        k = kids[r, j]
        for axis in range(3):
            rows[r, 4 * axis + j] = lo32[k, axis]
            rows[r, PLANES_HI + 4 * axis + j] = hi32[k, axis]
        leaf = count[k] > 0
        codes[r, CODES + j] = np.where(leaf, -(first[k].astype(np.int64) * LEAF_CODE + count[k]) - 1, row_of[k])
    return rows, codes, int(levels)


@dataclass
class Bvh:
    """Nodes: `nodes` (M, 6) boxes, lo xyz then hi xyz; `first`, `count`: a leaf holds triangles
    first..first+count-1 (in BVH order), an inner node (count = 0) has children first and first + 1;
    the traversal reads the same tree collapsed to 4 wide, `wide_rows`/`wide_codes` (`pack_wide_rows`), of
    `wide_levels` levels. Triangles in BVH order: `tris` (T, 9) packed vertices v0, v1, v2, `normal` the outward
    unit normals, and `tri_index` maps them back to the mesh's face numbers. `levels`: depth of the binary tree
    (the root alone: 1)."""

    first: np.ndarray
    count: np.ndarray
    normal: np.ndarray
    tri_index: np.ndarray
    nodes: np.ndarray
    tris: np.ndarray
    levels: int
    wide_rows: np.ndarray = None
    wide_codes: np.ndarray = None
    wide_levels: int = 0
    two_sided: np.ndarray = None  # int8 per triangle in BVH order: 1 for a two-sided sheet's (None: all 0)

    def __post_init__(self):
        if self.two_sided is None:
            self.two_sided = np.zeros(len(self.tri_index), np.int8)
        if self.wide_rows is None:
            self.wide_rows, self.wide_codes, self.wide_levels = pack_wide_rows(self.nodes, self.first, self.count)

    @property
    def n_nodes(self) -> int:
        return len(self.first)

    @property
    def stack_size(self) -> int:
        """Traversal stack entries a closest-hit query on this tree needs (with headroom)."""
        return max(STACK_SIZE, 3 * self.wide_levels + 1)

    def depth(self) -> int:
        return self.levels

    def arrays(self) -> BvhArrays:
        """The tree as the tracing kernel's record."""
        return BvhArrays(self.wide_rows, self.wide_codes, self.tris, self.normal, self.tri_index, self.stack_size,
                         self.two_sided)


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
              traversal_cost: float = TRAVERSAL_COST, two_sided=None) -> Bvh:
    """SAH BVH over triangles `faces` (int, (T, 3)) of `vertices` ((V, 3), metres): nodes of more than
    `leaf_size` triangles split where the binned SAH says it pays, nodes of more than `max_leaf` always.
    `two_sided`: per face (mesh order) 1 for a two-sided sheet's triangle (vleo.geometry.intake.two_sided_flags)."""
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
    flags = np.zeros(len(order), np.int8) if two_sided is None else np.asarray(two_sided, np.int8)[order]
    return Bvh(first, count, c(normal), order, c(np.hstack([bmin, bmax])), c(tri.reshape(-1, 9)), int(levels),
               two_sided=c(flags))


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
def _box_general(rows, r, j, ox, oy, oz, ix, iy, iz, fx, fy, fz, tmax):
    """Entry distance of the ray into child j's box of row r, or inf where it misses within [0, tmax]: `_axis`'s
    test, for a ray with a zero direction component (flat on that axis)."""
    tn, tf = _axis(ox, ix, fx, np.float64(rows[r, j]), np.float64(rows[r, PLANES_HI + j]), 0.0, tmax)
    tn, tf = _axis(oy, iy, fy, np.float64(rows[r, 4 + j]), np.float64(rows[r, PLANES_HI + 4 + j]), tn, tf)
    tn, tf = _axis(oz, iz, fz, np.float64(rows[r, 8 + j]), np.float64(rows[r, PLANES_HI + 8 + j]), tn, tf)
    return tn if tn <= tf * (1.0 + simd.ENTRY_SLACK) + 1e-300 else np.inf


@njit(cache=True, inline="always")
def _box4_general(rows, r, ox, oy, oz, ix, iy, iz, fx, fy, fz, tmax):
    """`simd.box4_entry` for a ray with a zero direction component: `_box_general` of each of the four boxes."""
    return (_box_general(rows, r, 0, ox, oy, oz, ix, iy, iz, fx, fy, fz, tmax),
            _box_general(rows, r, 1, ox, oy, oz, ix, iy, iz, fx, fy, fz, tmax),
            _box_general(rows, r, 2, ox, oy, oz, ix, iy, iz, fx, fy, fz, tmax),
            _box_general(rows, r, 3, ox, oy, oz, ix, iy, iz, fx, fy, fz, tmax))


@njit(cache=True, inline="always")
def _order2(ta, ca, tb, cb):
    """The pair (t, code) with the smaller t first (selects, no branch: a step of the sorting network)."""
    swap = tb < ta
    return (tb if swap else ta), (cb if swap else ca), (ta if swap else tb), (ca if swap else cb)


# error_model="numpy": divisions skip Python's zero check (no divisor here can be zero: det == 0 is
# rejected before dividing, and the dominant component of a unit direction is >= 1/sqrt(3)).
# inline="always": a call passes its six arrays as ~50 scalar fields on the stack, 30 ns a ray (a ray that misses
# the root box costs 19 ns inlined, 51 ns called; the same hits in every bit). Parallel kernels call `cast_rays`
# instead: inlined into a parallel function, this body takes numba's parfor passes ~30 s more to compile
@njit(cache=True, error_model="numpy", inline="always")
def closest_hit(ox, oy, oz, dx, dy, dz, tmax, skip, rows, codes, tris, order, stack, stack_t):
    """Nearest triangle hit by the ray o + t d, 0 < t < tmax, ignoring triangle `skip` (the one the ray
    leaves from). Watertight: a ray through a shared edge or vertex hits at least one of its triangles.
    Ties (triangles at exactly the same t, e.g. a ray through a shared edge) go to the smallest mesh face
    number `order[tri]`, so the answer depends neither on the tree's shape nor on the order it is walked.
    rows, codes: the wide rows (`pack_wide_rows`: four children's float32 boxes, then their codes read through
    the int64 view `codes`); tris: (T, 9) vertices in BVH order; stack, stack_t: scratch (child codes and their
    entry distances). Returns (t, triangle in BVH order or -1)."""
    ix, iy, iz = _safe_inv(dx), _safe_inv(dy), _safe_inv(dz)
    fx, fy, fz = dx == 0.0, dy == 0.0, dz == 0.0
    flat = fx or fy or fz  # a ray parallel to a slab takes `_axis`'s general test
    # entry planes per axis: the lower one for a positive direction component, else the upper one
    nx = 0 if dx > 0.0 else PLANES_HI
    ny = 4 if dy > 0.0 else PLANES_HI + 4
    nz = 8 if dz > 0.0 else PLANES_HI + 8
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
    code = np.int64(0)  # the root row
    while True:
        if code < 0:  # a leaf: triangles f .. f + cnt - 1
            q = -code - 1
            f, cnt = q // LEAF_CODE, q % LEAF_CODE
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
                # outside when the signs differ: some negative and some positive (min and max, one branch: the
                # short-circuit `or`s branched per comparison, 5-15 % slower casts on the curved meshes)
                if (min(u, min(v, w)) < 0.0) & (max(u, max(v, w)) > 0.0):
                    continue
                det = u + v + w
                if det == 0.0:
                    continue
                t = (u * a_z + v * b_z + w * c_z) * sz / det
                if t > 0.0 and (t < best_t or (t == best_t and best >= 0 and order[tri] < order[best])):
                    best_t, best = t, tri
        else:
            r = code
            if flat:
                t0, t1, t2, t3 = _box4_general(rows, r, ox, oy, oz, ix, iy, iz, fx, fy, fz, best_t)
            else:
                t0, t1, t2, t3 = simd.box4_entry(rows, r, nx, ny, nz, ox, oy, oz, ix, iy, iz, best_t)
            c0, c1, c2, c3 = codes[r, CODES], codes[r, CODES + 1], codes[r, CODES + 2], codes[r, CODES + 3]
            # the nearest child to t0 in three branch-free steps (the first three of a sorting network: the pairs
            # ordered, then their nearer ones), visited next; the others deferred as they come out (t3, the
            # farther of the second pair, deepest). Ordering them fully (two more steps) cost more than the
            # visits it saves: 3-10 % slower casts on four meshes
            t0, c0, t1, c1 = _order2(t0, c0, t1, c1)
            t2, c2, t3, c3 = _order2(t2, c2, t3, c3)
            t0, c0, t2, c2 = _order2(t0, c0, t2, c2)
            if t0 < np.inf:
                # each written, kept only if entered (sp moves on by 0 or 1): no branch per child
                stack[sp], stack_t[sp] = c3, t3
                sp += t3 < np.inf
                stack[sp], stack_t[sp] = c2, t2
                sp += t2 < np.inf
                stack[sp], stack_t[sp] = c1, t1
                sp += t1 < np.inf
                code = c0
                continue
        # pop until a child that can still hold a nearer (or, for the tie rule, an equally near) hit
        while True:
            if sp == 0:
                return best_t, best
            sp -= 1
            if stack_t[sp] <= best_t:
                code = stack[sp]
                break


@njit(cache=True, error_model="numpy")
def cast_rays(rays, k0, k1, t_out, tri_out, r0, rows, codes, tris, order, stack, stack_t):
    """`closest_hit` (no tmax, no skipped triangle) of rays k0 .. k1 - 1 of `rays` ((n, 6): origin, unit
    direction), stored at t_out[r0 + k - k0], tri_out[r0 + k - k0]: the loop that parallel kernels call per block
    of rays, with `closest_hit` inlined here and not in them."""
    for k in range(k0, k1):
        t_out[r0 + k - k0], tri_out[r0 + k - k0] = closest_hit(rays[k, 0], rays[k, 1], rays[k, 2], rays[k, 3],
                                                               rays[k, 4], rays[k, 5], np.inf, -1, rows, codes,
                                                               tris, order, stack, stack_t)
