"""Quasi-Monte Carlo points on the unit cube: scrambled Sobol' points (scipy.stats.qmc) for the percentiles and
Saltelli's scheme (SALib, from scrambled Sobol' points) for the Sobol indices."""

from __future__ import annotations

import numpy as np

from vleo.errors import VleoInputError


def _power_of_two(name: str, n: int) -> int:
    n = int(n)
    if n < 2 or n & (n - 1):
        raise VleoInputError(f"{name} must be a power of 2 >= 2 (Sobol' points balance only then), got {n!r}")
    return n


def sobol_points(n: int, d: int, seed: int = 0) -> np.ndarray:
    """n scrambled Sobol' points in (0, 1)^d (n a power of 2); reproducible from `seed`."""
    from scipy.stats import qmc

    n = _power_of_two("uncertainty.n_samples", n)
    pts = qmc.Sobol(d, scramble=True, seed=seed).random_base2(int(np.log2(n)))
    return np.clip(pts, 0.5 / n**2, 1.0 - 0.5 / n**2)  # a ppf of 0 or 1 would be infinite


def problem(names) -> dict:
    """SALib's problem dict on the unit cube (the inputs' maps act on u)."""
    return {"num_vars": len(names), "names": list(names), "bounds": [[0.0, 1.0]] * len(names)}


def saltelli_points(names, n_base: int, seed: int = 0) -> np.ndarray:
    """Saltelli's first- and total-order design on (0, 1)^d, n_base * (d + 2) points (SALib
    `sample.sobol.sample`, calc_second_order=False)."""
    from SALib.sample import sobol as sobol_sample

    n_base = _power_of_two("uncertainty.n_sobol", n_base)
    pts = sobol_sample.sample(problem(names), n_base, calc_second_order=False, scramble=True, seed=seed)
    return np.clip(pts, 0.5 / n_base**2, 1.0 - 0.5 / n_base**2)
