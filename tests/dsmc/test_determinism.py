"""Same seed -> bit-identical results for 1 and 2 threads (counter-based streams, fixed batching)."""

import numpy as np
import pytest
import trimesh
from dsmc_compare import assert_same_results  # tests/ is on sys.path (rootdir conftest)

from vleo.dsmc import FieldSpec, run_dsmc
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface


def test_same_seed_same_numbers_for_one_and_two_threads():
    ring = trimesh.creation.annulus(r_min=0.04, r_max=0.06, height=0.2, sections=32)
    ring.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    kw = dict(seed=42, aoa_deg=5.0, batches=8, field=FieldSpec(nx=20, ny=10, margin_m=0.05))
    atm, surface = Atmosphere.paper_350km(), Surface(0.8, 0.6)
    one = run_dsmc(ring, atm, surface, 40_000, threads=1, **kw)
    two = run_dsmc(ring, atm, surface, 40_000, threads=2, **kw)
    assert_same_results(one, two, field=True)
    other = run_dsmc(ring, atm, surface, 40_000, threads=1, **(kw | {"seed": 43}))
    assert other.drag_N != one.drag_N


def test_convex_shortcut_changes_no_number():
    box = trimesh.creation.box([0.3, 0.1, 0.1])
    atm, surface = Atmosphere.paper_350km(), Surface(0.9, 0.7)
    fast = run_dsmc(box, atm, surface, 20_000, seed=9, threads=1, batches=4)
    full = run_dsmc(box, atm, surface, 20_000, seed=9, threads=1, batches=4, convex_shortcut=False)
    assert fast.convex_shortcut and not full.convex_shortcut
    assert fast.drag_N == full.drag_N and np.array_equal(fast.force_N, full.force_N)
    assert fast.hits["rays_cast"] < full.hits["rays_cast"]


def test_one_compiled_kernel_serves_every_option():
    """The kernel's records are built with fixed field types: field on or off, any options, one signature
    (a second one would mean a recompile, ~25 s, in some runs)."""
    from vleo.dsmc.trace import trace_chunk

    box = trimesh.creation.box([0.1, 0.1, 0.1])
    atm = Atmosphere.paper_350km()
    run_dsmc(box, atm, Surface(1, 1), 2000, threads=1, batches=2)
    run_dsmc(box, atm, Surface(0.5, 0.2), 2000, seed=3, threads=1, batches=4, field=FieldSpec(nx=4, ny=4),
             aoa_deg=3, sideslip_deg=2, moment_point=[0, 0, 0], convex_shortcut=False, max_reflections=5)
    run_dsmc(box, atm.subset(["O"]), Surface(0.5, 0.2), 2000, threads=1, batches=4, inject_faces="upstream",
             a_ref_m2=1e-2)
    run_dsmc(box, atm, Surface(0.5, 0.2), 2000, threads=1, batches=4, first_hits=True)
    assert len(trace_chunk.signatures) == 1



def _cut_into_small_calls(monkeypatch, particles_per_call):
    """Kernel calls of at most `particles_per_call` particles; returns the list of the calls (b0, b1, p0, p1)."""
    import vleo.dsmc.api as api

    calls = []
    kernel = api.trace_chunk

    def counted(b0, b1, p0, p1, *args):
        calls.append((b0, b1, p0, p1))
        return kernel(b0, b1, p0, p1, *args)

    monkeypatch.setattr(api, "CALL_PARTICLES_FIRST", particles_per_call)
    monkeypatch.setattr(api, "CALL_PARTICLES_MAX", particles_per_call)
    monkeypatch.setattr(api, "trace_chunk", counted)
    return calls


def _ring():
    ring = trimesh.creation.annulus(r_min=0.04, r_max=0.06, height=0.2, sections=32)
    ring.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    return ring


@pytest.mark.parametrize("road", ["in-loop", "sorted"])
def test_kernel_calls_cut_small_change_no_number(monkeypatch, road):
    """The calls that bound Ctrl-C's wait (api.CALL_S) cut the chunks, the (species, face) groups and the rows of
    batches: 40 batches on 16 slots (two or three batches per slot, so a slot's triangle and field tallies take
    the hits of several batches), cut into calls of 2 particles per batch, give the numbers of the default run in
    every bit, with a flow field, with the first hits' tallies, and on the road of the sorted first flights."""
    import vleo.dsmc.api as api

    if road == "sorted":
        monkeypatch.setattr(api, "SORTED_FIRST_MIN_TRIANGLES", 0)
    atm, surface = Atmosphere.paper_350km(), Surface(0.3, 0.2)
    kw = dict(seed=7, aoa_deg=5.0, batches=40, threads=2, field=FieldSpec(nx=12, ny=8, margin_m=0.05))
    default = run_dsmc(_ring(), atm, surface, 40_000, **kw)
    hits = run_dsmc(_ring(), atm, surface, 40_000, **(kw | {"field": None, "first_hits": True}))
    calls = _cut_into_small_calls(monkeypatch, 2 * 16)
    small = run_dsmc(_ring(), atm, surface, 40_000, **kw)
    assert len(calls) > 16 * 3 * 30 and all(p1 - p0 <= 2 for _, _, p0, p1 in calls)
    assert_same_results(default, small, field=True)
    assert np.array_equal(default.field.velocity, small.field.velocity, equal_nan=True)
    assert np.array_equal(default.surface.heat_W, small.surface.heat_W)
    assert default.moment_Nm.tolist() == small.moment_Nm.tolist()
    calls.clear()
    hits_small = run_dsmc(_ring(), atm, surface, 40_000, **(kw | {"field": None, "first_hits": True}))
    assert len(calls) > 16 * 3 * 30
    assert_same_results(hits, hits_small)
    assert_same_results(hits.first_hit, hits_small.first_hit)
    assert hits.first_hit.moment_Nm.tolist() == hits_small.first_hit.moment_Nm.tolist()


def test_kernel_calls_cut_small_change_no_number_with_strata_and_face_groups(monkeypatch):
    """Stratified groups (many, of a few particles per batch), their pilot run and the per-slot face-group tallies
    are cut into calls too."""
    box = trimesh.creation.box([0.3, 0.1, 0.1])
    atm, surface = Atmosphere.paper_350km(), Surface(0.9, 0.7)
    kw = dict(seed=11, batches=48, threads=2, variance_reduction="wall,strata", face_groups=np.arange(12) % 3)
    default = run_dsmc(box, atm, surface, 48_000, **kw)
    calls = _cut_into_small_calls(monkeypatch, 3 * 16)
    small = run_dsmc(box, atm, surface, 48_000, **kw)
    assert len(calls) > 16 * 3 * 20
    assert default.variance_reduction["strata"] == small.variance_reduction["strata"]
    assert_same_results(default, small)
    assert np.array_equal(default.group_batch_force_N, small.group_batch_force_N)


def test_calls_trace_every_particle_once_and_each_slot_batch_after_batch():
    import vleo.dsmc.api as api

    n_batches, n_slots, c0, c1 = 37, 16, 100, 131
    for budget in (1, 5, 16, 100, 31 * 16, 31 * 16 * 2, 10**9):
        calls = list(api._calls(c0, c1, n_batches, n_slots, lambda b=budget: b))
        order = {s: [] for s in range(n_slots)}  # each slot's (batch, particle) in the order traced
        for b0, b1, p0, p1 in calls:
            assert b0 % n_slots == 0 and c0 <= p0 < p1 <= c1
            assert (b1 - b0) * (p1 - p0) <= max(budget, n_slots) or (p1 - p0 == c1 - c0 and b1 - b0 <= n_slots)
            for b in range(b0, b1):
                order[b % n_slots] += [(b, i) for i in range(p0, p1)]
        for s, seq in order.items():
            assert seq == [(b, i) for b in range(s, n_batches, n_slots) for i in range(c0, c1)], (budget, s)
    assert list(api._calls(c0, c1, n_batches, n_slots, lambda: 10**9)) == [(0, n_batches, c0, c1)]


def test_next_call_follows_the_speed_within_bounds():
    import vleo.dsmc.api as api

    assert api._next_call(1000, 1000, api.CALL_S) == 1000  # on target: the same size
    assert api._next_call(1000, 1000, api.CALL_S / 2) == 2000
    assert api._next_call(1000, 1000, 100 * api.CALL_S) == 1000 / api.CALL_GROWTH  # at most 4x fewer
    assert api._next_call(1000, 1000, 1e-9) == 1000 * api.CALL_GROWTH  # at most 4x more
    assert api._next_call(api.CALL_PARTICLES_MAX, api.CALL_PARTICLES_MAX, 1e-9) == api.CALL_PARTICLES_MAX
    assert api._next_call(1, 1, 1e3) == 1  # never below one particle
