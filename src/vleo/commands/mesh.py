"""`vleo mesh`: one watertight body (STL in metres + JSON facts, optional PNG) from a profile file, the
reference cylinder or a ring design."""

from __future__ import annotations

import json
from pathlib import Path

from vleo import paper
from vleo import preflight as pf
from vleo.errors import VleoInputError
from vleo.geometry.resolution import MeshResolution


def add_parser(sub):
    p = sub.add_parser("mesh", help="build one 3D body (profile shape a/b/c, reference cylinder or ring)")
    src = p.add_mutually_exclusive_group(required=True)
    pf.add_input(src, "--profile", kind="text", help="profile CSV (x_m,f_m) from `vleo optimise`; its JSON sidecar gives the shape")
    src.add_argument("--reference", action="store_true", help="the reference cylinder")
    pf.add_choice(src, "--ring", type=int, choices=(1, 2, 3), help="ring design (1), (2) or (3)")
    pf.add_input(src, "--combined", kind="text", nargs=3, metavar=("A_CSV", "B_CSV", "C_CSV"),
                     help="render the three shapes (a), (b), (c) from their profiles into one PNG (--out)")
    pf.add_choice(p, "--shape", choices=("a", "b", "c"), help="3D shape for --profile (default: from the sidecar)")
    pf.add_checked(p, "--radius", spec=pf.Check(check_radius, bad=["abc", "-1", "nan", "0", "inf", "1e308"]),
                   default="constraint",
                   help="reference radius: 'constraint' (sqrt(V/(pi L)), default), 'paper' (0.05 m) or metres")
    pf.add_number(p, "--length-m", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", default=paper.LENGTH_M,
                  help="body length for --reference/--ring")
    pf.add_number(p, "--volume-m3", lo=0.0, hi=pf.VOLUME_LIMIT_M3, lo_open=True, unit="m^3", default=paper.VOLUME_M3,
                  help="body volume for --reference/--ring")
    pf.add_number(p, "--tube-length-m", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", default=None,
                  help="ring 2: fix the tube length instead of optimising it")
    pf.add_number(p, "--tube-crossings", lo=0.0, hi=1000.0, lo_open=True, default=3.0,
                  help="ring 3: ray crossings of the tube")
    pf.add_choice(p, "--ring-objective", default="specular_drag",
                   choices=("specular_drag", "mirror_momentum", "frontal_area"),
                   help="ring 2 design rule for the free tube length (default: least fully specular drag)")
    pf.add_number(p, "--n-around", lo=16, hi=4096, integer=True, default=MeshResolution.n_around,
                  help="facets around round sections")
    pf.add_number(p, "--n-along", lo=1, hi=64, integer=True, default=MeshResolution.n_along,
                  help="subdivisions per profile section")
    pf.add_output(p, "--out", suffixes=(".stl", ".png"), required=True,
                  help="output STL (binary, metres; the JSON goes beside it), or the PNG for --combined")
    pf.add_output(p, "--png", suffixes=(".png",), nargs="?", const=True, default=None,
                   help="also render a PNG (beside the STL, or at the given path)")
    p.set_defaults(func=run)


def check_options(args) -> None:
    """Every option value, before any work (ranges as in the config schema)."""
    pf.number("--n-around", args.n_around, 16, 4096)
    pf.number("--n-along", args.n_along, 1, 64)
    pf.number("--length-m", args.length_m, 0.0, pf.LENGTH_LIMIT_M, lo_open=True, unit="m")
    pf.number("--volume-m3", args.volume_m3, 0.0, pf.VOLUME_LIMIT_M3, lo_open=True, unit="m^3")
    pf.number("--tube-length-m", args.tube_length_m, 0.0, pf.LENGTH_LIMIT_M, lo_open=True, unit="m")
    pf.number("--tube-crossings", args.tube_crossings, 0.0, 1000.0, lo_open=True)
    check_radius("--radius", args.radius)
    want = ".png" if args.combined else ".stl"
    if Path(args.out).suffix.lower() != want:
        raise VleoInputError(f"--out must name a {want} file {'for --combined' if args.combined else '(the STL)'}, "
                             f"got {args.out!r}")


def check_radius(option, value) -> None:
    """'constraint', 'paper' or a radius in metres, (0, LENGTH_LIMIT_M]."""
    if value not in ("constraint", "paper"):
        try:
            r = float(value)
        except ValueError:
            raise VleoInputError(f"{option} must be 'constraint', 'paper' or metres, got {value!r}") from None
        pf.number(option, r, 0.0, pf.LENGTH_LIMIT_M, lo_open=True, unit="m")


def _profile_inputs(paths) -> dict:
    inputs = {}
    for opt, p in paths:
        inputs[opt] = p
        inputs[f"{opt} sidecar"] = Path(p).with_suffix(".json")
    return inputs


def run(args) -> int:
    from vleo.geometry.build import profile_file_body, reference_body, ring_body  # trimesh: only in a run
    from vleo.geometry.mesh_checks import check_size

    check_options(args)
    res = MeshResolution(args.n_around, args.n_along)
    design = None
    if args.combined:
        from vleo.plots.bodies import render_shapes

        outputs = pf.OutputSet("mesh", _profile_inputs(("--combined", p) for p in args.combined), {"--out": args.out})
        with outputs:
            labels = ("(a) rotated", "(b) extruded", "(c) overlap")
            meshes = {lab: profile_file_body(path, shape, res)[0]
                      for lab, path, shape in zip(labels, args.combined, "abc")}
            render_shapes(meshes, outputs.path("--out"))
        print(args.out)
        return 0
    out = Path(args.out)
    png = args.png if args.png is not True else out.with_suffix(".png")
    outs = {"--out": out, "--png": png if args.png is not True else None}
    sidecars = {"--out": [out.with_suffix(".json")] + ([png] if args.png is True else [])}
    inputs = _profile_inputs([("--profile", args.profile)]) if args.profile else {}
    outputs = pf.OutputSet("mesh", inputs, outs, sidecars=sidecars)
    with outputs:
        if args.profile:
            mesh, info = profile_file_body(args.profile, args.shape, res)
            title = f"shape ({info['shape']}), tail {info.get('tail_pct')} %"
        elif args.reference:
            mesh, info = reference_body(args.length_m, args.volume_m3, args.radius, res)
            title = "reference cylinder"
        else:
            kw = {}
            if args.ring == 2:
                kw = {"objective": args.ring_objective, "tube_length_m": args.tube_length_m}
            elif args.ring == 3:
                kw = {"tube_crossings": args.tube_crossings}
            mesh, info, design = ring_body(args.ring, args.length_m, args.volume_m3, res, **kw)
            title = f"ring ({args.ring})"
        warnings: list[str] = []
        check_size(mesh, "body", warnings)
        if warnings:
            info["warnings"] = warnings
        staged_png = True if args.png is True else (outputs.path("--png") if args.png else None)
        from vleo.plots.bodies import write_with_png  # matplotlib: only in a run, not at `vleo --help`

        info = write_with_png(mesh, info, outputs.path("--out"), staged_png, title, design)
    keys = ("body", "shape", "volume_m3", "length_m", "a_ref_m2", "area_m2", "n_faces", "watertight", "genus")
    print(json.dumps({k: info.get(k) for k in keys}))
    return 0
