"""The config schema: defaults filled, typos and out-of-range values rejected before any job runs."""
import copy
import re
from pathlib import Path

import pytest
import yaml
from snakemake.utils import validate

from vleo.study.grid import BASELINE, parse_body, study_cases

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = str(ROOT / "workflow/schemas/config.schema.yaml")


def _config():
    return yaml.safe_load((ROOT / "config/config.yaml").read_text())


def test_config_valid_and_defaults_filled():
    cfg = {}
    validate(cfg, SCHEMA)
    assert cfg["body"]["volume_m3"] == pytest.approx(4e-3)
    assert cfg["atmosphere"]["table"]["number_density_m3"]["O"] == pytest.approx(2.64e14)
    full = _config()
    validate(full, SCHEMA)
    assert full["grid"]["tails"] == [0, 25, 50, 75]


@pytest.mark.parametrize("path, value, needle", [
    (("body", "volum_m3"), 1.0, "volum_m3"),
    (("grid", "surfaces"), [0.95, 1.2], "1.2"),
    (("dsmc", "particles", "reference"), 0, "minimum of 1000"),
    (("optimise", "objectives"), ["paper", "fastest"], "fastest"),
    (("optimise", "objectives"), ["body"], "paper"),
])
def test_bad_config_names_key_or_value(path, value, needle):
    cfg = copy.deepcopy(_config())
    node = cfg
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    with pytest.raises(Exception) as exc:
        validate(cfg, SCHEMA)
    assert needle in str(exc.value)


def test_grid_counts_match_paper_design():
    cfg = _config()
    validate(cfg, SCHEMA)
    cases = study_cases(cfg["grid"])
    groups = {g: sum(c.group == g for c in cases) for g in ("reference", "optimised", "ring", "aoa")}
    assert groups == {"reference": 3, "optimised": 36, "ring": 15, "aoa": 20}
    # beyond the paper: better_designs adds 12 body-objective and 12 piclas-objective designs (shapes a, c;
    # tails 0, 25; 3 surfaces)
    better = study_cases(cfg["grid"], cfg["better_designs"])[len(cases):]
    assert len(better) == 24 and all(c.group == "optimised" for c in better)
    assert sum(c.body.endswith("-body") for c in better) == sum(c.body.endswith("-piclas") for c in better) == 12
    assert {parse_body(c.body)["objective"] for c in better} == {"body", "piclas"}
    assert (cases[0].body, cases[0].alpha_t, cases[0].g, cases[0].aoa_deg) == BASELINE
    assert len({c.case_id for c in cases}) == len(cases)
    for c in cases:
        parse_body(c.body)  # every body id is well-formed


def test_one_adapter_convention():
    """Every script is the adapter of one rule and logs through vleo.runtime.adapter.setup; only the DSMC
    steps set numba threads; no script parses wildcards out of paths or picks a matplotlib backend."""
    import re

    rules = "".join(p.read_text() for p in sorted((ROOT / "workflow/rules").glob("*.smk")))
    used = re.findall(r'"\.\./scripts/([a-z_]+\.py)"', rules)
    scripts = sorted(p.name for p in (ROOT / "workflow/scripts").glob("*.py"))
    assert sorted(used) == scripts  # one rule per script, no orphans
    assert "run:" not in rules
    for name in scripts:
        text = (ROOT / "workflow/scripts" / name).read_text()
        numba = name in ("dsmc_case.py", "dsmc_field.py", "dsmc_cll.py", "app_dsmc.py", "app_field.py",
                         "app_species.py")
        assert ("setup(snakemake, numba=True)" if numba else "setup(snakemake)") in text, name
        assert "logging.basicConfig" not in text and "snakemake.rule ==" not in text, name
        assert not re.search(r"^import re$", text, re.M) and "matplotlib.use" not in text, name


# --- values that pass the schema but cannot run: `snakemake -n` stops, naming the key ---

def _merge(base: dict, over: dict) -> dict:
    """Snakemake's merge of a later --configfile over the earlier ones (nested dicts merged key by key)."""
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _merge(base[key], value)
        else:
            base[key] = value
    return base


DRY_RUN_STOPS = [
    ("grid: {surfaces: [.nan]}", "grid.surfaces[0] must be a finite number"),
    ("body: {mass_kg: .inf}", "body.mass_kg must be a finite number"),
    ("grid: {shapes: []}", "grid.shapes is empty"),
    ("dsmc: {min_particles: 200000, max_particles: 100000}", "dsmc.min_particles (200000) is larger than dsmc.max_particles"),
    ("atmosphere: {msis: {date: notadate}}", "atmosphere.msis.date must be an ISO 8601 date"),
    ("grid: {surfaces: [0.955]}", "grid.surfaces[0] = 0.955 has more than two decimals"),
    ("lifetime: {uncertainty: {inputs: {f107: {low: 200, high: 100}}}}",
     "lifetime.uncertainty.inputs.f107: need 60 <= low <= high <= 400 sfu, got low 200.0, high 100.0"),
    ("lifetime: {decay: {panel: sentman}}", "lifetime.uncertainty needs lifetime.decay.panel: aero"),
]


@pytest.mark.parametrize("override, needle", DRY_RUN_STOPS)
def test_values_that_would_fail_later_are_named_by_the_cross_checks(override, needle):
    """What the Snakefile does before any job, in-process: the configfiles merged in order (config.yaml,
    test.yaml, the override), validate() (defaults filled), then the cross-checks of check_before_run()."""
    from vleo.runtime.config_check import check_config

    cfg = _config()
    for layer in (yaml.safe_load((ROOT / "config/test.yaml").read_text()), yaml.safe_load(override)):
        _merge(cfg, layer)
    validate(cfg, SCHEMA)  # passes the schema ...
    assert any(needle in e for e in check_config(cfg)), check_config(cfg)  # ... but not the cross-checks


@pytest.mark.slow
@pytest.mark.parametrize("override, needle", [DRY_RUN_STOPS[3]])
def test_dry_run_stops_on_values_that_would_fail_later(tmp_path, override, needle):
    """The same through the Snakefile (one case: the wiring; every value is checked in-process above):
    `snakemake -n` exits 2 with the message, before any job."""
    import subprocess
    import sys

    from workflow_study import copy_study

    work = copy_study(tmp_path / "study")
    bad = tmp_path / "bad.yaml"
    bad.write_text(override + "\n")
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile", "config/test.yaml", str(bad)],
                         cwd=work, capture_output=True, text=True, timeout=300)
    assert res.returncode == 2, (res.stdout + res.stderr)[-2000:]
    assert needle in res.stdout + res.stderr, (res.stdout + res.stderr)[-2000:]
    assert not (work / "results").exists()


def test_cross_checks_accept_the_shipped_configs():
    from vleo.runtime.config_check import check_config

    full = _config()
    validate(full, SCHEMA)
    assert check_config(full) == []
    test = yaml.safe_load((ROOT / "config/test.yaml").read_text())
    for key, block in test.items():
        full.setdefault(key, {}).update(block)
    validate(full, SCHEMA)
    assert check_config(full) == []


@pytest.mark.parametrize("path, value, needle", [
    (("grid", "ring_surfaces"), [0.205], "grid.ring_surfaces[0] = 0.205"),
    (("grid", "aoa_surface"), 0.951, "grid.aoa_surface"),
    (("dsmc", "pilot_particles"), 30_000_000, "dsmc.pilot_particles"),
    (("dsmc", "pilot_particles"), 1200, "dsmc.pilot_particles = 1200 is below"),
    (("atmosphere", "msis"), {"f107": 1e6}, "atmosphere.msis.f107"),
])
def test_cross_checks_name_the_key(path, value, needle):
    from vleo.runtime.config_check import check_config

    cfg = copy.deepcopy(_config())
    node = cfg
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    validate(cfg, SCHEMA)
    assert any(needle in e for e in check_config(cfg)), check_config(cfg)


BEYOND_THE_PAPER_RULES = {"dsmc_cll", "cll_equivalent", "cll_ranking", "app_dsmc", "mesh_appendage", "app_tables",
                          "optimise_freeform", "mesh_freeform", "freeform_table", "decay_panels", "decay_scenario",
                          "decay_lifetimes"}


def test_paper_overlay_plans_the_papers_study_only(tmp_path):
    """config/paper.yaml (the paper's study alone, docs/speed.md) switches every beyond-the-paper DSMC part off
    and keeps the paper's grid: the planned jobs hold no CLL, appendage, free-form or decay job, and one dsmc
    per case of the grid, whose records the table step builds (no lifetime job per case)."""
    import subprocess
    import sys

    from workflow_study import copy_study

    work = copy_study(tmp_path / "study")
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile", "config/paper.yaml"],
                         cwd=work, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, (res.stdout + res.stderr)[-2000:]
    table = res.stdout.split("Job stats:")[1].split("\n\n")[0]
    counts = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}
    assert not BEYOND_THE_PAPER_RULES & set(counts), counts
    assert counts["dsmc"] > 0 and "lifetime" not in counts, counts
    cfg = _config()
    grid = cfg["grid"]
    designs = len(grid["shapes"]) * len(grid["tails"]) * len(grid["surfaces"])
    assert counts["mesh_optimised"] == designs, counts
