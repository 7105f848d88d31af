"""First-order and total Sobol indices with bootstrap confidence intervals (SALib `analyze.sobol`, Saltelli
2010 / Jansen estimators) of a model evaluated at `sample.saltelli_points`."""

from __future__ import annotations

import numpy as np

from vleo.uncertainty.sample import problem


def sobol_indices(names, y, n_resamples: int = 200, confidence: float = 0.95, seed: int = 0) -> list[dict]:
    """[{input, S1, S1_conf, ST, ST_conf}] (conf: half-width of the bootstrap interval at `confidence`) of the
    outputs y at the Saltelli points of `names`. A constant output has no variance to apportion: NaN indices."""
    from SALib.analyze import sobol as sobol_analyze

    y = np.asarray(y, float)
    if not np.all(np.isfinite(y)):
        raise ValueError("Sobol analysis of a non-finite output (censored lifetimes must be capped first)")
    if np.ptp(y) == 0.0:
        return [{"input": n, "S1": np.nan, "S1_conf": np.nan, "ST": np.nan, "ST_conf": np.nan} for n in names]
    res = sobol_analyze.analyze(problem(names), y, calc_second_order=False, num_resamples=int(n_resamples),
                                conf_level=float(confidence), seed=int(seed))
    return [{"input": n, "S1": float(res["S1"][i]), "S1_conf": float(res["S1_conf"][i]),
             "ST": float(res["ST"][i]), "ST_conf": float(res["ST_conf"][i])} for i, n in enumerate(names)]
