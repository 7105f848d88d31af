"""Lifetimes as distributions (issue 40, docs/uncertainty.md): uncertain inputs with cited default ranges
(`inputs`), quasi-Monte Carlo samples (`sample`), their propagation through the noise-free panel model and the
decay (`propagate`), Sobol sensitivity indices (`sobol`) and censoring-aware percentiles and rankings (`stats`).
The countermeasures budget (propellant, power; issue 38) is not built yet, so only lifetimes are propagated."""

from vleo.uncertainty.inputs import DEFAULT_INPUTS, INPUT_NAMES, Inputs, from_config
from vleo.uncertainty.stats import censored_percentiles, p_outlives

__all__ = ["DEFAULT_INPUTS", "INPUT_NAMES", "Inputs", "censored_percentiles", "from_config", "p_outlives"]
