"""Benchmark of the DSMC engine beside trimesh + embreex casting the same number of rays.

Reported per mesh: DSMC particles/s and ray casts/s (whole run: sampling, tracing, wall model, tallies),
this package's BVH alone on the same rays, and Embree (trimesh.ray.ray_pyembree, float32) on them."""

from __future__ import annotations

import sys
import time

import numba
import numpy as np
import trimesh
from numba import njit, prange

from vleo.dsmc._cache import apply_cache_policy
from vleo.dsmc.api import blas_on_one_thread, run_dsmc
from vleo.dsmc.bvh import build_bvh, cast_rays
from vleo.dsmc.claim import claim_next, new_counter
from vleo.dsmc.injection import InjectionBox, allocate, face_fluxes, inject_particle
from vleo.dsmc.kernel_records import Injection
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction
from vleo.rng import stream_key
from vleo.walls import Surface


def reference_cylinder(radius: float = 0.05, length: float = 0.5, sections: int = 128) -> trimesh.Trimesh:
    """The paper's reference body as a closed faceted cylinder, axis along x, nose at x = 0."""
    c = trimesh.creation.cylinder(radius=radius, height=length, sections=sections)
    c.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    c.apply_translation([-c.bounds[0, 0], 0.0, 0.0])
    return c


@njit(cache=True, parallel=True)
def _injection_rays(n, seed, inj, c_gas):
    """Origins and unit directions of free-stream particles, drawn by the DSMC's own injection
    (`inject_particle`): particle i belongs to group j of the batch allocation, j = i mod batch size."""
    o = np.empty((n, 3))
    d = np.empty((n, 3))
    per = inj.grp_offset[-1]
    for i in prange(n):
        grp = np.searchsorted(inj.grp_offset, i % per, side="right") - 1
        c = c_gas[inj.grp_species[grp]]
        px, py, pz, vx, vy, vz, _ = inject_particle(inj, inj.grp_face[grp], c, stream_key(seed, i))
        speed = np.sqrt(vx * vx + vy * vy + vz * vz)
        o[i, 0], o[i, 1], o[i, 2] = px, py, pz
        d[i, 0], d[i, 1], d[i, 2] = vx / speed, vy / speed, vz / speed
    return o, d


@njit(cache=True, parallel=True)
def _cast_all(o, d, bvh, parts):
    """The first hit of each ray, blocks of rays claimed one at a time by `parts` workers (as the DSMC's own
    kernels: vleo.dsmc.claim)."""
    n = o.shape[0]
    t = np.empty(n)
    hit = np.empty(n, np.int64)
    block = 4096
    n_blocks = (n + block - 1) // block
    nxt = new_counter()
    for _part in prange(parts):
        stack = np.empty(bvh.stack_size, np.int64)  # scratch per worker, not per ray
        stack_t = np.empty(bvh.stack_size)
        rays = np.empty((block, 6))
        while True:
            j = claim_next(nxt)
            if j >= n_blocks:
                break
            i0, i1 = j * block, min(n, (j + 1) * block)
            for i in range(i0, i1):
                rays[i - i0, 0], rays[i - i0, 1], rays[i - i0, 2] = o[i, 0], o[i, 1], o[i, 2]
                rays[i - i0, 3], rays[i - i0, 4], rays[i - i0, 5] = d[i, 0], d[i, 1], d[i, 2]
            cast_rays(rays, 0, i1 - i0, t, hit, i0, bvh.nodes, bvh.links, bvh.tris, bvh.order, stack, stack_t)
    return hit


apply_cache_policy(sys.modules[__name__])  # after the kernels above are defined


def injection_rays(mesh, atm: Atmosphere, n: int, seed: int = 0, aoa_deg: float = 0.0):
    box = InjectionBox.around(mesh.vertices)
    drift = atm.velocity_m_s * flow_direction(aoa_deg)
    flux = face_fluxes(box, drift, atm.number_densities, atm.thermal_speeds)
    alloc = allocate(flux, 100_000)
    ks, fs = np.nonzero(alloc)
    off = np.concatenate([[0], np.cumsum(alloc[ks, fs])]).astype(np.int64)
    weight = flux[ks, fs] / alloc[ks, fs]  # unused by the rays; the record carries it for the DSMC
    inj = Injection(ks.astype(np.int64), fs.astype(np.int64), off, weight, box.lo, box.hi, drift)
    return _injection_rays(n, np.uint64(seed), inj, np.asarray(atm.thermal_speeds, float))


def rays_needed(res) -> int:
    """The rays a DSMC run's physics needs: each particle's first flight and one flight after every reflection
    (hits that end at the reflection cap and leaked particles fly no further). The convex shortcut skips casting
    the exit rays; `rays_cast` says how many were cast."""
    return int(res.n_particles + res.hits["total_hits"] - res.reflection_cap_hits - res.leaked_particles)


def embree_caster(mesh, o, d):
    """trimesh + embreex's caster for `mesh`, its scene built and the rays (o, d) cast once untimed (the first
    full-size casts of a process ran 1.3-2x slower: first touches of their buffers' pages); None without embreex."""
    try:
        from trimesh.ray.ray_pyembree import RayMeshIntersector
    except ImportError:
        return None
    caster = RayMeshIntersector(mesh)
    caster.intersects_first(o, d)
    return caster


# BLAS on one thread throughout, not only inside run_dsmc: OpenBLAS's workers spin for ~0.1 s after each large
# numpy product (the ray setup, trimesh's ray queries), and that spinning is counted in the process CPU of
# whatever is timed next, the DSMC or Embree (docs/speed.md, *Threads*)
@blas_on_one_thread
def bench_mesh(name, mesh, n_particles: int, threads: int, surface: Surface, repeats: int = 5,
               convex_shortcut: bool = True) -> dict:
    atm = Atmosphere.paper_350km()
    bvh = build_bvh(mesh.vertices, mesh.faces)
    run_dsmc(mesh, atm, surface, 10_000, seed=0, threads=threads, bvh=bvh)  # warm-up (loads/compiles kernels)
    # process CPU seconds of a run's set-up and reduction (a 1e4-particle run), subtracted from the CPU
    # seconds of the timed runs: a measure of the tracing work that other jobs on the machine disturb less
    # than wall time does (with 1 thread; with more it is the work summed over the threads)
    setup_cpu = np.inf
    for _ in range(repeats):
        c0 = time.process_time()
        run_dsmc(mesh, atm, surface, 10_000, seed=0, threads=threads, bvh=bvh, convex_shortcut=convex_shortcut)
        setup_cpu = min(setup_cpu, time.process_time() - c0)

    # every timed run has seed 0: the same work each time (a run's numbers do not depend on the thread count)
    def dsmc_run():
        c0 = time.process_time()
        res = run_dsmc(mesh, atm, surface, n_particles, seed=0, threads=threads, bvh=bvh,
                       convex_shortcut=convex_shortcut)
        return res, time.process_time() - c0 - setup_cpu

    first, _ = dsmc_run()  # untimed: the full-size warm-up, and the run whose rays Embree casts
    rays = rays_needed(first)
    o, d = injection_rays(mesh, atm, rays, seed=1)
    old = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        _cast_all(o[:1000], d[:1000], bvh.arrays(), threads)
        t0 = time.perf_counter()
        own_hit = _cast_all(o, d, bvh.arrays(), threads)
        own_s = time.perf_counter() - t0
    finally:
        numba.set_num_threads(old)
    caster = embree_caster(mesh, o, d)
    # The DSMC's runs and Embree's casts alternate, one of each per repeat: on a shared VM a core's speed moves by
    # tens of per cent for tens of seconds (benchmarks/timing/bench_host_drift.py once caught the DSMC 40 % slower for
    # twenty rounds while a fixed serial loop moved 5 %: docs/dsmc.md, *Benchmark*), and a block of DSMC runs
    # followed by a block of Embree casts would time the two in different phases of the host.
    # `dsmc_over_embree_paired` is the median over the repeats of the ratio within each pair, the figure that
    # such drift disturbs least. Embree's casts are slower in a
    # pattern of their own: every third cast of 1.7e6 rays took 1.6-2.2x the others, because glibc had handed
    # the last call's buffers back to the system and their pages were touched anew (with MALLOC_MMAP_THRESHOLD_
    # and MALLOC_TRIM_THRESHOLD_ set high the pattern went away). The minimum leaves those casts out, and so does
    # the median while fewer than half of the casts are slowed.
    best, dsmc_cpu, embree_s, embree_cpu, embree_hit, pair_ratios = None, np.inf, np.inf, np.inf, None, []
    for _ in range(repeats):
        res, cpu = dsmc_run()
        dsmc_cpu = min(dsmc_cpu, cpu)
        if best is None or res.trace_s < best.trace_s:
            best = res
        if caster is not None:
            t0, c0 = time.perf_counter(), time.process_time()
            embree_hit = caster.intersects_first(o, d)
            wall = time.perf_counter() - t0
            embree_s, embree_cpu = min(embree_s, wall), min(embree_cpu, time.process_time() - c0)
            pair_ratios.append(res.trace_s / wall)
    out = {
        "mesh": name, "triangles": len(mesh.faces), "bvh_nodes": bvh.n_nodes, "bvh_depth": bvh.depth(),
        "threads": threads, "particles": best.n_particles, "rays": rays, "repeats": repeats,
        "dsmc_s": best.trace_s, "dsmc_cpu_s": dsmc_cpu, "dsmc_particles_per_s": best.n_particles / best.trace_s,
        "dsmc_rays_per_s": rays / best.trace_s, "rays_cast": best.hits["rays_cast"],
        "convex_shortcut": best.convex_shortcut,
        "bvh_cast_s": own_s, "bvh_rays_per_s": rays / own_s,
        "hit_fraction_first_rays": float((own_hit >= 0).mean()),
        "hits_per_particle": best.hits["hits_per_particle"],
    }
    if caster is not None:
        out |= {"embree_s": embree_s, "embree_rays_per_s": rays / embree_s,
                "embree_threads": "1 (embreex casts serially)",
                "dsmc_over_embree": best.trace_s / embree_s,
                "dsmc_over_embree_paired": float(np.median(pair_ratios)),
                "dsmc_over_embree_pairs": [float(x) for x in pair_ratios],
                "embree_cpu_s": embree_cpu, "dsmc_cpu_over_embree_cpu": dsmc_cpu / embree_cpu,
                "hit_agreement_with_embree": float((embree_hit >= 0).mean() and ((embree_hit >= 0) == (own_hit >= 0)).mean())}
    return out


def run_benchmark(n_particles: int = 1_000_000, threads: int = 2, sphere_subdivisions: int = 6,
                  alpha_t: float = 0.95, g: float = 0.95, convex_shortcut: bool = True,
                  repeats: int = 5) -> list[dict]:
    surface = Surface(alpha_t, g)
    try:  # the study's reference body, as the workflow meshes it
        from vleo.geometry.build import reference_body

        ref = reference_body()[0]
        ref_name = f"reference body (vleo.geometry, {len(ref.faces)} triangles)"
    except Exception:  # geometry helpers unavailable: an equivalent faceted cylinder
        ref = reference_cylinder()
        ref_name = "reference cylinder (128 sections)"
    meshes = [(ref_name, ref),
              (f"icosphere subdiv {sphere_subdivisions}",
               trimesh.creation.icosphere(subdivisions=sphere_subdivisions, radius=0.25))]
    return [bench_mesh(name, m, n_particles, threads, surface, repeats=repeats, convex_shortcut=convex_shortcut)
            for name, m in meshes]


def markdown(rows: list[dict]) -> str:
    cols = [("mesh", "{}"), ("triangles", "{}"), ("threads", "{}"), ("particles", "{:.3g}"), ("rays", "{:.3g}"),
            ("rays_cast", "{:.3g}"),
            ("dsmc_s", "{:.3f}"), ("dsmc_particles_per_s", "{:.3g}"), ("dsmc_rays_per_s", "{:.3g}"),
            ("bvh_rays_per_s", "{:.3g}"), ("embree_rays_per_s", "{:.3g}"), ("dsmc_over_embree", "{:.2f}"),
            ("dsmc_over_embree_paired", "{:.2f}"),
            ("dsmc_cpu_s", "{:.3f}"), ("embree_cpu_s", "{:.3f}"), ("dsmc_cpu_over_embree_cpu", "{:.2f}")]
    head = "| " + " | ".join(c for c, _ in cols) + " |"
    sep = "|" + "---|" * len(cols)
    body = ["| " + " | ".join(f.format(r[c]) if c in r else "-" for c, f in cols) + " |" for r in rows]
    return "\n".join([head, sep] + body)
