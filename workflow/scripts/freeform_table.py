"""Adapter: the case records (DSMC result + mesh facts -> beta, lifetime) of the free-form bodies and of the
compared cases -> freeform_designs table."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.runtime.adapter import setup
from vleo.study.aero_vs_dsmc import aero_vs_dsmc_table
from vleo.study.aggregate import all_cases_table
from vleo.study.case_rows import case_records
from vleo.study.freeform_designs import freeform_designs_table, payload_text, select_cases, summary_lines
from vleo.study.tables import write_table

log = setup(snakemake)
inp, p, out = snakemake.input, snakemake.params, snakemake.output
records = case_records(p.cases, inp.dsmc, inp.mesh_facts, p.altitude_km)
df = all_cases_table(records)  # Δt_L exactly as in all_cases.csv
by_case = {r["case"]: dm for r, dm in zip(records, zip(inp.dsmc, inp.meshes))}
picked = select_cases(df, p.surfaces)
cases = []
for _, _, r in picked:
    dsmc, mesh = by_case[r.case]
    cases.append((r.case, r.body_id, mesh, float(r.a_ref_m2), read_json(dsmc)))
atm = Atmosphere.from_table(read_json(inp.atmosphere))
panel = aero_vs_dsmc_table(cases, atm, p.wall_temperature_K) if cases else None
drag = {} if panel is None else dict(zip(panel["case"], panel["drag_panel_N"]))
payloads = {body: payload_text(read_json(path)["spec"].get("payload")) for body, path in zip(p.bodies, inp.designs)}
table = freeform_designs_table(df, p.surfaces, drag, payloads)
lines = summary_lines(table)
write_table(
    table,
    out.csv,
    out.md,
    "Free-form convex optimum beside the best design of every other kind, per surface",
    "DSMC of every body with the study's target-error budget; Δt_L against the reference at α_T = g = 0.95, "
    "± one standard error (the same records and formula as all_cases.csv). freeform_gain_pp: free-form Δt_L "
    "minus this row's (on the free-form row: minus the best other design at that surface), with its error bar; "
    "verdict at 1σ. drag_panel_N: exact panel model (vleo aero, the DSMC's wall kernel; exact on convex bodies). "
    + " ".join(lines),
    html_path=out.html,
)
log.info("%d rows. %s", len(table), " ".join(lines))
