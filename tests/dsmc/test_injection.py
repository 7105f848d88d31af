"""Free-stream injection: the flux-weighted sampler's moments, flux-proportional allocation, and the
six-face injection against upstream-only injection for hydrogen (s ~ 1.9), whose thermal motion
reaches the body through the side and rear faces of the box."""

import numpy as np
import pytest
import trimesh
from numba import njit
from scipy.integrate import quad

from vleo.dsmc import run_dsmc
from vleo.dsmc.injection import allocate, sample_flux_normal
from vleo.geometry.flow_facts import projected_area
from vleo.physics.analytic import sphere_cd_diffuse
from vleo.physics.atmosphere import Atmosphere
from vleo.rng import stream_key
from vleo.walls import Surface


@njit  # not cached: it inlines package kernels, and numba would not notice their changes
def _draw(a, n, seed):
    out = np.empty(n)
    for i in range(n):
        x, _ = sample_flux_normal(a, stream_key(seed, i))
        out[i] = x
    return out


@pytest.mark.parametrize("a", [-3.0, -0.8, -0.2, 0.0, 0.3, 1.9, 7.4])
def test_flux_weighted_normal_sampler_moments(a):
    n = 200_000
    x = _draw(a, n, 7)
    assert x.min() > 0.0
    def pdf(t, k):  # density ~ x exp(-(x - a)^2) on x > 0
        return t**k * t * np.exp(-(t - a) ** 2)
    z = quad(pdf, 0, np.inf, args=(0,))[0]
    for k in (1, 2):
        exact = quad(pdf, 0, np.inf, args=(k,))[0] / z
        err = np.std(x**k) / np.sqrt(n)
        assert abs(np.mean(x**k) - exact) < 5 * err


def test_allocation_is_proportional_and_covers_every_group():
    flux = np.array([[10.0, 1e-30, 3.0], [0.0, 7.0, 5e-4]])
    alloc = allocate(flux, 1000)
    assert alloc.sum() == 1000
    assert alloc[1, 0] == 0 and (alloc[flux > 0] >= 1).all()  # no flux dropped, none invented
    share = alloc / alloc.sum()
    assert np.allclose(share[flux > 1], (flux / flux.sum())[flux > 1], atol=5e-3)


def test_six_face_injection_reproduces_hydrogen_sphere_drag_upstream_only_fails():
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.1)
    atm = Atmosphere.paper_350km().subset(["H"])
    surface = Surface(1.0, 1.0)
    s = float(atm.speed_ratios[0])
    assert 1.5 < s < 2.5
    exact = (sphere_cd_diffuse(s, surface.wall_temperature_K / atm.temperature_K)
             * atm.dynamic_pressure_Pa * projected_area(sphere, [1, 0, 0]))
    all_faces = run_dsmc(sphere, atm, surface, 400_000, seed=1, threads=1)
    upstream = run_dsmc(sphere, atm, surface, 400_000, seed=1, threads=1, inject_faces="upstream")
    # faceting of the 1280-triangle sphere is ~0.3 %; the statistical error ~0.1 %
    assert abs(all_faces.drag_N - exact) < 4 * all_faces.drag_stderr_N + 5e-3 * exact
    assert exact - upstream.drag_N > 20 * upstream.drag_stderr_N  # biased low...
    assert (exact - upstream.drag_N) / exact > 0.05  # ...by several per cent
