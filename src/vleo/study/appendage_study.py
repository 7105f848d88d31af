"""The appendage study of the workflow (config block `appendages`, workflow/rules/appendages.smk): named
configurations of wings, fins and booms on a body of the study, swept over cant, flown by the DSMC at the
study's surfaces and attitudes, and compared with the exact shaded panel model (vleo.aero, first hits only).

Body ids of the appendage meshes: `app-{config}-c{cant}` (results/meshes/app-two-wing-c30.stl, .json with
the per-triangle part labels under `face_part`, .png).

The cant of a configuration's sweep (`cant_deg`) is applied to every wing and every fin of it. Fins use the
wing convention (vleo.geometry.appendages): span along cos(cant) e_r + sin(cant) e_x, i.e. flare = 90 - cant
(cant 0: radial fins, 90: folded along the body).
"""

from __future__ import annotations

import math
import re
import time

import numpy as np

from vleo.errors import VleoInputError
from vleo.physics.frames import flow_direction

APP_PREFIX = "app-"
KINDS = ("body", "wing", "fin", "boom")  # per-kind drag columns of results/tables/appendages.csv


def part_kind(name: str) -> str:
    """body / wing / fin / boom of a part label name (wing0 -> wing, boom1 -> boom)."""
    return re.sub(r"\d+$", "", name)


def fmt_cant(cant) -> str:
    return f"{float(cant):g}"


def app_body(config: str, cant) -> str:
    return f"{APP_PREFIX}{config}-c{fmt_cant(cant)}"


def specs_for(cfg: dict, cant: float) -> list:
    """Appendage specs of one named configuration (config appendages.configs.NAME) at one cant."""
    from vleo.geometry.appendages import BoomSpec, FinSpec, WingSpec  # trimesh, manifold3d: not for the DSMC

    specs = []
    if cfg.get("wings"):
        specs.append(WingSpec(**dict(cfg["wings"]), cant_deg=float(cant)))
    if cfg.get("fins"):
        specs.append(FinSpec(**dict(cfg["fins"]), flare_deg=90.0 - float(cant)))
    for k, boom in enumerate(cfg.get("booms") or []):
        b = dict(boom)
        for key in ("direction", "origin_m"):
            if b.get(key) is not None:
                b[key] = tuple(float(v) for v in b[key])
        b.setdefault("name", f"boom{k}" if len(cfg["booms"]) > 1 else "boom")
        specs.append(BoomSpec(**b))
    if not specs:
        raise VleoInputError("an appendage configuration needs wings, fins or booms")
    return specs


def build_mesh(base_mesh, base_info: dict, cfg: dict, cant: float, max_edge_m: float | None = None):
    """(mesh, info) of one configuration at one cant on its base body; info['face_part'] is a list."""
    from vleo.geometry.appendages import attach_appendages

    mesh, info = attach_appendages(base_mesh, specs_for(cfg, cant), base_info, max_edge_m=max_edge_m)
    info = dict(info)
    info["face_part"] = np.asarray(info["face_part"]).astype(int).tolist()
    info["cant_deg"] = float(cant)
    return mesh, info


def speed_ratio(atm, species: str) -> float:
    """s = V / sqrt(2 k T / m) of one species of the free stream."""
    from scipy.constants import k

    i = list(atm.species).index(species)
    return float(atm.velocity_m_s / math.sqrt(2.0 * k * atm.temperature_K / atm.masses_kg[i]))


def panel(mesh, atm, surface, aoa_deg: float = 0.0):
    """The exact first-hit panel model of the DSMC's own wall (PICLas Maxwell), shading always on."""
    from vleo.aero import panel_loads

    return panel_loads(mesh, atm, surface, aoa_deg=aoa_deg, model="maxwell", shading="on")


def _with_vr(kw: dict, vr: tuple) -> dict:
    """run_dsmc keywords with the techniques `vr` (none: no keyword, so a plain run is called as before)."""
    kw = {k: v for k, v in kw.items() if k != "variance_reduction"}
    return kw | {"variance_reduction": vr} if vr else kw


def run_case(mesh, face_part, names, atm, surface, aoa_deg: float, n_particles: int, n_seeds: int, seed: int,
             batches: int, threads: int, a_ref_m2: float, base_mesh=None, base_a_ref_m2: float | None = None,
             run=None, variance_reduction=None, base_particles: int | None = None,
             base_variance_reduction=None, base_result: dict | None = None) -> dict:
    """One appendage case: DSMC total drag, first-hit-only DSMC (paired, same particles) and the panel
    model (first hits, no noise), per-part drag, bare-body drag.

    Error bars: drag and the multiple-reflection drag from the batches of one run (n_particles) and its paired
    first-hit tally; per-part drag (and per kind of part, summed per sample) from the same run's independent samples
    (`run_dsmc(face_groups=...)`: one work slot each, 16 at 32 batches) when n_seeds is 0 / None, or, with
    n_seeds >= 2, from n_seeds extra independent runs of n_particles // n_seeds each (docs/appendages.md,
    *One DSMC run per case*; same expectation). Panel-model quantities are exact, so DSMC - panel
    carries the DSMC's error bar only.

    variance_reduction: techniques of vleo.dsmc.variance for every DSMC run of the case on the appendage
    mesh (None / (): the plain estimator); unbiased for each run type (docs/appendages.md, Variance reduction).
    Bare base body (drag cost): base_result, a DSMC result dict of the base at this surface and attitude
    (the workflow passes the study's own results/dsmc/{base}/... JSON: drag_N, drag_stderr_N, n_particles),
    or else one run of base_mesh here with base_particles (None: n_particles) and base_variance_reduction
    (None: as the case's)."""
    from vleo.study.parts import batch_part_drag, mean_stderr, multiple_reflection_share, part_breakdown

    if run is None:
        from vleo.dsmc.api import run_dsmc as run
    t0 = time.perf_counter()
    kw = dict(batches=int(batches), threads=threads, a_ref_m2=float(a_ref_m2))
    vr = tuple(variance_reduction or ())
    if vr:  # only then, so that a plain case calls `run` exactly as before
        kw["variance_reduction"] = vr
    fp = np.asarray(face_part, np.int64)
    n_parts = len(names)
    from_seeds = bool(n_seeds)
    cache = {}

    def cached_run(m, a, s, n, first_hits=False, **k):  # both comparisons below share one run
        key = (id(m), int(n), tuple(sorted((kk, id(v) if isinstance(v, np.ndarray) else v) for kk, v in k.items())))
        if key not in cache or (first_hits and cache[key].first_hit is None):
            cache[key] = run(m, a, s, n, first_hits=first_hits, **k)
        return cache[key]

    common = dict(seed=int(seed), aoa_deg=float(aoa_deg), run=cached_run, **kw)
    if not from_seeds:
        common["face_groups"] = fp  # per-sample part forces of the full and the first-hit tallies
    mr = multiple_reflection_share(mesh, atm, surface, int(n_particles), face_part=fp, **common)
    pl = panel(mesh, atm, surface, aoa_deg)  # after the first DSMC run: the panel model imports trimesh

    def panel_first_hits(m):
        return float(pl.drag_N) if m is mesh else float(panel(m, atm, surface, aoa_deg).drag_N)

    mr_panel = multiple_reflection_share(mesh, atm, surface, int(n_particles), single_hit=panel_first_hits, **common)
    if from_seeds:
        pb = part_breakdown(mesh, fp, names, atm, surface, int(n_particles), n_seeds=int(n_seeds),
                            seed=int(seed) + 1000, run=run, aoa_deg=float(aoa_deg), **kw)
        from vleo.study.parts import part_forces

        samples = np.stack([part_forces(r, fp, n_parts)["drag_N"] for r in pb.runs])
        extra_runs, extra_leaked, extra_lost = int(n_seeds), pb.leaked_particles, pb.lost_particles
    else:
        full = next(iter(cache.values()))
        samples = _pad(batch_part_drag(full), n_parts)
        extra_runs = extra_leaked = extra_lost = 0
    part_d, part_e = mean_stderr(samples)
    mr_samples = mr.get("part_mr_drag_samples_N")
    mr_samples = None if mr_samples is None else _pad(mr_samples, n_parts)
    panel_part = np.bincount(fp, weights=pl.panel_force_N @ flow_direction(aoa_deg), minlength=n_parts)
    d1, d1e = mr["single_hit_drag_N"], mr["single_hit_drag_stderr_N"]
    row = {
        "drag_dsmc_N": mr["drag_N"], "drag_dsmc_stderr_N": mr["drag_stderr_N"],
        "cd_dsmc": mr["cd"], "cd_dsmc_stderr": mr["cd_stderr"],
        "drag_first_hit_dsmc_N": d1, "drag_first_hit_dsmc_stderr_N": d1e,
        "drag_panel_N": float(pl.drag_N), "lift_panel_N": float(pl.lift_N),
        "panel_shaded_fraction": float(pl.shaded_fraction),
        # DSMC first-hit-only split: paired runs, per-batch difference
        "multi_reflection_pct": 100.0 * mr["mr_share"], "multi_reflection_stderr_pct": 100.0 * mr["mr_share_stderr"],
        # the panel model (exact first hits, straight-line shadows) as the no-re-hit reference
        "panel_diff_pct": 100.0 * mr_panel["mr_share"], "panel_diff_stderr_pct": 100.0 * mr_panel["mr_share_stderr"],
        # first-hit DSMC vs the panel model: the panel model's own error (shadows without thermal spread)
        "first_hit_vs_panel_pct": 100.0 * (d1 / float(pl.drag_N) - 1.0),
        "first_hit_vs_panel_stderr_pct": 100.0 * d1e / float(pl.drag_N),
        "mr_particle_fraction": mr["multiple_reflection_fraction"],
        # every run of the case: the one run of all reflections and first hits (cache; its first-hit tally
        # counts the same particles, so its leaks are among the run's), and the per-part seeds if any
        "leaked_particles": sum(int(r.leaked_particles) for r in cache.values()) + extra_leaked,
        "lost_particles": sum(int(r.lost_particles) for r in cache.values()) + extra_lost,
        "n_particles": int(n_particles),
        # independent samples behind the per-part error bars: the seeds, or the full run's work slots
        "n_seeds": int(len(samples)),
        "n_runs": len(cache) + extra_runs,
    }
    for i, name in enumerate(names):
        if name in KINDS:
            continue  # "body": its kind's columns below
        row[f"drag_{name}_N"] = float(part_d[i])
        row[f"drag_{name}_stderr_N"] = float(part_e[i])
        row[f"mr_drag_{name}_N"] = float(mr["part_mr_drag_N"][i])
        row[f"drag_panel_{name}_N"] = float(panel_part[i])
    # per kind of part (body, wing, fin, boom: the labels' names without their index), error bars from the
    # same samples (the parts of one sample are correlated, so the kind's parts are summed before the error)
    for kind in KINDS:
        idx = [i for i, n in enumerate(names) if part_kind(n) == kind]
        tot = samples[:, idx].sum(axis=1)
        row[f"drag_{kind}_N"] = float(tot.mean())
        row[f"drag_{kind}_stderr_N"] = float(tot.std(ddof=1) / np.sqrt(len(tot)))
        row[f"drag_panel_{kind}_N"] = float(panel_part[idx].sum()) if idx else 0.0
        row[f"mr_drag_{kind}_N"] = float(np.asarray(mr["part_mr_drag_N"])[idx].sum()) if idx else 0.0
        if mr_samples is not None:  # paired per-sample differences: the re-hits' error bar per kind
            row[f"mr_drag_{kind}_stderr_N"] = float(mean_stderr(mr_samples[:, idx].sum(axis=1))[1])
    if base_result is not None:
        row.update(drag_base_dsmc_N=float(base_result["drag_N"]),
                   drag_base_dsmc_stderr_N=float(base_result["drag_stderr_N"]),
                   drag_base_panel_N=float(panel(base_mesh, atm, surface, aoa_deg).drag_N)
                   if base_mesh is not None else float("nan"),
                   n_base_particles=int(base_result["n_particles"]))
    elif base_mesh is not None:
        n_base = int(n_particles if base_particles is None else base_particles)
        base = run(base_mesh, atm, surface, n_base, seed=int(seed) + 2000, aoa_deg=float(aoa_deg),
                   **_with_vr(dict(kw, a_ref_m2=float(base_a_ref_m2)),
                              vr if base_variance_reduction is None else tuple(base_variance_reduction)))
        row.update(drag_base_dsmc_N=float(base.drag_N), drag_base_dsmc_stderr_N=float(base.drag_stderr_N),
                   drag_base_panel_N=float(panel(base_mesh, atm, surface, aoa_deg).drag_N), n_base_particles=n_base)
        row["leaked_particles"] += int(base.leaked_particles)
        row["lost_particles"] += int(base.lost_particles)
    row["wall_s"] = time.perf_counter() - t0
    return row


def _pad(samples, n_parts: int) -> np.ndarray:
    """(samples, n_parts): zero columns for labels past the last one that has triangles."""
    a = np.asarray(samples, float)
    return np.pad(a, ((0, 0), (0, max(0, n_parts - a.shape[1]))))


def static_margin(mesh, atm, surface, aoa_deg: float, length_m: float) -> dict:
    """Pitch static margin from the panel model: (x_cp - x_cg) / L at angle of attack `aoa_deg`, CG at the
    volume centroid (positive: centre of pressure aft of the CG, statically stable)."""
    pl = panel(mesh, atm, surface, aoa_deg)
    x_cg = float(mesh.center_mass[0])
    return {"cp_x_m": float(pl.cp_x_m), "cg_x_m": x_cg, "static_margin": (float(pl.cp_x_m) - x_cg) / length_m,
            "c_pitch": float(pl.moment_Nm[2] / (pl.q_Pa * pl.a_ref_m2 * pl.l_ref_m))}


def least_drag(df, key: str = "drag_dsmc_N"):
    """Per (config, alpha_t, g, aoa_deg): the cant of least drag (DSMC) with its drag and error bar."""
    rows = []
    for (cfg, a, g, aoa), grp in df.groupby(["config", "alpha_t", "g", "aoa_deg"], sort=True):
        best = grp.loc[grp[key].idxmin()]
        rows.append({"config": cfg, "alpha_t": a, "g": g, "aoa_deg": aoa, "least_drag_cant_deg": best["cant_deg"],
                     "drag_dsmc_N": best["drag_dsmc_N"], "drag_dsmc_stderr_N": best["drag_dsmc_stderr_N"],
                     "least_drag_cant_panel_deg": grp.loc[grp["drag_panel_N"].idxmin(), "cant_deg"]})
    import pandas as pd

    return pd.DataFrame(rows)


def species_rows(mesh, atm, surface, species, n_particles: int, seed: int, batches: int, threads: int,
                 a_ref_m2: float, run=None) -> list[dict]:
    """Panel model vs DSMC in the free stream of each species alone (`atm.subset([species])`, its density
    unchanged): all reflections and first hits only (paired runs), the panel model, the speed ratio."""
    from vleo.study.parts import multiple_reflection_share

    if run is None:
        from vleo.dsmc.api import run_dsmc as run
    rows = []
    for sp in species:
        a = atm.subset([sp])
        mr = multiple_reflection_share(mesh, a, surface, int(n_particles), seed=int(seed), batches=int(batches),
                                       threads=threads, a_ref_m2=float(a_ref_m2), run=run)
        pl = panel(mesh, a, surface, 0.0)
        d, de, d1, d1e = mr["drag_N"], mr["drag_stderr_N"], mr["single_hit_drag_N"], mr["single_hit_drag_stderr_N"]
        rows.append({
            "species": sp, "speed_ratio": speed_ratio(atm, sp), "alpha_t": surface.alpha_t, "g": surface.g,
            "drag_dsmc_N": d, "drag_dsmc_stderr_N": de, "drag_first_hit_dsmc_N": d1,
            "drag_first_hit_dsmc_stderr_N": d1e, "drag_panel_N": float(pl.drag_N),
            "multi_reflection_pct": 100.0 * mr["mr_share"],
            "multi_reflection_stderr_pct": 100.0 * mr["mr_share_stderr"],
            "panel_diff_pct": 100.0 * (d - float(pl.drag_N)) / d, "panel_diff_stderr_pct": 100.0 * de / abs(d),
            "first_hit_vs_panel_pct": 100.0 * (d1 / float(pl.drag_N) - 1.0),
            "first_hit_vs_panel_stderr_pct": 100.0 * d1e / float(pl.drag_N),
            "leaked_particles": int(mr["leaked_particles"]), "lost_particles": int(mr["lost_particles"]),
            "wall_s": float(mr["wall_s"]),
        })
    return rows


def write_species_table(rows: list[dict], config: str, csv, md, title: str) -> None:
    """results/tables/app_species_*.{csv,md} from species_rows (pandas imported here, after the DSMC)."""
    import pandas as pd

    from vleo.study.tables import write_table

    df = pd.DataFrame(rows)
    df.insert(0, "config", config)
    write_table(df, csv, md, title,
                "Free stream of each species alone (its Table-3 density). panel_diff_pct = (DSMC − panel)/DSMC; "
                "first_hit_vs_panel_pct = DSMC first hits only / panel − 1 (the panel model's straight-line "
                "shadows against the DSMC's thermal ones); ± one standard error.")


TABLE_COLUMNS = [
    "config", "base", "cant_deg", "alpha_t", "g", "aoa_deg", "a_ref_m2", "drag_dsmc_N", "drag_dsmc_stderr_N",
    "cd_dsmc", "cd_dsmc_stderr", "drag_panel_N", "drag_first_hit_dsmc_N", "drag_first_hit_dsmc_stderr_N",
    "multi_reflection_pct", "multi_reflection_stderr_pct", "panel_diff_pct", "panel_diff_stderr_pct",
    "first_hit_vs_panel_pct", "first_hit_vs_panel_stderr_pct",
    *[f"drag_{k}_N" for k in KINDS], *[f"drag_{k}_stderr_N" for k in KINDS],
    *[f"drag_panel_{k}_N" for k in KINDS], *[f"mr_drag_{k}_N" for k in KINDS],
    "drag_base_dsmc_N", "drag_base_dsmc_stderr_N", "drag_base_panel_N", "mr_particle_fraction",
    "leaked_particles", "lost_particles", "n_particles", "n_seeds", "wall_s",
]


def cases_table(records: list[dict]):
    """results/tables/appendages.csv from the app_dsmc records (one row per configuration, cant, surface,
    attitude), in the contract's column order."""
    import pandas as pd

    df = pd.DataFrame(records)
    df = df[TABLE_COLUMNS].sort_values(["config", "alpha_t", "aoa_deg", "cant_deg"], kind="stable")
    return df.reset_index(drop=True)


def margin_table(df, meshes: dict, atm, wall_temperature_K: float, margin_aoa_deg: float, length_m: float):
    """Static margin (panel model, CG at the volume centroid) of every configuration and cant at each
    surface, beside the drag cost of the appendages (DSMC at aoa 0: drag - bare-body drag, with error bar)."""
    import pandas as pd

    from vleo.walls import Surface

    rows = []
    for r in df[df["aoa_deg"] == 0.0].itertuples(index=False):
        mesh = meshes[(r.config, float(r.cant_deg))]
        m = static_margin(mesh, atm, Surface(r.alpha_t, r.g, wall_temperature_K), margin_aoa_deg, length_m)
        cost = r.drag_dsmc_N - r.drag_base_dsmc_N
        rows.append({"config": r.config, "cant_deg": r.cant_deg, "alpha_t": r.alpha_t, "g": r.g,
                     "margin_aoa_deg": margin_aoa_deg, **m,
                     "drag_cost_N": cost, "drag_cost_stderr_N": float(np.hypot(r.drag_dsmc_stderr_N,
                                                                              r.drag_base_dsmc_stderr_N)),
                     "drag_cost_pct": 100.0 * cost / r.drag_base_dsmc_N,
                     "drag_cost_panel_N": r.drag_panel_N - r.drag_base_panel_N})
    return pd.DataFrame(rows)
