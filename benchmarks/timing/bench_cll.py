"""Per-hit cost of the CLL wall kernel against PICLas' Maxwell wall (not a test).

`python benchmarks/timing/bench_cll.py [--hits 200000] [--repeats 80]`: both kernels in the same tight njit loop
over the same arriving velocities and wall normals (one particle stream per hit, as in the DSMC), after a
warm-up; best of `repeats`. Prints a markdown table for docs/cll.md.

`python benchmarks/timing/bench_cll.py --dsmc [--particles 1000000] [--dsmc-repeats 5] [--threads 1]`: the full
`run_dsmc` on the reference body (the study's reference cylinder) with the Maxwell wall and with CLL walls,
runs alternating within each repeat, best trace time per wall hit (`trace_s / hits.total_hits`)."""

import argparse
import os
import time

import numpy as np
from numba import njit

from vleo.rng import stream_key
from vleo.walls.cll_kernel import reflect_cll
from vleo.walls.maxwell_kernel import reflect


@njit(cache=False)  # compiled fresh: a cached loop would not see edits of the kernels it inlines
def _loop_maxwell(v, n, g, alpha_t, c_w, seed):
    acc = 0.0
    for i in range(v.shape[0]):
        state = stream_key(seed, i)
        rx, ry, rz, state = reflect(v[i, 0], v[i, 1], v[i, 2], n[i, 0], n[i, 1], n[i, 2], g, alpha_t, c_w, state)
        acc += rx + ry + rz
    return acc


@njit(cache=False)  # compiled fresh: a cached loop would not see edits of the kernels it inlines
def _loop_cll(v, n, alpha_n, sigma_t, c_w, seed):
    acc = 0.0
    for i in range(v.shape[0]):
        state = stream_key(seed, i)
        rx, ry, rz, state = reflect_cll(v[i, 0], v[i, 1], v[i, 2], n[i, 0], n[i, 1], n[i, 2],
                                        alpha_n, sigma_t, c_w, state)
        acc += rx + ry + rz
    return acc


@njit(cache=False)  # compiled fresh: a cached loop would not see edits of the kernels it inlines
def _loop_keys(v, seed):
    """The loop's own cost (stream key and the sum) without a wall kernel."""
    acc = 0.0
    for i in range(v.shape[0]):
        state = stream_key(seed, i)
        acc += v[i, 0] + float(state & np.uint64(1))
    return acc


def _arrivals(m, seed=0):
    rng = np.random.default_rng(seed)
    n = rng.normal(size=(m, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    v = np.array([7600.0, 0.0, 0.0]) + rng.normal(scale=700.0, size=(m, 3))
    vn = (v * n).sum(1)
    n[vn > 0] *= -1.0  # every molecule arrives: v.n < 0
    return v, n


def _best(cases, repeats):
    """Best time of each (fn, args) case; the cases alternate within every repeat, so a load burst on the
    shared machine hits all of them alike."""
    for fn, a in cases:
        fn(*a)  # compile / load and warm up
    best = [np.inf] * len(cases)
    for _ in range(repeats):
        for k, (fn, a) in enumerate(cases):
            t0 = time.perf_counter()
            fn(*a)
            best[k] = min(best[k], time.perf_counter() - t0)
    return best


def dsmc_benchmark(particles: int, repeats: int, threads: int) -> None:
    """Full run_dsmc on the reference body: ns per wall hit of the whole trace, Maxwell vs CLL."""
    from vleo.dsmc import run_dsmc
    from vleo.geometry.build import reference_body
    from vleo.physics.atmosphere import Atmosphere
    from vleo.walls import CllSurface, Surface

    mesh = reference_body()[0]
    atm = Atmosphere.paper_350km()
    walls = [("Maxwell, alpha_T = g = 0.95", Surface(0.95, 0.95)),
             ("Maxwell, alpha_T = g = 0.65", Surface(0.65, 0.65)),
             ("CLL, alpha_n = 0.96, sigma_t = 1 (Maxwell 0.95 equivalent)", CllSurface(0.96, 1.0)),
             ("CLL, alpha_n = sigma_t = 0.5", CllSurface(0.5, 0.5))]
    for _, surf in walls:  # compile / load
        run_dsmc(mesh, atm, surf, 20_000, seed=1, threads=threads, batches=4)
    best = [np.inf] * len(walls)
    hits = [0] * len(walls)
    for _ in range(repeats):
        for k, (_, surf) in enumerate(walls):
            r = run_dsmc(mesh, atm, surf, particles, seed=1, threads=threads, batches=16)
            hits[k] = r.hits["total_hits"]
            best[k] = min(best[k], r.trace_s / hits[k])
    print(f"load average {os.getloadavg()[0]:.1f}; reference body ({len(mesh.faces)} faces), {particles:.0e} "
          f"particles, {threads} thread(s), best of {repeats}")
    print("| wall | hits | ns/hit (whole trace) | / Maxwell (0.95) |")
    print("|---|---|---|---|")
    for (name, _), h, t in zip(walls, hits, best):
        print(f"| {name} | {h} | {t * 1e9:.1f} | {t / best[0]:.2f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--hits", type=int, default=200_000)
    ap.add_argument("--repeats", type=int, default=80)
    ap.add_argument("--dsmc", action="store_true", help="full run_dsmc on the reference body instead")
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--dsmc-repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)
    if args.dsmc:
        dsmc_benchmark(args.particles, args.dsmc_repeats, args.threads)
        return
    v, n = _arrivals(args.hits)
    c_w = 560.0
    names = ["Maxwell `wall.reflect`, g = alpha_T = 0.95",
             "Maxwell `wall.reflect`, g = alpha_T = 1 (always diffuse)",
             "CLL `cll.reflect_cll`, alpha_n = sigma_t = 0.9",
             "CLL `cll.reflect_cll`, alpha_n = sigma_t = 1"]
    base, *times = _best([(_loop_keys, (v, 1)),
                          (_loop_maxwell, (v, n, 0.95, 0.95, c_w, 1)),
                          (_loop_maxwell, (v, n, 1.0, 1.0, c_w, 1)),
                          (_loop_cll, (v, n, 0.9, 0.9, c_w, 1)),
                          (_loop_cll, (v, n, 1.0, 1.0, c_w, 1))], args.repeats)
    rows = list(zip(names, times))
    ref = rows[0][1]
    print(f"load average {os.getloadavg()[0]:.1f}; hits per run: {args.hits:.0e}, best of {args.repeats}; "
          f"loop without a kernel: "
          f"{base / args.hits * 1e9:.1f} ns/hit")
    print("| kernel | ns/hit | ns/hit net of the loop | / Maxwell (0.95) |")
    print("|---|---|---|---|")
    for name, t in rows:
        print(f"| {name} | {t / args.hits * 1e9:.1f} | {(t - base) / args.hits * 1e9:.1f} | {t / ref:.2f} |")


if __name__ == "__main__":
    main()
