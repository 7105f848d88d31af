"""A/B of the two roads of a particle's first ray (docs/dsmc.md, *First flights in entry order*): cast inside the
tracing loop in index order, or cast beforehand by `trace.first_flights` in the order of the rays' entry points.

One process, the same mesh, tree and seeds; the two roads alternate repeat by repeat (the host's speed drifts
by tens of per cent within minutes, so separate processes minutes apart compare the host, not the code). Per mesh:
CPU seconds of the whole `run_dsmc` and its tracing wall time, minimum over the repeats, and whether both roads
gave the same drag in every bit.

    python benchmarks/ab/bench_first_flights.py [--threads 1] [--repeats 5] [--particles 1000000] [--subdivisions 5 6 7]
        [--mesh results/meshes/opt-a-t0-s0.95.stl ...]
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np
import trimesh

import vleo.dsmc.api as api
from vleo.dsmc.bvh import build_bvh
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

IN_LOOP, SORTED = 10**12, 0  # api.SORTED_FIRST_MIN_TRIANGLES forcing either road


def ab(name, mesh, n, repeats, surface):
    atm = Atmosphere.paper_350km()
    bvh = build_bvh(mesh.vertices, mesh.faces)
    cpu = {IN_LOOP: np.inf, SORTED: np.inf}
    trace = dict(cpu)
    same = True
    for road in cpu:  # warm-up: loads (or compiles) both roads' kernels
        api.SORTED_FIRST_MIN_TRIANGLES = road
        api.run_dsmc(mesh, atm, surface, 20_000, seed=0, bvh=bvh)
    for r in range(repeats):
        drags = set()
        for road in cpu:
            api.SORTED_FIRST_MIN_TRIANGLES = road
            c0 = time.process_time()
            res = api.run_dsmc(mesh, atm, surface, n, seed=r, bvh=bvh)
            cpu[road] = min(cpu[road], time.process_time() - c0)
            trace[road] = min(trace[road], res.trace_s)
            drags.add(res.drag_N)
        same &= len(drags) == 1
    return (f"| {name} | {len(mesh.faces)} | {cpu[IN_LOOP]:.3f} | {cpu[SORTED]:.3f} | {cpu[SORTED] / cpu[IN_LOOP]:.3f} "
            f"| {trace[IN_LOOP]:.3f} | {trace[SORTED]:.3f} | {trace[SORTED] / trace[IN_LOOP]:.3f} | {same} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--subdivisions", type=int, nargs="*", default=[5, 6, 7])
    ap.add_argument("--mesh", nargs="*", default=[], help="STL files to add (e.g. the study's meshes)")
    args = ap.parse_args(argv)
    numba.set_num_threads(args.threads)
    surface = Surface(0.95, 0.95)
    meshes = [(f"icosphere {s}", trimesh.creation.icosphere(subdivisions=s, radius=0.25)) for s in args.subdivisions]
    meshes += [(p.rsplit("/", 1)[-1], trimesh.load(p)) for p in args.mesh]
    print(f"threads {args.threads}, {args.particles:.3g} particles, alpha_T = g = 0.95, min of {args.repeats}; "
          f"load {open('/proc/loadavg').read().split()[0]}")
    print("| mesh | triangles | CPU s in loop | CPU s sorted | ratio | trace s in loop | trace s sorted | ratio | same drag |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, mesh in meshes:
        print(ab(name, mesh, args.particles, args.repeats, surface), flush=True)


if __name__ == "__main__":
    main()
