"""Censoring-aware statistics of sampled lifetimes: percentiles with a distribution-free order-statistic interval
and the probability that one design outlives another."""

from __future__ import annotations

import numpy as np


def percentile_interval(n: int, q: float, confidence: float = 0.95) -> tuple[int, int, int]:
    """0-based order-statistic indices (point, low, high) of the q-quantile of n samples: the point is the
    inverse-CDF sample quantile X_(ceil(q n)); [X_(l), X_(u)] with l, u from Binomial(n, q) covers the true
    quantile with probability >= `confidence` for independent samples (distribution-free). For scrambled Sobol'
    points the error is smaller than for independent ones, so the interval is conservative there."""
    from scipy.stats import binom

    a = 1.0 - confidence
    point = max(int(np.ceil(q * n)), 1) - 1
    lo = max(int(binom.ppf(a / 2.0, n, q)), 1) - 1
    hi = min(int(binom.ppf(1.0 - a / 2.0, n, q)) + 1, n) - 1
    return point, lo, hi


def censored_percentiles(values, censored, qs=(0.05, 0.5, 0.95), confidence: float = 0.95) -> list[dict]:
    """[{q, value, low, high, censored, low_censored, high_censored}] of samples `values` where `censored` marks
    the ones that outlived the horizon (their value is the horizon, a lower bound). A percentile that falls among
    the censored samples is only known to exceed the horizon: value None, censored True (tables write
    `> horizon`); so is either end of its interval."""
    v = np.asarray(values, float)
    c = np.asarray(censored, bool)
    order = np.where(c, np.inf, v)
    s = np.sort(order)
    n = len(s)
    out = []
    for q in qs:
        p, lo, hi = percentile_interval(n, q, confidence)
        row = {"q": float(q)}
        for key, i in (("value", p), ("low", lo), ("high", hi)):
            cens = not np.isfinite(s[i])
            row[key] = None if cens else float(s[i])
            row[("" if key == "value" else key + "_") + "censored"] = cens
        out.append(row)
    return out


def p_outlives(a, b) -> tuple[float, float]:
    """(P(A outlives B), its standard error) from paired samples of two designs' lifetimes (censored ones at the
    horizon: two censored lifetimes, like equal ones, count one half)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    w = (a > b) + 0.5 * (a == b)
    p = float(w.mean())
    return p, float(np.sqrt(max(p * (1.0 - p), 0.0) / len(w)))
