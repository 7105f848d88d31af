"""Shape volumes (Appendix C): exact integrals, gradients, closed forms, the paper's quadratures."""

import numpy as np
import pytest
from scipy.integrate import quad

from vleo.design.volume import (
    cut_cross_section,
    paper_volume,
    projected_area,
    shape_volume,
    volume_cut,
    volume_revolved,
    volume_square,
)
from vleo.errors import VleoInputError

L = 0.5


def _profile(seed=3, n=12, unique_max=True):
    rng = np.random.default_rng(seed)
    x = np.sort(np.r_[0.0, rng.uniform(0, L, n - 2), L])
    f = np.sort(rng.uniform(0.0, 0.06, n))
    f[4] = f[3] + 1e-7                                   # a nearly flat section (the Gauss-Legendre branch)
    if unique_max:
        f[-2] = f[-1] - 1e-5
    return x, f


def _quad(fun, x):
    return quad(fun, 0.0, L, points=x[1:-1], limit=400, epsabs=1e-15, epsrel=1e-13)[0]


def test_closed_forms():
    r = 0.05
    x = np.linspace(0, L, 7)
    assert volume_revolved(x, np.full(7, r))[0] == pytest.approx(np.pi * r * r * L, rel=1e-14)
    assert volume_revolved(x, r * x / L)[0] == pytest.approx(np.pi * r * r * L / 3, rel=1e-14)  # cone
    assert volume_square(x, np.full(7, r), r)[0] == pytest.approx(4 * r * r * L, rel=1e-14)  # box
    assert volume_cut(x, np.full(7, r), r)[0] == pytest.approx(np.pi * r * r * L, rel=1e-13)  # cylinder
    assert volume_cut(x, np.zeros(7), r)[0] == pytest.approx(0.0, abs=1e-18)
    assert cut_cross_section(r, r) == pytest.approx(np.pi * r * r, rel=1e-15)
    assert cut_cross_section(0.5 * r, r) == pytest.approx(r * r * (np.pi / 3 + np.sqrt(3) / 2), rel=1e-14)


def test_exact_against_adaptive_quadrature():
    x, f = _profile()
    fi = lambda t: np.interp(t, x, f)  # noqa: E731
    r = f.max()
    assert volume_revolved(x, f)[0] == pytest.approx(np.pi * _quad(lambda t: fi(t) ** 2, x), rel=1e-12)
    assert volume_square(x, f, r)[0] == pytest.approx(4 * r * _quad(fi, x), rel=1e-12)
    assert volume_cut(x, f, r)[0] == pytest.approx(_quad(lambda t: cut_cross_section(fi(t), r), x), rel=1e-11)


@pytest.mark.parametrize("shape", ["a", "b", "c"])
def test_gradients_match_finite_differences(shape):
    x, f = _profile(unique_max=True)
    V, g = shape_volume(shape, x, f)
    h = 1e-8
    fd = np.array([(shape_volume(shape, x, f + e)[0] - shape_volume(shape, x, f - e)[0]) / (2 * h)
                   for e in np.eye(f.size) * h])
    np.testing.assert_allclose(g, fd, rtol=1e-5, atol=1e-6 * np.abs(g).max())


def test_cut_radius_derivative():
    x, f = _profile()
    r, h = 0.07, 1e-8
    _, _, g_r = volume_cut(x, f, r)
    fd = (volume_cut(x, f, r + h)[0] - volume_cut(x, f, r - h)[0]) / (2 * h)
    assert g_r == pytest.approx(fd, rel=1e-6)


def test_paper_quadratures():
    """(a) 2-point Gauss and (b) trapezoid are exact for linear sections; (c) midpoint is not."""
    x, f = _profile(unique_max=False)
    for shape in "ab":
        assert paper_volume(shape, x, f) == pytest.approx(shape_volume(shape, x, f)[0], rel=1e-13)
    exact, mid = shape_volume("c", x, f)[0], paper_volume("c", x, f)
    assert mid != pytest.approx(exact, rel=1e-6)
    assert abs(mid / exact - 1) < 0.01                   # but close for these section lengths


def test_projected_area_and_bad_input():
    assert projected_area("a", 0.05) == pytest.approx(np.pi * 0.0025)
    assert projected_area("b", 0.05) == pytest.approx(0.01)
    assert projected_area("c", 0.05) == projected_area("a", 0.05)
    with pytest.raises(VleoInputError, match="shape"):
        projected_area("d", 0.05)
    with pytest.raises(VleoInputError):
        shape_volume("a", [0, 1], [1, 2, 3])
