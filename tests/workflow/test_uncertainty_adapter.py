"""The `lifetime_uncertainty` adapter (workflow/scripts/lifetime_uncertainty.py) on hand-made inputs: it writes
every output of the rule, the CSVs read back with the study's columns, and no file holds inf."""
import json
import runpy
from pathlib import Path

import pandas as pd

from vleo.geometry.build import reference_body
from vleo.paper import TABLE3_ATMOSPHERE
from vleo.study.decay_lifetimes import write_panels
from vleo.study.lifetime_uncertainty import COLUMNS, SENS_COLUMNS

ROOT = Path(__file__).resolve().parents[2]


class _Files(list):
    def __init__(self, **named):
        super().__init__(named.values())
        self.__dict__.update(named)


class _Params(dict):
    __getattr__ = dict.__getitem__


def test_adapter_writes_every_output(tmp_path):
    mesh = reference_body()[0]
    cases, dsmc, meshes = [], [], []
    for k, (body, s, scale) in enumerate((("reference", 0.95, 1.0), ("opt-a-t0-s0.95", 0.95, 0.8),
                                          ("reference", 0.0, 1.0))):
        stl, res = tmp_path / f"{k}.stl", tmp_path / f"{k}.json"
        mesh.copy().apply_scale([1.0, scale, scale]).export(stl)
        res.write_text(json.dumps({"cda_m2": 0.03044 * scale**2, "alpha_t": s, "g": s}))
        cases.append((body, s, s))
        dsmc.append(str(res))
        meshes.append(str(stl))
    write_panels(cases, meshes, tmp_path / "panels.npz")
    (tmp_path / "atmosphere.json").write_text(json.dumps(TABLE3_ATMOSPHERE))
    pd.DataFrame([{"body": "reference", "alpha_t": 0.95, "g": 0.95, "scenario": "moderate", "start_km": 350.0,
                   "lifetime_d": 147.9, "reentered": True, "censored": False}]).to_csv(tmp_path / "decay.csv")
    out = {k: str(tmp_path / "out" / f) for k, f in (
        ("csv", "lifetime_uncertainty.csv"), ("md", "lifetime_uncertainty.md"), ("sens_csv", "sensitivity.csv"),
        ("sens_md", "sensitivity.md"), ("dist_png", "lifetime_distributions.png"), ("sobol_png", "sobol.png"))}
    (tmp_path / "out").mkdir()
    unc = {"enabled": True, "n_samples": 64, "n_sobol": 32, "n_bootstrap": 20, "confidence": 0.95, "seed": 0,
           "n_f107": 9, "inputs": {}}
    fake = type("Snakemake", (), {})()
    fake.input = _Files(dsmc=dsmc, meshes=meshes, panels=[str(tmp_path / "panels.npz")],
                        atmosphere=str(tmp_path / "atmosphere.json"), decay=str(tmp_path / "decay.csv"))
    fake.output = _Files(**out)
    fake.log = [str(tmp_path / "job.log")]
    fake.rule = "lifetime_uncertainty"
    fake.params = _Params(cases=cases, mass_kg=4.0, masses={}, wall_temperature_K=300.0, panel="aero",
                          start_km=350.0, start_date="2025-01-01", reentry_km=120.0, inclination_deg=0.0,
                          uncertainty=unc)
    runpy.run_path(str(ROOT / "workflow/scripts/lifetime_uncertainty.py"), init_globals={"snakemake": fake})
    df = pd.read_csv(out["csv"])
    sens = pd.read_csv(out["sens_csv"])
    assert list(df.columns) == COLUMNS and len(df) == 3
    assert list(sens.columns) == SENS_COLUMNS and len(sens) == 3 * 7
    for key in ("csv", "md", "sens_csv", "sens_md"):
        assert "inf" not in Path(out[key]).read_text().lower(), key
    for key in ("dist_png", "sobol_png"):
        assert Path(out[key]).stat().st_size > 5000
    assert "3 bodies x 64 samples" in (tmp_path / "job.log").read_text()
