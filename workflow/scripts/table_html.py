"""Adapter: CSV tables -> their HTML pages (params.titles: output name -> (title, note))."""

import vleo.runtime.warm_start  # noqa: F401 (first: runs the job in the workflow's warm process, docs/speed.md)

# isort: split
from pathlib import Path

import pandas as pd

from vleo.runtime.adapter import setup
from vleo.study.tables import html_page, write_text

log = setup(snakemake)
for key, (title, note) in snakemake.params.titles.items():
    csv = Path(snakemake.input[key])
    text = csv.read_text(encoding="utf-8")
    df = pd.read_csv(csv)
    write_text(snakemake.output[key], html_page(title, [(None, df, note)], [(csv.name, text)]))
    log.info("%s -> %s", csv, snakemake.output[key])
