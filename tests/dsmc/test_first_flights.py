"""First flights cast in the order of their entry points (trace.first_flights) give the numbers of casting
them in index order inside the tracing loop: same hits, same tallies, in every bit, for any thread count."""

import numba
import numpy as np
import pytest
import trimesh
from dsmc_compare import assert_same_results  # tests/ is on sys.path (rootdir conftest)

import vleo.dsmc.api as api
from vleo.dsmc import FieldSpec, run_dsmc
from vleo.dsmc.trace import (
    ENTRY_PART_MIN,
    MAX_BIN_BITS,
    _morton,
    bin_bits,
    cast_in_order,
    entry_order,
    inject_first_flights,
    to_particle_order,
    trace_chunk,
)
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

SORTED, IN_LOOP = 0, 10**9  # values of api.SORTED_FIRST_MIN_TRIANGLES that force either road


def _ring():
    ring = trimesh.creation.annulus(r_min=0.04, r_max=0.06, height=0.2, sections=32)
    ring.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    return ring


def _run(monkeypatch, road, mesh, surface, n, **kw):
    monkeypatch.setattr(api, "SORTED_FIRST_MIN_TRIANGLES", road)
    return run_dsmc(mesh, Atmosphere.paper_350km(), surface, n, **kw)


@pytest.mark.parametrize("threads", [1, 2])
def test_sorted_first_flights_change_no_number_on_a_concave_body_with_a_field(monkeypatch, threads):
    """Ring (multiple reflections, so the loop casts rays of its own after the first), angle of attack,
    flow field on: the sorted first flights and the in-loop ones agree in every tally."""
    if threads > numba.config.NUMBA_NUM_THREADS:
        pytest.skip("needs two numba threads")
    kw = dict(seed=5, aoa_deg=4.0, batches=8, threads=threads, field=FieldSpec(nx=12, ny=8, margin_m=0.05))
    loop = _run(monkeypatch, IN_LOOP, _ring(), Surface(0.3, 0.2), 30_000, **kw)
    srt = _run(monkeypatch, SORTED, _ring(), Surface(0.3, 0.2), 30_000, **kw)
    assert_same_results(loop, srt, field=True)
    assert loop.hits["multiple_reflection_fraction"] > 0  # the loop's own casts were exercised


def test_sorted_first_flights_change_no_number_with_strata_and_the_convex_shortcut(monkeypatch):
    """Stratified injection (groups on face cells and speed bands, a pilot run) on a convex box."""
    box = trimesh.creation.box([0.3, 0.1, 0.1])
    kw = dict(seed=11, batches=16, threads=1, variance_reduction="wall,strata")
    loop = _run(monkeypatch, IN_LOOP, box, Surface(0.9, 0.7), 40_000, **kw)
    srt = _run(monkeypatch, SORTED, box, Surface(0.9, 0.7), 40_000, **kw)
    assert loop.convex_shortcut
    assert_same_results(loop, srt)


def test_one_thread_and_two_give_the_same_sorted_first_flights(monkeypatch):
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs two numba threads")
    kw = dict(seed=3, aoa_deg=10.0, batches=8)
    one = _run(monkeypatch, SORTED, _ring(), Surface(0.0, 0.0), 20_000, threads=1, **kw)
    two = _run(monkeypatch, SORTED, _ring(), Surface(0.0, 0.0), 20_000, threads=2, **kw)
    assert_same_results(one, two)


def test_both_roads_share_one_compiled_tracing_kernel(monkeypatch):
    """The empty NO_FIRST_FLIGHTS record has the field types of first_flights' output: one signature (of the
    tracing kernel, and of each of first_flights' four kernels)."""
    box = trimesh.creation.box([0.1, 0.1, 0.1])
    _run(monkeypatch, IN_LOOP, box, Surface(1, 1), 2000, threads=1, batches=2)
    _run(monkeypatch, SORTED, box, Surface(1, 1), 2000, threads=1, batches=2)
    assert len(trace_chunk.signatures) == 1
    assert all(len(k.signatures) == 1 for k in (inject_first_flights, entry_order, cast_in_order, to_particle_order))


@pytest.mark.parametrize("threads", [1, 2, 3, 7])
def test_the_entry_order_is_the_stable_sort_for_any_number_of_parts(threads):
    """Keys of 6 faces x 4**5 bins, many shared, on enough particles for up to 7 parts: the particles in
    the order of a stable sort (ties in index order), and pos its inverse."""
    per_face = 4**5
    n = 7 * ENTRY_PART_MIN + 123
    key = np.random.default_rng(threads).integers(0, 6 * per_face, n)
    key[: n // 3] = key[0]  # a long run of one key that spans part boundaries
    perm, pos = entry_order(key, per_face, threads)
    np.testing.assert_array_equal(perm, np.argsort(key, kind="stable"))
    np.testing.assert_array_equal(pos[perm], np.arange(n))


def test_morton_keys_are_a_bijection_of_the_bins():
    for bits in (1, 3, MAX_BIN_BITS):
        keys = {_morton(i, j) for i in range(1 << bits) for j in range(1 << bits)}
        assert keys == set(range(4**bits))


def test_morton_keys_interleave_the_bits_of_the_two_bins():
    # the definition, bit by bit: bit b of i at 2b, bit b of j at 2b + 1 (the largest grid: every i, every 7th j)
    bits = MAX_BIN_BITS
    for i in range(1 << bits):
        for j in range(0, 1 << bits, 7):
            want = sum(((i >> b) & 1) << (2 * b) | ((j >> b) & 1) << (2 * b + 1) for b in range(bits))
            assert _morton(i, j) == want, (i, j)


def test_bins_hold_about_eight_rays_each_and_never_exceed_the_cap():
    assert bin_bits(1) == 1
    for n in (100, 5_000, 62_500, 10**6, 10**9):
        bits = bin_bits(n)
        assert 1 <= bits <= MAX_BIN_BITS
        if bits < MAX_BIN_BITS and bits > 1:
            assert 8 * 4**bits <= n < 8 * 4 ** (bits + 1)
