"""Variance per particle of the DSMC C_d with and without variance reduction (not a test).

    NUMBA_NUM_THREADS=1 python benchmarks/variance/dsmc_variance.py [--particles 1000000] [--batches 64] [--out v.json]

For each case type of the study (reference cylinder, an optimised convex body, a sphere, rings 1/2/3 at
alpha_T = g = 0.95, 0.20, 0.00) and each setting of `variance_reduction` it runs `run_dsmc` once on one
thread and reports

- v = N (stderr(C_d) / C_d)^2, the relative variance per particle (N = particles of the run; the pilot of
  "strata" is not in N but in the time), from B batches: v itself is uncertain by ~sqrt(2 / (B - 1));
- CPU seconds per particle of the whole call (pilot included), process time (the machine is shared);
- the particles and CPU seconds that reach the study's target stderr(C_d)/C_d = 0.15 %: N* = v / 0.0015^2,
  time = N* x CPU per particle (the pilot's share of the time taken as in this run)."""

from __future__ import annotations

import argparse
import json
import time

TARGET = 0.0015
SETTINGS = ("none", "wall", "strata", "wall,strata")


def cases():
    import trimesh

    from vleo.design.optimise import optimise_profile
    from vleo.geometry.build import profile_body, reference_body, ring_body
    from vleo.walls import Surface

    opt = optimise_profile("a", 0.0, Surface(0.95, 0.95))
    out = [("reference", reference_body()[0], 0.95), ("opt-a-t0", profile_body(opt.x, opt.f, "a")[0], 0.95),
           ("sphere", trimesh.creation.icosphere(subdivisions=4, radius=0.1), 0.95),
           ("sphere", trimesh.creation.icosphere(subdivisions=4, radius=0.1), 0.0)]
    for kind in (1, 2, 3):
        ring = ring_body(kind)[0]
        out += [(f"ring{kind}", ring, s) for s in (0.95, 0.20, 0.00)]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--batches", type=int, default=64)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--out", default=None)
    ap.add_argument("--only", default=None, help="comma-separated case names (reference, opt-a-t0, sphere, ring1, ...)")
    args = ap.parse_args(argv)

    from vleo.dsmc import run_dsmc
    from vleo.physics.atmosphere import Atmosphere
    from vleo.walls import Surface

    atm = Atmosphere.paper_350km()
    rows = []
    only = None if args.only is None else set(args.only.split(","))
    for name, mesh, s in cases():
        if only is not None and name not in only:
            continue
        run_dsmc(mesh, atm, Surface(s, s), 10_000, seed=0, threads=1, batches=4)  # warm-up (kernels loaded)
        for vr in SETTINGS:
            t0 = time.process_time()
            res = run_dsmc(mesh, atm, Surface(s, s), args.particles, seed=args.seed, threads=1, batches=args.batches,
                           variance_reduction=None if vr == "none" else vr)
            cpu = time.process_time() - t0
            rel = res.cd_stderr / abs(res.cd)
            v = res.n_particles * rel**2
            n_star = v / TARGET**2
            row = {"case": name, "surface": s, "variance_reduction": vr, "cd": res.cd, "cd_stderr": res.cd_stderr,
                   "v_per_particle": v, "cpu_s": cpu, "cpu_us_per_particle": 1e6 * cpu / res.n_particles,
                   "particles_for_target": n_star, "cpu_s_for_target": n_star * cpu / res.n_particles,
                   "hits_per_particle": res.hits["hits_per_particle"],
                   "vr": res.to_dict()["variance_reduction"]}
            rows.append(row)
            print(f"{name:10s} {s:4.2f} {vr:12s} Cd {res.cd:.5f} +- {res.cd_stderr:.2e}  v {v:9.4g}  "
                  f"{row['cpu_us_per_particle']:.2f} us/p  N* {n_star:9.3g}  t* {row['cpu_s_for_target']:7.2f} s",
                  flush=True)
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
