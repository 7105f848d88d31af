"""CPU time of the full study's `decay_lifetimes` step, in process (issue 19; docs/speed.md).

    PYTHONPATH=src python benchmarks/timing/bench_decay_study.py --results /path/to/results [--profile] [--save out.csv]

Builds the rule's inputs as workflow/rules/decay.smk does (config/config.yaml with the schema's defaults,
the aligned cases of the grid) from an existing results/ directory (its DSMC JSONs and meshes), runs
vleo.study.decay_lifetimes.decay_study and prints its CPU seconds (time.process_time); --save writes the table
(as the rule writes it) to compare two versions bit for bit."""

import argparse
import cProfile
import pstats
import time
from pathlib import Path

import yaml
from snakemake.utils import validate

from vleo.io import read_json
from vleo.physics.atmosphere import Atmosphere
from vleo.study.decay_lifetimes import decay_cases, decay_study
from vleo.study.grid import study_cases

ROOT = Path(__file__).resolve().parents[2]


def rule_inputs(config_path, results):
    config = yaml.safe_load(Path(config_path).read_text())
    validate(config, str(ROOT / "workflow/schemas/config.schema.yaml"))  # fills the defaults, as the Snakefile
    cases = decay_cases(study_cases(config["grid"], config["better_designs"], config["custom_bodies"]))
    rows = [(c.body, c.alpha_t, c.g, f"{results}/dsmc/{c.body}/{c.stem}.json", f"{results}/meshes/{c.body}.stl")
            for c in cases]
    return config, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", default="results")
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--save")
    a = ap.parse_args()
    config, rows = rule_inputs(a.config, a.results)
    d = config["lifetime"]["decay"]
    atm = Atmosphere.from_table(read_json(f"{a.results}/atmosphere.json"))
    prof = cProfile.Profile(time.process_time) if a.profile else None
    t0 = time.process_time()
    if prof:
        prof.enable()
    df, _ = decay_study(rows, atm, config["body"]["mass_kg"], d["scenarios"], d["start_kms"], d["start_date"],
                        d["reentry_km"], d["inclination_deg"], eq4_altitude_km=config["lifetime"]["altitude_km"],
                        panel=d["panel"])
    if prof:
        prof.disable()
    print(f"{len(rows)} bodies x {len(d['scenarios'])} scenarios x {len(d['start_kms'])} start altitudes: "
          f"{time.process_time() - t0:.2f} s CPU")
    if prof:
        pstats.Stats(prof).sort_stats("tottime").print_stats(25)
        pstats.Stats(prof).sort_stats("cumulative").print_stats(25)
    if a.save:
        df.to_csv(a.save, index=False, float_format="%.17g")


if __name__ == "__main__":
    main()
