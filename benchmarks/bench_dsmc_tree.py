"""DSMC speed with the BVH of today's build (SAH leaf termination) against the build of before (split
down to <= 4 triangles per leaf), beside Embree on the same rays, interleaved in one process.

    python benchmarks/bench_dsmc_tree.py [--particles 1000000] [--threads 1] [--repeats 7]

Both trees give bit-identical DSMC results (first hits are tree-independent, ties included), so the only
difference between the two timed runs is the tree. Interleaving the three timings (old tree, new tree,
Embree) repeat by repeat exposes them to the same machine state; the minimum over repeats is reported,
as wall seconds of the tracing kernel (`trace_s`) and as process CPU seconds of the run minus those of
a 1e4-particle run (set-up and reduction). Embree (trimesh + embreex, float32, serial) casts the rays
the DSMC needs: each particle's first flight plus one per reflection (the DSMC's convex shortcut skips
the last ones)."""

from __future__ import annotations

import argparse
import os
import time

# before numpy loads: OpenBLAS's spinning workers would be counted in the CPU seconds timed here, Embree's too
# (docs/speed.md, seventh round)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args(argv)

    import trimesh
    from trimesh.ray.ray_pyembree import RayMeshIntersector

    from vleo.dsmc.api import run_dsmc
    from vleo.dsmc.bench import injection_rays, rays_needed
    from vleo.dsmc.bvh import build_bvh
    from vleo.geometry.build import reference_body
    from vleo.physics.atmosphere import Atmosphere
    from vleo.walls import Surface

    atm, surf, n, th = Atmosphere.paper_350km(), Surface(0.95, 0.95), a.particles, a.threads
    meshes = [("reference body", reference_body()[0]),
              ("icosphere 6", trimesh.creation.icosphere(subdivisions=6, radius=0.25))]
    for name, mesh in meshes:
        trees = {"before (leaves <= 4)": build_bvh(mesh.vertices, mesh.faces, leaf_size=4, max_leaf=4),
                 "after (SAH leaves <= 12)": build_bvh(mesh.vertices, mesh.faces)}
        setup = {}
        for k, b in trees.items():
            run_dsmc(mesh, atm, surf, 10_000, seed=0, threads=th, bvh=b)  # warm-up
            c = []
            for _ in range(3):
                c0 = time.process_time()
                run_dsmc(mesh, atm, surf, 10_000, seed=0, threads=th, bvh=b)
                c.append(time.process_time() - c0)
            setup[k] = min(c)
        res0 = run_dsmc(mesh, atm, surf, n, seed=0, threads=th, bvh=trees["after (SAH leaves <= 12)"])
        rays = rays_needed(res0)
        o, d = injection_rays(mesh, atm, rays, seed=1)
        caster = RayMeshIntersector(mesh)
        caster.intersects_first(o[:1000], d[:1000])
        wall = {k: [] for k in [*trees, "embree"]}
        cpu = {k: [] for k in wall}
        drags = {}
        for r in range(a.repeats):
            for k, b in trees.items():
                c0 = time.process_time()
                res = run_dsmc(mesh, atm, surf, n, seed=r, threads=th, bvh=b)
                cpu[k].append(time.process_time() - c0 - setup[k])
                wall[k].append(res.trace_s)
                drags.setdefault(r, set()).add(res.drag_N)
            t0, c0 = time.perf_counter(), time.process_time()
            caster.intersects_first(o, d)
            wall["embree"].append(time.perf_counter() - t0)
            cpu["embree"].append(time.process_time() - c0)
        same = all(len(v) == 1 for v in drags.values())
        print(f"{name}: {len(mesh.faces)} triangles, {n:.3g} particles, {rays:.3g} rays, {th} thread(s); "
              f"drag identical for both trees in every repeat: {same}")
        e_w, e_c = min(wall["embree"]), min(cpu["embree"])
        for k in wall:
            w, c = min(wall[k]), min(cpu[k])
            print(f"  {k:26s} wall {w:.3f} s  CPU {c:.3f} s  {rays / w:.3g} rays/s (wall)  "
                  f"/ Embree: wall {w / e_w:.2f}  CPU {c / e_c:.2f}  "
                  f"[nodes {trees[k].n_nodes if k in trees else '-'}]", flush=True)


if __name__ == "__main__":
    main()
