"""Adapter: DSMC result + mesh metadata -> beta, lifetime (one row of all_cases.csv)."""
import logging
from pathlib import Path

from vleo.aggregate import case_record
from vleo.io import read_json, write_json

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
w = snakemake.wildcards
stem = Path(snakemake.output.json).stem
record = case_record(f"{w.body}_{stem}", w.body, read_json(snakemake.input.dsmc), read_json(snakemake.input.meta),
                     snakemake.params.mass_kg, snakemake.params.altitude_km)
logging.info("%s: beta = %.2f kg/m^2, t_L = %.2f d", record["case"], record["beta_kg_m2"], record["lifetime_d"])
write_json(snakemake.output.json, record)
