"""Thread scaling of the DSMC (issue 19 goal 5): the same run on 1 and on 2 threads, alternating repeat by repeat
in one process (the host's speed drifts by tens of per cent within minutes), same seeds, same numbers required.

    python benchmarks/bench_scaling.py [--repeats 7] [--particles 1000000] [--mesh results/meshes/ring1.stl ...]
        [--pairs]

Per mesh: tracing wall time (`DsmcResult.trace_s`), minimum over the repeats, on 1 and 2 threads, their ratio (the
speed-up), and the process CPU seconds of the same runs (2 threads: both threads' work summed).

--pairs adds the machine's own ceiling: the same one-thread run in one process alone, then in two processes
started together (nothing shared but the hardware). If two processes each trace s times slower than one alone,
no threading can give more than 2 / s on this machine."""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

import numba
import numpy as np
import trimesh

from vleo.dsmc.api import run_dsmc
from vleo.dsmc.bvh import build_bvh
from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.surface import Surface


def scaling(name, mesh, n, repeats, surface, threads=(1, 2)):
    atm = Atmosphere.paper_350km()
    bvh = build_bvh(mesh.vertices, mesh.faces)
    for t in threads:
        run_dsmc(mesh, atm, surface, 20_000, seed=0, threads=t, bvh=bvh)  # loads the kernels, starts the pool
    wall = {t: np.inf for t in threads}
    cpu = dict(wall)
    for r in range(repeats):
        drags = set()
        for t in threads:
            c0 = time.process_time()
            res = run_dsmc(mesh, atm, surface, n, seed=r, threads=t, bvh=bvh)
            cpu[t] = min(cpu[t], time.process_time() - c0)
            wall[t] = min(wall[t], res.trace_s)
            drags.add(res.drag_N)
        if len(drags) != 1:
            raise SystemExit(f"{name}: 1 and 2 threads gave different drags {drags}")
    a, b = threads
    return (f"| {name} | {len(mesh.faces)} | {wall[a]:.3f} | {wall[b]:.3f} | **{wall[a] / wall[b]:.2f}** | "
            f"{cpu[a]:.3f} | {cpu[b]:.3f} |")


def _meshes(extra):
    meshes = [("reference body", reference_body()[0]),
              ("icosphere 6", trimesh.creation.icosphere(subdivisions=6, radius=0.25))]
    return meshes + [(p.rsplit("/", 1)[-1], trimesh.load(p)) for p in extra]


def _child(index, extra, n, repeats, start):
    """One-thread runs of mesh `index`, timed from the wall-clock moment `start` on; prints the min trace_s."""
    numba.set_num_threads(1)
    _, mesh = _meshes(extra)[index]
    atm, surface = Atmosphere.paper_350km(), Surface(0.95, 0.95)
    bvh = build_bvh(mesh.vertices, mesh.faces)
    run_dsmc(mesh, atm, surface, 20_000, seed=0, threads=1, bvh=bvh)
    while time.time() < start:
        time.sleep(0.005)
    print(min(run_dsmc(mesh, atm, surface, n, seed=r, threads=1, bvh=bvh).trace_s for r in range(repeats)))


def pair_slowdown(index, extra, n, repeats):
    """min trace_s of one process alone, and of each of two processes run at the same time."""
    def launch(k):
        start = time.time() + 20.0  # after both have imported and warmed up
        cmd = [sys.executable, __file__, "--child", str(index), "--start", repr(start), "--particles", str(n),
               "--repeats", str(repeats), "--mesh", *extra]
        procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True) for _ in range(k)]
        return [float(p.communicate()[0].split()[-1]) for p in procs]
    alone = launch(1)[0]
    return alone, launch(2)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--mesh", nargs="*", default=[], help="STL files to add (e.g. the study's meshes)")
    ap.add_argument("--pairs", action="store_true", help="also time two one-thread processes at once")
    ap.add_argument("--child", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--start", type=float, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child is not None:
        return _child(args.child, args.mesh, args.particles, args.repeats, args.start)
    if numba.config.NUMBA_NUM_THREADS < 2:
        raise SystemExit("needs NUMBA_NUM_THREADS >= 2")
    meshes = _meshes(args.mesh)
    print(f"{args.particles:.3g} particles, alpha_T = g = 0.95, min of {args.repeats}; "
          f"load {open('/proc/loadavg').read().split()[0]}")
    print("| mesh | triangles | trace s, 1 thread | trace s, 2 threads | speed-up | CPU s, 1 thread | CPU s, 2 threads |")
    print("|---|---|---|---|---|---|---|")
    for name, mesh in meshes:
        print(scaling(name, mesh, args.particles, args.repeats, Surface(0.95, 0.95)), flush=True)
    if args.pairs:
        print("\n| mesh | trace s, one process alone | trace s, each of two at once | slowdown | ceiling 2 / slowdown |")
        print("|---|---|---|---|---|")
        for i, (name, _) in enumerate(meshes):
            alone, two = pair_slowdown(i, args.mesh, args.particles, args.repeats)
            slow = max(two) / alone
            print(f"| {name} | {alone:.3f} | {two[0]:.3f} / {two[1]:.3f} | {slow:.2f} | {2 / slow:.2f} |", flush=True)


if __name__ == "__main__":
    main()
