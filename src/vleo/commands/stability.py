"""`vleo stability MESH.stl ...`: static attitude stability of a closed mesh about its CG (exact panel model)."""

from __future__ import annotations

import math
import re
import sys
import time
from pathlib import Path

from vleo import preflight as pf
from vleo.errors import VleoInputError

RANGE_LIMIT_DEG = 90.0  # the curves run over -RANGE..RANGE, below a quarter turn
MIN_STEP_DEG = 0.01  # at most 2 x 9000 + 1 attitudes per curve
CG_OFFSET_LIMIT_PCT = 100.0  # a CG within one body length of the volume centroid


def add_parser(sub):
    p = sub.add_parser("stability", help="static pitch/yaw stability about the CG: C_m_alpha, C_n_beta, "
                                         "neutral point, static margin, stiffness, trims, roll moment")
    pf.add_input(p, "mesh", help="triangle mesh (STL, OBJ, PLY; closed shells and open sheets, vleo mesh check), "
                                 "nose at x = 0, flow along +x")
    pf.add_units(p)
    pf.add_number(p, "--alpha-t", lo=0.0, hi=1.0, required=True, help="energy accommodation alpha_T")
    pf.add_number(p, "--g", lo=0.0, hi=1.0, required=True, help="diffuse fraction g (PICLas MomentumACC)")
    pf.add_checked(p, "--cg", spec=pf.POINT, default=None, help="centre of mass x,y,z in m (default: volume centroid)")
    pf.add_number(p, "--cg-offset", lo=-CG_OFFSET_LIMIT_PCT, hi=CG_OFFSET_LIMIT_PCT, unit="% of L", default=None,
                  help="centre of mass as an offset along +x from the volume centroid, %% of L (e.g. -10)")
    pf.add_number(p, "--range", lo=0.0, hi=RANGE_LIMIT_DEG, lo_open=True, hi_open=True, unit="deg", default=15.0,
                  help="C_m(chi), C_n(beta) over -RANGE..RANGE degrees (default 15)")
    pf.add_number(p, "--step", lo=MIN_STEP_DEG, hi=RANGE_LIMIT_DEG, hi_open=True, unit="deg", default=1.0,
                  help="step of those curves, degrees, at most RANGE (default 1)")
    from vleo.commands.aero import add_panel_options

    add_panel_options(p)
    pf.add_output(p, "--out", suffixes=(".json",), required=True,
                  help="SUMMARY.json; the curves go to SUMMARY.csv beside it")
    p._negative_number_matcher = re.compile(r"^-\.?\d")  # `--cg-offset -10`, `--cg -0.1,0,0`
    p.set_defaults(func=run)


def run(args) -> int:
    from vleo import __version__
    from vleo.commands.aero import check_references, free_stream, parse_point
    from vleo.io import write_json
    from vleo.walls import Surface

    t0 = time.perf_counter()
    # --- every input check before any work or output (the option limits: vleo.preflight.check_parsed)
    out = Path(args.out)
    pf.number("--wall-temperature", args.wall_temperature, 0.0, pf.WALL_TEMPERATURE_LIMIT_K, lo_open=True, unit="K")
    surface = Surface(args.alpha_t, args.g, args.wall_temperature)
    if args.shading not in ("auto", "on", "off"):
        raise VleoInputError(f"--shading must be auto, on or off, got {args.shading!r}")
    rng = float(pf.number("--range", args.range, 0.0, RANGE_LIMIT_DEG, lo_open=True, hi_open=True, unit="deg"))
    step = float(pf.number("--step", args.step, MIN_STEP_DEG, RANGE_LIMIT_DEG, hi_open=True, unit="deg"))
    if step > rng:
        raise VleoInputError(f"--step {step:g} deg is larger than --range {rng:g} deg: the curves would hold one "
                             "attitude and no slope")
    from vleo.aero.stability import attitude_range

    attitude_range(rng, step)  # range checks (exit 2 naming the value)
    if args.cg is not None and args.cg_offset is not None:
        raise VleoInputError("give --cg or --cg-offset, not both")
    cg = parse_point(args.cg, "--cg") if args.cg is not None else None
    offset = pf.number("--cg-offset", args.cg_offset, -CG_OFFSET_LIMIT_PCT, CG_OFFSET_LIMIT_PCT, unit="% of L")
    offset = float(offset) if offset is not None else None
    check_references(args)
    csv = out.with_suffix(".csv")
    outputs = pf.OutputSet("stability", {"MESH": args.mesh, "--atmosphere": args.atmosphere}, {"--out": out},
                           sidecars={"--out": [csv]})
    with outputs:
        atm = free_stream(args)
        from vleo.first_run import AERO_ENTRY_POINTS, notice_if_cold

        notice_if_cold("stability", "the panel model's kernel", AERO_ENTRY_POINTS, "a few seconds")
        from vleo.aero import AeroMesh
        from vleo.aero.stability import resolve_cg, stability
        from vleo.geometry.mesh_io import read_command_mesh

        size_warnings: list = []
        mesh = read_command_mesh(args.mesh, args.units, size_warnings)  # the checks and messages of `vleo dsmc`
        am = AeroMesh.from_mesh(mesh)
        import warnings as _w

        with _w.catch_warnings():
            _w.simplefilter("ignore")  # reported below, once
            _, _, warnings = resolve_cg(am, cg, offset)
            st = stability(am, atm, surface, cg=cg, offset_pct_L=offset, range_deg=rng, step_deg=step,
                           shading=args.shading, a_ref_m2=args.a_ref, l_ref_m=args.l_ref)
        for w in warnings:
            print(f"vleo stability: warning: {w}", file=sys.stderr)
        warnings = size_warnings + list(warnings)  # the size warning is printed already

        # --- write (staged: the JSON and its CSV land together)
        import pandas as pd

        curves = pd.concat([st.pitch.assign(sweep="pitch"), st.yaw.assign(sweep="yaw")], ignore_index=True)
        staged = outputs.path("--out")
        curves.to_csv(staged.with_suffix(".csv"), index=False, float_format="%.10g")
        summary = {"mesh": str(Path(args.mesh)), "n_panels": len(am.areas), "alpha_t": surface.alpha_t,
                   "g": surface.g, "wall_temperature_K": surface.wall_temperature_K, "atmosphere": atm.as_table(),
                   **st.summary(), "range_deg": rng, "step_deg": step, "curves_csv": csv.name,
                   "sign_convention": "vleo.physics.frames; cm_alpha = dC_pitch/dchi, cn_beta = -dC_yaw/dbeta per "
                                      "rad, positive = restoring (stable); static margin = (neutral point - CG) / L",
                   "warnings": warnings, "vleo_version": __version__, "wall_s": time.perf_counter() - t0}
        from vleo.geometry.intake import add_mesh_record

        add_mesh_record(summary, mesh, f"mesh {args.mesh!r}", "stability")
        write_json(staged, summary)
    print(f"{Path(args.mesh).name}: {st.verdict}; C_m_alpha {st.cm_alpha_per_rad:+.4g}/rad, C_n_beta "
          f"{st.cn_beta_per_rad:+.4g}/rad, neutral point x = {st.cp_x_m:.{_digits(st)}g} m, static margin "
          f"{st.static_margin_pct_L:+.3g} % L, stiffness {st.stiffness_pitch_Nm_per_rad:.3g} N m/rad, "
          f"max |C_roll| {st.max_abs_c_roll:.2g} -> {out}")
    return 0


def _digits(st) -> int:
    """Significant digits that show the neutral point to 1e-4 of the body's length wherever the body lies."""
    reach = max(abs(st.cp_x_m), st.length_m) if math.isfinite(st.cp_x_m) else st.length_m
    return max(4, int(math.ceil(math.log10(reach / st.length_m))) + 4)
