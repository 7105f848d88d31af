"""Adapter: every case's DSMC result + mesh facts -> its record (beta, lifetime), all_cases.csv and the paper's
tables (CSV + Markdown)."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.runtime.adapter import setup
from vleo.study import aggregate as agg
from vleo.study.case_rows import case_records
from vleo.study.tables import write_table

log = setup(snakemake)
inp, p = snakemake.input, snakemake.params
df = agg.all_cases_table(case_records(p.cases, inp.dsmc, inp.meshes, p.altitude_km))
out = snakemake.output
write_table(df, out.all_cases, title="All cases (one row per simulated case)", html_path=out.all_cases_html,
            note="Standard errors from independent DSMC batches; Δt_L against the reference at α_T = g = 0.95, χ = 0.")
log.info("%d cases; largest relative Cd error bar %.3f %%", len(df), 100 * (df.cd_stderr / df.cd).max())
note = "Ours (vleo DSMC, ± one standard error from independent batches) beside the paper's printed values."
s = snakemake.params.aoa_surface
tables = [
    (agg.table6_reference(df), "table6", "Table 6: reference body"),
    (agg.table_best(df, 0), "table7", "Table 7: best optimised bodies (no tail)"),
    (agg.table_best(df, 25), "table8", "Table 8: best optimised bodies, 25 % tail"),
    (agg.table9_ring(df), "table9", "Table 9: ring geometry (2)"),
    (agg.aoa_table(df, s), "aoa", f"Angle of attack (alpha_T = g = {s:.2f})"),
    (agg.grid_table(df), "grid", "All optimised designs at their own surface"),
]
for table, key, title in tables:
    write_table(table, out[f"{key}_csv"], out[f"{key}_md"], title, note, html_path=out[f"{key}_html"])
