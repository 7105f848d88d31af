"""Adapter: panel model vs DSMC per species on one appendage configuration -> CSV + Markdown."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.geometry.mesh_io import read_dsmc_mesh
from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import rule_threads, setup
from vleo.study.appendage_study import species_rows, write_species_table
from vleo.walls import Surface

log = setup(snakemake, numba=True)
p, out = snakemake.params, snakemake.output
sp = p.species
meta = read_json(snakemake.input.meta)
s = float(sp["surface"])
rows = species_rows(read_dsmc_mesh(snakemake.input.mesh), Atmosphere.from_table(read_json(snakemake.input.atmosphere)),
                    Surface(s, s, p.wall_temperature_K), sp["species"], int(p.particles), int(p.seed),
                    int(p.batches), rule_threads(snakemake), float(meta["a_ref_m2"]))
write_species_table(rows, f"{sp['config']}-c{sp['cant_deg']}", out.csv, out.md,
                    f"Panel model vs DSMC per species: {sp['config']}, cant {sp['cant_deg']}°, α_T = g = {s:.2f}")
for r in rows:
    log.info("%s (s = %.2f): DSMC %.5g N, panel %.5g N, diff %.2f %%, first hits vs panel %.2f %%", r["species"],
             r["speed_ratio"], r["drag_dsmc_N"], r["drag_panel_N"], r["panel_diff_pct"], r["first_hit_vs_panel_pct"])
