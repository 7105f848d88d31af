"""Adapter: the optimum at every resolution level -> resolution / multi-start table."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.design.freeform_study import revolved_verdict
from vleo.io import read_json
from vleo.runtime.adapter import setup
from vleo.study.freeform_study import resolution_table, result_row
from vleo.study.tables import write_table

log = setup(snakemake)
rows = [
    result_row(read_json(path), surface, tail, sym, level)
    for path, (surface, tail, sym, level) in zip(snakemake.input.runs, snakemake.params.runs)
]
table = resolution_table(rows)
verdicts = []
for tail, grp in table.groupby("tail_pct"):
    for _, v in revolved_verdict(grp).iterrows():
        verdicts.append(
            f"α_T = g = {v.alpha_t:.2f}, tail {tail} %, {v.n_polar} x {v.n_azimuth}: "
            + ("a revolved body is optimal" if v.revolved else f"{v.best_free_symmetry} beats the revolved body")
            + f" (drag {v.gain_pct:+.2f} % less than axisymmetric)."
        )
out = snakemake.output
write_table(
    table,
    out.csv,
    out.md,
    "Free-form optimum against the polytope's resolution (panel model, no DSMC)",
    "drag_N: the optimum's panel-model drag (the DSMC's wall kernel) at α_T = g, aligned; drag_vs_cylinder_pct: "
    "against the constraint cylinder in the same measure; drag_vs_finest_pct: against the finest level of the "
    "same surface, tail and symmetry; starts, starts_failed, starts_within_0.1pct, start_spread_pct: the multi-start "
    "(how many starts fail, how many reach the best within 0.1 %, how far apart the local optima are); "
    "gain_vs_axisymmetric_pct: drag of this symmetry's optimum below the axisymmetric one at the same level. "
    + " ".join(verdicts),
    html_path=out.html,
)
log.info("%d rows", len(table))
