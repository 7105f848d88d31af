"""Adapter: panel model vs DSMC per species on one appendage configuration -> CSV + Markdown."""

import pandas as pd

from vleo.dsmc import load_mesh
from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.surface import Surface
from vleo.study.adapter import rule_threads, setup
from vleo.study.appendage_study import species_rows
from vleo.study.tables import write_table

log = setup(snakemake, numba=True)
p, out = snakemake.params, snakemake.output
sp = p.species
meta = read_json(snakemake.input.meta)
s = float(sp["surface"])
rows = species_rows(load_mesh(snakemake.input.mesh), Atmosphere.from_table(read_json(snakemake.input.atmosphere)),
                    Surface(s, s, p.wall_temperature_K), sp["species"], int(p.particles), int(p.seed),
                    int(p.batches), rule_threads(snakemake), float(meta["a_ref_m2"]))
df = pd.DataFrame(rows)
df.insert(0, "config", f"{sp['config']}-c{sp['cant_deg']}")
write_table(df, out.csv, out.md, f"Panel model vs DSMC per species: {sp['config']}, cant {sp['cant_deg']}°, "
            f"α_T = g = {s:.2f}",
            "Free stream of each species alone (its Table-3 density). panel_diff_pct = (DSMC − panel)/DSMC; "
            "first_hit_vs_panel_pct = DSMC first hits only / panel − 1 (the panel model's straight-line shadows "
            "against the DSMC's thermal ones); ± one standard error.")
for r in rows:
    log.info("%s (s = %.2f): DSMC %.5g N, panel %.5g N, diff %.2f %%, first hits vs panel %.2f %%", r["species"],
             r["speed_ratio"], r["drag_dsmc_N"], r["drag_panel_N"], r["panel_diff_pct"], r["first_hit_vs_panel_pct"])
