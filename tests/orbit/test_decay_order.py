"""A body's decay does not depend on which bodies were flown before it in the same process. The atmosphere
blocks (vleo.orbit.msis.block) are cached per (scenario, inclination, grid, epoch block, altitude range);
before, a body that reached a block higher up than the bodies before it extended the cached block, whose
altitude spline was then refitted over the wider range and moved the earlier bodies' values (relative ~2e-7
in a lifetime)."""

import numpy as np

from vleo.orbit import ConstantCdA, clear_cache, decay, msis

FIELDS = ("t_s", "altitude_km", "density_kg_m3", "cda_m2", "temperature_K")


def _run(cda_m2, start_km=300.0):
    return decay(ConstantCdA(cda_m2), 4.0, start_km, "moderate", "2025-01-01", inclination_deg=51.6)


def _assert_same(a, b):
    assert a.lifetime_s == b.lifetime_s
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_a_body_after_a_slower_decaying_one_gets_the_same_bits_as_alone():
    # the low-drag body is higher than the high-drag one in every block after the first, so it leaves
    # blocks that reach further up than the second body asks for
    clear_cache()
    alone = _run(0.02)
    clear_cache()
    slow = _run(0.012)
    after = _run(0.02)
    assert after.lifetime_s < 0.7 * slow.lifetime_s  # the premise: the bodies part after the first block
    _assert_same(after, alone)


def test_a_higher_start_does_not_change_a_lower_one():
    clear_cache()
    alone = _run(0.012, 280.0)
    clear_cache()
    _run(0.012, 320.0)
    _assert_same(_run(0.012, 280.0), alone)


def test_blocks_are_shared_by_bodies_of_the_same_start():
    clear_cache()
    _run(0.012)
    n0 = msis.CALLS["pymsis"]
    _run(0.02)  # decays within the first body's blocks: nothing new from pymsis
    assert msis.CALLS["pymsis"] == n0
