"""CPU time of one full-study free-form optimisation, in process, and its optimum to compare versions bit for
bit (issue 19; docs/freeform.md "Speed").

    PYTHONPATH=src python benchmarks/timing/bench_freeform_study.py OUT.npz SURFACE [NPxNA SYMMETRY] [--atmosphere JSON]
    python benchmarks/timing/bench_freeform_study.py --compare OLD.npz NEW.npz

The spec is the workflow's (`spec_config` of config/config.yaml's freeform and body blocks, tail 0), optionally
at another resolution level; the free stream the study's results/atmosphere.json."""

import argparse
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[2]


def run(a):
    from vleo.design.freeform import FreeformSpec, optimise_freeform
    from vleo.io import read_json
    from vleo.physics.atmosphere import Atmosphere
    from vleo.study.freeform_study import spec_config
    from vleo.walls import Surface

    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    level = tuple(map(int, a.level.split("x"))) if a.level else None
    spec = FreeformSpec.from_config(spec_config(cfg["freeform"], cfg["body"], 0, level, a.symmetry))
    atm = Atmosphere.from_table(read_json(a.atmosphere))
    s = float(a.surface)
    t0 = time.process_time()
    res = optimise_freeform(spec, atm, Surface(s, s, cfg["body"]["wall_temperature_K"]))
    cpu = time.process_time() - t0
    np.savez(a.out, h=res.h, drags=np.array([r["drag_N"] for r in res.starts]),
             nit=np.array([r["nit"] for r in res.starts]), cpu=cpu)
    print(f"{a.out}: {cpu:.2f} s CPU, drag {res.drag_N!r} N, iterations {[r['nit'] for r in res.starts]}")


def compare(old, new):
    a, b = np.load(old), np.load(new)
    print("h identical:", np.array_equal(a["h"], b["h"]), "| start drags identical:",
          np.array_equal(a["drags"], b["drags"], equal_nan=True), "| iterations identical:",
          np.array_equal(a["nit"], b["nit"]), f"| CPU {float(a['cpu']):.2f} -> {float(b['cpu']):.2f} s")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("out", nargs="?")
    ap.add_argument("surface", nargs="?")
    ap.add_argument("level", nargs="?")
    ap.add_argument("symmetry", nargs="?")
    ap.add_argument("--atmosphere", default="results/atmosphere.json")
    ap.add_argument("--compare", nargs=2)
    args = ap.parse_args()
    compare(*args.compare) if args.compare else run(args)
