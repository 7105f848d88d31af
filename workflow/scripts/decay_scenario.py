"""Adapter: DSMC results + decay panels (or meshes) + the study free stream -> one scenario's decay rows and
altitude curves."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import time

from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import setup
from vleo.study.decay_lifetimes import decay_models, read_panels, scenario_rows, write_scenario

log = setup(snakemake)
p, i, o, w = snakemake.params, snakemake.input, snakemake.output, snakemake.wildcards
d = p.decay
t0 = time.perf_counter()
rows = [(body, a, g, res, stl) for (body, a, g), res, stl in zip(p.cases, i.dsmc, i.meshes, strict=True)]
atm = Atmosphere.from_table(read_json(i.atmosphere))
panels = read_panels(i.panels[0]) if i.panels else None
models = decay_models(rows, atm, d["panel"], panels)
out, results = scenario_rows(models, p.mass_kg, w.scenario, d["start_kms"], d["start_date"], d["reentry_km"],
                             d["inclination_deg"], eq4_altitude_km=p.eq4_altitude_km, masses=p.masses)
write_scenario(out, results, o.rows, o.curves)
log.info("%d bodies x %d start altitudes, scenario %s, in %.1f s", len(rows), len(d["start_kms"]), w.scenario,
         time.perf_counter() - t0)
