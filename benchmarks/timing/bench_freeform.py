"""Free-form optimisation benchmark and study (not a test): `python benchmarks/timing/bench_freeform.py`.

Default: one optimisation at the default resolution (FreeformSpec()) per listed surface, CPU and wall time
with the load average. --study OUT_STEM: the resolution / multi-start study of vleo.design.freeform_study
(both symmetries, the resolutions, zero attitude and an attitude range), rows appended to OUT_STEM.csv as
they finish and the verdict table written to OUT_STEM.md."""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import pandas as pd

from vleo.design.freeform import FreeformSpec, optimise_freeform
from vleo.design.freeform_study import resolution_study, revolved_verdict
from vleo.walls import Surface


def load() -> str:
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


def bench(surfaces, starts):
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {platform.node()}, load {load()}")
    print("| surface | symmetry | n_polar x n_azimuth | starts | drag / N | vs cylinder | CPU / s | wall / s |")
    print("|---|---|---|---|---|---|---|---|")
    for s in surfaces:
        spec = FreeformSpec(starts=starts)
        t0, c0 = time.perf_counter(), time.process_time()
        r = optimise_freeform(spec, None, Surface(s, s))
        cpu, wall = time.process_time() - c0, time.perf_counter() - t0
        print(f"| {s:.2f} | {spec.symmetry} | {spec.n_polar} x {spec.n_azimuth} | {starts} | {r.drag_N:.5e} | "
              f"{r.drag_vs_cylinder_pct:+.2f} % | {cpu:.1f} | {wall:.1f} |", flush=True)
    print(f"load after: {load()}")


def study(stem, surfaces, resolutions, attitudes, starts):
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    csv = stem.with_suffix(".csv")
    done = pd.read_csv(csv) if csv.exists() else pd.DataFrame()

    def save(row):
        nonlocal done
        done = pd.concat([done, pd.DataFrame([row])], ignore_index=True)
        done.to_csv(csv, index=False, float_format="%.8g")
        print({k: row[k] for k in ("alpha_t", "chi_max_deg", "symmetry", "n_polar", "n_azimuth", "drag_N",
                                   "best_start", "start_spread_pct", "wall_s")}, flush=True)

    for s in surfaces:
        resolution_study([s], FreeformSpec(starts=starts), resolutions=resolutions, attitudes=attitudes,
                         progress=save)
    v = revolved_verdict(done)
    stem.with_suffix(".md").write_text(v.to_markdown(index=False, floatfmt=".5g") + "\n")
    print(v.to_string())


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--surfaces", default="0.95,0.8,0.65,0.2,0.0")
    p.add_argument("--starts", type=int, default=3)
    p.add_argument("--study", default=None, help="output stem of the study tables")
    p.add_argument("--resolutions", default="6x16,12x16", help="n_polar x n_azimuth list")
    p.add_argument("--attitudes", default="0/0,10/5", help="chi_max/sideslip_max list, degrees")
    a = p.parse_args()
    surfaces = [float(v) for v in a.surfaces.split(",")]
    if a.study:
        res = [tuple(int(v) for v in r.split("x")) for r in a.resolutions.split(",")]
        att = [tuple(float(v) for v in r.split("/")) for r in a.attitudes.split(",")]
        study(a.study, surfaces, res, att, a.starts)
    else:
        bench(surfaces, a.starts)


if __name__ == "__main__":
    main()
