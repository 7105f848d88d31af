"""`vleo dsmc MESH.stl ...`: collisionless DSMC of a closed mesh in the paper's free stream (docs/design.md, file contract 2)."""

from __future__ import annotations

import sys
from pathlib import Path

from vleo import preflight as pf
from vleo.errors import VleoInputError
from vleo.io import write_json
from vleo.walls import DEFAULT_WALL, WALL_LAWS, law_of, make_surface, parameter_names

WALL_OPTION_NAMES = {"wall_model": "--wall-model"} | {p.name: p.option for law in WALL_LAWS.values()
                                                       for p in law.parameters}


def add_wall_options(p) -> None:
    """--wall-model LAW and every registered law's coefficients (vleo.walls); shared with `vleo aero`, `vleo
    stability`."""
    laws = "; ".join(f"{law.name} ({law.doc}: {', '.join(q.option for q in law.parameters)})"
                     for law in WALL_LAWS.values())
    pf.add_choice(p, "--wall-model", default=DEFAULT_WALL, choices=list(WALL_LAWS), help=f"wall law: {laws}")
    for law in WALL_LAWS.values():
        for q in law.parameters:
            pf.add_number(p, q.option, dest=q.name, lo=0.0, hi=1.0, default=None,
                          help=f"{law.name}: {q.help} (required with {law.name})")


def wall_surface(args, wall_temperature_K):
    """The parameter record of the wall options' law; VleoInputError naming the option (mixed, missing, out of
    [0, 1])."""
    coefficients = {name: getattr(args, name) for name in parameter_names()}
    for name, v in coefficients.items():
        pf.number(WALL_OPTION_NAMES[name], v, 0.0, 1.0)
    return make_surface(args.wall_model, wall_temperature_K, names=WALL_OPTION_NAMES, **coefficients)


def wall_label(surface) -> str:
    return law_of(surface).label(surface)


def add_parser(sub):
    p = sub.add_parser("dsmc", help="free-molecular DSMC of a triangle mesh: solids and two-sided sheets (drag, lift, Cd, fields)")
    pf.add_input(p, "mesh", help="triangle mesh (STL, OBJ, PLY; closed shells and open sheets, vleo mesh check), "
                                 "flow along +x")
    pf.add_units(p)
    add_wall_options(p)
    pf.add_number(p, "--particles", lo=1, hi=1e12, integer=True, required=True, help="test particles in total")
    pf.add_number(p, "--seed", lo=0, hi=2**64 - 1, integer=True, required=True, help="random seed")
    pf.add_number(p, "--aoa", lo=-pf.AOA_LIMIT_DEG, hi=pf.AOA_LIMIT_DEG, unit="deg", default=0.0,
                  help="angle of attack, degrees (flow turned in x-y)")
    pf.add_number(p, "--sideslip", lo=-pf.SIDESLIP_LIMIT_DEG, hi=pf.SIDESLIP_LIMIT_DEG, unit="deg", default=0.0,
                  help="sideslip, degrees (flow then lifted out of x-y towards +z; vleo.physics.frames)")
    pf.add_number(p, "--a-ref", lo=0.0, hi=pf.AREA_LIMIT_M2, lo_open=True, unit="m^2", default=None,
                  help="reference area, m^2 (default: frontal area)")
    pf.add_number(p, "--wall-temperature", lo=0.0, hi=pf.WALL_TEMPERATURE_LIMIT_K, lo_open=True, unit="K",
                  default=300.0, help="wall temperature, K")
    pf.add_checked(p, "--species", spec=pf.SPECIES, default=None,
                   help="comma-separated subset of the paper's species, e.g. O,N2")
    pf.add_input(p, "--atmosphere", kind="atmosphere", default=None,
                 help="atmosphere JSON (as written by `vleo atmosphere --out`)")
    pf.add_number(p, "--threads", lo=1, hi=pf.max_threads, integer=True, default=None, help="numba threads")
    pf.add_number(p, "--batches", lo=2, hi=4096, integer=True, default=32,
                  help="independent batches for the error bars")
    pf.add_number(p, "--max-reflections", lo=1, hi=1e9, integer=True, default=100_000,
                  help="cap on wall hits per particle")
    pf.add_output(p, "--surface-out", suffixes=(".npz", ".csv"), default=None,
                  help="per-triangle pressure, shear, heat flux (.npz or .csv)")
    pf.add_output(p, "--profile-out", suffixes=(".csv",), default=None, help="drag force per area along the body")
    pf.add_number(p, "--profile-bins", lo=1, hi=100_000, integer=True, default=50, help="slices of --profile-out")
    pf.add_output(p, "--field-out", directory=True, default=None,
                  help="directory for number density / velocity PNG maps + VTK")
    pf.add_checked(p, "--field-cells", spec=pf.Check(field_cells, bad=["abc", "0x5", "5", "1x1x1", "99999x10", "x"],
                                                     about="NXxNY, each 4..2048"),
                   default="200x80", help="field grid NXxNY (default 200x80)")
    pf.add_number(p, "--field-margin", lo=0.0, hi=100.0, unit="m", default=0.1,
                  help="free space around the body in the field, m")
    p.add_argument("--no-progress", action="store_true", help="no progress bar even on a terminal")
    pf.add_checked(p, "--variance-reduction", spec=pf.Check(_techniques, bad=["fast", "wall,antithetic"]),
                   default="none",
                   help="comma-separated unbiased techniques: wall (Rao-Blackwellised wall tally, Maxwell wall), "
                        "strata (pilot + Neyman allocation over species x face cells x speed bands), or none "
                        "(default; docs/dsmc.md, Variance reduction)")
    pf.add_output(p, "--out", suffixes=(".json",), required=True, help="RESULT.json")
    p.set_defaults(func=run)


def field_cells(option, text):
    """NX, NY of the field grid from 'NXxNY', each in [4, 2048]."""
    try:
        nx, ny = (int(v) for v in str(text).lower().split("x"))
    except ValueError:
        raise VleoInputError(f"{option} must look like 200x80, got {text!r}") from None
    for v in (nx, ny):
        pf.number(option, v, 4, 2048)
    return nx, ny


def _techniques(option, text):
    from vleo.dsmc.variance import parse_techniques

    try:
        parse_techniques(text)
    except VleoInputError as exc:
        raise VleoInputError(f"{option}: {exc}") from None


def _field_spec(args):
    from vleo.dsmc import FieldSpec

    nx, ny = field_cells("--field-cells", args.field_cells)
    return FieldSpec(nx=nx, ny=ny, margin_m=args.field_margin)


def check_options(args) -> None:
    """Every option value, before any work (messages name the option)."""
    import numba

    wall_surface(args, 300.0)
    pf.number("--particles", args.particles, 1, 1e12)
    pf.number("--seed", args.seed, 0, 2**64 - 1)
    pf.number("--aoa", args.aoa, -180.0, 180.0, unit="deg")
    pf.number("--sideslip", args.sideslip, -90.0, 90.0, unit="deg")
    pf.number("--a-ref", args.a_ref, 0.0, None, lo_open=True, unit="m^2")
    pf.number("--wall-temperature", args.wall_temperature, 0.0, 1e4, lo_open=True, unit="K")
    if args.threads is not None:
        pf.number("--threads", args.threads, 1, numba.config.NUMBA_NUM_THREADS)
    pf.number("--batches", args.batches, 2, 4096)
    pf.number("--max-reflections", args.max_reflections, 1, 1e9)
    pf.number("--profile-bins", args.profile_bins, 1, 100_000)
    pf.number("--field-margin", args.field_margin, 0.0, 100.0, unit="m")
    if args.field_out:
        _field_spec(args)
    from vleo.dsmc.variance import parse_techniques

    try:
        parse_techniques(args.variance_reduction)
    except VleoInputError as exc:
        raise VleoInputError(f"--variance-reduction: {exc}") from None


def run(args) -> int:
    from vleo.dsmc import run_dsmc
    from vleo.dsmc.api import SORTED_FIRST_MIN_TRIANGLES
    from vleo.dsmc.memory import check_memory
    from vleo.first_run import DSMC_ENTRY_POINTS, DSMC_LARGE_MESH_ENTRY_POINTS, notice_if_cold
    from vleo.geometry.intake import add_mesh_record
    from vleo.geometry.mesh_io import read_command_mesh
    from vleo.physics.atmosphere import Atmosphere

    check_options(args)
    warnings: list[str] = []
    pf.check_plausible(warnings, "--wall-temperature", args.wall_temperature, 150.0, 600.0, "K",
                       "spacecraft walls in VLEO run at about 200-400 K")
    surface = wall_surface(args, args.wall_temperature)
    outputs = pf.OutputSet("dsmc", {"MESH": args.mesh, "--atmosphere": args.atmosphere},
                           {"--out": args.out, "--surface-out": args.surface_out, "--profile-out": args.profile_out,
                            "--field-out": args.field_out}, dirs=("--field-out",))
    with outputs:
        atm = pf.atmosphere_input("--atmosphere", args.atmosphere) if args.atmosphere else Atmosphere.paper_350km()
        if args.species is not None:
            species = pf.species_list("--species", args.species)
            try:
                atm = atm.subset(species)
            except VleoInputError as exc:
                raise VleoInputError(f"--species: {exc}") from None
        field = _field_spec(args) if args.field_out else None
        mesh = read_command_mesh(args.mesh, args.units, warnings, dsmc=True)  # metres: without trimesh
        check_memory(len(mesh.faces), f"mesh {args.mesh!r}")
        progress = sys.stderr.isatty() and not args.no_progress
        large = len(mesh.faces) >= SORTED_FIRST_MIN_TRIANGLES  # the large meshes' road: four kernels more
        notice_if_cold("dsmc", "the DSMC kernels", DSMC_LARGE_MESH_ENTRY_POINTS if large else DSMC_ENTRY_POINTS)
        res = run_dsmc(mesh, atm, surface, args.particles, seed=args.seed, aoa_deg=args.aoa,
                       sideslip_deg=args.sideslip, a_ref_m2=args.a_ref,
                       threads=args.threads, batches=args.batches, field=field, progress=progress,
                       max_reflections=args.max_reflections, profile_bins=args.profile_bins,
                       variance_reduction=args.variance_reduction)
        out = res.to_dict()
        out["mesh"] = str(Path(args.mesh))
        add_mesh_record(out, mesh, f"mesh {args.mesh!r}", "dsmc")
        if args.surface_out:
            res.surface.write(outputs.path("--surface-out"))
            out["surface_out"] = args.surface_out
        if args.profile_out:
            res.profile.write(outputs.path("--profile-out"))
            out["profile_out"] = args.profile_out
        if field is not None:
            from vleo.plots.field import write_field_outputs  # matplotlib: only for --field-out

            paths = write_field_outputs(res.field, outputs.path("--field-out"), mesh,
                                        f"{Path(args.mesh).stem}: {wall_label(surface)}")
            out["field_out"] = [str(Path(args.field_out) / p.name) for p in paths]
        if res.reflection_cap_hits:
            warnings.append(f"{res.reflection_cap_hits} particles reached the reflection cap ({res.reflection_cap})")
            print(f"warning: {warnings[-1]}", file=sys.stderr)
        out["warnings"] = warnings
        write_json(outputs.path("--out"), out)
    print(f"drag {res.drag_N:.5e} +- {res.drag_stderr_N:.2e} N, Cd {res.cd:.4f} +- {res.cd_stderr:.4f} "
          f"(A_ref {res.a_ref_m2:.4e} m^2), lift {res.lift_N:.3e} N, side {res.side_N:.3e} N, Kn {res.knudsen:.3g}, "
          f"{res.n_particles} particles in {res.wall_s:.2f} s")
    return 0
