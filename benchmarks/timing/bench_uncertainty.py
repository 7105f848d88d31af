"""Wall time of the `lifetime_uncertainty` step on synthetic bodies, in process (issue 40; docs/uncertainty.md).

    PYTHONPATH=src python benchmarks/timing/bench_uncertainty.py [--bodies 78] [--config config/config.yaml]

No study results needed: `--bodies` scaled copies of the reference mesh at the three surfaces 0.95, 0.65 and 0
(a DSMC result faked at the panel value) go through `decay_panels` (not timed: the decay study's step), then
vleo.study.lifetime_uncertainty.uncertainty_study with the config's `lifetime.uncertainty` settings, the
Markdown tables and both figures (timed), as the rule runs them. The full study has ~78 aligned bodies."""

import argparse
import json
import tempfile
import time
from pathlib import Path

import yaml
from snakemake.utils import validate

from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.plots.uncertainty import plot_lifetime_distributions, plot_sobol
from vleo.study.decay_lifetimes import decay_models, read_panels, write_panels
from vleo.study.lifetime_uncertainty import (
    distribution_curves,
    sensitivity_markdown,
    uncertainty_markdown,
    uncertainty_study,
)
from vleo.uncertainty.inputs import from_config

ROOT = Path(__file__).resolve().parents[2]


def merge(base: dict, over: dict) -> dict:
    """A later --configfile over the earlier ones, nested dicts key by key (as Snakemake merges them)."""
    for k, v in over.items():
        base[k] = merge(dict(base.get(k) or {}), v) if isinstance(v, dict) and isinstance(base.get(k), dict) else v
    return base


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bodies", type=int, default=78)
    ap.add_argument("--config", action="append", default=None, help="config files merged in order")
    args = ap.parse_args()
    config = {}
    for path in args.config or [str(ROOT / "config/config.yaml")]:
        merge(config, yaml.safe_load(Path(path).read_text()) or {})
    validate(config, str(ROOT / "workflow/schemas/config.schema.yaml"))
    u = config["lifetime"]["uncertainty"]
    tmp = Path(tempfile.mkdtemp())
    mesh = reference_body()[0]
    rows = []
    for k in range(args.bodies):
        s = (0.95, 0.65, 0.0)[k % 3]
        scale = 0.7 + 0.3 * k / args.bodies
        body = "reference" if k < 3 else f"opt-{'abc'[k % 3]}-t{(0, 25, 50, 75)[(k // 3) % 4]}-s{s:.2f}"
        stl, res = tmp / f"{k}.stl", tmp / f"{k}.json"
        mesh.copy().apply_scale([1.0, scale, scale]).export(stl)
        res.write_text(json.dumps({"cda_m2": 0.03044 * scale**2, "alpha_t": s, "g": s}))
        rows.append((body, s, s, str(res), str(stl)))
    write_panels([r[:3] for r in rows], [r[4] for r in rows], tmp / "panels.npz")
    atm = Atmosphere.paper_350km()
    t0 = time.perf_counter()
    inputs = from_config(u["inputs"])
    models = decay_models(rows, atm, "aero", read_panels(tmp / "panels.npz"))
    df, sens, samples = uncertainty_study(models, inputs, atm, mass_kg=4.0, start_km=350.0, start_date="2025-01-01",
                                          inclination_deg=0.0, reentry_km=120.0, n_samples=u["n_samples"],
                                          n_sobol=u["n_sobol"], n_bootstrap=u["n_bootstrap"],
                                          confidence=u["confidence"], n_f107=u["n_f107"], seed=u["seed"],
                                          meshes={r[0]: r[4] for r in rows})  # attitude factor: cost only
    uncertainty_markdown(df, inputs)
    sensitivity_markdown(sens)
    plot_lifetime_distributions(distribution_curves(df, samples), float(df["horizon_d"].iloc[0]), tmp / "d.png")
    plot_sobol(sens, tmp / "s.png")
    print(f"{args.bodies} bodies, n_samples {u['n_samples']}, n_sobol {u['n_sobol']}: "
          f"{time.perf_counter() - t0:.1f} s wall")


if __name__ == "__main__":
    main()
