"""Orbit-averaged NRLMSISE-00: vectorised, cached, converged in the sample count and grid."""

import numpy as np
import pymsis
import pytest

from vleo.orbit import ConstantCdA, MsisGrid, clear_cache, decay, msis
from vleo.orbit.solar import scenario


@pytest.fixture
def counted(monkeypatch):
    """Count pymsis.calculate calls and their sizes."""
    calls = []
    real = pymsis.calculate

    def wrapper(dates, *args, **kw):
        calls.append(np.size(dates))
        return real(dates, *args, **kw)

    monkeypatch.setattr(pymsis, "calculate", wrapper)
    clear_cache()
    yield calls
    clear_cache()


def test_pymsis_vectorised_and_cached(counted):
    res = decay(ConstantCdA(4 / 133.7), 4.0, 300.0, "high", "2025-01-01", inclination_deg=51.6)
    assert res.reentered
    assert len(counted) == res.n_blocks  # one call per 30-day block, none per step
    assert res.n_rhs > 20 * len(counted)
    assert min(counted) > 1000  # epochs x altitudes x orbit points in one call
    again = decay(ConstantCdA(4 / 133.7), 4.0, 300.0, "high", "2025-01-01", inclination_deg=51.6)
    assert len(counted) == res.n_blocks  # the second body reuses the cached tables
    assert again.lifetime_s == res.lifetime_s


def test_panel_model_tabulated_not_per_step(counted):
    from vleo.geometry.build import reference_body
    from vleo.orbit import SentmanMesh
    from vleo.walls import Surface

    mesh, _ = reference_body()
    model = SentmanMesh(mesh, Surface(0.95, 0.95))
    n_cda = [0]
    real = model.cda_m2

    class Counting:
        varies = True
        surface = model.surface

        def cda_m2(self, atm):
            n_cda[0] += 1
            return real(atm)

    res = decay(Counting(), 4.0, 300.0, "high", "2025-01-01")
    assert res.reentered
    assert n_cda[0] < res.n_rhs / 5  # C_D A on the coarse table only
    assert n_cda[0] % 10 == 0  # 10 altitude nodes (120..300 km every 20 km) per tabulated epoch


@pytest.mark.parametrize("inclination", [0.0, 51.6, 97.4])
def test_orbit_average_sample_convergence(inclination):
    """The default 8 x 8 orbit points against 24 x 32 (converged to ~1e-5): within 0.2 % at 150-400 km, low and
    high activity (measured: 8.5e-5 at 0 deg, 3.6e-4 at 51.6 deg, 1.7e-3 at 97.4 deg; 6 x 8 gives 3.8e-3 at
    97.4 deg, 2 x 4 up to 18 %)."""
    ep = np.array(["2025-03-01", "2025-09-15"], dtype="datetime64[s]")
    alts = np.array([150.0, 250.0, 350.0, 400.0])
    worst, coarse = 0.0, 0.0
    for name in ("low", "high"):
        s = scenario(name)
        ref = msis.orbit_mean(ep, alts, s, inclination, (24, 32))[0]
        worst = max(worst, np.abs(msis.orbit_mean(ep, alts, s, inclination, (8, 8))[0] / ref - 1).max())
        coarse = max(coarse, np.abs(msis.orbit_mean(ep, alts, s, inclination, (2, 4))[0] / ref - 1).max())
    assert worst < 2e-3
    if inclination > 0:
        assert coarse > 5 * worst


def test_orbit_samples_geometry():
    lat, lon, ut = msis.orbit_samples(51.6, 6, 8)
    assert lat.shape == lon.shape == ut.shape == (48,)
    assert msis.DEFAULT_GRID.samples == (8, 8)
    assert np.abs(lat).max() <= 51.6 + 1e-9
    local_time = (ut / 3600 + lon / 15) % 24  # of each column's first point
    # each orbit point's local times over the columns are evenly spaced (a full local-time average)
    for j in range(6):
        lt = np.sort(local_time[j * 8:(j + 1) * 8])
        np.testing.assert_allclose(np.diff(lt), 3.0, atol=1e-9)
    lat0, _, _ = msis.orbit_samples(0.0, 6, 8)
    assert lat0.shape == (8,) and np.all(lat0 == 0)


def test_grid_convergence_lifetime():
    """Default MsisGrid (2 km table, MSIS every 10 km and 10 days) against one 2x finer in every step:
    lifetime within 0.1 % (measured 6.5e-4 at 300 km, moderate, from an equinox; the epoch step dominates)."""
    model = ConstantCdA(4 / 133.7)
    fine = decay(model, 4.0, 300.0, "moderate", "2025-03-01", grid=MsisGrid(1.0, 5.0, 5.0)).lifetime_s
    default = decay(model, 4.0, 300.0, "moderate", "2025-03-01").lifetime_s
    assert default == pytest.approx(fine, rel=1e-3)
