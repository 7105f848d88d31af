"""The schema is the one home of the study's defaults: README, schema, config.yaml and vleo.paper agree."""
from pathlib import Path

import pytest
import yaml

from vleo import paper
from vleo.runtime import config_doc

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def schema():
    return config_doc.load_schema(ROOT / "workflow/schemas/config.schema.yaml")


def _flatten(cfg: dict, documented: set, prefix: str = "") -> dict:
    out = {}
    for k, v in cfg.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and key not in documented:
            out.update(_flatten(v, documented, key + "."))
        else:
            out[key] = v
    return out


def test_readme_is_generated_from_the_schema(schema):
    assert (ROOT / "config/README.md").read_text() == config_doc.render(schema), (
        "config/README.md is out of date: run `python -m vleo.runtime.config_doc`")


def test_every_key_has_a_default_and_a_description(schema):
    for key, node in config_doc.leaves(schema):
        assert "default" in node and node.get("description"), key


def test_config_yaml_values_are_the_schema_defaults(schema):
    defaults = config_doc.defaults(schema)
    cfg = _flatten(yaml.safe_load((ROOT / "config/config.yaml").read_text()), set(defaults))
    assert set(cfg) <= set(defaults), set(cfg) - set(defaults)
    differ = {k: (v, defaults[k]) for k, v in cfg.items() if v != defaults[k]}
    assert not differ, f"config/config.yaml differs from the schema's defaults (value, default): {differ}"


def test_schema_body_and_atmosphere_defaults_are_the_papers(schema):
    d = config_doc.defaults(schema)
    assert d["body.length_m"] == paper.LENGTH_M
    assert d["body.volume_m3"] == paper.VOLUME_M3
    assert d["body.mass_kg"] == paper.MASS_KG
    assert d["body.wall_temperature_K"] == paper.WALL_TEMPERATURE_K
    assert d["body.tail_angle_deg"] == paper.TAIL_ANGLE_DEG
    table = {k[len("atmosphere.table."):]: v for k, v in d.items() if k.startswith("atmosphere.table.")}
    assert table == paper.TABLE3_ATMOSPHERE
    assert list(table["number_density_m3"]) == list(paper.TABLE3_ATMOSPHERE["number_density_m3"])
