"""Numba kernel of the per-face loop of vleo.design.freeform_geometry.polytope (in Python the loop
takes ~90 % of a free-form optimisation's CPU time, 20 ms per polytope for the full study's 422 planes;
docs/freeform.md, *Speed*).

Bit-identical to the numpy loop it replaces (tests/design/test_freeform_kernels.py checks every output
bit for bit against that loop, and the optimisations' support values against the numpy-loop run), so the
optimiser's iterates do not change. That needs numpy's own orders of summation, reproduced here:

- `rel.mean(axis=0)`: a sequential sum over the rows (a reduction over the outer axis), then / n;
- `np.einsum("ij,j->i", rel, e)` with 3 columns: numpy's two-lane SIMD sum of products, lane 0 holding
  columns 0 and 2, lane 1 column 1, both started from +0.0: (r0 e0 + r2 e2) + r1 e1, never -0.0;
- `np.sum(t)` of the shoelace terms: numpy's pairwise sum (8 accumulators from 8 elements on, blocks of 128);
- `np.hypot`: the C library's hypot (numba's np.hypot calls it; Python's math.hypot is another algorithm).

No fastmath (no contraction into fused multiply-adds: numpy's loops round every product).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _block_sum(a, lo, n):
    """numpy's pairwise_sum of a[lo:lo + n] for n <= 128: sequential below 8, else 8 accumulators."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[lo + i]
        return res
    r = np.empty(8)
    for j in range(8):
        r[j] = a[lo + j]
    i = 8
    while i < n - (n % 8):
        for j in range(8):
            r[j] += a[lo + i + j]
        i += 8
    res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit(cache=True)
def _pairwise_sum(a, n):
    """numpy's pairwise_sum of a[:n] (numpy/_core/src/umath/loops_utils.h.src), started from 0: blocks of
    at most 128, halves split at a multiple of 8 and added left + right. An explicit stack, not recursion
    (a recursive @njit(cache=True) function crashed when loaded from numba's cache)."""
    lo_s = np.empty(64, np.int64)
    n_s = np.empty(64, np.int64)
    state = np.empty(64, np.int64)
    vals = np.empty(64)
    top, nval = 0, 0
    lo_s[0], n_s[0], state[0] = 0, n, 0
    while top >= 0:
        lo, m = lo_s[top], n_s[top]
        if m <= 128:
            vals[nval] = _block_sum(a, lo, m)
            nval += 1
            top -= 1
            continue
        half = m // 2
        half -= half % 8
        if state[top] == 0:  # left half first
            state[top] = 1
            top += 1
            lo_s[top], n_s[top], state[top] = lo, half, 0
        elif state[top] == 1:  # then the right half
            state[top] = 2
            top += 1
            lo_s[top], n_s[top], state[top] = lo + half, m - half, 0
        else:  # both done: left + right
            nval -= 1
            vals[nval - 1] = vals[nval - 1] + vals[nval]
            top -= 1
    return vals[0]


@njit(cache=True)
def polytope_faces(verts, on, basis1, basis2, cos_nn):
    """The face loop of polytope(): per plane k the counter-clockwise vertex ring, the area (shoelace) and
    the edges it owns.

    Returns areas (K,), ring_len (K,) (0: no face), rings (sum ring_len,) vertex indices face after face,
    and the edges in order of discovery: edge_k, edge_j (k < j), edge_len. The caller sums repeated (k, j)
    in that order, as the numpy loop's dict did."""
    nv, K = on.shape
    areas = np.zeros(K)
    ring_len = np.zeros(K, np.int64)
    rings = np.empty(8 * nv + 16, np.int64)
    n_ring = 0
    cap = 4 * nv + 16
    edge_k = np.empty(cap, np.int64)
    edge_j = np.empty(cap, np.int64)
    edge_len = np.empty(cap)
    n_edge = 0
    idx = np.empty(nv, np.int64)
    for k in range(K):
        m = 0
        for v in range(nv):
            if on[v, k]:
                idx[m] = v
                m += 1
        if m < 3:
            continue
        mean0 = 0.0
        mean1 = 0.0
        mean2 = 0.0
        for i in range(m):
            mean0 += verts[idx[i], 0]
            mean1 += verts[idx[i], 1]
            mean2 += verts[idx[i], 2]
        mean0 /= m
        mean1 /= m
        mean2 /= m
        e10, e11, e12 = basis1[k, 0], basis1[k, 1], basis1[k, 2]
        e20, e21, e22 = basis2[k, 0], basis2[k, 1], basis2[k, 2]
        u0 = np.empty(m)
        w0 = np.empty(m)
        for i in range(m):
            r0 = verts[idx[i], 0] - mean0
            r1 = verts[idx[i], 1] - mean1
            r2 = verts[idx[i], 2] - mean2
            # + 0.0: numpy's lanes start from +0.0, so its sum is never -0.0 (the sign of a zero decides
            # arctan2(+-0, x < 0) = +-pi, and with it where the ring starts and the shoelace's order)
            u0[i] = ((r0 * e10 + r2 * e12) + r1 * e11) + 0.0
            w0[i] = ((r0 * e20 + r2 * e22) + r1 * e21) + 0.0
        o = np.argsort(np.arctan2(w0, u0))
        ring = np.empty(m, np.int64)
        u = np.empty(m)
        w = np.empty(m)
        for i in range(m):
            ring[i] = idx[o[i]]
            u[i] = u0[o[i]]
            w[i] = w0[o[i]]
        t = np.empty(m)
        for i in range(m):
            nx = (i + 1) % m
            t[i] = u[i] * w[nx] - u[nx] * w[i]
        a = 0.5 * _pairwise_sum(t, m)
        if a <= 0.0:
            continue
        if n_ring + m > rings.size:
            grown = np.empty(2 * (n_ring + m), np.int64)
            grown[:n_ring] = rings[:n_ring]
            rings = grown
        rings[n_ring:n_ring + m] = ring
        n_ring += m
        ring_len[k] = m
        areas[k] = a
        for i in range(m):
            nx = (i + 1) % m
            length = np.hypot(u[nx] - u[i], w[nx] - w[i])
            # the edge belongs to the neighbour whose normal differs most from n_k (first of the smallest
            # cosines, as np.argmin); a plane that merely touches the edge does not bound a face along it
            best = -1
            best_c = np.inf
            for j in range(K):
                if j != k and on[ring[i], j] and on[ring[nx], j]:
                    if best < 0 or cos_nn[k, j] < best_c:
                        best, best_c = j, cos_nn[k, j]
            if best >= 0 and k < best:
                if n_edge == edge_k.size:
                    edge_k = np.concatenate((edge_k, np.empty(cap, np.int64)))
                    edge_j = np.concatenate((edge_j, np.empty(cap, np.int64)))
                    edge_len = np.concatenate((edge_len, np.empty(cap)))
                edge_k[n_edge] = k
                edge_j[n_edge] = best
                edge_len[n_edge] = length
                n_edge += 1
    return areas, ring_len, rings[:n_ring], edge_k[:n_edge], edge_j[:n_edge], edge_len[:n_edge]
