"""`vleo aero MESH.stl ...`: attitude database of a closed mesh from the exact panel model of the DSMC wall."""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from vleo import preflight as pf
from vleo.errors import VleoInputError

if TYPE_CHECKING:
    import numpy as np

MAX_ATTITUDES = pf.MAX_ATTITUDES
MAX_SHADING_SAMPLES = 32  # per panel edge: 32^2 = 1024 sample points per panel
MAX_SHADING_POINTS = 20_000_000  # panels x samples^2: two (N, 3) float64 arrays, about 1 GB, cast per attitude


def parse_angles(text: str, name: str, lo: float = -pf.AOA_LIMIT_DEG, hi: float = pf.AOA_LIMIT_DEG) -> np.ndarray:
    """Degrees from 'start:stop:step' (stop included when on the grid), a single value or a comma list, each
    in [lo, hi], at most MAX_ATTITUDES values (`vleo.preflight.angles`)."""
    return pf.angles(name, text, lo, hi, MAX_ATTITUDES)


def check_references(args) -> None:
    """--a-ref and --l-ref, when given, are positive (shared by `vleo aero` and `vleo stability`)."""
    pf.number("--a-ref", args.a_ref, 0.0, pf.AREA_LIMIT_M2, lo_open=True, unit="m^2")
    pf.number("--l-ref", args.l_ref, 0.0, pf.LENGTH_LIMIT_M, lo_open=True, unit="m")


def free_stream(args):
    """The atmosphere of --atmosphere (default: the paper's Table 3), reduced to --species if given."""
    from vleo.physics.atmosphere import Atmosphere

    atm = pf.atmosphere_input("--atmosphere", args.atmosphere) if args.atmosphere else Atmosphere.paper_350km()
    if args.species is not None:
        try:
            atm = atm.subset(pf.species_list("--species", args.species))
        except VleoInputError as exc:
            raise VleoInputError(f"--species: {exc}" if "--species" not in str(exc) else str(exc)) from None
    return atm


def parse_point(text: str, name: str) -> np.ndarray:
    return pf.point(name, text)


def add_panel_options(p) -> None:
    """Free stream, references and shading of the panel-model commands (vleo aero, vleo stability)."""
    pf.add_input(p, "--atmosphere", kind="atmosphere", default=None,
                 help="atmosphere JSON (as written by `vleo atmosphere --out`)")
    pf.add_checked(p, "--species", spec=pf.SPECIES, default=None,
                   help="comma-separated subset of the species, e.g. O,N2")
    pf.add_number(p, "--wall-temperature", lo=0.0, hi=pf.WALL_TEMPERATURE_LIMIT_K, lo_open=True, unit="K",
                  default=300.0, help="wall temperature, K")
    pf.add_number(p, "--a-ref", lo=0.0, hi=pf.AREA_LIMIT_M2, lo_open=True, unit="m^2", default=None,
                  help="reference area, m^2 (default: frontal area along x)")
    pf.add_number(p, "--l-ref", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", default=None,
                  help="reference length, m (default: body length along x)")
    pf.add_checked(p, "--shading", spec=pf.Choice(("auto", "on", "off")), default="auto",
                   help="auto (ray-cast unless convex), on or off")


def add_parser(sub):
    p = sub.add_parser("aero", help="attitude database (forces, moments, coefficients) from the exact panel model")
    pf.add_input(p, "mesh", help="triangle mesh (STL, OBJ, PLY; closed shells and open sheets, vleo mesh check), "
                                 "nose at x = 0, flow along +x")
    pf.add_units(p)
    from vleo.commands.dsmc import add_wall_options

    add_wall_options(p)
    pf.add_checked(p, "--aoa", spec=pf.Angles(-pf.AOA_LIMIT_DEG, pf.AOA_LIMIT_DEG), default="0",
                   help="angles of attack, degrees: start:stop:step, a value or a list")
    pf.add_checked(p, "--sideslip", spec=pf.Angles(-pf.SIDESLIP_LIMIT_DEG, pf.SIDESLIP_LIMIT_DEG), default="0",
                   help="sideslip angles, degrees: start:stop:step, a value or a list")
    pf.add_checked(p, "--cg", spec=pf.POINT, default=None,
                   help="moment reference point x,y,z in m (default: volume centroid)")
    from vleo.walls import WALL_MODELS

    pf.add_checked(p, "--model", spec=pf.Check(_check_model, bad=["fastest", "", "MAXWELL"]), default=None,
                   help=f"panel model: the exact stress of the wall law ({', '.join(WALL_MODELS)}; the default, the "
                        f"law of --wall-model), or a Sentman approximation of the maxwell wall: sentman (alpha_T = 1) "
                        f"or appendix_b (the paper's sigma, sigma'); piclas: deprecated name of maxwell")
    add_panel_options(p)
    pf.add_number(p, "--shading-samples", lo=1, hi=MAX_SHADING_SAMPLES, integer=True, default=1,
                  help=f"shading sample points per panel edge (k^2 per panel; panels x k^2 at most "
                       f"{MAX_SHADING_POINTS:.0e}, about 1 GB)")
    p.add_argument("--png", action="store_true", help="also write OUT.png: C_D and C_pitch over the attitudes")
    pf.add_output(p, "--out", suffixes=(".csv",), required=True,
                  help="DB.csv (a DB.json sidecar is written beside it)")
    # `--aoa -10:10:1`: let words that start with -digit be values (argparse only knows plain negative
    # numbers); no option of this command starts with a digit
    p._negative_number_matcher = re.compile(r"^-\.?\d")
    p.set_defaults(func=run)


def _check_model(option, value):
    from vleo.aero.loads import DEPRECATED_MODELS, MODELS

    if value not in MODELS and value not in DEPRECATED_MODELS:
        raise VleoInputError(f"{option}: unknown model {value!r} (use one of {', '.join(MODELS)})")


def run(args) -> int:
    import numpy as np

    from vleo import __version__
    from vleo.io import write_json

    t0 = time.perf_counter()
    from vleo.aero import AeroMesh, database
    from vleo.aero.loads import DEPRECATED_MODELS, MODELS, SENTMAN_MODELS
    from vleo.walls.maxwell_table import shared_wall_table

    # --- every input check before any work or output (the option limits: vleo.preflight.check_parsed)
    out = Path(args.out)
    from vleo.commands.dsmc import wall_label, wall_surface

    pf.number("--wall-temperature", args.wall_temperature, 0.0, pf.WALL_TEMPERATURE_LIMIT_K, lo_open=True, unit="K")
    surface = wall_surface(args, args.wall_temperature)
    if args.model in DEPRECATED_MODELS:
        print(f"vleo aero: note: --model {args.model} is deprecated, use --model {DEPRECATED_MODELS[args.model]}",
              file=sys.stderr)
        args.model = DEPRECATED_MODELS[args.model]
    if args.model is None:
        args.model = surface.model
    if args.model not in MODELS:
        raise VleoInputError(f"--model: unknown model {args.model!r} (use one of {', '.join(MODELS)})")
    if args.model != surface.model and not (args.model in SENTMAN_MODELS and surface.model == "maxwell"):
        raise VleoInputError(f"--model {args.model} does not go with --wall-model {args.wall_model} "
                             "(a wall law's model takes that law's wall; sentman and appendix_b the maxwell wall)")
    if args.shading not in ("auto", "on", "off"):
        raise VleoInputError(f"--shading must be auto, on or off, got {args.shading!r}")
    pf.number("--shading-samples", args.shading_samples, 1, MAX_SHADING_SAMPLES)
    aoa = parse_angles(args.aoa, "--aoa", -pf.AOA_LIMIT_DEG, pf.AOA_LIMIT_DEG)
    beta = parse_angles(args.sideslip, "--sideslip", -pf.SIDESLIP_LIMIT_DEG, pf.SIDESLIP_LIMIT_DEG)
    if aoa.size * beta.size > MAX_ATTITUDES:
        raise VleoInputError(f"--aoa x --sideslip: {aoa.size} x {beta.size} attitudes is more than {MAX_ATTITUDES}")
    cg = parse_point(args.cg, "--cg") if args.cg is not None else None
    check_references(args)
    sidecars = [out.with_suffix(".json")] + ([out.with_suffix(".png")] if args.png else [])
    outputs = pf.OutputSet("aero", {"MESH": args.mesh, "--atmosphere": args.atmosphere}, {"--out": out},
                           sidecars={"--out": sidecars})
    with outputs:
        atm = free_stream(args)
        from vleo.geometry.mesh_io import read_command_mesh

        size_warnings: list = []
        mesh = read_command_mesh(args.mesh, args.units, size_warnings)  # the checks and messages of `vleo dsmc`
        am = AeroMesh.from_mesh(mesh)
        check_shading_points(len(am.areas), args.shading_samples, args.shading)
        warnings = []
        if cg is not None:
            lo, hi = am.bounds
            if np.any(cg < lo) or np.any(cg > hi):
                warnings.append(f"--cg {cg.tolist()} m lies outside the mesh bounding box "
                                f"{lo.tolist()} .. {hi.tolist()} m")
        for w in warnings:
            print(f"vleo aero: warning: {w}", file=sys.stderr)
        warnings = size_warnings + warnings  # the size warning is printed already

        # --- compute, then write (staged; the CSV, its JSON and PNG land together)
        if args.model == "maxwell":  # the exact Maxwell wall's panel model is compiled (numba); the others are numpy
            from vleo.first_run import AERO_ENTRY_POINTS, notice_if_cold

            notice_if_cold("aero", "the panel model's kernel", AERO_ENTRY_POINTS, "a few seconds")
        table = shared_wall_table(atm, surface) if args.model == "maxwell" else None  # once per surface
        df = database(am, atm, surface, aoa, beta, args.model, cg, args.a_ref, args.l_ref, args.shading,
                      args.shading_samples, table)
        ref = am.volume_centroid_m if cg is None else cg
        meta = {
            "mesh": str(Path(args.mesh)), "n_panels": len(am.areas), "model": args.model,
            "alpha_t": getattr(surface, "alpha_t", None), "g": getattr(surface, "g", None),
            "wall_temperature_K": surface.wall_temperature_K, "wall_model": surface.model,
            "alpha_n": getattr(surface, "alpha_n", None), "sigma_t": getattr(surface, "sigma_t", None),
            "atmosphere": atm.as_table(), "dynamic_pressure_Pa": atm.dynamic_pressure_Pa,
            "reference_point_m": ref, "reference_point": "--cg" if cg is not None else "volume centroid",
            "a_ref_m2": float(df["a_ref_m2"].iloc[0]), "l_ref_m": float(df["l_ref_m"].iloc[0]),
            "a_ref": "--a-ref" if args.a_ref is not None else "projected area along +x (frontal area at zero attitude)",
            "l_ref": "--l-ref" if args.l_ref is not None else "body length along x",
            "convex": am.convex, "shading": args.shading, "shading_samples": args.shading_samples,
            "max_shaded_fraction": float(df["shaded_fraction"].max()),
            "aoa_deg": aoa, "sideslip_deg": beta, "n_attitudes": len(df),
            "kernel_quadrature_rel_error": table.quadrature_rel_error if table is not None else None,
            "frames": "vleo.physics.frames: u(chi, beta) = (cos chi cos beta, sin chi cos beta, sin beta), l = (-sin "
                      "chi, cos chi, 0), s = u x l; c_roll = M_x, c_pitch = M_z, c_yaw = M_y on q A_ref L_ref",
            "warnings": warnings, "vleo_version": __version__, "csv": out.name,
        }
        from vleo.geometry.intake import add_mesh_record

        add_mesh_record(meta, mesh, f"mesh {args.mesh!r}", "aero")
        staged = outputs.path("--out")
        df.to_csv(staged, index=False, float_format="%.10g")
        meta["wall_s"] = time.perf_counter() - t0
        write_json(staged.with_suffix(".json"), meta)
        if args.png:
            from vleo.plots.aero import plot_database

            plot_database(df, staged.with_suffix(".png"),
                          f"{Path(args.mesh).name}: {args.model}, {wall_label(surface)}")
    print(f"{len(df)} attitudes, {len(am.areas)} panels, C_D {df['cd'].min():.4f} .. {df['cd'].max():.4f}, "
          f"max shaded fraction {meta['max_shaded_fraction']:.3f} -> {out}")
    return 0


def check_shading_points(n_panels: int, samples: int, shading: str) -> None:
    """panels x samples^2 shading points at most MAX_SHADING_POINTS (memory and time of one attitude)."""
    if shading != "off" and samples > 1 and n_panels * samples**2 > MAX_SHADING_POINTS:
        raise VleoInputError(f"--shading-samples {samples}: {n_panels} panels x {samples}^2 = "
                             f"{n_panels * samples**2} shading points is more than {MAX_SHADING_POINTS} "
                             f"(about 1 GB); use fewer samples or a coarser mesh")
