"""One row of all_cases.csv per DSMC case: ballistic coefficient and lifetime (the workflow's lifetime step).

Only numpy: the lifetime step runs once per case and should not pay for pandas (vleo.study.aggregate
builds the tables from these records and re-exports the names below)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vleo.physics.lifetime import ballistic_coefficient, lifetime_days
from vleo.study.grid import parse_body

# docs/design.md, file contract 1, in this order; extra columns follow.
CONTRACT_COLUMNS = ["case", "body", "shape", "tail_pct", "ring", "alpha_t", "g", "aoa_deg", "a_ref_m2", "cd",
                    "cd_stderr", "drag_N", "drag_stderr_N", "lift_N", "beta_kg_m2", "lifetime_d", "dlifetime_pct",
                    "volume_m3", "length_m", "n_particles", "wall_s"]
EXTRA_COLUMNS = ["body_id", "design_surface", "lift_stderr_N", "cda_m2", "cda_stderr_m2", "beta_stderr_kg_m2",
                 "lifetime_stderr_d", "dlifetime_stderr_pct", "knudsen", "objective",
                 "label", "user_mesh", "mass_kg"]


def case_record(case_id: str, body_id: str, dsmc: dict, mesh_meta: dict, mass_kg: float, altitude_km: float,
                label: str = "") -> dict:
    """One row of all_cases.csv (without dlifetime, which needs the baseline). `label`: the user body's name
    for tables and figures (empty for the study's bodies); `user_mesh`: the user's mesh file (from the facts)."""
    parts = parse_body(body_id)
    cd, cd_err, a_ref = float(dsmc["cd"]), float(dsmc["cd_stderr"]), float(dsmc["a_ref_m2"])
    beta = float(ballistic_coefficient(mass_kg, cd, a_ref))
    rel = cd_err / cd
    t_l = float(lifetime_days(beta, altitude_km))
    return {
        "case": case_id, "body": parts["body"], "shape": parts["shape"], "tail_pct": parts["tail_pct"],
        "ring": parts["ring"], "alpha_t": float(dsmc["alpha_t"]), "g": float(dsmc["g"]),
        "aoa_deg": float(dsmc["aoa_deg"]), "a_ref_m2": a_ref, "cd": cd, "cd_stderr": cd_err,
        "drag_N": float(dsmc["drag_N"]), "drag_stderr_N": float(dsmc["drag_stderr_N"]),
        "lift_N": float(dsmc["lift_N"]), "beta_kg_m2": beta, "lifetime_d": t_l, "dlifetime_pct": np.nan,
        "volume_m3": float(mesh_meta["volume_m3"]), "length_m": float(mesh_meta["length_m"]),
        "n_particles": int(dsmc["n_particles"]), "wall_s": float(dsmc["wall_s"]),
        "body_id": body_id, "design_surface": parts["design_surface"],
        "lift_stderr_N": float(dsmc.get("lift_stderr_N", np.nan)),
        "cda_m2": cd * a_ref, "cda_stderr_m2": cd_err * a_ref,
        "beta_stderr_kg_m2": beta * rel, "lifetime_stderr_d": t_l * rel, "dlifetime_stderr_pct": np.nan,
        "knudsen": float(dsmc.get("knudsen", np.nan)), "objective": parts["objective"],
        "label": label, "user_mesh": mesh_meta.get("source_mesh", ""), "mass_kg": float(mass_kg),
    }


def case_records(specs, dsmc_jsons, mesh_jsons, altitude_km: float) -> list[dict]:
    """The records of many cases in one process: what `write_case_record` writes for each, in the order of
    `specs` ([body_id, case stem, mass_kg, label] per case, with its DSMC JSON in `dsmc_jsons`); `mesh_jsons`
    holds each body's mesh facts once (file stem = body id). The workflow's tables build their rows this way,
    not from one lifetime job per case (~0.6 s of process and scheduling for 0.01 s of work, docs/speed.md)."""
    from vleo.io import read_json

    specs, dsmc_jsons = list(specs), list(dsmc_jsons)
    if len(specs) != len(dsmc_jsons):
        raise ValueError(f"{len(specs)} case specs but {len(dsmc_jsons)} DSMC results")
    facts = {Path(m).stem: read_json(m) for m in mesh_jsons}
    out = []
    for (body_id, stem, mass_kg, label), dsmc_json in zip(specs, dsmc_jsons):
        if body_id not in facts:
            raise ValueError(f"no mesh facts for body {body_id!r} among {sorted(facts)}")
        out.append(case_record(f"{body_id}_{stem}", body_id, read_json(dsmc_json), facts[body_id], float(mass_kg),
                               altitude_km, str(label)))
    return out


def write_case_record(dsmc_json, mesh_json, out_json, body_id: str, mass_kg: float, altitude_km: float,
                      log_path=None, label: str = "") -> dict:
    """The workflow's lifetime step: DSMC result + mesh facts -> beta, lifetime (one all_cases row)."""
    from vleo.io import read_json, write_json

    record = case_record(f"{body_id}_{Path(out_json).stem}", body_id, read_json(dsmc_json), read_json(mesh_json),
                         mass_kg, altitude_km, label)
    write_json(out_json, record)
    if log_path:
        Path(log_path).write_text(f"{record['case']}: beta = {record['beta_kg_m2']:.3f} kg/m^2, "
                                  f"t_L = {record['lifetime_d']:.3f} d\n")
    return record
