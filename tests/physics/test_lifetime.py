import numpy as np
import pytest

from vleo.errors import VleoInputError
from vleo.physics.lifetime import VALLADO_EXPONENTIAL, ballistic_coefficient, exponential_density, lifetime_days


def test_paper_reference_lifetime():
    assert lifetime_days(133.7, 350.0) == pytest.approx(167.1, abs=0.2)


def test_lifetime_linear_in_beta():
    assert lifetime_days(2 * 133.7) == pytest.approx(2 * lifetime_days(133.7), rel=1e-12)


def test_ballistic_coefficient_definition():
    assert ballistic_coefficient(4.0, 3.81, 7.9e-3) == pytest.approx(4.0 / (3.81 * 7.9e-3))
    with pytest.raises(VleoInputError):
        ballistic_coefficient(4.0, -1.0, 7.9e-3)


def test_table_is_continuous_enough_and_covers_range():
    # each row's exponential evaluated at the next base lies within 15 % of the next row's density
    for (h0, r0, H), (h1, r1, _) in zip(VALLADO_EXPONENTIAL[9:-1], VALLADO_EXPONENTIAL[10:]):
        assert r0 * np.exp(-(h1 - h0) / H) == pytest.approx(r1, rel=0.15)
    assert exponential_density(100.0)[0] == pytest.approx(5.297e-7)
    assert exponential_density(1000.0)[0] == pytest.approx(3.019e-15)
    assert lifetime_days(100.0, 500.0) > lifetime_days(100.0, 400.0) > lifetime_days(100.0, 300.0)


@pytest.mark.parametrize("alt", [50.0, 1200.0])
def test_altitude_outside_table_named(alt):
    with pytest.raises(VleoInputError, match=str(alt)):
        lifetime_days(133.7, alt)


def test_negative_beta_named():
    with pytest.raises(VleoInputError, match="-3"):
        lifetime_days(-3.0)
