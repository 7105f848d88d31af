"""`vleo aero MESH.stl ...`: attitude database of a closed mesh from the exact panel model of the DSMC wall."""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

import numpy as np

from vleo.errors import VleoInputError

MAX_ATTITUDES = 1_000_000


def parse_angles(text: str, name: str) -> np.ndarray:
    """Degrees from 'start:stop:step' (stop included when on the grid), a single value or a comma list."""
    text = str(text).strip()
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) != 3:
                raise ValueError
            start, stop, step = parts
        else:
            values = np.array([float(p) for p in text.split(",")])
            start = stop = step = None
    except ValueError:
        raise VleoInputError(f"{name} must be 'start:stop:step', a number or a comma list, got {text!r}") from None
    if start is not None:
        if not all(np.isfinite([start, stop, step])):
            raise VleoInputError(f"{name} range must be finite, got {text!r}")
        if step == 0 or (stop - start) * step < 0:
            raise VleoInputError(f"{name} range {text!r} has no values (step 0 or pointing away from stop)")
        n = int(np.floor((stop - start) / step + 1e-9)) + 1
        if n > MAX_ATTITUDES:
            raise VleoInputError(f"{name} range {text!r} has {n} values (at most {MAX_ATTITUDES})")
        values = np.round(start + step * np.arange(n), 12)
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise VleoInputError(f"{name} must be finite, got {text!r}")
    return values


def check_references(args) -> None:
    """--a-ref and --l-ref, when given, are positive (shared by `vleo aero` and `vleo stability`)."""
    for name, v in (("--a-ref", args.a_ref), ("--l-ref", args.l_ref)):
        if v is not None and (not np.isfinite(v) or v <= 0):
            raise VleoInputError(f"{name} must be > 0, got {v!r}")


def free_stream(args):
    """The atmosphere of --atmosphere (default: the paper's Table 3), reduced to --species if given."""
    from vleo.io import read_json
    from vleo.physics.atmosphere import Atmosphere

    atm = Atmosphere.from_table(read_json(args.atmosphere)) if args.atmosphere else Atmosphere.paper_350km()
    if args.species:
        atm = atm.subset([s.strip() for s in args.species.split(",") if s.strip()])
    return atm


def parse_point(text: str, name: str) -> np.ndarray:
    try:
        p = np.array([float(v) for v in str(text).split(",")])
    except ValueError:
        p = np.array([])
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise VleoInputError(f"{name} must be three finite numbers x,y,z in metres, got {text!r}")
    return p


def add_panel_options(p) -> None:
    """Free stream, references and shading of the panel-model commands (vleo aero, vleo stability)."""
    p.add_argument("--atmosphere", default=None, help="atmosphere JSON (as written by `vleo atmosphere --out`)")
    p.add_argument("--species", default=None, help="comma-separated subset of the species, e.g. O,N2")
    p.add_argument("--wall-temperature", type=float, default=300.0, help="wall temperature, K")
    p.add_argument("--a-ref", type=float, default=None, help="reference area, m^2 (default: frontal area along x)")
    p.add_argument("--l-ref", type=float, default=None, help="reference length, m (default: body length along x)")
    p.add_argument("--shading", default="auto", help="auto (ray-cast unless convex), on or off")


def add_parser(sub):
    p = sub.add_parser("aero", help="attitude database (forces, moments, coefficients) from the exact panel model")
    p.add_argument("mesh", help="closed triangle mesh in metres (STL, OBJ, PLY), nose at x = 0, flow along +x")
    from vleo.commands.dsmc import add_wall_options

    add_wall_options(p)
    p.add_argument("--aoa", default="0", help="angles of attack, degrees: start:stop:step, a value or a list")
    p.add_argument("--sideslip", default="0", help="sideslip angles, degrees: start:stop:step, a value or a list")
    p.add_argument("--cg", default=None, help="moment reference point x,y,z in m (default: volume centroid)")
    from vleo.walls import WALL_MODELS

    p.add_argument("--model", default=None,
                   help=f"panel model: the exact stress of the wall law ({', '.join(WALL_MODELS)}; the default, the "
                        f"law of --wall-model), or a Sentman approximation of the maxwell wall: sentman (alpha_T = 1) "
                        f"or appendix_b (the paper's sigma, sigma'); piclas: deprecated name of maxwell")
    add_panel_options(p)
    p.add_argument("--shading-samples", type=int, default=1, help="shading sample points per panel edge")
    p.add_argument("--png", action="store_true", help="also write OUT.png: C_D and C_pitch over the attitudes")
    p.add_argument("--out", required=True, help="DB.csv (a DB.json sidecar is written beside it)")
    # `--aoa -10:10:1`: let words that start with -digit be values (argparse only knows plain negative
    # numbers); no option of this command starts with a digit
    p._negative_number_matcher = re.compile(r"^-\.?\d")
    p.set_defaults(func=run)


def run(args) -> int:
    from vleo import __version__
    from vleo.io import atomic_path, write_json

    t0 = time.perf_counter()
    from vleo.aero import AeroMesh, database
    from vleo.aero.loads import DEPRECATED_MODELS, MODELS, SENTMAN_MODELS
    from vleo.walls.maxwell_table import shared_wall_table

    # --- every input check before any work or output
    out = Path(args.out)
    if out.suffix.lower() != ".csv":
        raise VleoInputError(f"--out must name a .csv file, got {args.out!r}")
    from vleo.commands.dsmc import wall_label, wall_surface

    if not np.isfinite(args.wall_temperature) or args.wall_temperature <= 0:
        raise VleoInputError(f"--wall-temperature must be > 0 K, got {args.wall_temperature!r}")
    surface = wall_surface(args, args.wall_temperature)
    if args.model in DEPRECATED_MODELS:
        print(f"vleo aero: note: --model {args.model} is deprecated, use --model {DEPRECATED_MODELS[args.model]}",
              file=sys.stderr)
        args.model = DEPRECATED_MODELS[args.model]
    if args.model is None:
        args.model = surface.model
    if args.model not in MODELS:
        raise VleoInputError(f"unknown model {args.model!r} (use one of {', '.join(MODELS)})")
    if args.model != surface.model and not (args.model in SENTMAN_MODELS and surface.model == "maxwell"):
        raise VleoInputError(f"--model {args.model} does not go with --wall-model {args.wall_model} "
                             "(a wall law's model takes that law's wall; sentman and appendix_b the maxwell wall)")
    if args.shading not in ("auto", "on", "off"):
        raise VleoInputError(f"--shading must be auto, on or off, got {args.shading!r}")
    if args.shading_samples < 1:
        raise VleoInputError(f"--shading-samples must be >= 1, got {args.shading_samples!r}")
    aoa = parse_angles(args.aoa, "--aoa")
    beta = parse_angles(args.sideslip, "--sideslip")
    if aoa.size * beta.size > MAX_ATTITUDES:
        raise VleoInputError(f"{aoa.size} x {beta.size} attitudes is more than {MAX_ATTITUDES}")
    cg = parse_point(args.cg, "--cg") if args.cg is not None else None
    check_references(args)
    atm = free_stream(args)
    from vleo.geometry.mesh_checks import check_size
    from vleo.geometry.mesh_io import load_mesh

    mesh = load_mesh(args.mesh)  # the checks and messages of `vleo dsmc` (vleo.geometry.mesh_checks)
    size_warnings: list = []
    check_size(mesh, f"mesh {args.mesh!r}", size_warnings)  # likely millimetres: warned as `vleo dsmc` warns
    am = AeroMesh.from_mesh(mesh)
    warnings = []
    if cg is not None:
        lo, hi = am.bounds
        if np.any(cg < lo) or np.any(cg > hi):
            warnings.append(f"--cg {cg.tolist()} m lies outside the mesh bounding box "
                            f"{lo.tolist()} .. {hi.tolist()} m")
    for w in warnings:
        print(f"vleo aero: warning: {w}", file=sys.stderr)
    warnings = size_warnings + warnings  # the size warning is printed already

    # --- compute, then write
    table = shared_wall_table(atm, surface) if args.model == "maxwell" else None  # once per surface in a process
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
        "frames": "vleo.physics.frames: u(chi, beta) = (cos chi cos beta, sin chi cos beta, sin beta), l = (-sin chi, "
                  "cos chi, 0), s = u x l; c_roll = M_x, c_pitch = M_z, c_yaw = M_y on q A_ref L_ref",
        "warnings": warnings, "vleo_version": __version__, "csv": out.name,
    }
    with atomic_path(out) as tmp:
        df.to_csv(tmp, index=False, float_format="%.10g")
    meta["wall_s"] = time.perf_counter() - t0
    write_json(out.with_suffix(".json"), meta)
    if args.png:
        from vleo.plots.aero import plot_database

        plot_database(df, out.with_suffix(".png"), f"{Path(args.mesh).name}: {args.model}, {wall_label(surface)}")
    print(f"{len(df)} attitudes, {len(am.areas)} panels, C_D {df['cd'].min():.4f} .. {df['cd'].max():.4f}, "
          f"max shaded fraction {meta['max_shaded_fraction']:.3f} -> {out}")
    return 0
