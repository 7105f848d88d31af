"""`vleo optimise`: constant-volume minimum-drag profile (paper Sec. 4.1) -> CSV + JSON (+ PNG)."""

from __future__ import annotations

import sys
from pathlib import Path

from vleo import paper
from vleo import preflight as pf
from vleo.design.choices import GAS_MODELS, OBJECTIVES
from vleo.errors import VleoInputError
from vleo.walls import Surface


def add_parser(sub):
    p = sub.add_parser("optimise", help="optimise a 2D profile at constant volume (Sentman, SLSQP)",
                       description="Minimum-drag profile of fixed length and 3D-shape volume. Writes OUT (CSV "
                                   "x_m,f_m), OUT with .json (metadata) and, unless --no-plot, .png.")
    pf.add_choice(p, "--shape", required=True, choices=["a", "b", "c"],
                   help="a: revolved, b: square extrusion, c: extrusion cut by the cylinder r = f_max")
    pf.add_number(p, "--tail", lo=0.0, hi=100.0, hi_open=True, unit="%", default=0.0,
                  help="tail share of the length in %% (0, 25, 50, 75)")
    pf.add_number(p, "--alpha-t", lo=0.0, hi=1.0, required=True, help="energy accommodation alpha_T")
    pf.add_number(p, "--g", lo=0.0, hi=1.0, required=True, help="diffuse fraction g")
    pf.add_number(p, "--wall-temperature", lo=0.0, hi=pf.WALL_TEMPERATURE_LIMIT_K, lo_open=True, unit="K",
                  default=paper.WALL_TEMPERATURE_K, help="K (default 300)")
    pf.add_number(p, "--n-sections", lo=4, hi=400, integer=True, default=40,
                  help="linear sections of the front (default 40)")
    pf.add_number(p, "--volume", lo=0.0, hi=pf.VOLUME_LIMIT_M3, lo_open=True, unit="m^3", default=paper.VOLUME_M3,
                  help="m^3 (default 4e-3, paper Table 2)")
    pf.add_number(p, "--length", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", default=paper.LENGTH_M,
                  help="m (default 0.5, paper Table 2)")
    pf.add_number(p, "--max-radius", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", default=None,
                  help="optional cap on f_max, m")
    pf.add_number(p, "--tail-angle", lo=0.0, hi=45.0, lo_open=True, hi_open=True, unit="deg",
                  default=paper.TAIL_ANGLE_DEG, help="deg (default 8, the paper's refill angle)")
    pf.add_number(p, "--min-end-height", lo=0.0, hi=pf.LENGTH_LIMIT_M, lo_open=True, unit="m", default=1e-3,
                  help="smallest tail end half-height, m")
    pf.add_choice(p, "--objective", choices=OBJECTIVES, default="paper",
                   help="paper: the 2D drag function D (default); body: Sentman drag of the 3D body; "
                        "piclas: drag of the 3D body under the DSMC's exact wall kernel (vleo aero)")
    pf.add_choice(p, "--gas-model", choices=GAS_MODELS, default="mixture",
                   help="mixture: B summed over species (default); single: one gas of --molar-mass")
    pf.add_number(p, "--molar-mass", lo=0.0, hi=1.0, lo_open=True, unit="kg/mol", default=paper.MOLAR_MASS_KG_MOL,
                  help="kg/mol for --gas-model single")
    pf.add_input(p, "--atmosphere", kind="atmosphere", default=None,
                 help="JSON atmosphere (as written by `vleo atmosphere --out`)")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG")
    p.add_argument("--allow-unconverged", action="store_true",
                   help="write the result even if SLSQP did not report success (constraints still checked)")
    pf.add_output(p, "--out", suffixes=(".csv",), required=True,
                  help="profile CSV path; .json and .png use the same stem")
    p.set_defaults(func=run)


def check_options(args) -> None:
    """Every option value, before any work (messages name the option; ranges as in the config schema)."""
    pf.number("--tail", args.tail, 0.0, 100.0, hi_open=True, unit="%")
    pf.number("--alpha-t", args.alpha_t, 0.0, 1.0)
    pf.number("--g", args.g, 0.0, 1.0)
    pf.number("--wall-temperature", args.wall_temperature, 0.0, 1e4, lo_open=True, unit="K")
    pf.number("--n-sections", args.n_sections, 4, 400)
    pf.number("--volume", args.volume, 0.0, pf.VOLUME_LIMIT_M3, lo_open=True, unit="m^3")
    pf.number("--length", args.length, 0.0, pf.LENGTH_LIMIT_M, lo_open=True, unit="m")
    pf.number("--max-radius", args.max_radius, 0.0, pf.LENGTH_LIMIT_M, lo_open=True, unit="m")
    pf.number("--tail-angle", args.tail_angle, 0.0, 45.0, lo_open=True, hi_open=True, unit="deg")
    pf.number("--min-end-height", args.min_end_height, 0.0, pf.LENGTH_LIMIT_M, lo_open=True, unit="m")
    pf.number("--molar-mass", args.molar_mass, 0.0, 1.0, lo_open=True, unit="kg/mol")


def run(args) -> int:
    out = Path(args.out)
    if out.suffix.lower() != ".csv":
        raise VleoInputError(f"--out must name a .csv file, got {args.out!r}")
    check_options(args)
    sidecars = [out.with_suffix(".json")] + ([] if args.no_plot else [out.with_suffix(".png")])
    outputs = pf.OutputSet("optimise", {"--atmosphere": args.atmosphere}, {"--out": out},
                           sidecars={"--out": sidecars})
    with outputs:
        return _run(args, outputs)


def _run(args, outputs) -> int:
    from vleo.design.optimise import optimise_profile  # scipy: only in a run
    from vleo.physics.atmosphere import Atmosphere

    warnings: list[str] = []
    pf.check_plausible(warnings, "--length", args.length, 0.01, 50.0, "m", "a satellite body, in metres")
    pf.check_plausible(warnings, "--volume", args.volume, 1e-6, 1e3, "m^3", "a satellite body, in cubic metres")
    atm = pf.atmosphere_input("--atmosphere", args.atmosphere) if args.atmosphere else Atmosphere.paper_350km()
    surface = Surface(args.alpha_t, args.g, args.wall_temperature)
    res = optimise_profile(args.shape, args.tail, surface, atm, n_sections=args.n_sections,
                           volume_m3=args.volume, length_m=args.length, max_radius_m=args.max_radius,
                           objective=args.objective, gas_model=args.gas_model, tail_angle_deg=args.tail_angle,
                           min_end_height_m=args.min_end_height, molar_mass_kg_mol=args.molar_mass)
    m = res.metadata
    if warnings:
        m["warnings"] = warnings
    if not m["feasible"]:
        raise VleoInputError(f"optimum violates the constraints (volume error {m['volume_rel_error']:.2e}, "
                             f"min rise {m['min_rise_m']:.2e} m); nothing written")
    if not m["converged"] and not args.allow_unconverged:
        print(f"vleo optimise: SLSQP did not converge ({m['message']}); nothing written "
              "(--allow-unconverged writes it anyway)", file=sys.stderr)
        outputs.discard()  # nothing lands
        return 3
    out = Path(args.out)
    written = res.write(outputs.path("--out"))
    if not args.no_plot:
        from vleo.plots.profile import plot_profile

        written["png"] = written["csv"].with_suffix(".png")
        plot_profile(res, written["png"])
    paths = {k: out.with_name(p.name) for k, p in written.items()}
    print(f"shape {m['shape']}, tail {m['tail_pct']:g} %, alpha_T {m['alpha_t']:g}, g {m['g']:g}, "
          f"objective {m['objective']}: D = {m['D']:.6g} m ({-m['D_reduction_pct']:+.2f} % vs the reference "
          f"{m['D_reference']:.6g} m), body D = {m['D_body_m2']:.6g} m^2 ({-m['D_body_reduction_pct']:+.2f} %), "
          f"A_ref = {m['a_ref_m2']:.4g} m^2, {m['iterations']} iterations, {m['wall_s']:.3f} s, {m['message']}")
    print("wrote " + ", ".join(str(p) for p in paths.values()))
    return 0
