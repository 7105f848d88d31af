"""`vleo decay`: orbit decay from a start altitude to re-entry through NRLMSISE-00 under a solar scenario.

`vleo lifetime` is the same command under its former name, kept for one release (a note on stderr says so); the
paper's closed-form lifetime, Eq. (4), is `vleo.physics.lifetime`, which the study's tables use."""

from __future__ import annotations

import sys
from pathlib import Path

from vleo import preflight as pf
from vleo.io import write_json

START_KM_LIMITS = (60.0, 1000.0)  # NRLMSISE-00's range as offered here (vleo.orbit.decay)


def add_parser(sub):
    p = sub.add_parser("decay", aliases=["lifetime"],
                       help="orbit decay to re-entry through NRLMSISE-00 and the solar cycle (alias: lifetime)")
    pf.add_number(p, "--mass", lo=0.0, hi=pf.MASS_LIMIT_KG, lo_open=True, unit="kg", required=True,
                  help="spacecraft mass, kg")
    pf.add_input(p, "--body", required=True,
                 help="RESULT.json of `vleo dsmc` (constant C_D A) or a mesh STL/OBJ/PLY (panel model)")
    pf.add_number(p, "--alpha-t", lo=0.0, hi=1.0, default=None,
                  help="energy accommodation (mesh bodies; checked for JSON)")
    pf.add_number(p, "--g", lo=0.0, hi=1.0, default=None, help="diffuse fraction (mesh bodies; checked for JSON)")
    pf.add_input(p, "--panel-mesh", default=None,
                 help="with a RESULT.json: scale the panel model on this mesh to the DSMC C_D A at the "
                      "free stream of --atmosphere (default: the paper's 350 km Table 3)")
    pf.add_units(p)
    pf.add_choice(p, "--panel", default="aero", choices=["aero", "sentman"],
                   help="panel model of mesh bodies: aero (exact model of the DSMC's wall, default) or sentman")
    pf.add_choice(p, "--sentman-model", default="sentman", choices=["sentman", "appendix_b", "maxwell"],
                   help="with --panel sentman: sentman (Sentman's diffuse/specular mix, default) or appendix_b "
                        "(the paper's sigma, sigma'); maxwell: the former name of sentman, kept for one release")
    pf.add_input(p, "--atmosphere", kind="atmosphere", default=None,
                 help="ATM.json (results/atmosphere.json) at which --panel-mesh is scaled to the DSMC")
    pf.add_number(p, "--start-km", lo=START_KM_LIMITS[0], hi=START_KM_LIMITS[1], lo_open=True, unit="km",
                  default=350.0, help="start altitude, km")
    pf.add_number(p, "--reentry-km", lo=START_KM_LIMITS[0], hi=START_KM_LIMITS[1], hi_open=True, unit="km",
                  default=120.0, help="re-entry altitude, km (below --start-km)")
    pf.add_checked(p, "--solar", spec=pf.Choice(("low", "moderate", "high", "cycle")), default="moderate",
                   help="solar activity: low | moderate | high | cycle")
    pf.add_checked(p, "--start-date", spec=pf.DATE, default="2025-01-01",
                   help="UTC start epoch, ISO (e.g. 2025-01-01T00:00)")
    pf.add_number(p, "--inclination-deg", lo=0.0, hi=180.0, unit="deg", default=0.0, help="orbit inclination")
    p.add_argument("--corotating", action="store_true", help="co-rotating atmosphere (default: inertial speed)")
    pf.add_number(p, "--max-years", lo=0.0, hi=pf.MAX_YEARS, lo_open=True, unit="years", default=30.0,
                  help="stop without re-entry after this long")
    pf.add_output(p, "--out", suffixes=(".csv",), required=True,
                  help="decay curve CSV; the JSON sidecar goes beside it")
    p.add_argument("--png", action="store_true", help="also plot the curve (OUT with .png)")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.sentman_model == "maxwell":  # "maxwell" names the DSMC's wall everywhere else
        print("vleo decay: note: --sentman-model maxwell is now --sentman-model sentman", file=sys.stderr)
        args.sentman_model = "sentman"
    if args.command == "lifetime":
        print("vleo lifetime: note: the command is now `vleo decay`; `lifetime` stays as an alias for one release",
              file=sys.stderr)
    from vleo.errors import VleoInputError
    from vleo.orbit.decay import check_inputs, decay
    from vleo.orbit.table import load_body

    # --- every input check before any work or output (the option limits: vleo.preflight.check_parsed)
    if args.start_km <= args.reentry_km:
        raise VleoInputError(f"--start-km {args.start_km:g} must lie above --reentry-km {args.reentry_km:g}")
    check_inputs(args.mass, args.start_km, args.reentry_km, args.inclination_deg)
    pf.number("--max-years", args.max_years, 0.0, pf.MAX_YEARS, lo_open=True, unit="years")
    out = Path(args.out)
    sidecars = [out.with_suffix(".json")] + ([out.with_suffix(".png")] if args.png else [])
    outputs = pf.OutputSet("decay", {"--body": args.body, "--panel-mesh": args.panel_mesh,
                                     "--atmosphere": args.atmosphere}, {"--out": out}, sidecars={"--out": sidecars})
    with outputs:
        ref_atm = pf.atmosphere_input("--atmosphere", args.atmosphere) if args.atmosphere is not None else None
        model, meta = load_body(args.body, args.alpha_t, args.g, args.panel_mesh, args.sentman_model, args.panel,
                                ref_atm, reference_name=f"--atmosphere {args.atmosphere!r}", units=args.units)
        for note in meta.get("notes", []):
            print(f"vleo decay: note: {note}", file=sys.stderr)
        res = decay(model, args.mass, args.start_km, args.solar, args.start_date, args.reentry_km,
                    args.inclination_deg, corotating=args.corotating, max_years=args.max_years)
        summary = res.summary()
        summary["body"] = meta
        life = f"{res.lifetime_d:.2f} d" if res.reentered else f"no re-entry within {args.max_years:g} years"
        staged = outputs.path("--out")
        res.frame().to_csv(staged, index=False, float_format="%.9g")
        write_json(staged.with_suffix(".json"), summary)
        if args.png:
            from vleo.plots.orbit import plot_decay

            plot_decay({meta["body"]: res}, staged.with_suffix(".png"),
                       title=f"{meta['body']}: {args.solar}, {args.start_km:g} km from {res.inputs['start_date'][:10]}")
    print(f"lifetime {life} ({args.solar}, {args.start_km:g} -> {args.reentry_km:g} km, "
          f"start {res.inputs['start_date']}, beta0 = {args.mass / res.cda_m2[0]:.1f} kg/m^2)")
    return 0
