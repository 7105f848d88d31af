"""`vleo freeform --alpha-t A --g G -o design.json [--mesh out.stl]`: free-form convex body of least
panel-model drag (vleo.design.freeform, docs/freeform.md)."""

from __future__ import annotations

import sys
from pathlib import Path

from vleo import paper
from vleo import preflight as pf
from vleo.errors import VleoInputError

MESH_SUFFIXES = (".stl", ".obj", ".ply")


def add_parser(sub):
    p = sub.add_parser("freeform", help="3D free-form convex body of least drag (exact panel model, SLSQP)",
                       description="Convex polytope with fixed normals and free support values, optimised for "
                                   "the exact panel-model drag of the DSMC's wall at fixed volume and length. "
                                   "Writes the design JSON (spec, normals, h, metrics) and optionally its mesh.")
    pf.add_number(p, "--alpha-t", lo=0.0, hi=1.0, required=True, help="energy accommodation alpha_T")
    pf.add_number(p, "--g", lo=0.0, hi=1.0, required=True, help="diffuse fraction g")
    pf.add_number(p, "--wall-temperature", lo=0.0, hi=pf.WALL_TEMPERATURE_LIMIT_K, lo_open=True, unit="K",
                  default=paper.WALL_TEMPERATURE_K, help="K (default 300)")
    pf.add_input(p, "--atmosphere", kind="atmosphere", default=None,
                 help="JSON atmosphere (as written by `vleo atmosphere --out`)")
    pf.add_number(p, "--length", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", default=paper.LENGTH_M,
                  help="body length limit, m (default 0.5)")
    pf.add_number(p, "--volume", lo=0.0, hi=pf.VOLUME_LIMIT_M3, lo_open=True, unit="m^3", default=paper.VOLUME_M3,
                  help="body volume, m^3 (default 4e-3)")
    pf.add_checked(p, "--symmetry", spec=pf.Choice(("axisymmetric", "quad", "mirror", "none")), default="mirror",
                   help="axisymmetric, quad, mirror (default) or none")
    pf.add_number(p, "--n-polar", lo=2, hi=64, integer=True, default=6,
                  help="polar intervals per hemisphere (default 6: 15 deg)")
    pf.add_number(p, "--n-azimuth", lo=4, hi=256, integer=True, default=16, help="normals per ring (default 16)")
    pf.add_number(p, "--max-radius", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", default=None,
                  help="lateral envelope: every side plane within this distance of the axis, m (default none)")
    pf.add_number(p, "--tail", lo=0.0, hi=100.0, hi_open=True, unit="%", default=0.0,
                  help="tail share of the length in %% (default 0: free rear)")
    pf.add_number(p, "--tail-angle", lo=0.0, hi=90.0, lo_open=True, hi_open=True, unit="deg",
                  default=paper.TAIL_ANGLE_DEG, help="deg (default 8)")
    g = p.add_mutually_exclusive_group()
    pf.add_number(g, "--payload-box", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", nargs=3,
                  metavar=("LX", "LY", "LZ"), default=None, help="a centred box payload that must fit inside, m")
    pf.add_number(g, "--payload-cylinder", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", nargs=2,
                  metavar=("LENGTH", "RADIUS"), default=None,
                  help="a centred cylinder payload (axis x) that must fit inside, m")
    pf.add_number(p, "--chi-max", lo=0.0, hi=90.0, hi_open=True, unit="deg", default=0.0,
                  help="average the drag over chi in [0, CHI_MAX] deg")
    pf.add_number(p, "--sideslip-max", lo=0.0, hi=90.0, hi_open=True, unit="deg", default=0.0,
                  help="... and sideslip in [0, SIDESLIP_MAX] deg")
    pf.add_number(p, "--n-attitudes", lo=1, hi=100, integer=True, default=5,
                  help="samples per averaged angle (default 5)")
    pf.add_number(p, "--starts", lo=1, hi=100, integer=True, default=3, help="multi-start count (default 3)")
    pf.add_number(p, "--seed", lo=0, hi=2**32 - 1, integer=True, default=0, help="seed of the random starts")
    p.add_argument("--no-revolved-start", action="store_true",
                   help="skip the start from the best revolved design (vleo optimise --objective piclas)")
    pf.add_output(p, "-o", "--out", suffixes=(".json",), required=True, help="design JSON")
    pf.add_output(p, "--mesh", suffixes=MESH_SUFFIXES, default=None,
                  help="also write the closed triangle mesh (.stl, .obj or .ply)")
    p.set_defaults(func=run)


def spec_from_args(args):
    from vleo.design.freeform import FreeformSpec

    payload = None
    if args.payload_box is not None:
        payload = {"box": list(args.payload_box)}
    elif args.payload_cylinder is not None:
        payload = {"cylinder": list(args.payload_cylinder)}
    pf.number("--tail", args.tail, 0.0, 100.0, hi_open=True, unit="%")
    return FreeformSpec(length_m=args.length, volume_m3=args.volume, n_polar=args.n_polar,
                        n_azimuth=args.n_azimuth, symmetry=args.symmetry, tail_fraction=args.tail / 100.0,
                        tail_angle_deg=args.tail_angle, payload=payload, chi_max_deg=args.chi_max,
                        sideslip_max_deg=args.sideslip_max, n_attitudes=args.n_attitudes, starts=args.starts,
                        seed=args.seed, max_radius_m=args.max_radius)


def run(args) -> int:
    out = Path(args.out)
    if out.suffix.lower() != ".json":
        raise VleoInputError(f"--out must name a .json file, got {args.out!r}")
    if args.mesh is not None and Path(args.mesh).suffix.lower() not in MESH_SUFFIXES:
        raise VleoInputError(f"--mesh must name a {', '.join(MESH_SUFFIXES)} file, got {args.mesh!r}")
    pf.number("--alpha-t", args.alpha_t, 0.0, 1.0)
    pf.number("--g", args.g, 0.0, 1.0)
    pf.number("--wall-temperature", args.wall_temperature, 0.0, pf.WALL_TEMPERATURE_LIMIT_K, lo_open=True, unit="K")
    pf.number("--length", args.length, 0.0, pf.LENGTH_LIMIT_M, lo_open=True, unit="m")
    pf.number("--volume", args.volume, 0.0, pf.VOLUME_LIMIT_M3, lo_open=True, unit="m^3")
    spec = spec_from_args(args)  # every value checked (exit 2 naming it) before any work
    outputs = pf.OutputSet("freeform", {"--atmosphere": args.atmosphere}, {"--out": out, "--mesh": args.mesh})
    with outputs:
        return _run(args, spec, outputs)


def _run(args, spec, outputs) -> int:
    from vleo import __version__
    from vleo.design.freeform import optimise_freeform
    from vleo.io import write_json
    from vleo.physics.atmosphere import Atmosphere
    from vleo.walls import Surface

    atm = pf.atmosphere_input("--atmosphere", args.atmosphere) if args.atmosphere else Atmosphere.paper_350km()
    surface = Surface(args.alpha_t, args.g, args.wall_temperature)
    res = optimise_freeform(spec, atm, surface, revolved_start=not args.no_revolved_start)
    d = res.to_json()
    d["atmosphere"] = atm.as_table()
    d["vleo_version"] = __version__
    if args.mesh is not None:
        mesh = res.mesh()
        d["mesh"] = {"path": str(args.mesh), "n_triangles": int(len(mesh.faces))}
        mesh.export(outputs.path("--mesh"))
    write_json(outputs.path("--out"), d)
    m = res.metrics()
    if not res.converged:
        print("vleo freeform: warning: SLSQP did not report success for the best start (constraints hold)",
              file=sys.stderr)
    print(f"freeform {spec.symmetry}, alpha_T {surface.alpha_t:g}, g {surface.g:g}: drag {m['drag_N']:.6g} N "
          f"({m['drag_vs_cylinder_pct']:+.2f} % vs the cylinder of equal V, L), {m['n_faces']} faces, "
          f"frontal area {m['frontal_area_m2']:.4g} m^2, length {m['length_m']:.4g} m, {m['wall_s']:.1f} s -> {args.out}"
          + (f", {args.mesh}" if args.mesh else ""))
    return 0
