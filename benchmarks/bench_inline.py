"""What inlining the traversal and the wall buys (docs/speed.md, fourteenth round): in one process, the package's
kernels (`closest_hit`, `wall.reflect` inlined) against clones of the same kernels that call them, on one thread.

    python benchmarks/bench_inline.py [--repeats 7] [--particles 1000000] [--meshes reference ring2 ico6]

1. The fixed cost of one `closest_hit`: the same ray cast 1e6 times (cache-hot, branches predicted), one that
   misses the root box and one that hits icosphere 6, inlined into the caster and called from it.
2. `trace_chunk` per mesh (`run_dsmc`'s tracing after the first flights; on the reference body and ring (2) the
   first rays are cast inside it): the package's kernel against a clone whose `trace_slot` calls `closest_hit` and
   `reflect`; the two alternate repeat by repeat with the same seeds, and every number of the two results must be
   equal (timings aside). Minimum over the repeats. The clones compile on first use (~1 min)."""

from __future__ import annotations

import argparse
import json
import time
import types

import numba
import numpy as np
import trimesh
from numba import njit

import vleo.dsmc.api as api
import vleo.dsmc.bvh as bvh_mod
import vleo.dsmc.trace as trace_mod
import vleo.walls.maxwell_kernel as wall_mod
from vleo.dsmc.bvh import build_bvh
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

TIMING_KEYS = ("wall_s", "trace_s", "threads")


def _clone(dispatcher, **swap):
    """The Python function behind `dispatcher` with some of its globals replaced (to be compiled anew)."""
    g = dict(dispatcher.py_func.__globals__)
    g.update(swap)
    return types.FunctionType(dispatcher.py_func.__code__, g)


def _repeat_caster(hit_fn):
    @njit(error_model="numpy")
    def cast(o, d, a, reps):
        stack = np.empty(a.stack_size, np.int64)
        stack_t = np.empty(a.stack_size)
        s = 0
        for _ in range(reps):
            for i in range(o.shape[0]):
                _, h = hit_fn(o[i, 0], o[i, 1], o[i, 2], d[i, 0], d[i, 1], d[i, 2], np.inf, -1, a.nodes, a.links,
                              a.tris, a.order, stack, stack_t)
                s += h
        return s

    return cast


def fixed_cost(called_hit, repeats):
    mesh = trimesh.creation.icosphere(subdivisions=6, radius=0.25)
    a = build_bvh(mesh.vertices, mesh.faces).arrays()
    casters = {"inlined": _repeat_caster(bvh_mod.closest_hit), "called": _repeat_caster(called_hit)}
    d = np.array([[-0.99, 0.1, 0.0995]])
    d /= np.linalg.norm(d)
    rows = []
    for name, o in (("misses the root box", [[1.0, 1.0, 1.0]]), ("hits icosphere 6", [[1.0, 0.01, 0.02]])):
        oo, dd = np.repeat(np.array(o), 1000, 0), np.repeat(d, 1000, 0)
        best = {}
        for c in casters.values():
            c(oo, dd, a, 1)
        for _ in range(repeats):
            for k, c in casters.items():
                t0 = time.perf_counter()
                c(oo, dd, a, 1000)
                best[k] = min(best.get(k, np.inf), time.perf_counter() - t0)
        rows.append(f"| a ray that {name} | {best['called'] * 1e3:.1f} ns | {best['inlined'] * 1e3:.1f} ns |")
    return rows


def meshes(names):
    from vleo.geometry.build import reference_body, ring_body

    make = {"reference": lambda: reference_body()[0], "ring2": lambda: ring_body(2)[0],
            "ico6": lambda: trimesh.creation.icosphere(subdivisions=6, radius=0.25)}
    return [(n, make[n]()) for n in names]


def trace_ab(called_hit, names, n, repeats):
    called_reflect = njit(cache=False)(wall_mod.reflect.py_func)
    slot = njit(error_model="numpy")(_clone(trace_mod.trace_slot, closest_hit=called_hit, reflect=called_reflect))
    chunk_called = njit(parallel=True, error_model="numpy")(_clone(trace_mod.trace_chunk, trace_slot=slot))
    variants = {"called": chunk_called, "inlined": trace_mod.trace_chunk}
    spent = {}
    current = [None]

    def timed_chunk(*args):
        t0 = time.perf_counter()
        out = current[0](*args)
        spent["s"] = spent.get("s", 0.0) + time.perf_counter() - t0
        return out

    package_chunk = api.trace_chunk
    api.trace_chunk = timed_chunk
    atm, surface = Atmosphere.paper_350km(), Surface(0.95, 0.95)
    rows = []
    try:
        for name, mesh in meshes(names):
            tree = build_bvh(mesh.vertices, mesh.faces)
            best = {}
            for rep in range(repeats + 1):  # repeat 0: a small warm-up run of each variant (compiles the clone)
                numbers = {}
                for k, f in variants.items():
                    current[0] = f
                    spent.clear()
                    res = api.run_dsmc(mesh, atm, surface, n if rep else 20_000, seed=rep, threads=1, bvh=tree)
                    numbers[k] = json.dumps({x: v for x, v in res.to_dict().items() if x not in TIMING_KEYS})
                    if rep:
                        best[k] = min(best.get(k, np.inf), spent["s"])
                if numbers["called"] != numbers["inlined"]:
                    raise SystemExit(f"{name}: the inlined kernels changed a number")
            rows.append(f"| {name} ({len(mesh.faces)} triangles), `trace_chunk` | {best['called'] * 1e3:.1f} ms | "
                        f"{best['inlined'] * 1e3:.1f} ms |")
    finally:
        api.trace_chunk = package_chunk
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--meshes", nargs="*", default=["reference", "ring2", "ico6"],
                    choices=["reference", "ring2", "ico6"])
    args = ap.parse_args()
    numba.set_num_threads(1)
    called_hit = njit(error_model="numpy")(bvh_mod.closest_hit.py_func)  # the same traversal, not inlined
    print(f"one thread, best of {args.repeats}; {args.particles:.3g} particles, alpha_T = g = 0.95; same numbers "
          "in every run\n")
    print("| what | called | inlined |\n|---|---|---|")
    for row in fixed_cost(called_hit, args.repeats) + trace_ab(called_hit, args.meshes, args.particles,
                                                                args.repeats):
        print(row)


if __name__ == "__main__":
    main()
