"""Adapter: meshes + atmosphere + DSMC moment checks -> results/tables/stability.{csv,md}, the DSMC check
and roll-orientation tables, the C_m(chi) curves and figure."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import time

from vleo.io import atomic_path, read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.plots.stability import plot_cm_families
from vleo.runtime.adapter import setup
from vleo.study.stability_table import BodyCase, markdown, roll_table, stability_table

log = setup(snakemake)
t0 = time.perf_counter()
p, i, o = snakemake.params, snakemake.input, snakemake.output
cfg = dict(p.stability)
cases = [BodyCase(b, float(s)) for b, s in p.cases]
bodies = list(dict.fromkeys(c.body for c in cases))
meshes = dict(zip(bodies, i.meshes, strict=True))
metas = {b: read_json(m) for b, m in zip(bodies, i.metas, strict=True)}
atm = Atmosphere.from_table(read_json(i.atmosphere))
dsmc = {(b, float(s), float(a)): read_json(path) for (b, s, a), path in zip(p.dsmc, i.dsmc, strict=True)}
table, curves, dsmc_df = stability_table(cases, meshes, metas, atm, cfg, p.mass_kg, p.altitude_km,
                                         p.wall_temperature_K, dsmc, masses=p.masses)
roll = roll_table(cases, meshes, metas, atm, cfg, p.mass_kg, p.altitude_km, p.wall_temperature_K, masses=p.masses)
cg = cfg["cg"]
cg_text = f"point {list(cg)} m" if isinstance(cg, (list, tuple)) else (
    "volume centroid of a uniform body" if float(cg) == 0 else f"volume centroid {float(cg):+g} % L along x")
for frame, path in ((table, o.csv), (dsmc_df, o.dsmc), (roll, o.roll), (curves, o.curves)):
    with atomic_path(path) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.10g")
with atomic_path(o.md) as tmp, open(tmp, "w") as fh:
    fh.write(markdown(table, dsmc_df, roll, cg_text))
plot_cm_families(curves, table, o.png, f"C_m(chi) about the CG ({cg_text})")
for w in table.loc[table["warnings"] != "", "warnings"]:
    log.warning("%s", w)
log.info("%d rows, %d stable, %d DSMC checks (max |z| %.2f), %.1f s", len(table), int(table["stable"].sum()),
         len(dsmc_df), float(dsmc_df["max_abs_z"].max()) if len(dsmc_df) else float("nan"),
         time.perf_counter() - t0)
