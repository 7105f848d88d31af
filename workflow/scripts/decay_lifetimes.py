"""Adapter: DSMC results + meshes + the study free stream -> decay lifetimes, ranking and altitude figure."""

import vleo.study.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import time

from vleo.io import atomic_path, read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.study.adapter import setup
from vleo.study.decay import altitude_figure, decay_markdown, decay_study, ranking_markdown

log = setup(snakemake)
p, i, o = snakemake.params, snakemake.input, snakemake.output
d = p.decay
t0 = time.perf_counter()
rows = [(body, a, g, res, stl) for (body, a, g), res, stl in zip(p.cases, i.dsmc, i.meshes, strict=True)]
atm = Atmosphere.from_table(read_json(i.atmosphere))
df, results = decay_study(rows, atm, p.mass_kg, d["scenarios"], d["start_kms"], d["start_date"], d["reentry_km"],
                          d["inclination_deg"], eq4_altitude_km=p.eq4_altitude_km, panel=d["panel"])
with atomic_path(o.csv) as tmp:
    df.to_csv(tmp, index=False, float_format="%.9g")
with atomic_path(o.md) as tmp:
    tmp.write_text(decay_markdown(df))
with atomic_path(o.ranking) as tmp:
    tmp.write_text(ranking_markdown(df))
altitude_figure(df, results, o.png)
log.info("%d bodies x %d scenarios x %d start altitudes in %.1f s", len(rows), len(d["scenarios"]),
         len(d["start_kms"]), time.perf_counter() - t0)
