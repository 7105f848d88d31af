"""Adapter: every scenario's decay rows and curves -> decay lifetimes table, ranking and altitude figure."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from vleo.io import atomic_path
from vleo.plots.orbit import plot_decay
from vleo.runtime.adapter import setup
from vleo.study.decay_lifetimes import (
    altitude_curves,
    decay_markdown,
    decay_table,
    make_name,
    ranking_markdown,
    read_scenarios,
)

log = setup(snakemake)
p, i, o = snakemake.params, snakemake.input, snakemake.output
rows, results = read_scenarios(i.rows, i.curves)
df = decay_table(rows, p.start_kms, [make_name(s) for s in p.scenarios])
with atomic_path(o.csv) as tmp:
    df.to_csv(tmp, index=False, float_format="%.9g")
with atomic_path(o.md) as tmp:
    tmp.write_text(decay_markdown(df))
with atomic_path(o.ranking) as tmp:
    tmp.write_text(ranking_markdown(df))
curves, title = altitude_curves(df, results)
plot_decay(curves, o.png, title)
log.info("%d rows (%d scenarios) -> %s", len(df), len(p.scenarios), o.csv)
