"""Bit-for-bit comparison of two DSMC results (tests that two roads, or two thread counts, give the same numbers)."""

import numpy as np

SUMMARY_KEYS = ("drag_N", "drag_stderr_N", "lift_N", "force_N", "moment_Nm", "heat_W", "hits", "species_drag_N",
                "max_rel_speed_change")


def assert_same_results(a, b, field: bool = False):
    """Every summary number, the batch drags, the per-triangle forces and hit rates and the drag profile of the
    DsmcResults a and b are equal in every bit (and the flow field's density, with field=True)."""
    da, db = a.to_dict(), b.to_dict()
    for key in SUMMARY_KEYS:
        assert da[key] == db[key], key
    assert np.array_equal(a.batch_drag_N, b.batch_drag_N)
    assert np.array_equal(a.surface.force, b.surface.force)
    assert np.array_equal(a.surface.hit_rate, b.surface.hit_rate)
    assert np.array_equal(a.profile.drag_N, b.profile.drag_N)
    if field:
        assert np.array_equal(a.field.number_density, b.field.number_density)
