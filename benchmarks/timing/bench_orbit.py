"""Benchmark of the orbit decay (vleo.orbit): one decay 350 km -> 120 km, and a study-sized table.

    python benchmarks/timing/bench_orbit.py [--designs 45] [--out benchmarks/out]

1. One decay, moderate activity, from 2025-01-01: constant C_D A (beta = 133.7 kg/m^2) and the Sentman panel
   model on the reference cylinder, equatorial and 51.6 deg; cold (empty MSIS cache) and warm (cached tables,
   i.e. every body after the first of a study).
2. `designs` bodies x (low, moderate, high) through `decay_table`, constant C_D A and panel bodies (cylinders
   of different slenderness, ~1150 triangles each), one process.
Not a test: prints a Markdown table and writes orbit_bench.md under --out.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import platform
import time
from pathlib import Path

import numpy as np

from vleo.geometry.build import reference_body
from vleo.orbit import ConstantCdA, SentmanMesh, clear_cache, decay, decay_table, msis
from vleo.walls import Surface


def timed(fn):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - t0, time.process_time() - c0


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--designs", type=int, default=45)
    ap.add_argument("--out", default="benchmarks/out")
    args = ap.parse_args(argv)
    rows = []
    mesh, _ = reference_body()
    surface = Surface(0.95, 0.95)
    models = {"constant C_D A": ConstantCdA(4 / 133.7), "Sentman panel (1152 tri)": SentmanMesh(mesh, surface)}
    for inc in (0.0, 51.6):
        for name, model in models.items():
            clear_cache()
            n0 = msis.CALLS["pymsis"]
            def run(model=model, inc=inc):
                return decay(model, 4.0, 350.0, "moderate", "2025-01-01", inclination_deg=inc)

            res, wall, cpu = timed(run)
            calls = msis.CALLS["pymsis"] - n0
            _, wall2, cpu2 = timed(run)
            rows.append(f"| one decay, {name}, i = {inc:g} deg | {res.lifetime_d:.2f} d | cold {wall:.3f} s "
                        f"(cpu {cpu:.3f}), warm {wall2:.3f} s (cpu {cpu2:.3f}) | {res.n_blocks} blocks, {calls} "
                        f"pymsis calls, {res.n_rhs} rhs |")
    # study-sized tables
    for kind in ("constant", "panel"):
        bodies = {}
        for i in range(args.designs):
            if kind == "constant":
                bodies[(f"d{i:02d}", 0.95, 0.95)] = (ConstantCdA(4 / (120.0 + 2.0 * i)), 4.0)
            else:
                r = 0.040 + 0.0008 * i  # cylinders of 4 dm^3, radius 40..75 mm
                m, _ = reference_body(length_m=4e-3 / (np.pi * r * r), radius=r)
                bodies[(f"d{i:02d}", 0.95, 0.95)] = (SentmanMesh(m, surface), 4.0)
        clear_cache()
        def table(bodies=bodies):
            return decay_table(bodies, ("low", "moderate", "high"), (350.0,), reference="d00",
                               start_date="2025-01-01")

        df, wall, cpu = timed(table)
        rows.append(f"| {args.designs} designs x 3 scenarios, {kind}, i = 0 | lifetimes {df.lifetime_d.min():.1f}"
                    f"..{df.lifetime_d.max():.1f} d | {wall:.2f} s (cpu {cpu:.2f}) | {len(df)} decays, one process |")
    head = (f"# vleo.orbit benchmark ({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {platform.node()}, "
            f"{os.cpu_count()} cores, Python {platform.python_version()})\n\n| case | result | time | notes |\n"
            "|---|---|---|---|\n")
    text = head + "\n".join(rows) + "\n"
    print(text)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "orbit_bench.md").write_text(text)


if __name__ == "__main__":
    main()
