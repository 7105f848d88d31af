"""The decay's C_D A tables take their free streams from a per-process cache (vleo.orbit.msis.orbit_mean_cached,
issue 19): the numbers are those of a fresh MSIS evaluation, bit for bit, and a second body reuses the first
body's free streams instead of calling pymsis again."""

import numpy as np

from vleo.orbit import clear_cache, decay, msis


class _TemperatureCdA:
    """A drag model that depends on the free stream (so the decay tabulates it): C_D A grows with T."""

    varies = True

    def __init__(self, scale):
        self.scale = scale

    def cda_m2(self, atm):
        return self.scale * (0.02 + 1e-5 * atm.temperature_K + 1e-20 * sum(atm.number_density_m3.values()))


def _run(model):
    return decay(model, 4.0, 260.0, "moderate", "2025-01-01", inclination_deg=51.6)


def test_cached_free_streams_give_the_same_bits_and_save_msis_calls():
    a_model, b_model = _TemperatureCdA(1.0), _TemperatureCdA(1.3)
    clear_cache()
    fresh_b = _run(b_model)  # the second body alone: every free stream from pymsis
    clear_cache()
    n0 = msis.CALLS["pymsis"]
    _run(a_model)
    n1 = msis.CALLS["pymsis"]
    shared_b = _run(b_model)  # after another body: every C_D A row's free stream from the cache
    n2 = msis.CALLS["pymsis"]
    assert n1 - n0 > 0 and n2 == n1  # (it decays faster: its blocks and rows are the first body's)
    assert shared_b.lifetime_s == fresh_b.lifetime_s
    for name in ("t_s", "altitude_km", "density_kg_m3", "cda_m2", "temperature_K"):
        np.testing.assert_array_equal(getattr(shared_b, name), getattr(fresh_b, name))
    # the cached arrays cannot be changed by a caller
    (_, n, temp, *_), = list(msis._MEANS.values())[:1]
    assert not temp.flags.writeable and not n.flags.writeable
