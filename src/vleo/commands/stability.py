"""`vleo stability MESH.stl ...`: static attitude stability of a closed mesh about its CG (exact panel model)."""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

import numpy as np

from vleo.errors import VleoInputError


def _finite(value: str, name: str) -> float:
    try:
        v = float(value)
    except ValueError:
        raise VleoInputError(f"{name} must be a number, got {value!r}") from None
    if not np.isfinite(v):
        raise VleoInputError(f"{name} must be finite, got {value!r}")
    return v


def add_parser(sub):
    p = sub.add_parser("stability", help="static pitch/yaw stability about the CG: C_m_alpha, C_n_beta, "
                                         "neutral point, static margin, stiffness, trims, roll moment")
    p.add_argument("mesh", help="closed triangle mesh in metres (STL, OBJ, PLY), nose at x = 0, flow along +x")
    p.add_argument("--alpha-t", type=float, required=True, help="energy accommodation alpha_T in [0, 1]")
    p.add_argument("--g", type=float, required=True, help="diffuse fraction g (PICLas MomentumACC) in [0, 1]")
    p.add_argument("--cg", default=None, help="centre of mass x,y,z in m (default: volume centroid)")
    p.add_argument("--cg-offset", default=None,
                   help="centre of mass as an offset along +x from the volume centroid, %% of L (e.g. -10)")
    p.add_argument("--range", default="15", help="C_m(chi), C_n(beta) over -RANGE..RANGE degrees (default 15)")
    p.add_argument("--step", default="1", help="step of those curves, degrees (default 1)")
    from vleo.commands.aero import add_panel_options

    add_panel_options(p)
    p.add_argument("--out", required=True, help="SUMMARY.json; the curves go to SUMMARY.csv beside it")
    p._negative_number_matcher = re.compile(r"^-\.?\d")  # `--cg-offset -10`, `--cg -0.1,0,0`
    p.set_defaults(func=run)


def run(args) -> int:
    from vleo import __version__
    from vleo.commands.aero import check_references, free_stream, parse_point
    from vleo.io import atomic_path, write_json
    from vleo.walls import Surface

    t0 = time.perf_counter()
    # --- every input check before any work or output
    out = Path(args.out)
    if out.suffix.lower() != ".json":
        raise VleoInputError(f"--out must name a .json file, got {args.out!r}")
    surface = Surface(args.alpha_t, args.g, args.wall_temperature)
    if args.shading not in ("auto", "on", "off"):
        raise VleoInputError(f"--shading must be auto, on or off, got {args.shading!r}")
    rng, step = _finite(args.range, "--range"), _finite(args.step, "--step")
    from vleo.aero.stability import attitude_range

    attitude_range(rng, step)  # range checks (exit 2 naming the value)
    if args.cg is not None and args.cg_offset is not None:
        raise VleoInputError("give --cg or --cg-offset, not both")
    cg = parse_point(args.cg, "--cg") if args.cg is not None else None
    offset = _finite(args.cg_offset, "--cg-offset") if args.cg_offset is not None else None
    check_references(args)
    atm = free_stream(args)
    from vleo.aero import AeroMesh
    from vleo.aero.stability import resolve_cg, stability
    from vleo.geometry.mesh_checks import check_size
    from vleo.geometry.mesh_io import load_mesh

    mesh = load_mesh(args.mesh)  # the checks and messages of `vleo dsmc` (vleo.geometry.mesh_checks)
    size_warnings: list = []
    check_size(mesh, f"mesh {args.mesh!r}", size_warnings)  # likely millimetres: warned as `vleo dsmc` warns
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

    # --- write
    import pandas as pd

    curves = pd.concat([st.pitch.assign(sweep="pitch"), st.yaw.assign(sweep="yaw")], ignore_index=True)
    csv = out.with_suffix(".csv")
    with atomic_path(csv) as tmp:
        curves.to_csv(tmp, index=False, float_format="%.10g")
    summary = {"mesh": str(Path(args.mesh)), "n_panels": len(am.areas), "alpha_t": surface.alpha_t, "g": surface.g,
               "wall_temperature_K": surface.wall_temperature_K, "atmosphere": atm.as_table(),
               **st.summary(), "range_deg": rng, "step_deg": step, "curves_csv": csv.name,
               "sign_convention": "vleo.physics.frames; cm_alpha = dC_pitch/dchi, cn_beta = -dC_yaw/dbeta per rad, "
                                  "positive = restoring (stable); static margin = (neutral point - CG) / L",
               "warnings": warnings, "vleo_version": __version__, "wall_s": time.perf_counter() - t0}
    write_json(out, summary)
    print(f"{Path(args.mesh).name}: {st.verdict}; C_m_alpha {st.cm_alpha_per_rad:+.4g}/rad, C_n_beta "
          f"{st.cn_beta_per_rad:+.4g}/rad, neutral point x = {st.cp_x_m:.{_digits(st)}g} m, static margin "
          f"{st.static_margin_pct_L:+.3g} % L, stiffness {st.stiffness_pitch_Nm_per_rad:.3g} N m/rad, "
          f"max |C_roll| {st.max_abs_c_roll:.2g} -> {out}")
    return 0


def _digits(st) -> int:
    """Significant digits that show the neutral point to 1e-4 of the body's length wherever the body lies."""
    reach = max(abs(st.cp_x_m), st.length_m) if np.isfinite(st.cp_x_m) else st.length_m
    return max(4, int(np.ceil(np.log10(reach / st.length_m))) + 4)
