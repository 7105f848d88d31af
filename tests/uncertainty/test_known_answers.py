"""vleo.uncertainty where the answer is known: percentiles through a monotone model, Sobol indices of an input
that does not enter and of a linear model, P(A outlives B) against its closed form, censored percentiles."""
import numpy as np
import pytest
from scipy.stats import norm

from vleo.uncertainty.inputs import from_config
from vleo.uncertainty.propagate import LifetimeModel
from vleo.uncertainty.sample import saltelli_points, sobol_points
from vleo.uncertainty.sobol import sobol_indices
from vleo.uncertainty.stats import censored_percentiles, p_outlives, percentile_interval

ONLY_DENSITY = {"alpha_t": {"half_width": 0}, "g": {"half_width": 0}, "f107": {"low": 140, "high": 140},
                "mass": {"rel_sigma": 0}, "start_km": {"half_width_km": 0}, "density_scale": {"sigma_ln": 0.15},
                "attitude_deg": {"sigma_deg": 0}}


def _toy_model(horizon_d=1e9):
    """A frozen-atmosphere lifetime with G linear in altitude and no accommodation dependence."""
    h = np.linspace(120.0, 400.0, 1121)
    return LifetimeModel([(140.0, h, 1e4 * (h - 120.0))], lambda a, g: np.ones(np.shape(a)), horizon_d)


def test_percentiles_map_exactly_through_a_monotone_model():
    inputs = from_config(ONLY_DENSITY)
    assert inputs.names == ("density_scale",)
    n = 1024
    u = sobol_points(n, 1, seed=3)
    v = inputs.values(u, 0.95, 0.95, 4.0, 350.0)
    t, cens = _toy_model().lifetime_d(v)
    assert not cens.any()
    nominal = 4.0 * 1e4 * 230.0 / 86400.0  # T = m G(h0) / s, s = 1
    pt = censored_percentiles(t, cens, (0.05, 0.5, 0.95))
    s_sorted = np.sort(v["density_scale"])
    for q, p_t in zip((0.05, 0.5, 0.95), pt, strict=True):
        # T decreasing in s: T's k-th smallest sample is T at s's k-th largest, so the sample quantile maps
        k = percentile_interval(n, q)[0]
        assert p_t["value"] == pytest.approx(nominal / s_sorted[n - 1 - k], rel=1e-12)
        # ... and the exact quantile of the distribution lies within the stated interval
        exact = nominal / np.exp(0.15 * norm.ppf(1.0 - q))
        assert p_t["low"] <= exact <= p_t["high"], (q, p_t, exact)
        assert p_t["high"] / p_t["low"] < 1.1  # the interval says something at n = 1024


def test_input_that_does_not_enter_has_zero_indices():
    names = ["x1", "x2", "x3"]
    u = saltelli_points(names, 512, seed=1)
    y = np.exp(u[:, 0]) + 3.0 * u[:, 1] ** 2  # x3 absent
    ind = {r["input"]: r for r in sobol_indices(names, y, n_resamples=200, seed=1)}
    assert abs(ind["x3"]["S1"]) <= ind["x3"]["S1_conf"] + 1e-12
    assert abs(ind["x3"]["ST"]) <= ind["x3"]["ST_conf"] + 1e-12
    assert ind["x2"]["ST"] > 0.5  # the check above is not vacuous: the others carry the variance


def test_linear_model_analytic_indices():
    a, b = 1.0, 2.0
    names = ["x1", "x2"]
    u = saltelli_points(names, 2048, seed=2)
    y = a * u[:, 0] + b * u[:, 1]  # independent uniforms: S1_i = ST_i = c_i^2 / (a^2 + b^2)
    ind = {r["input"]: r for r in sobol_indices(names, y, n_resamples=300, seed=2)}
    for name, c in (("x1", a), ("x2", b)):
        exact = c**2 / (a**2 + b**2)
        assert abs(ind[name]["S1"] - exact) <= ind[name]["S1_conf"], (name, ind[name], exact)
        assert abs(ind[name]["ST"] - exact) <= ind[name]["ST_conf"], (name, ind[name], exact)


@pytest.mark.parametrize("seed", [0, 7])
def test_same_seed_same_intervals(seed):
    """The bootstrap intervals follow the seed, 0 included (SALib leaves a zero seed unseeded)."""
    names = ["x1", "x2"]
    u = saltelli_points(names, 256, seed=3)
    y = u[:, 0] + 2.0 * u[:, 1] ** 2
    first, second = (sobol_indices(names, y, n_resamples=50, seed=seed) for _ in range(2))
    assert first == second
    other = sobol_indices(names, y, n_resamples=50, seed=seed + 1)
    assert [r["S1_conf"] for r in other] != [r["S1_conf"] for r in first]  # the seed is used


def test_p_outlives_matches_its_closed_form():
    """A's lifetime lognormal about 100 d (density scale), B's fixed at 110 d: P(A > B) = Phi(-ln 1.1 / 0.15)."""
    inputs = from_config(ONLY_DENSITY)
    u = sobol_points(4096, 1, seed=5)
    v = inputs.values(u, 0.95, 0.95, 4.0, 350.0)
    a = 100.0 / v["density_scale"]
    b = np.full_like(a, 110.0)
    p, se = p_outlives(a, b)
    exact = norm.cdf(-np.log(1.1) / 0.15)
    assert abs(p - exact) < 3 * se and 0.1 < exact < 0.4
    assert p_outlives(b, a)[0] == pytest.approx(1.0 - p)
    assert p_outlives(a, a)[0] == 0.5  # equal (or both censored) lifetimes split


def test_censored_percentiles_report_beyond_horizon():
    n = 1000
    horizon = 0.7
    x = (np.arange(n) + 0.5) / n
    cens = x >= horizon
    t = np.where(cens, horizon, x)
    p5, p50, p95 = censored_percentiles(t, cens)
    assert p5["value"] == pytest.approx(0.05, abs=1e-3) and not p5["censored"]
    assert p50["value"] == pytest.approx(0.5, abs=1e-3) and not p50["censored"]
    assert p95["censored"] and p95["value"] is None and p95["high_censored"]


def test_censoring_in_the_lifetime_model():
    inputs = from_config(ONLY_DENSITY)
    v = inputs.values(sobol_points(256, 1), 0.95, 0.95, 4.0, 350.0)
    horizon = 4.0 * 1e4 * 230.0 / 86400.0  # the nominal lifetime: about half the samples outlive it
    t, cens = _toy_model(horizon).lifetime_d(v)
    assert 0.3 < cens.mean() < 0.7 and np.all(t[cens] == horizon) and np.all(t[~cens] < horizon)
    assert np.isfinite(t).all()


def test_order_statistic_interval_covers_the_true_quantile():
    """Independent uniforms, n = 200: the stated 95 % interval of P5, P50 and P95 holds the true quantile in
    at least 93 % of 2000 repetitions (binomial error of the count ~0.5 %), and not in every one (it is not
    the whole range)."""
    rng = np.random.default_rng(7)
    n, reps = 200, 2000
    x = np.sort(rng.random((reps, n)), axis=1)
    for q in (0.05, 0.5, 0.95):
        _, lo, hi = percentile_interval(n, q, 0.95)
        cover = np.mean((x[:, lo] <= q) & (q <= x[:, hi]))
        assert 0.93 <= cover < 1.0, (q, cover)
