"""The DSMC's convex shortcut (no exit ray after a hit) must only be taken on truly convex bodies: a
fine ring that trimesh's own is_convex calls convex must keep its multiple reflections."""

from vleo.dsmc import run_dsmc
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body, ring_body
from vleo.geometry.convexity import is_convex
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface


def test_fine_ring_is_not_flown_as_convex():
    ring, _, _ = ring_body(2, resolution=MeshResolution(n_around=768, n_along=2))
    assert not is_convex(ring)
    res = run_dsmc(ring, Atmosphere.paper_350km().subset(["O"]), Surface(0.0, 0.0), 20_000, seed=1, batches=4)
    assert not res.convex_shortcut
    assert res.hits["multiple_reflection_fraction"] > 0  # the bore's mirrors are still seen


def test_reference_cylinder_takes_the_shortcut():
    body, _ = reference_body()
    assert is_convex(body)
    res = run_dsmc(body, Atmosphere.paper_350km().subset(["O"]), Surface(0.95, 0.95), 4_000, seed=1, batches=4)
    assert res.convex_shortcut
