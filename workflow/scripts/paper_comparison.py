"""Adapter: all_cases.csv -> paper_comparison.csv/.md/.html."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
import pandas as pd

from vleo.runtime.adapter import setup
from vleo.study.paper_comparison import comparison_markdown, comparison_table, recommendations
from vleo.study.tables import html_page, to_markdown, write_text

log = setup(snakemake)
df = pd.read_csv(snakemake.input.all_cases)
table = comparison_table(df, snakemake.params.aoa_surface)
recs = recommendations(df)
csv_text = table.to_csv(index=False)
write_text(snakemake.output.csv, csv_text)
write_text(
    snakemake.output.md,
    comparison_markdown(table) + "\n## Design recommendations from our numbers\n\n" + to_markdown(recs),
)
within = (table["within_band"] == "yes").sum()
note = (
    f"{within} of {len(table)} rows within band. vleo values are DSMC results ± one standard error "
    "(independent batches); Δt_L against the reference at α_T = g = 0.95, χ = 0; 'pp' = percentage points."
)
write_text(
    snakemake.output.html,
    html_page(
        "Paper vs vleo",
        [
            (None, table, note),
            ("Design recommendations from our numbers", recs, "The longest-lived aligned body per surface."),
        ],
        [("paper_comparison.csv", csv_text), ("recommendations.csv", recs.to_csv(index=False))],
    ),
)
log.info("%d of %d rows within band", within, len(table))
