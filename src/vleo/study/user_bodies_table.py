"""The user-body table: every case of a user body (config custom_bodies) with its mesh facts, beside the
reference and the longest-lived optimised design (paper objective) at the same surface."""

from __future__ import annotations

import numpy as np
import pandas as pd

from vleo.study.aggregate import _at, best_design
from vleo.study.grid import fmt_surface

COLUMNS = ["label", "body_id", "user_mesh", "alpha_t=g", "aoa_deg", "mass_kg", "n_faces", "volume_m3", "area_m2",
           "a_ref_m2", "length_m", "l_ref_m", "convex", "watertight", "notes", "cd", "cd_stderr", "drag_N",
           "drag_stderr_N", "lift_N", "lift_stderr_N", "beta_kg_m2", "beta_stderr_kg_m2", "lifetime_d",
           "lifetime_stderr_d", "dlifetime_pct", "dlifetime_stderr_pct", "n_particles", "reference_cd",
           "reference_drag_N", "reference_lifetime_d", "best_body_id", "best_drag_N", "best_lifetime_d",
           "best_dlifetime_pct"]


def user_bodies_table(df: pd.DataFrame, metas: dict) -> pd.DataFrame:
    """df: all_cases; metas: {body_id: mesh facts JSON} of the user bodies."""
    rows = []
    user = df[df["body"] == "user"].sort_values(["body_id", "alpha_t", "aoa_deg"], ascending=[True, False, True])
    for _, r in user.iterrows():
        meta = metas.get(r.body_id, {})
        s = float(r.alpha_t)
        row = {k: r[k] for k in ("label", "body_id", "user_mesh", "aoa_deg", "mass_kg", "volume_m3", "a_ref_m2",
                                  "length_m", "cd", "cd_stderr", "drag_N", "drag_stderr_N", "lift_N",
                                  "lift_stderr_N", "beta_kg_m2", "beta_stderr_kg_m2", "lifetime_d",
                                  "lifetime_stderr_d", "dlifetime_pct", "dlifetime_stderr_pct", "n_particles")}
        row.update({"alpha_t=g": fmt_surface(s), "n_faces": meta.get("n_faces"), "area_m2": meta.get("area_m2"),
                    "l_ref_m": meta.get("l_ref_m"), "convex": meta.get("convex"),
                    "watertight": meta.get("watertight"), "notes": "; ".join(meta.get("notes", []))})
        ref = _at(df, "reference", s)
        if not ref.empty and np.isclose(r.g, s):
            ref = ref.iloc[0]
            row.update(reference_cd=ref.cd, reference_drag_N=ref.drag_N, reference_lifetime_d=ref.lifetime_d)
        best = best_design(df, s, 0) if np.isclose(r.g, s) else None
        for tail in (25, 50, 75):
            other = best_design(df, s, tail) if np.isclose(r.g, s) else None
            if other is not None and (best is None or other.lifetime_d > best.lifetime_d):
                best = other
        if best is not None:
            row.update(best_body_id=best.body_id, best_drag_N=best.drag_N, best_lifetime_d=best.lifetime_d,
                       best_dlifetime_pct=best.dlifetime_pct)
        rows.append(row)
    return pd.DataFrame(rows, columns=COLUMNS)
