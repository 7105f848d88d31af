"""The workflow's side of the free-form optimisation (config `freeform`, library `vleo.design.freeform`):
the spec of one design from the config, and the rows of the resolution / multi-start study.

The library owns the parametrisation, the constraints and the optimiser; this module only translates the
study's config into its `FreeformSpec.from_config` dict and reads its results back."""

from __future__ import annotations

import math

# FreeformSpec.from_config keys taken from the config block as they are (the others are derived below)
SPEC_KEYS = ("symmetry", "n_polar", "n_azimuth", "tail_angle_deg", "payload", "chi_max_deg", "sideslip_max_deg",
             "n_attitudes", "starts", "seed")


def spec_config(ff: dict, body: dict, tail_pct: int, resolution: tuple[int, int] | None = None,
                symmetry: str | None = None) -> dict:
    """`FreeformSpec.from_config` input of one design: the study's L and V (config `body`), the tail as a
    length fraction (config `freeform.tails` is in % of L, like the grid's), optionally another
    (n_polar, n_azimuth) and symmetry for the resolution study."""
    cfg = {k: ff[k] for k in SPEC_KEYS if k in ff}
    cfg.update(length_m=float(body["length_m"]), volume_m3=float(body["volume_m3"]),
               tail_fraction=int(tail_pct) / 100.0)
    if resolution is not None:
        cfg.update(n_polar=int(resolution[0]), n_azimuth=int(resolution[1]))
    if symmetry is not None:
        cfg["symmetry"] = str(symmetry)
    return cfg


def result_row(result: dict, surface: float, tail_pct: int, symmetry: str, resolution: tuple[int, int]) -> dict:
    """One row of the resolution / multi-start table from an optimum's JSON (FreeformResult.to_json plus
    the optimise step's `workflow` block), in the column names of vleo.design.freeform_study.resolution_study."""
    m, spec = result["metrics"], result.get("spec", {})
    starts = result.get("starts", [])
    drags = [float(r["drag_N"]) for r in starts]
    ok = [v for v in drags if math.isfinite(v)]
    best = float(m["drag_N"])
    revolved = [float(r.get("start_drag_N", math.nan)) for r in starts if str(r["start"]).startswith("revolved")]
    return {"alpha_t": float(surface), "g": float(surface), "chi_max_deg": float(spec.get("chi_max_deg", 0.0)),
            "sideslip_max_deg": float(spec.get("sideslip_max_deg", 0.0)), "tail_pct": int(tail_pct),
            "symmetry": symmetry, "n_polar": int(resolution[0]), "n_azimuth": int(resolution[1]),
            "n_planes": len(result["h"]), "n_faces": int(m["n_faces"]), "drag_N": best,
            "cylinder_drag_N": float(m["cylinder_drag_N"]), "drag_vs_cylinder_pct": float(m["drag_vs_cylinder_pct"]),
            "revolved_start_drag_N": min(revolved) if revolved else math.nan,
            "best_start": next((r["start"] for r in starts if float(r["drag_N"]) == best), ""),
            "frontal_area_m2": float(m["frontal_area_m2"]), "volume_m3": float(m["volume_m3"]),
            "length_m": float(m["length_m"]), "converged": bool(m["converged"]), "starts": len(starts),
            "starts_failed": len(drags) - len(ok),
            "starts_within_0.1pct": sum(1 for v in ok if v <= best * 1.001),
            "start_spread_pct": 100.0 * (max(ok) / min(ok) - 1.0) if ok else math.nan,
            "wall_s": float(m["wall_s"])}  # (CPU time: the JSON's workflow block; tables carry no timing but wall_s)


def resolution_table(rows: list[dict]):
    """The resolution study: per surface, tail and symmetry, each level's optimum and its change against the
    finest level; per level, the best non-axisymmetric body against the axisymmetric one (gain_vs_axisymmetric_pct
    > 0: the non-revolved body has less drag)."""
    import pandas as pd

    df = pd.DataFrame(rows)
    if df.empty:
        return df
    df = df.sort_values(["alpha_t", "tail_pct", "symmetry", "n_polar", "n_azimuth"],
                        ascending=[False, True, True, True, True], ignore_index=True)
    finest = df.groupby(["alpha_t", "tail_pct", "symmetry"])["drag_N"].transform("last")
    df["drag_vs_finest_pct"] = 100.0 * (df["drag_N"] / finest - 1.0)
    key = ["alpha_t", "tail_pct", "n_polar", "n_azimuth"]
    axi = df[df["symmetry"] == "axisymmetric"].set_index(key)["drag_N"]
    df["gain_vs_axisymmetric_pct"] = [100.0 * (1.0 - r.drag_N / axi[tuple(r[key])]) if tuple(r[key]) in axi.index
                                      else math.nan for _, r in df.iterrows()]
    return df


def load_result(design: dict):
    """FreeformResult of an optimum's JSON dict (the optimise step's file: the library's JSON plus the
    workflow's `workflow` block)."""
    from vleo.design.freeform import FreeformResult

    return FreeformResult.from_json({k: v for k, v in design.items() if k != "workflow"})


def freeform_body_mesh(design: dict, length_m: float, volume_m3: float):
    """The optimum's closed convex mesh in the study frame (nose at x = 0, flow along +x: the library's
    polytope translated along x only) and its facts: mesh_info plus the constraint errors against the
    study's L and V and the convex-hull excess volume (0 for a convex body up to rounding)."""

    from vleo.geometry.meshinfo import mesh_info

    res = load_result(design)
    mesh = res.mesh()  # the closed convex triangle mesh of P(h)
    mesh.apply_translation([-float(mesh.bounds[0, 0]), 0.0, 0.0])
    spec = design.get("spec", {})
    info = mesh_info(mesh)
    info.update(body="freeform", shape="", tail_pct=int(round(100 * float(spec.get("tail_fraction", 0.0)))),
                alpha_t=float(design["alpha_t"]), g=float(design["g"]),
                converged=bool(design["metrics"]["converged"]),
                panel_drag_N=float(design["metrics"]["drag_N"]),
                symmetry=spec.get("symmetry", ""), n_polar=spec.get("n_polar"), n_azimuth=spec.get("n_azimuth"),
                payload=spec.get("payload"), n_planes=int(len(res.h)),
                target_volume_m3=float(volume_m3), target_length_m=float(length_m),
                volume_rel_error=info["volume_m3"] / volume_m3 - 1.0,
                length_rel_error=info["length_m"] / length_m - 1.0,
                hull_volume_excess=float(mesh.convex_hull.volume / mesh.volume - 1.0))
    return mesh, info


def optimise_to_json(spec_cfg: dict, atmosphere_json, surface: float, wall_temperature_K: float, out_json, log=None):
    """The optimise steps of the workflow: one design (FreeformSpec.from_config input) at alpha_T = g =
    `surface` in the study's free stream -> the library's JSON plus a `workflow` block (CPU and wall time,
    the config it came from)."""
    import resource
    import time

    from vleo.design.freeform import FreeformSpec, optimise_freeform
    from vleo.io import read_json, write_json
    from vleo.physics.atmosphere import Atmosphere
    from vleo.walls import Surface

    spec = FreeformSpec.from_config(spec_cfg)
    atm = Atmosphere.from_table(read_json(atmosphere_json))
    cpu0, wall0 = resource.getrusage(resource.RUSAGE_SELF).ru_utime, time.perf_counter()
    result = optimise_freeform(spec, atm, Surface(float(surface), float(surface), float(wall_temperature_K)))
    cpu_s = resource.getrusage(resource.RUSAGE_SELF).ru_utime - cpu0
    data = result.to_json()
    data["workflow"] = {"cpu_s": cpu_s, "wall_s": time.perf_counter() - wall0, "config": dict(spec_cfg)}
    write_json(out_json, data)
    if log is not None:
        m = data["metrics"]
        log.info("%s: drag %.6g N (%+.2f %% vs the constraint cylinder), %d faces, converged %s; starts %s; "
                 "%.1f s CPU", out_json, m["drag_N"], m["drag_vs_cylinder_pct"], m["n_faces"], m["converged"],
                 [(r["start"], r["drag_N"]) for r in result.starts], cpu_s)
    return data
