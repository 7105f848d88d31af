"""Same seed -> bit-identical results for 1 and 2 threads (counter-based streams, fixed batching)."""

import numpy as np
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
