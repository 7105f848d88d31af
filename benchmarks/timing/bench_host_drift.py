"""How much the host's own speed drifts while a benchmark runs (docs/benchmarks.md, *How to measure*): in one process,
on one thread, round after round, a fixed serial floating-point loop (1e8 dependent multiply-adds: the core's
clock), the reference body's DSMC run (1e6 particles, alpha_T = g = 0.95, seed 0: the same work every time) and
Embree casting as many rays as that run needs (the same rays every round).

    python benchmarks/timing/bench_host_drift.py [--rounds 20] [--particles 1000000] [--json out.json]

Where the DSMC's time jumps and Embree's jumps with it, the DSMC/Embree ratio stays put: the spread is the host's,
not the code's. That is why `vleo bench` alternates its DSMC runs with Embree's casts and reports the paired
ratio (`dsmc_over_embree_paired`). Where the loop stays put while both jump, the clock did not change: something
else took the core's shared resources (on a VM, most likely another guest on the core's second hardware thread).
Where Embree alone jumps every few rounds, that is its own buffers' pages touched anew (glibc hands them back to
the system between calls); `MALLOC_MMAP_THRESHOLD_=4000000000 MALLOC_TRIM_THRESHOLD_=4000000000` before the
command shows it by removing the jumps."""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np
from numba import njit

from vleo.dsmc.api import blas_on_one_thread, run_dsmc
from vleo.dsmc.bench import embree_caster, injection_rays, rays_needed
from vleo.dsmc.bvh import build_bvh
from vleo.geometry.build import reference_body
from vleo.io import write_json
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface


@njit(cache=True)
def fixed_loop(n):
    # a chain of dependent multiply-adds: its time is the core's clock (and whatever the hypervisor takes)
    x = 1.0
    for _ in range(n):
        x = x * 1.0000001 + 1e-9
    return x


@blas_on_one_thread
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    numba.set_num_threads(1)
    mesh = reference_body()[0]
    atm, surface = Atmosphere.paper_350km(), Surface(0.95, 0.95)
    bvh = build_bvh(mesh.vertices, mesh.faces)
    res = run_dsmc(mesh, atm, surface, args.particles, seed=0, threads=1, bvh=bvh)
    fixed_loop(10)
    o, d = injection_rays(mesh, atm, rays_needed(res), seed=1)
    caster = embree_caster(mesh, o, d)
    if caster is None:
        print("embreex is not installed: the Embree column is left out")
    rows = []
    print(f"{'round':>5} {'loop_s':>7} {'dsmc_s':>7} {'embree_s':>8} {'dsmc/loop':>9} {'dsmc/embree':>11}", flush=True)
    for k in range(args.rounds):
        t0 = time.perf_counter()
        fixed_loop(100_000_000)
        loop_s = time.perf_counter() - t0
        dsmc_s = run_dsmc(mesh, atm, surface, args.particles, seed=0, threads=1, bvh=bvh).trace_s
        embree_s = np.nan
        if caster is not None:
            t0 = time.perf_counter()
            caster.intersects_first(o, d)
            embree_s = time.perf_counter() - t0
        rows.append({"round": k, "loop_s": loop_s, "dsmc_s": dsmc_s, "embree_s": embree_s})
        print(f"{k:5d} {loop_s:7.3f} {dsmc_s:7.3f} {embree_s:8.3f} {dsmc_s / loop_s:9.2f} {dsmc_s / embree_s:11.2f}",
              flush=True)
    col = {c: np.array([r[c] for r in rows]) for c in ("loop_s", "dsmc_s", "embree_s")}
    spread = lambda x: x.max() / x.min() - 1.0  # noqa: E731
    print(f"spread (max/min - 1): loop {spread(col['loop_s']):.1%}, DSMC {spread(col['dsmc_s']):.1%}, "
          f"Embree {spread(col['embree_s']):.1%}, DSMC/Embree {spread(col['dsmc_s'] / col['embree_s']):.1%}; "
          f"median DSMC/Embree {np.median(col['dsmc_s'] / col['embree_s']):.2f}")
    if args.json:
        write_json(args.json, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
