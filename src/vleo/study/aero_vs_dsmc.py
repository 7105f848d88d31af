"""Panel model (vleo.aero, exact PICLas wall) vs DSMC for every case of the study: one row per DSMC result.

The panel model integrates the DSMC's own wall kernel over the same free stream on the same triangles, so on
a convex body (no molecule hits twice) the two must agree within the DSMC's error bar; on concave bodies
(rings) the panel model has first-hit shading but no multiple reflections, and the table shows the
difference. Sentman with the paper's Appendix-B sigma, sigma' (`appendix_b`) is given for comparison.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from vleo.physics.atmosphere import Atmosphere
from vleo.study.grid import parse_body
from vleo.walls import Surface

# Convexity of a mesh read from STL: its convex hull holds no more than this fraction of volume beyond the
# body's own. vleo.geometry.convexity.is_convex (the DSMC's and vleo.aero's test: every edge convex to 1e-9 x size) is
# below the float32 rounding of STL vertices (6e-8 relative): coplanar trapezoids of a revolved frustum look
# dented by 1e-8 x size (opt-a-t0-s0.95, 48 facets) and the sliver faces where shape (c)'s flat faces meet
# its cylinder arcs by 1.5e-7 x size, so it calls every design concave. The hull's excess volume is ~1e-9 for
# those and percent-level for the rings' bores, at any mesh resolution.
CONVEX_TOL_STL = 1e-6

COLUMNS = ["case", "body_id", "objective", "alpha_t", "g", "aoa_deg", "convex", "convex_strict", "a_ref_m2",
           "drag_panel_N",
           "drag_dsmc_N", "drag_dsmc_stderr_N", "diff_sigma", "diff_pct", "drag_appendix_b_N",
           "appendix_b_diff_pct", "cd_panel", "cd_dsmc", "cd_dsmc_stderr", "lift_panel_N", "lift_dsmc_N",
           "lift_dsmc_stderr_N", "multiple_reflection_fraction", "n_particles"]


def is_convex_stl(tm, rel_tol: float = CONVEX_TOL_STL) -> bool:
    """One genus-0 shell whose convex hull exceeds its volume by at most rel_tol (float32-safe convexity)."""
    if tm.euler_number != 2 or not tm.is_volume:
        return False
    return bool(tm.convex_hull.volume <= tm.volume * (1.0 + rel_tol))


def aero_vs_dsmc_table(cases, atm: Atmosphere, wall_temperature_K: float) -> pd.DataFrame:
    """cases: iterable of (case_id, body_id, mesh (path or trimesh), a_ref_m2, dsmc result dict).

    diff_sigma = (panel - DSMC) / DSMC stderr; diff_pct = 100 (panel - DSMC) / DSMC; the same A_ref as the
    DSMC case (the mesh's JSON) for the coefficients. Wall kernel tables are built once per (alpha_T, g).
    convex: `is_convex_stl` (float32-aware); convex_strict: the DSMC's and vleo.aero's own test (AeroMesh)."""
    from vleo.aero import AeroMesh, panel_loads, wall_table
    from vleo.geometry.mesh_io import load_mesh

    tables, meshes, rows = {}, {}, []
    from vleo.orbit.provenance import check_atmosphere

    for case_id, body_id, mesh, a_ref, res in cases:
        check_atmosphere(res, atm, f"the DSMC result of case {case_id}", "the atmosphere of the panel model")
        alpha, g, aoa = float(res["alpha_t"]), float(res["g"]), float(res.get("aoa_deg", 0.0))
        surface = Surface(alpha, g, wall_temperature_K)
        key = (alpha, g)
        if key not in tables:
            tables[key] = wall_table(atm, surface)
        if body_id not in meshes:
            am = AeroMesh.from_mesh(load_mesh(mesh) if isinstance(mesh, str) else mesh)
            meshes[body_id] = (am, is_convex_stl(am.mesh))
        am, convex = meshes[body_id]
        pan = panel_loads(am, atm, surface, aoa, model="maxwell", a_ref_m2=a_ref, table=tables[key])
        sen = panel_loads(am, atm, surface, aoa, model="appendix_b", a_ref_m2=a_ref)
        d, e = float(res["drag_N"]), float(res["drag_stderr_N"])
        rows.append({
            "case": case_id, "body_id": body_id, "objective": parse_body(body_id)["objective"], "alpha_t": alpha,
            "g": g, "aoa_deg": aoa, "convex": convex, "convex_strict": bool(am.convex), "a_ref_m2": float(a_ref),
            "drag_panel_N": pan.drag_N, "drag_dsmc_N": d, "drag_dsmc_stderr_N": e,
            "diff_sigma": (pan.drag_N - d) / e if e > 0 else np.nan, "diff_pct": 100.0 * (pan.drag_N / d - 1.0),
            "drag_appendix_b_N": sen.drag_N, "appendix_b_diff_pct": 100.0 * (sen.drag_N / d - 1.0),
            "cd_panel": pan.cd, "cd_dsmc": float(res["cd"]), "cd_dsmc_stderr": float(res["cd_stderr"]),
            "lift_panel_N": pan.lift_N, "lift_dsmc_N": float(res.get("lift_N", np.nan)),
            "lift_dsmc_stderr_N": float(res.get("lift_stderr_N", np.nan)),
            "multiple_reflection_fraction": float(res.get("hits", {}).get("multiple_reflection_fraction", np.nan)),
            "n_particles": int(res["n_particles"]),
        })
    return pd.DataFrame(rows, columns=COLUMNS)


def agreement_summary(df: pd.DataFrame) -> str:
    """One line per group (convex / concave): how far the panel model is from the DSMC."""
    out = []
    conv = df[df["convex"]]
    if len(conv):
        worst = conv.loc[conv["diff_sigma"].abs().idxmax()]
        out.append(f"Convex bodies ({len(conv)} cases): max |panel - DSMC| = {conv['diff_sigma'].abs().max():.2f} "
                   f"DSMC standard errors ({worst['case']}), mean {conv['diff_sigma'].mean():+.2f} σ, "
                   f"max |diff| {conv['diff_pct'].abs().max():.3f} %.")
    conc = df[~df["convex"]]
    if len(conc):
        out.append(f"Concave bodies ({len(conc)} cases, first-hit panel model without multiple reflections): "
                   f"panel - DSMC from {conc['diff_pct'].min():+.2f} % to {conc['diff_pct'].max():+.2f} %.")
    return " ".join(out)
