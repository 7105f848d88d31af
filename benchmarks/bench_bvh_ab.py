"""A/B of the BVH traversal against an earlier revision's, on the rays a DSMC run casts (not a test).

    python benchmarks/bench_bvh_ab.py --base 04d52e3 [--rays 300000] [--repeats 5] [MESH.stl ...]

Loads `src/vleo/dsmc/bvh.py` as it was at git revision `--base` beside the current one, builds both trees on
each mesh (default: the reference body, ring (1) and an 82k-triangle icosphere), and traces the same rays with
each kernel: free-stream particles drawn by the DSMC's own injection (`vleo.dsmc.bench.injection_rays`),
followed through specular reflections until they leave, so that concave bodies get their reflected rays too.
The two kernels alternate repeat by repeat in one process (the host's speed drifts by tens of per cent within
minutes); the figure is CPU microseconds per ray, the minimum over the repeats. Both must give the same hit
sequence on every ray (checked: a weighted sum of t and face numbers along each path)."""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

ROOT = Path(__file__).resolve().parents[1]


def load_revision(rev: str):
    """The module src/vleo/dsmc/bvh.py of git revision `rev`, imported under another name."""
    text = subprocess.run(["git", "show", f"{rev}:src/vleo/dsmc/bvh.py"], cwd=ROOT, capture_output=True, text=True,
                          check=True).stdout
    path = Path(tempfile.mkdtemp()) / f"bvh_{rev}.py"
    path.write_text(text)
    spec = importlib.util.spec_from_file_location(f"bvh_{rev}", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # its dataclasses look their module up there
    spec.loader.exec_module(mod)
    return mod


def chain_kernel(closest_hit):
    """A jitted loop over rays that follows each through specular reflections with `closest_hit`."""

    @njit
    def chain(o, d, nodes, links, tris, normal, order, stack_size, max_hits, out):
        stack = np.empty(stack_size, np.int64)
        stack_t = np.empty(stack_size)
        n_rays = 0
        for i in range(o.shape[0]):
            ox, oy, oz, dx, dy, dz = o[i, 0], o[i, 1], o[i, 2], d[i, 0], d[i, 1], d[i, 2]
            skip, acc = -1, 0.0
            for _ in range(max_hits):
                n_rays += 1
                t, tri = closest_hit(ox, oy, oz, dx, dy, dz, np.inf, skip, nodes, links, tris, order, stack, stack_t)
                if tri < 0:
                    break
                acc += t * (order[tri] + 1.0)
                ox, oy, oz = ox + t * dx, oy + t * dy, oz + t * dz
                dn = dx * normal[tri, 0] + dy * normal[tri, 1] + dz * normal[tri, 2]
                dx, dy, dz = dx - 2 * dn * normal[tri, 0], dy - 2 * dn * normal[tri, 1], dz - 2 * dn * normal[tri, 2]
                skip = tri
            out[i] = acc
        return n_rays

    return chain


def meshes(paths):
    import trimesh

    from vleo.geometry.build import reference_body, ring_body

    if paths:
        return {Path(p).stem: trimesh.load(p, force="mesh") for p in paths}
    return {"reference body": reference_body()[0], "ring (1)": ring_body(1)[0],
            "icosphere 6": trimesh.creation.icosphere(subdivisions=6, radius=0.1)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("meshes", nargs="*", help="STL files (default: reference body, ring (1), icosphere 6)")
    ap.add_argument("--base", required=True, help="git revision to compare against")
    ap.add_argument("--rays", type=int, default=300_000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT / "src"))
    from vleo.dsmc import bvh as new
    from vleo.dsmc.bench import injection_rays
    from vleo.physics.atmosphere import Atmosphere

    old = load_revision(args.base)
    kernels = {args.base: (old, chain_kernel(old.closest_hit)), "current": (new, chain_kernel(new.closest_hit))}
    print(f"| mesh | triangles | rays per particle | {args.base} us/ray | current us/ray | change |")
    print("|---|---|---|---|---|---|")
    for name, mesh in meshes(args.meshes).items():
        o, d = injection_rays(mesh, Atmosphere.paper_350km(), args.rays, seed=1)
        trees = {}
        for label, (mod, chain) in kernels.items():
            b = mod.build_bvh(mesh.vertices, mesh.faces)
            rec = b.arrays()
            trees[label] = (chain, (rec.nodes, rec.links, rec.tris, rec.normal, rec.order, rec.stack_size))
        best, sums = {k: np.inf for k in trees}, {}
        for rep in range(args.repeats + 1):  # the first pass compiles
            for label, (chain, arrays) in trees.items():
                out = np.empty(len(o))
                t0 = time.process_time()
                n = chain(o, d, *arrays, 1000, out)
                dt = time.process_time() - t0
                if rep:
                    best[label] = min(best[label], dt / n * 1e6)
                sums[label] = out
        a, b = sums.values()
        if not np.array_equal(a, b):
            raise SystemExit(f"{name}: the kernels disagree on {np.count_nonzero(a != b)} of {len(a)} rays")
        base_us, cur_us = best[args.base], best["current"]
        print(f"| {name} | {len(mesh.faces)} | {n / len(o):.2f} | {base_us:.3f} | {cur_us:.3f} | "
              f"{100 * (cur_us / base_us - 1):+.1f} % |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
