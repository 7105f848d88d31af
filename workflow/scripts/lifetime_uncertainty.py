"""Adapter: DSMC results + decay panels (or meshes) + the study free stream + the decay table -> lifetime
distributions, rankings as probabilities and Sobol indices (tables and figures)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import time

import pandas as pd

from vleo.io import atomic_path, read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.plots.uncertainty import plot_lifetime_distributions, plot_sobol
from vleo.runtime.adapter import setup
from vleo.study.decay_lifetimes import decay_models, read_panels
from vleo.study.lifetime_uncertainty import (
    distribution_curves,
    sensitivity_markdown,
    uncertainty_markdown,
    uncertainty_study,
)
from vleo.uncertainty.inputs import from_config

log = setup(snakemake)
p, i, o = snakemake.params, snakemake.input, snakemake.output
u = p.uncertainty
t0 = time.perf_counter()
inputs = from_config(u["inputs"])
rows = [(body, a, g, res, stl) for (body, a, g), res, stl in zip(p.cases, i.dsmc, i.meshes, strict=True)]
atm = Atmosphere.from_table(read_json(i.atmosphere))
panels = read_panels(i.panels[0]) if i.panels else None
models = decay_models(rows, atm, p.panel, panels)
df, sens, samples = uncertainty_study(
    models, inputs, atm, mass_kg=p.mass_kg, start_km=p.start_km, start_date=p.start_date,
    inclination_deg=p.inclination_deg, reentry_km=p.reentry_km, decay_df=pd.read_csv(i.decay), masses=p.masses,
    n_samples=u["n_samples"], n_sobol=u["n_sobol"], n_bootstrap=u["n_bootstrap"], confidence=u["confidence"],
    n_f107=u["n_f107"], seed=u["seed"], wall_temperature_K=p.wall_temperature_K,
    meshes={body: stl for (body, _a, _g, _res, stl) in rows})
with atomic_path(o.csv) as tmp:
    df.to_csv(tmp, index=False, float_format="%.9g")
with atomic_path(o.md) as tmp:
    tmp.write_text(uncertainty_markdown(df, inputs))
with atomic_path(o.sens_csv) as tmp:
    sens.to_csv(tmp, index=False, float_format="%.9g")
with atomic_path(o.sens_md) as tmp:
    tmp.write_text(sensitivity_markdown(sens))
horizon_d = float(df["horizon_d"].iloc[0])
plot_lifetime_distributions(distribution_curves(df, samples), horizon_d, o.dist_png,
                            f"lifetime from {p.start_km:g} km under uncertain inputs ({len(df)} bodies)")
plot_sobol(sens, o.sobol_png, "Sobol indices of ln lifetime per design")
log.info("%d bodies x %d samples (+ %d for Sobol) in %.1f s", len(df), u["n_samples"],
         u["n_sobol"] * (len(inputs.names) + 2), time.perf_counter() - t0)
