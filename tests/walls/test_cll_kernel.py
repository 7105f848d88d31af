"""CLL wall kernel (vleo.walls.cll_kernel.reflect_cll), hit by hit: each test is a physical fact of the kernel,
with a tolerance from its Monte-Carlo error (4 standard errors, or a KS p-value above 1e-3; fixed seeds)."""
import numpy as np
import pytest
from numba import njit
from scipy import stats

from vleo.physics.cll import cll_mean_normal_speed, cll_mean_tangential_velocity, tangential_energy_accommodation
from vleo.rng import stream_key
from vleo.walls.cll_kernel import reflect_cll
from vleo.walls.maxwell_kernel import reflect, tangent_basis

C_W = 560.0  # m/s: sqrt(2 k 300 K / m_O)
N = 200_000


@njit(cache=False)
def _reflect_many(v, n, alpha_n, sigma_t, c_w, seed):
    out = np.empty_like(v)
    for i in range(v.shape[0]):
        state = stream_key(seed, i)
        rx, ry, rz, state = reflect_cll(v[i, 0], v[i, 1], v[i, 2], n[i, 0], n[i, 1], n[i, 2],
                                        alpha_n, sigma_t, c_w, state)
        out[i, 0] = rx
        out[i, 1] = ry
        out[i, 2] = rz
    return out


@njit(cache=False)
def _frames(n):
    t1 = np.empty_like(n)
    t2 = np.empty_like(n)
    for i in range(n.shape[0]):
        a, b = tangent_basis(n[i, 0], n[i, 1], n[i, 2])
        for k in range(3):
            t1[i, k] = a[k]
            t2[i, k] = b[k]
    return t1, t2


def _random_normals(m, seed):
    z = np.random.default_rng(seed).normal(size=(m, 3))
    return z / np.linalg.norm(z, axis=1, keepdims=True)


def _split(out, n):
    """Normal speed and the two wall-frame tangential components of the re-emitted velocities."""
    t1, t2 = _frames(n)
    return (out * n).sum(1), (out * t1).sum(1), (out * t2).sum(1)


def _fixed(v_in, m=N, normal=(0.0, 0.0, 1.0)):
    return np.tile(np.asarray(v_in, float), (m, 1)), np.tile(np.asarray(normal, float), (m, 1))


def _maxwell_flux(m, c, normals, seed):
    """Velocities drawn from the flux-weighted (non-drifting) Maxwellian at thermal speed c arriving on
    walls of outward normals `normals`: normal speed c sqrt(-ln R) towards the wall, tangential N(0, c^2/2)."""
    rng = np.random.default_rng(seed)
    w = c * np.sqrt(-np.log(rng.random(m)))
    t1, t2 = _frames(normals)
    z = rng.normal(scale=c / np.sqrt(2.0), size=(m, 2))
    return -w[:, None] * normals + z[:, :1] * t1 + z[:, 1:] * t2, w, z


def _within(sample, expected, k=4.0):
    return abs(sample.mean() - expected) <= k * sample.std() / np.sqrt(sample.size)


# --- limits -------------------------------------------------------------------------------------------
@pytest.mark.parametrize("v_in", [(0.0, 0.0, -7500.0), (6000.0, -2000.0, -300.0), (1.0, 0.0, -1e-3)])
def test_full_accommodation_is_diffuse_at_wall_temperature(v_in):
    # alpha_n = sigma_t = 1: whatever arrives leaves with v_n ~ v exp(-v^2/c_w^2) (so (v_n/c_w)^2 ~ Exp(1))
    # and each tangential component ~ Normal(0, c_w^2/2)
    v, n = _fixed(v_in)
    vn, a1, a2 = _split(_reflect_many(v, n, 1.0, 1.0, C_W, 11), n)
    assert (vn > 0).all()
    assert stats.kstest((vn / C_W) ** 2, "expon").pvalue > 1e-3
    for a in (a1, a2):
        assert stats.kstest(a / C_W, "norm", args=(0.0, np.sqrt(0.5))).pvalue > 1e-3
    assert abs(np.corrcoef(vn, a1)[0, 1]) < 4 / np.sqrt(N)


def test_full_accommodation_forgets_the_incoming_velocity():
    # the same random numbers give the same re-emitted velocity whatever arrived (bit for bit) ...
    same = [_reflect_many(*_fixed(v_in, 1000), 1.0, 1.0, C_W, 3)
            for v_in in ((0.0, 0.0, -7500.0), (6000.0, -2000.0, -300.0))]
    assert np.array_equal(same[0], same[1])
    # ... and independent streams give the same law
    v1, n1 = _fixed((0.0, 0.0, -7500.0), 100_000)
    v2, n2 = _fixed((6000.0, -2000.0, -300.0), 100_000)
    o1, o2 = _reflect_many(v1, n1, 1.0, 1.0, C_W, 3), _reflect_many(v2, n2, 1.0, 1.0, C_W, 4)
    for k in range(3):
        assert stats.ks_2samp(o1[:, k], o2[:, k]).pvalue > 1e-3


@njit(cache=False)
def _maxwell_many(v, n, c_w, seed):
    out = np.empty_like(v)
    for i in range(v.shape[0]):
        state = stream_key(seed, i)
        rx, ry, rz, state = reflect(v[i, 0], v[i, 1], v[i, 2], n[i, 0], n[i, 1], n[i, 2], 1.0, 1.0, c_w, state)
        out[i, 0] = rx
        out[i, 1] = ry
        out[i, 2] = rz
    return out


def test_full_accommodation_is_the_maxwell_wall_at_full_accommodation():
    # PICLas' wall at g = alpha_T = 1 and CLL at alpha_n = sigma_t = 1 re-emit the same law
    n = _random_normals(100_000, 8)
    v = -4000.0 * n + np.cross(n, [0.3, 0.5, 0.8]) * 3000.0
    vn_c, a1_c, a2_c = _split(_reflect_many(v, n, 1.0, 1.0, C_W, 81), n)
    vn_m, a1_m, a2_m = _split(_maxwell_many(v, n, C_W, 82), n)
    for x, y in ((vn_c, vn_m), (a1_c, a1_m), (a2_c, a2_m)):
        assert stats.ks_2samp(x, y).pvalue > 1e-3


def test_zero_accommodation_is_specular():
    m = 100_000
    rng = np.random.default_rng(5)
    n = _random_normals(m, 6)
    v = rng.normal(scale=3000.0, size=(m, 3))
    vn = (v * n).sum(1)
    v = np.where(vn[:, None] < 0, v, v - 2 * vn[:, None] * n)  # arriving: v.n < 0
    out = _reflect_many(v, n, 0.0, 0.0, C_W, 1)
    spec = v - 2 * (v * n).sum(1)[:, None] * n
    rel = np.abs(out - spec).max(1) / np.linalg.norm(v, axis=1)
    assert rel.max() < 1e-12
    speed = np.linalg.norm(out, axis=1) / np.linalg.norm(v, axis=1)
    assert np.abs(speed - 1).max() < 1e-12


# --- the kernel's laws for a fixed incoming velocity -----------------------------------------------------
@pytest.mark.parametrize("alpha_n,w", [(0.2, 300.0), (0.5, 3000.0), (0.8, 7000.0)])
def test_normal_speed_is_the_bessel_kernel(alpha_n, w):
    # P(v'|w) = 2v'/(a c_w^2) exp(-(v'^2 + (1-a) w^2)/(a c_w^2)) I0(2 sqrt(1-a) w v'/(a c_w^2)):
    # the Rice law with nu = sqrt(1-a) w, sigma = c_w sqrt(a/2)
    v, n = _fixed((1200.0, 400.0, -w))
    vn, _, _ = _split(_reflect_many(v, n, alpha_n, 0.5, C_W, 21), n)
    sig = C_W * np.sqrt(alpha_n / 2)
    assert stats.kstest(vn, "rice", args=(np.sqrt(1 - alpha_n) * w / sig, 0.0, sig)).pvalue > 1e-3


@pytest.mark.parametrize("sigma_t", [0.1, 0.5, 0.9])
def test_tangential_components_are_shifted_gaussians(sigma_t):
    # along the incoming tangential direction: Normal((1 - sigma_t)|u_t|, alpha_t c_w^2/2); across: mean 0
    u_t = np.array([3000.0, -4000.0, 0.0])
    v, n = _fixed(u_t + [0.0, 0.0, -2000.0])
    out = _reflect_many(v, n, 0.5, sigma_t, C_W, 31)
    e1 = u_t / np.linalg.norm(u_t)
    e2 = np.cross([0.0, 0.0, 1.0], e1)
    sd = C_W * np.sqrt(tangential_energy_accommodation(sigma_t) / 2)
    along, across = out @ e1, out @ e2
    assert stats.kstest(along, "norm", args=((1 - sigma_t) * 5000.0, sd)).pvalue > 1e-3
    assert stats.kstest(across, "norm", args=(0.0, sd)).pvalue > 1e-3


@pytest.mark.parametrize("alpha_n,sigma_t", [(0.05, 0.3), (0.4, 0.7), (0.9, 0.95)])
@pytest.mark.parametrize("v_in", [(7000.0, 0.0, -1000.0), (200.0, 100.0, -7000.0), (500.0, 0.0, -50.0)])
def test_mean_reemitted_velocity_matches_panel_model(alpha_n, sigma_t, v_in):
    v, n = _fixed(v_in, 100_000)
    vn, a1, a2 = _split(_reflect_many(v, n, alpha_n, sigma_t, C_W, 41), n)
    assert _within(vn, float(cll_mean_normal_speed(-v_in[2], alpha_n, C_W)))
    t1, t2 = _frames(n[:1])
    ut = np.array(v_in, float) - v_in[2] * np.array([0.0, 0.0, 1.0])
    mean_t = cll_mean_tangential_velocity(ut, sigma_t)
    assert _within(a1, mean_t @ t1[0]) and _within(a2, mean_t @ t2[0])


# --- equilibrium, reciprocity, accommodation ----------------------------------------------------------------
@pytest.mark.parametrize("alpha_n,sigma_t", [(0.1, 0.2), (0.5, 0.5), (0.9, 0.3)])
def test_wall_maxwellian_is_preserved(alpha_n, sigma_t):
    # gas at T_w: the flux-weighted Maxwellian arriving leaves as the same flux-weighted Maxwellian
    n = _random_normals(N, 50)
    v, w, z = _maxwell_flux(N, C_W, n, 51)
    vn, a1, a2 = _split(_reflect_many(v, n, alpha_n, sigma_t, C_W, 52), n)
    assert (vn > 0).all()
    assert stats.kstest((vn / C_W) ** 2, "expon").pvalue > 1e-3
    assert _within(vn, C_W * np.sqrt(np.pi) / 2) and _within(vn**2, C_W**2)
    for a in (a1, a2):
        assert stats.kstest(a / C_W, "norm", args=(0.0, np.sqrt(0.5))).pvalue > 1e-3
        assert _within(a**2, C_W**2 / 2)


@pytest.mark.parametrize("alpha_n,sigma_t", [(0.2, 0.3), (0.7, 0.6)])
def test_reciprocity(alpha_n, sigma_t):
    # detailed balance at T_gas = T_w: the joint law of (incoming, outgoing) speeds is symmetric under
    # exchange, so E[w^2 v'] = E[w v'^2] and E[u^3 u'] = E[u u'^3] (each side alone is far from 0)
    n = _random_normals(N, 60)
    v, w, z = _maxwell_flux(N, C_W, n, 61)
    vn, a1, _ = _split(_reflect_many(v, n, alpha_n, sigma_t, C_W, 62), n)
    u = z[:, 0]
    assert _within((w**2 * vn - w * vn**2) / C_W**3, 0.0)
    assert _within((u**3 * a1 - u * a1**3) / C_W**4, 0.0)
    assert abs(np.mean(w**2 * vn)) / C_W**3 > 0.5  # the statistic is not trivially zero


@pytest.mark.parametrize("alpha_n,sigma_t", [(0.3, 0.4), (0.8, 0.9)])
@pytest.mark.parametrize("c_gas", [1500.0, 150.0])
def test_energy_accommodation_coefficients(alpha_n, sigma_t, c_gas):
    # flux-weighted Maxwellian at T != T_w: alpha = (E_i - E_r) / (E_i - E_w) of the normal energy flux is
    # alpha_n (E_w = c_w^2 per molecule) and of each tangential component alpha_t = sigma_t (2 - sigma_t)
    n = _random_normals(N, 70)
    v, w, z = _maxwell_flux(N, c_gas, n, 71)
    vn, a1, a2 = _split(_reflect_many(v, n, alpha_n, sigma_t, C_W, 72), n)
    e_i, e_w = c_gas**2, C_W**2  # <w^2> of the flux-weighted normal speed, and at T_w
    assert _within(vn**2, e_i + alpha_n * (e_w - e_i))
    a_t = tangential_energy_accommodation(sigma_t)
    for a in (a1, a2):
        assert _within(a**2, (e_i + a_t * (e_w - e_i)) / 2)
    # Lord's property: the re-emitted normal speeds are flux-weighted Maxwellian at c'^2 = e_i + alpha_n (e_w - e_i)
    c_out = np.sqrt(e_i + alpha_n * (e_w - e_i))
    assert stats.kstest((vn / c_out) ** 2, "expon").pvalue > 1e-3
