"""The numba face loop of freeform_geometry.polytope is bit-identical to the numpy loop it replaced (issue 19):
areas, rings and edge lengths equal bit for bit on random polytopes of the study's normal sets, so the
free-form optimiser's iterates (and its optima) are those of the numpy version."""

import numpy as np
import pytest

from vleo.design import freeform_geometry as fg
from vleo.design.freeform import FreeformSpec, build_problem, cylinder_h


def numpy_faces(verts, on, basis1, basis2, cos_nn):
    """The per-face loop as it was written in numpy before the kernel (reference, test only)."""
    faces, areas, edges = [], np.zeros(on.shape[1]), {}
    for k in range(on.shape[1]):
        idx = np.nonzero(on[:, k])[0]
        if len(idx) < 3:
            faces.append([])
            continue
        e1, e2 = basis1[k], basis2[k]
        rel = verts[idx] - verts[idx].mean(axis=0)
        u, w = np.einsum("ij,j->i", rel, e1), np.einsum("ij,j->i", rel, e2)
        o = np.argsort(np.arctan2(w, u))
        ring, u, w = idx[o], u[o], w[o]
        nx = np.arange(1, len(ring) + 1) % len(ring)
        a = 0.5 * float(np.sum(u * w[nx] - u[nx] * w))
        if a <= 0.0:
            faces.append([])
            continue
        faces.append(list(ring))
        areas[k] = a
        lengths = np.hypot(u[nx] - u, w[nx] - w)
        shared = on[ring] & on[ring[nx]]
        shared[:, k] = False
        cosines = np.where(shared, cos_nn[k][None, :], np.inf)
        for j, length, any_ in zip(np.argmin(cosines, axis=1), lengths, shared.any(axis=1)):
            if any_ and k < j:
                edges[(k, int(j))] = edges.get((k, int(j)), 0.0) + float(length)
    return faces, areas, edges


def _inputs(normals, h):
    """The face loop's inputs as polytope() builds them (taken from a polytope: vertices, on-plane mask)."""
    poly = fg.polytope(normals, h)
    size = float(np.ptp(poly.vertices, axis=0).max())
    on = np.abs(np.einsum("vj,kj->vk", poly.vertices, normals) - h[None, :]) < fg.REL_TOL * size
    ref = np.where(np.abs(normals[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    b1 = np.cross(normals, ref)
    b1 /= np.linalg.norm(b1, axis=1)[:, None]
    b2 = np.cross(normals, b1)
    return poly, (poly.vertices, on, b1, b2, np.einsum("ij,kj->ik", normals, normals))


@pytest.mark.parametrize("sym,n_polar,n_azimuth", [("quad", 18, 12), ("axisymmetric", 6, 8), ("none", 4, 16)])
def test_kernel_bit_identical_to_numpy_loop(sym, n_polar, n_azimuth):
    spec = FreeformSpec(n_polar=n_polar, n_azimuth=n_azimuth, symmetry=sym)
    prob = build_problem(spec)
    h0 = cylinder_h(prob, spec)
    rng = np.random.default_rng(7)
    checked_faces, largest = 0, 0
    for trial in range(12):
        # cut the planes into the cylinder by random amounts: faces of 3 to 2 n_azimuth vertices
        # symmetric (one cut per symmetry group, as the optimiser's iterates): vertices on the mirror planes,
        # zero coordinates whose sign decides where a ring starts
        sup = np.max(fg.polytope(prob.normals, h0).vertices @ prob.normals.T, axis=0)
        cut = prob.expand(rng.uniform(0.0, 0.3, prob.n_groups)) * 0.05 * (trial % 4 + 1) / 4
        h = h0.copy()
        h[2:] = sup[2:] - cut[2:]
        poly, args = _inputs(prob.normals, h)
        faces, areas, edges = numpy_faces(*args)
        assert np.array_equal(poly.areas, areas)  # bit for bit (array_equal: exact)
        assert [list(map(int, f)) for f in poly.faces] == [list(map(int, f)) for f in faces]
        assert list(poly.edges) == list(edges)  # same keys in the same order (the Hessian's assembly order)
        assert all(poly.edges[e] == edges[e] for e in edges)
        checked_faces += sum(len(f) >= 3 for f in faces)
        largest = max(largest, max(len(f) for f in faces))
    assert checked_faces > 12 * 10
    assert largest >= 8  # a face long enough for numpy's 8-accumulator pairwise sum


def test_pairwise_sum_is_numpys_sum():
    """The shoelace sum reproduces np.sum's order exactly (sequential < 8, 8 accumulators, blocks of 128)."""
    from vleo.design.freeform_kernels import _pairwise_sum

    rng = np.random.default_rng(3)
    for n in [*range(0, 300), 1000, 4097]:
        a = rng.standard_normal(n) * 10.0 ** rng.integers(-8, 8, n)  # cancellation: the order shows
        assert _pairwise_sum(a, n) == np.sum(a)


def test_same_spec_same_optimum_bit_for_bit():
    """The premise of reading the main design as its resolution level (workflow/rules/freeform_functions.smk):
    the spec the workflow builds for that level is the main design's, and the optimiser returns the same
    bits for the same spec (no state carried between calls: the kernel's and the wall tables' caches)."""
    from vleo.design.freeform import optimise_freeform
    from vleo.physics.atmosphere import Atmosphere
    from vleo.study.freeform_study import spec_config
    from vleo.walls import Surface

    ff = {"symmetry": "quad", "n_polar": 3, "n_azimuth": 8, "starts": 2, "seed": 0}
    body = {"length_m": 0.5, "volume_m3": 0.004}
    main = spec_config(ff, body, 0)
    assert spec_config(ff, body, 0, (3, 8), "quad") == main
    assert spec_config(ff, body, 0, (4, 8), "quad") != main and spec_config(ff, body, 0, (3, 8), "mirror") != main
    atm, surf = Atmosphere.paper_350km(), Surface(0.95, 0.95)
    first = optimise_freeform(FreeformSpec.from_config(main), atm, surf)
    optimise_freeform(FreeformSpec.from_config(spec_config(ff, body, 0, (4, 8), "axisymmetric")), atm, surf)
    again = optimise_freeform(FreeformSpec.from_config(main), atm, surf)
    assert np.array_equal(first.h, again.h) and first.drag_N == again.drag_N
    assert [r["drag_N"] for r in first.starts] == [r["drag_N"] for r in again.starts]
