"""Decay lifetimes of several bodies under several scenarios and start altitudes, as one pandas table
(the workflow's results/tables/decay_lifetimes.{csv,md})."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vleo.errors import VleoInputError
from vleo.orbit.decay import decay
from vleo.orbit.drag import (
    ConstantCdA,
    Scaled,
    SentmanMesh,
    constant_from_json,
    dsmc_scaled_panel,
)
from vleo.orbit.solar import scenario as make_scenario

MESH_SUFFIXES = (".stl", ".obj", ".ply", ".off")
COLUMNS = ["body", "alpha_t", "g", "scenario", "start_km", "reentry_km", "start_date", "inclination_deg",
           "mass_kg", "cda_start_m2", "beta_start_kg_m2", "lifetime_d", "dlifetime_pct", "reentered"]


def _surface_of(model):
    while isinstance(model, Scaled):
        model = model.base
    return getattr(model, "surface", None)


PANELS = ("aero", "sentman")


def _panel_model(mesh, surface, panel, sentman_model):
    if panel == "aero":
        from vleo.orbit.aero_drag import AeroPanel

        return AeroPanel(mesh, surface)
    return SentmanMesh(mesh, surface, sentman_model)


def load_body(path, alpha_t=None, g=None, panel_mesh=None, sentman_model: str = "sentman", panel: str = "aero",
              reference_atm=None, reference_name: str | None = None, units: str = "m"):
    """(DragModel, meta) from a `vleo dsmc` RESULT.json or a closed mesh (metres, flow along +x).

    panel: "aero" (default; the exact panel model of the DSMC's wall, `vleo.orbit.aero_drag.AeroPanel`) or
    "sentman" (`SentmanMesh` with `sentman_model`, the earlier stand-in). units: the mesh file's unit (auto|m|cm|mm,
    vleo.geometry.mesh_checks.resolve_units).
    RESULT.json alone: its C_D A as a constant. RESULT.json + panel_mesh: the panel model on that mesh scaled
    to the DSMC C_D A at `reference_atm` (default: the paper's 350 km free stream; the workflow passes the
    study's results/atmosphere.json), so non-convex bodies keep their multiple reflections. Mesh: the panel
    model at alpha_t, g (both required). meta = {body, alpha_t, g, source, panel, scale}. reference_name: how messages
    name `reference_atm` (e.g. "--atmosphere 'atm.json'")."""
    from vleo.walls import Surface

    if panel not in PANELS:
        raise VleoInputError(f"unknown panel model {panel!r} (use one of {', '.join(PANELS)})")

    path = Path(path)
    if not path.is_file():
        raise VleoInputError(f"body file {str(path)!r} not found")
    if path.suffix.lower() == ".json":
        const = constant_from_json(path)
        from vleo.io import read_json

        data = read_json(path)
        meta = {"body": path.stem, "source": str(path)}
        for name, given in (("alpha_t", alpha_t), ("g", g)):
            stored = data.get(name)
            if given is not None and stored is not None and not np.isclose(float(given), float(stored)):
                raise VleoInputError(f"--{name.replace('_', '-')} {given!r} disagrees with {name} = {stored!r} "
                                     f"in {str(path)!r}")
            meta[name] = float(stored if stored is not None else given) if (stored is not None or given is not None) \
                else None
        if panel_mesh is None:
            return const, meta
        if meta["alpha_t"] is None or meta["g"] is None:
            raise VleoInputError("a scaled panel model needs alpha_t and g (in the result or given)")
        surface = Surface(meta["alpha_t"], meta["g"], float(data.get("wall_temperature_K", 300.0)))
        from vleo.orbit.provenance import check_atmosphere
        from vleo.physics.atmosphere import Atmosphere

        atm_used = reference_atm if reference_atm is not None else Atmosphere.paper_350km()
        what = f"{reference_name or 'the atmosphere'} (the panel model's scaling)" if reference_atm is not None else \
            "the paper's 350 km free stream (the default of the scaling; give --atmosphere for another)"
        meta["notes"] = check_atmosphere(data, atm_used, repr(str(path)), what)
        unit_warnings: list = []
        mesh = _load_mesh(panel_mesh, units, unit_warnings)
        meta["warnings"] = unit_warnings + _size_warnings(mesh, panel_mesh)
        if panel == "aero":
            from vleo.orbit.aero_drag import dsmc_scaled_aero

            model = dsmc_scaled_aero(mesh, surface, const.cda, reference_atm)
        else:
            model = dsmc_scaled_panel(mesh, surface, const.cda, reference_atm, model=sentman_model)
        meta.update(panel=panel, scale=model.factor, dsmc_cda_m2=const.cda,
                    source=f"{path} scaled {panel} panel on {panel_mesh} (factor {model.factor:.4f})")
        return model, meta
    if path.suffix.lower() in MESH_SUFFIXES:
        if alpha_t is None or g is None:
            raise VleoInputError("a mesh body needs --alpha-t and --g for its panel model")
        warnings: list = []
        mesh = _load_mesh(path, units, warnings)
        warnings += _size_warnings(mesh, path)
        model = _panel_model(mesh, Surface(float(alpha_t), float(g)), panel, sentman_model)
        return model, {"body": path.stem, "alpha_t": float(alpha_t), "g": float(g), "source": str(path),
                       "panel": panel, "scale": 1.0, "warnings": warnings}
    raise VleoInputError(f"body must be a RESULT.json or a mesh ({', '.join(MESH_SUFFIXES)}), got {str(path)!r}")


def _size_warnings(mesh, path) -> list:
    """The size warning of `vleo dsmc` (a body larger than a satellite: a file in millimetres?), printed and kept."""
    from vleo.geometry.mesh_checks import check_size

    warnings: list = []
    check_size(mesh, f"mesh {str(path)!r}", warnings)
    return warnings


def _load_mesh(path, units: str = "m", warnings: list | None = None):
    """A decay body's mesh, read and checked as every command reads one (`vleo.geometry.mesh_io.load_mesh`: the
    checks and messages of `vleo dsmc`, vleo.geometry.mesh_checks), with the convexity recorded beside a study STL."""
    from vleo.geometry.mesh_io import load_mesh

    return load_mesh(path, units, warnings)


def decay_table(bodies: dict, scenarios=("low", "moderate", "high"), start_kms=(350.0,), reference=None,
                start_date="2025-01-01", reentry_km: float = 120.0, inclination_deg: float = 0.0, **decay_kw):
    """One decay per body x scenario x start altitude -> pandas.DataFrame with COLUMNS.

    bodies: {key: (drag model, mass_kg)} or {key: (drag model, mass_kg, {"alpha_t": .., "g": ..})}; key a body
    name or a (name, alpha_t, g) tuple (alpha_t, g otherwise from the meta dict or the model's surface).
    reference: the key (or body name) whose lifetime under the same scenario, start altitude and surface
    (alpha_t, g; any surface if the reference has one only) defines dlifetime_pct = 100 (t / t_ref - 1).
    decay_kw go to vleo.orbit.decay (corotating, max_years, grid, ...). All inputs are checked first."""
    import pandas as pd

    if not bodies:
        raise VleoInputError("decay_table needs at least one body")
    scens = [make_scenario(s) for s in scenarios]
    start_kms = [float(s) for s in start_kms]
    rows, specs = [], []
    for key, spec in bodies.items():
        if not isinstance(spec, (tuple, list)) or len(spec) not in (2, 3):
            raise VleoInputError(f"body {key!r}: expected (drag model, mass) or (drag model, mass, meta)")
        model, mass = spec[0], spec[1]
        meta = dict(spec[2]) if len(spec) == 3 else {}
        name = key
        if isinstance(key, tuple):
            name = key[0]
            meta.setdefault("alpha_t", key[1] if len(key) > 1 else None)
            meta.setdefault("g", key[2] if len(key) > 2 else None)
        surf = _surface_of(model)
        meta.setdefault("alpha_t", getattr(surf, "alpha_t", None))
        meta.setdefault("g", getattr(surf, "g", None))
        specs.append((key, str(name), model, mass, meta))
    if reference is not None and not any(reference in (k, n) for k, n, *_ in specs):
        raise VleoInputError(f"reference body {reference!r} is not among the bodies")
    for start_km in start_kms:
        for scen in scens:
            for key, name, model, mass, meta in specs:
                res = decay(model, mass, start_km, scen, start_date, reentry_km, inclination_deg, **decay_kw)
                rows.append({"key": key, "body": name, "alpha_t": meta.get("alpha_t"), "g": meta.get("g"),
                             "scenario": scen.name, "start_km": start_km, "reentry_km": float(reentry_km),
                             "start_date": res.inputs["start_date"], "inclination_deg": float(inclination_deg),
                             "mass_kg": float(mass), "cda_start_m2": float(res.cda_m2[0]),
                             "beta_start_kg_m2": float(mass) / float(res.cda_m2[0]),
                             "lifetime_d": res.lifetime_d, "dlifetime_pct": np.nan, "reentered": res.reentered})
    df = pd.DataFrame(rows)
    if reference is not None:
        is_ref = df["key"].apply(lambda k: k == reference) | (df["body"] == str(reference))
        ref = df[is_ref]
        for i, row in df.iterrows():
            cand = ref[(ref["scenario"] == row["scenario"]) & (ref["start_km"] == row["start_km"])]
            same = cand[(cand["alpha_t"] == row["alpha_t"]) & (cand["g"] == row["g"])]
            cand = same if len(same) else (cand if len(cand) == 1 else cand.iloc[0:0])
            if len(cand):
                df.at[i, "dlifetime_pct"] = 100.0 * (row["lifetime_d"] / cand["lifetime_d"].iloc[0] - 1.0)
    return df[COLUMNS]


__all__ = ["COLUMNS", "ConstantCdA", "decay_table", "load_body"]
