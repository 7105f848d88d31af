"""vleo.physics.erf: the error function without scipy, equal in every bit to scipy.special.erf (the DSMC's
injected flux and the wall's accommodation depend on these bits; same seed, same numbers)."""

import numpy as np
import pytest
import scipy.special

from vleo.physics.erf import erf


def _bits(a):
    return np.asarray(a, np.float64).view(np.int64)


def test_equal_bits_to_scipy_on_every_branch():
    rng = np.random.default_rng(20261215)
    x = np.concatenate([
        rng.uniform(-1.0, 1.0, 200_000),  # x T(x^2)/U(x^2)
        rng.uniform(1.0, 8.0, 200_000),  # 1 - exp(-x^2) P/Q
        rng.uniform(8.0, 30.0, 100_000),  # 1 - exp(-x^2) R/S, and exp underflow beyond ~26.6
        -rng.uniform(0.0, 30.0, 200_000),  # odd symmetry
        rng.normal(0.0, 1e-3, 50_000),  # the injection's nearly tangential faces
        10.0 ** rng.uniform(-320, 0, 50_000),  # subnormal to 1
        [0.0, -0.0, 1.0, -1.0, np.nextafter(1.0, 2.0), np.nextafter(1.0, 0.0), 8.0, np.nextafter(8.0, 0.0),
         26.5, 27.3, 1e300, np.inf, -np.inf],
    ])
    np.testing.assert_array_equal(_bits(erf(x)), _bits(scipy.special.erf(x)))


def test_nan_and_shapes():
    assert np.isnan(erf(np.nan))
    x = np.linspace(-3.0, 3.0, 24).reshape(2, 3, 4)[:, ::2]  # non-contiguous view, 3-d
    out = erf(x)
    assert out.shape == x.shape
    np.testing.assert_array_equal(_bits(out), _bits(scipy.special.erf(x)))
    scalar = erf(0.5)
    assert isinstance(scalar, np.floating) and scalar == scipy.special.erf(0.5)
    assert erf([0.1, 0.2]).shape == (2,)


@pytest.mark.parametrize("x, value", [(0.0, 0.0), (np.inf, 1.0), (-np.inf, -1.0)])
def test_limits(x, value):
    assert erf(x) == value
