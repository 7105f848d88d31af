"""`vleo decay`: orbit decay from a start altitude to re-entry through NRLMSISE-00 under a solar scenario.

`vleo lifetime` is the same command under its former name, kept for one release (a note on stderr says so); the
paper's closed-form lifetime, Eq. (4), is `vleo.physics.lifetime`, which the study's tables use."""

from __future__ import annotations

import sys
from pathlib import Path

from vleo.io import atomic_path, write_json


def add_parser(sub):
    p = sub.add_parser("decay", aliases=["lifetime"],
                       help="orbit decay to re-entry through NRLMSISE-00 and the solar cycle (alias: lifetime)")
    p.add_argument("--mass", type=float, required=True, help="spacecraft mass, kg")
    p.add_argument("--body", required=True,
                   help="RESULT.json of `vleo dsmc` (constant C_D A) or a mesh STL/OBJ/PLY (panel model)")
    p.add_argument("--alpha-t", type=float, default=None, help="energy accommodation (mesh bodies; checked for JSON)")
    p.add_argument("--g", type=float, default=None, help="diffuse fraction (mesh bodies; checked for JSON)")
    p.add_argument("--panel-mesh", default=None,
                   help="with a RESULT.json: scale the panel model on this mesh to the DSMC C_D A at the "
                        "free stream of --atmosphere (default: the paper's 350 km Table 3)")
    p.add_argument("--panel", default="aero", choices=["aero", "sentman"],
                   help="panel model of mesh bodies: aero (exact model of the DSMC's wall, default) or sentman")
    p.add_argument("--sentman-model", default="sentman", choices=["sentman", "appendix_b", "maxwell"],
                   help="with --panel sentman: sentman (Sentman's diffuse/specular mix, default) or appendix_b "
                        "(the paper's sigma, sigma'); maxwell: the former name of sentman, kept for one release")
    p.add_argument("--atmosphere", default=None,
                   help="ATM.json (results/atmosphere.json) at which --panel-mesh is scaled to the DSMC")
    p.add_argument("--start-km", type=float, default=350.0)
    p.add_argument("--reentry-km", type=float, default=120.0)
    p.add_argument("--solar", default="moderate", help="low | moderate | high | cycle")
    p.add_argument("--start-date", default="2025-01-01", help="UTC start epoch, ISO (e.g. 2025-01-01T00:00)")
    p.add_argument("--inclination-deg", type=float, default=0.0)
    p.add_argument("--corotating", action="store_true", help="co-rotating atmosphere (default: inertial speed)")
    p.add_argument("--max-years", type=float, default=30.0, help="stop without re-entry after this long")
    p.add_argument("--out", required=True, help="decay curve CSV; the JSON sidecar goes beside it")
    p.add_argument("--png", action="store_true", help="also plot the curve (OUT with .png)")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.sentman_model == "maxwell":  # "maxwell" names the DSMC's wall everywhere else
        print("vleo decay: note: --sentman-model maxwell is now --sentman-model sentman", file=sys.stderr)
        args.sentman_model = "sentman"
    if args.command == "lifetime":
        print("vleo lifetime: note: the command is now `vleo decay`; `lifetime` stays as an alias for one release",
              file=sys.stderr)
    from vleo.orbit.decay import decay
    from vleo.orbit.table import load_body
    from vleo.plots.orbit import plot_decay

    out = Path(args.out)
    ref_atm = None
    if args.atmosphere is not None:
        from vleo.errors import VleoInputError
        from vleo.io import read_json
        from vleo.physics.atmosphere import Atmosphere

        if not Path(args.atmosphere).is_file():
            raise VleoInputError(f"atmosphere file {args.atmosphere!r} not found")
        ref_atm = Atmosphere.from_table(read_json(args.atmosphere))
    model, meta = load_body(args.body, args.alpha_t, args.g, args.panel_mesh, args.sentman_model, args.panel,
                            ref_atm, reference_name=f"--atmosphere {args.atmosphere!r}")
    for note in meta.get("notes", []):
        print(f"vleo decay: note: {note}", file=sys.stderr)
    res = decay(model, args.mass, args.start_km, args.solar, args.start_date, args.reentry_km,
                args.inclination_deg, corotating=args.corotating, max_years=args.max_years)
    summary = res.summary()
    summary["body"] = meta
    life = f"{res.lifetime_d:.2f} d" if res.reentered else f"no re-entry within {args.max_years:g} years"
    with atomic_path(out) as tmp:
        res.frame().to_csv(tmp, index=False, float_format="%.9g")
    write_json(out.with_suffix(".json"), summary)
    if args.png:
        plot_decay({meta["body"]: res}, out.with_suffix(".png"),
                   title=f"{meta['body']}: {args.solar}, {args.start_km:g} km from {res.inputs['start_date'][:10]}")
    print(f"lifetime {life} ({args.solar}, {args.start_km:g} -> {args.reentry_km:g} km, "
          f"start {res.inputs['start_date']}, beta0 = {args.mass / res.cda_m2[0]:.1f} kg/m^2)")
    return 0
