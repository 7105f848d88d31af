"""`vleo bench`: DSMC speed (particles/s, rays/s) beside trimesh + embreex casting the same rays."""

from __future__ import annotations

from vleo import preflight as pf
from vleo.errors import VleoInputError
from vleo.io import write_json


def add_parser(sub):
    p = sub.add_parser("bench", help="benchmark the DSMC engine against Embree ray casting")
    p.add_argument("--particles", type=int, default=1_000_000)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--sphere-subdivisions", type=int, default=6, help="icosphere level (6: 81920 triangles)")
    p.add_argument("--no-convex-shortcut", action="store_true",
                   help="cast the exit ray after a reflection even on convex bodies (every ray the physics needs)")
    p.add_argument("--repeats", type=int, default=5,
                   help="timed runs per mesh, each a DSMC run followed by Embree casting the same rays")
    p.add_argument("--out", default=None, help="write the figures as JSON")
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
