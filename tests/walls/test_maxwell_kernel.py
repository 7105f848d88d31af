"""PICLas wall model, hit by hit: energy rescaling and re-emission direction of the diffuse branch."""
import numpy as np
import pytest

from vleo.rng import stream_key
from vleo.walls.maxwell_kernel import reflect


def _hits(alpha_t, g, v_in, n_hits=20000, c_wall=500.0, seed=7):
    normal = np.array([0.0, 0.0, 1.0])
    out = np.empty((n_hits, 3))
    for i in range(n_hits):
        state = np.uint64(stream_key(seed, i))
        vx, vy, vz, _ = reflect(v_in[0], v_in[1], v_in[2], normal[0], normal[1], normal[2], g, alpha_t, c_wall, state)
        out[i] = vx, vy, vz
    return out, c_wall


@pytest.mark.parametrize("alpha_t", [0.3, 0.5, 0.9])
def test_diffuse_energy_is_accommodated_fraction(alpha_t):
    # E_new = E_old + alpha_T (E_w - E_old) per hit; the wall sample has <|w|^2> = 2 c_w^2
    # (Rayleigh tangential: c_w^2, flux-weighted normal: c_w^2), so <v_out^2> = (1 - a) v_in^2 + a 2 c_w^2.
    v_in = np.array([3000.0, 0.0, -6000.0])
    out, c_w = _hits(alpha_t, 1.0, v_in)
    v2 = (out**2).sum(axis=1)
    expected = (1 - alpha_t) * (v_in @ v_in) + alpha_t * 2 * c_w**2
    assert v2.mean() == pytest.approx(expected, abs=4 * v2.std() / np.sqrt(len(v2)))


def test_diffuse_direction_follows_cosine_law():
    out, _ = _hits(0.5, 1.0, np.array([3000.0, 0.0, -6000.0]))
    cos = out[:, 2] / np.linalg.norm(out, axis=1)
    assert (cos > 0).all()  # always away from the wall
    assert cos.mean() == pytest.approx(2.0 / 3.0, abs=4 * cos.std() / np.sqrt(len(cos)))


def test_diffuse_fraction_is_g():
    v_in = np.array([3000.0, 0.0, -6000.0])
    out, _ = _hits(1.0, 0.3, v_in)
    specular = np.all(np.isclose(out, [3000.0, 0.0, 6000.0]), axis=1)
    frac = 1.0 - specular.mean()
    assert frac == pytest.approx(0.3, abs=4 * np.sqrt(0.3 * 0.7 / len(out)))
