"""`vleo bench`: DSMC speed (particles/s, rays/s) beside trimesh + embreex casting the same rays."""

from __future__ import annotations

from vleo import preflight as pf
from vleo.errors import VleoInputError
from vleo.io import write_json


def add_parser(sub):
    p = sub.add_parser("bench", help="benchmark the DSMC engine against Embree ray casting")
    pf.add_number(p, "--particles", lo=10_000, hi=1e10, integer=True, default=1_000_000,
                  help="particles per DSMC run (at least 10000 for a meaningful benchmark)")
    pf.add_number(p, "--threads", lo=1, hi=pf.max_threads, integer=True, default=2, help="numba threads")
    pf.add_number(p, "--sphere-subdivisions", lo=1, hi=7, integer=True, default=6,
                  help="icosphere level (6: 81920 triangles)")
    p.add_argument("--no-convex-shortcut", action="store_true",
                   help="cast the exit ray after a reflection even on convex bodies (every ray the physics needs)")
    pf.add_number(p, "--repeats", lo=1, hi=100, integer=True, default=5,
                  help="timed runs per mesh, each a DSMC run followed by Embree casting the same rays")
    pf.add_output(p, "--out", suffixes=(".json",), default=None, help="write the figures as JSON")
    p.set_defaults(func=run)


def run(args) -> int:
    import numba

    from vleo.dsmc.bench import markdown, run_benchmark

    if args.particles < 10_000:
        raise VleoInputError(f"--particles must be >= 10000 for a meaningful benchmark, got {args.particles}")
    pf.number("--particles", args.particles, 10_000, 1e10)
    pf.number("--threads", args.threads, 1, numba.config.NUMBA_NUM_THREADS)
    pf.number("--repeats", args.repeats, 1, 100)
    if not 1 <= args.sphere_subdivisions <= 7:
        raise VleoInputError(f"--sphere-subdivisions must be in 1..7, got {args.sphere_subdivisions}")
    outputs = pf.OutputSet("bench", {}, {"--out": args.out})
    with outputs:
        rows = run_benchmark(args.particles, args.threads, args.sphere_subdivisions,
                             convex_shortcut=not args.no_convex_shortcut, repeats=args.repeats)
        print(markdown(rows))
        if args.out:
            write_json(outputs.path("--out"), rows)
    return 0
