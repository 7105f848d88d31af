"""Resolution and multi-start study of the free-form optimum, and the revolved-vs-free verdict
(docs/freeform.md, "Is a revolved body optimal?")."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from vleo.design.freeform import FreeformSpec, optimise_freeform
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

DEFAULT_RESOLUTIONS = ((6, 16), (12, 16))
DEFAULT_SYMMETRIES = ("axisymmetric", "mirror")


def resolution_study(surfaces, base: FreeformSpec | None = None, atm: Atmosphere | None = None,
                     resolutions=DEFAULT_RESOLUTIONS, symmetries=DEFAULT_SYMMETRIES,
                     attitudes=((0.0, 0.0),), progress=None) -> pd.DataFrame:
    """One row per (surface, attitude range, symmetry, resolution): the best drag over the starts, the
    spread over the starts, the cylinder of the same parametrisation and the revolved start.

    surfaces: alpha_T = g values or Surface objects; attitudes: (chi_max, sideslip_max) pairs, degrees."""
    base = base or FreeformSpec()
    atm = atm or Atmosphere.paper_350km()
    rows = []
    for s in surfaces:
        surf = s if isinstance(s, Surface) else Surface(float(s), float(s))
        for chi_max, beta_max in attitudes:
            for sym in symmetries:
                for n_polar, n_az in resolutions:
                    spec = replace(base, symmetry=sym, n_polar=int(n_polar), n_azimuth=int(n_az),
                                   chi_max_deg=float(chi_max), sideslip_max_deg=float(beta_max))
                    res = optimise_freeform(spec, atm, surf)
                    drags = np.array([r["drag_N"] for r in res.starts], float)
                    ok = np.isfinite(drags)
                    revolved = [r["start_drag_N"] for r in res.starts if r["start"].startswith("revolved")]
                    best = res.starts[int(np.nanargmin(drags))]["start"]
                    rows.append({"alpha_t": surf.alpha_t, "g": surf.g, "chi_max_deg": chi_max,
                                 "sideslip_max_deg": beta_max, "symmetry": sym, "n_polar": n_polar,
                                 "n_azimuth": n_az, "tail_fraction": spec.tail_fraction,
                                 "payload": str(spec.payload) if spec.payload else "",
                                 "n_faces": res.n_faces, "starts": len(res.starts), "drag_N": res.drag_N,
                                 "cylinder_drag_N": res.cylinder_drag_N,
                                 "drag_vs_cylinder_pct": res.drag_vs_cylinder_pct,
                                 "revolved_start_drag_N": min(revolved) if revolved else np.nan,
                                 "best_start": best,
                                 "start_spread_pct": 100.0 * (drags[ok].max() / drags[ok].min() - 1.0),
                                 "frontal_area_m2": res.frontal_area_m2, "converged": res.converged,
                                 "wall_s": res.wall_s})
                    if progress:
                        progress(rows[-1])
    return pd.DataFrame(rows)


def revolved_verdict(df: pd.DataFrame) -> pd.DataFrame:
    """Per surface, attitude range and resolution: the best non-axisymmetric drag against the
    axisymmetric one (gain_pct > 0: the non-revolved body has less drag)."""
    keys = ["alpha_t", "g", "chi_max_deg", "sideslip_max_deg", "n_polar", "n_azimuth"]
    out = []
    for key, grp in df.groupby(keys):
        axi = grp[grp.symmetry == "axisymmetric"]
        free = grp[grp.symmetry != "axisymmetric"]
        if axi.empty or free.empty:
            continue
        i = free.drag_N.idxmin()
        d_axi, d_free = float(axi.drag_N.min()), float(free.drag_N[i])
        out.append({**dict(zip(keys, key)), "axisymmetric_drag_N": d_axi, "best_free_drag_N": d_free,
                    "best_free_symmetry": free.symmetry[i], "gain_pct": 100.0 * (1.0 - d_free / d_axi),
                    "revolved": d_free >= d_axi * (1.0 - 1e-6)})
    return pd.DataFrame(out)
