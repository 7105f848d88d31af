"""Thread scaling of the DSMC (issue 19 goal 5): the same run on 1 and on 2 threads, alternating repeat by repeat
in one process (the host's speed drifts by tens of per cent within minutes), same seeds, same numbers required.

    python benchmarks/timing/bench_scaling.py [--repeats 7] [--particles 1000000] [--mesh results/meshes/ring1.stl ...]
        [--pairs] [--phases]

Per mesh: tracing wall time (`DsmcResult.trace_s`), minimum over the repeats, on 1 and 2 threads, their ratio (the
speed-up), and the process CPU seconds of the same runs (2 threads: both threads' work summed; numba's OpenMP
threads spin while they wait, so this counts waiting too). --phases adds each kernel's time per run (minimum over
the repeats): where a speed-up below 2 is lost.

--pairs adds the machine's own ceiling: the same one-thread run in one process alone, and in two processes at
once (nothing shared but the hardware). If two processes each trace s times slower than one alone, no threading
can give more than 2 / s on this machine. The two processes stay up for all repeats and the rounds alternate
(one alone, then both together), so that the ceiling and the speed-up are measured in the same minutes of a
host whose speed drifts: s is the fastest round of the pair (its slower process) over the fastest alone."""

from __future__ import annotations

import argparse
import collections
import os
import subprocess
import sys
import time

import numba
import numpy as np
import trimesh

import vleo.dsmc.api as api
from vleo.dsmc import trace
from vleo.dsmc.api import run_dsmc
from vleo.dsmc.bvh import build_bvh
from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

# the kernels of a run, timed one by one with --phases (first_flights' four only on the sorted road)
PHASES = ((trace, "inject_first_flights"), (trace, "entry_order"), (trace, "cast_in_order"),
          (trace, "to_particle_order"), (api, "trace_chunk"))


def _timed_phases():
    """Wrap PHASES' kernels (looked up by module attribute at each call) to add their wall time to a dict."""
    spent = collections.defaultdict(float)

    def wrap(kernel, name):
        def timed(*a):
            t0 = time.perf_counter()
            out = kernel(*a)
            spent[name] += time.perf_counter() - t0
            return out
        return timed
    for module, name in PHASES:
        setattr(module, name, wrap(getattr(module, name), name))
    return spent


def scaling(name, mesh, n, repeats, surface, threads=(1, 2), spent=None):
    atm = Atmosphere.paper_350km()
    bvh = build_bvh(mesh.vertices, mesh.faces)
    for t in threads:
        run_dsmc(mesh, atm, surface, 20_000, seed=0, threads=t, bvh=bvh)  # loads the kernels, starts the pool
    wall = {t: np.inf for t in threads}
    cpu = dict(wall)
    spent = {} if spent is None else spent  # without --phases nothing is timed into it
    phase = collections.defaultdict(lambda: np.inf)  # (kernel, threads): min seconds per run
    for r in range(repeats):
        drags = set()
        for t in threads:
            spent.clear()
            c0 = time.process_time()
            res = run_dsmc(mesh, atm, surface, n, seed=r, threads=t, bvh=bvh)
            cpu[t] = min(cpu[t], time.process_time() - c0)
            wall[t] = min(wall[t], res.trace_s)
            drags.add(res.drag_N)
            for k, v in spent.items():
                phase[k, t] = min(phase[k, t], v)
        if len(drags) != 1:
            raise SystemExit(f"{name}: 1 and 2 threads gave different drags {drags}")
    a, b = threads
    row = (f"| {name} | {len(mesh.faces)} | {wall[a]:.3f} | {wall[b]:.3f} | **{wall[a] / wall[b]:.2f}** | "
           f"{cpu[a]:.3f} | {cpu[b]:.3f} |")
    kernels = [k for _, k in PHASES if (k, a) in phase]
    return row, [f"| {name} | `{k}` | {phase[k, a] * 1e3:.1f} | {phase[k, b] * 1e3:.1f} | "
                 f"{phase[k, a] / phase[k, b]:.2f} |" for k in kernels]


def _meshes(extra):
    meshes = [("reference body", reference_body()[0]),
              ("icosphere 6", trimesh.creation.icosphere(subdivisions=6, radius=0.25))]
    return meshes + [(p.rsplit("/", 1)[-1], trimesh.load(p)) for p in extra]


def _child(index, extra):
    """A one-thread process for `pair_slowdown`: warms up, says "ready", then for each line "r" on stdin
    traces mesh `index` with seed r and prints its trace_s; stops at end of input."""
    numba.set_num_threads(1)
    _, mesh = _meshes(extra)[index]
    atm, surface = Atmosphere.paper_350km(), Surface(0.95, 0.95)
    bvh = build_bvh(mesh.vertices, mesh.faces)
    run_dsmc(mesh, atm, surface, 20_000, seed=0, threads=1, bvh=bvh)
    print("ready", flush=True)
    n = int(sys.stdin.readline())
    for line in sys.stdin:
        print(run_dsmc(mesh, atm, surface, n, seed=int(line), threads=1, bvh=bvh).trace_s, flush=True)


def pair_slowdown(index, extra, n, repeats):
    """min trace_s of one process alone, and the min over rounds of the slower of two processes run at the
    same time; alone and pair rounds alternate in the same two processes."""
    cmd = [sys.executable, __file__, "--child", str(index), "--mesh", *extra]
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    procs = [subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)
             for _ in range(2)]
    def send(p, value):
        p.stdin.write(f"{value}\n")
        p.stdin.flush()

    try:
        for p in procs:
            if p.stdout.readline().strip() != "ready":
                raise SystemExit(f"pair child for mesh {index} did not start")
            send(p, n)
        alone, pair = np.inf, np.inf
        for r in range(repeats):
            send(procs[0], r)
            alone = min(alone, float(procs[0].stdout.readline()))
            for p in procs:  # both started within microseconds of each other
                send(p, r)
            pair = min(pair, max(float(p.stdout.readline()) for p in procs))
    finally:
        for p in procs:
            p.stdin.close()
            p.wait()
    return alone, pair


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--mesh", nargs="*", default=[], help="STL files to add (e.g. the study's meshes)")
    ap.add_argument("--pairs", action="store_true", help="also time two one-thread processes at once")
    ap.add_argument("--phases", action="store_true", help="also time each kernel of a run on 1 and 2 threads")
    ap.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child is not None:
        return _child(args.child, args.mesh)
    if numba.config.NUMBA_NUM_THREADS < 2:
        raise SystemExit("needs NUMBA_NUM_THREADS >= 2")
    meshes = _meshes(args.mesh)
    print(f"{args.particles:.3g} particles, alpha_T = g = 0.95, min of {args.repeats}; "
          f"load {open('/proc/loadavg').read().split()[0]}")
    print("| mesh | triangles | trace s, 1 thread | trace s, 2 threads | speed-up | CPU s, 1 thread | CPU s, 2 threads |")
    print("|---|---|---|---|---|---|---|")
    spent = _timed_phases() if args.phases else None
    phase_rows = []
    for name, mesh in meshes:
        row, rows = scaling(name, mesh, args.particles, args.repeats, Surface(0.95, 0.95), spent=spent)
        print(row, flush=True)
        phase_rows += rows
    if args.phases:
        print("\n| mesh | kernel | ms per run, 1 thread | ms per run, 2 threads | speed-up |")
        print("|---|---|---|---|---|")
        print("\n".join(phase_rows), flush=True)
    if args.pairs:
        print("\n| mesh | trace s, one process alone | trace s, the slower of two at once | slowdown | ceiling 2 / slowdown |")
        print("|---|---|---|---|---|")
        for i, (name, _) in enumerate(meshes):
            alone, pair = pair_slowdown(i, args.mesh, args.particles, args.repeats)
            slow = pair / alone
            print(f"| {name} | {alone:.3f} | {pair:.3f} | {slow:.2f} | {2 / slow:.2f} |", flush=True)


if __name__ == "__main__":
    main()
