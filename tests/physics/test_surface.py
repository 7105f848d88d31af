import numpy as np
import pytest

from vleo.errors import VleoInputError
from vleo.physics.surface import momentum_accommodation
from vleo.walls import Surface

GAMMAS = np.linspace(0.05, 1.0, 20)
S, TW_TI = 7.35, 300.0 / 1056.6


def _sig(a, g, gamma=GAMMAS):
    return momentum_accommodation(a, g, gamma, np.sqrt(1 - gamma**2), S, TW_TI)


def test_full_accommodation_gives_unity():
    sigma, sigma_p = _sig(1.0, 1.0)
    np.testing.assert_allclose(sigma, 1.0, atol=1e-12)
    np.testing.assert_allclose(sigma_p, 1.0, atol=1e-12)


def test_specular_limit_gives_zero():
    sigma, sigma_p = _sig(0.0, 0.0)
    np.testing.assert_allclose(sigma, 0.0, atol=1e-12)
    np.testing.assert_allclose(sigma_p, 0.0, atol=1e-12)


def test_tangential_is_g_when_fully_diffuse_or_energy_kept():
    # alpha_T = 0 keeps |I_r| = |I_i|, so sigma = g exactly.
    for g in (0.0, 0.3, 0.8):
        np.testing.assert_allclose(_sig(0.0, g)[0], g, atol=1e-12)


def test_monotone_in_energy_accommodation():
    # More energy accommodation -> less reflected momentum -> both coefficients grow (den p_i - p_w > 0).
    values = np.linspace(0.0, 1.0, 11)
    for g in (0.0, 0.5, 0.9):
        rows = [_sig(a, g) for a in values]
        assert np.all(np.diff([r[0] for r in rows], axis=0) >= -1e-12)
        assert np.all(np.diff([r[1] for r in rows], axis=0) >= -1e-12)


def test_sigma_monotone_in_g_and_bounded():
    values = np.linspace(0.0, 1.0, 11)
    sig = np.array([_sig(0.9, g)[0] for g in values])
    assert np.all(np.diff(sig, axis=0) >= -1e-12)
    assert np.all((sig >= -1e-12) & (sig <= 1 + 1e-12))


def test_sigma_prime_above_one_for_lossy_specular():
    # Appendix B's specular part scales p_i by |I_r|/|I_i| < 1: at grazing incidence that removes more
    # normal momentum than diffuse re-emission, so sigma' > 1 there and falls with g (a property of the model).
    sig_p = np.array([_sig(0.9, g, np.array([0.1]))[1][0] for g in (0.0, 0.5, 1.0)])
    assert sig_p[0] > 1.0 and np.all(np.diff(sig_p) < 0)


@pytest.mark.parametrize("bad", [dict(alpha_t=1.2, g=0.5), dict(alpha_t=0.5, g=-0.1), dict(alpha_t=float("nan"), g=0.5)])
def test_surface_validation_names_value(bad):
    name, value = [(k, v) for k, v in bad.items() if not 0 <= v <= 1 or v != v][0]
    with pytest.raises(VleoInputError, match=name):
        Surface(**bad)
    with pytest.raises(VleoInputError, match=str(value)):
        Surface(**bad)
