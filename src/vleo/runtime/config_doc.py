"""config/README.md from the config schema (workflow/schemas/config.schema.yaml), the one home of the
study's defaults and of the meaning of every key.

    python -m vleo.runtime.config_doc            # rewrite config/README.md
    python -m vleo.runtime.config_doc --check    # exit 1 if it is out of date

tests/runtime/test_config_doc.py checks the README, the schema and config/config.yaml against each other."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[3]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
README = ROOT / "config/README.md"

HEADER = """\
# Configuration keys

<!-- Generated from workflow/schemas/config.schema.yaml by `python -m vleo.runtime.config_doc`: edit the
schema (defaults and descriptions live there only), then regenerate this file. -->

`config/config.yaml` is the paper's study, every value written out (each equals the schema's default);
`config/test.yaml` a reduced grid merged over it (`snakemake -j2 --configfile config/test.yaml`). Both are
validated against `workflow/schemas/config.schema.yaml` before any job runs: an unknown key or an
out-of-range value stops Snakemake with a message naming it. `vleo.runtime.config_check` then checks what the
schema cannot express, also before any job runs (`snakemake -n` stops): every number finite;
`grid.surfaces`, `grid.ring_surfaces` and `grid.aoa_surface` multiples of 0.01 (file names carry two
decimals); no grid or `better_designs` list empty; `dsmc.min_particles` and `dsmc.pilot_particles` ≤
`dsmc.max_particles`; every particle count ≥ species × 6 injection faces × `dsmc.batches`;
`atmosphere.msis.date` an ISO 8601 date, `f107`/`f107a` ≤ 1000 and `ap` ≤ 400; a `freeform.payload` that can
fit in a convex body of `body.length_m` and `body.volume_m3`, and every free-form design and resolution level
accepted by `vleo.design.freeform.FreeformSpec`; `lifetime.uncertainty.inputs.f107.low` ≤ `high` and `lifetime.decay.panel: aero` while
`lifetime.uncertainty` is on
(these checks exit with code 2). Missing keys take the
schema's defaults (the values below). Units are SI unless the key says otherwise.

| key | default | meaning |
|---|---|---|
"""

FOOTER = """
Body ids used in paths: `reference`, `ring1|ring2|ring3`, `opt-{shape}-t{tail}-s{surface}` for the designs
of the paper's objective (e.g. `opt-a-t25-s0.95`, profile `results/profiles/a-t25-s0.95.csv`) and
`opt-{shape}-t{tail}-s{surface}-{objective}` for any other objective (e.g. `opt-a-t25-s0.95-body`, profile
`results/profiles/a-t25-s0.95-body.csv`); `all_cases.csv` names the objective in its `objective` column;
`user-{name}` for the user bodies of `custom_bodies` (`body` column `user`, `label` and `user_mesh` columns).
Results: `results/dsmc/{body}/at{α_T}_g{g}_aoa{χ}.json`; ask for any such path to rebuild that case alone
(`snakemake -j1 results/dsmc/opt-a-t25-s0.95/at0.95_g0.95_aoa0.json`).
"""


def load_schema(path=SCHEMA) -> dict:
    return yaml.safe_load(Path(path).read_text())


def _is_block(node: dict) -> bool:
    """A nested block of keys (documented key by key) rather than one value with a mapping default."""
    return node.get("type") == "object" and "properties" in node and node.get("default") == {}


def leaves(schema: dict, prefix: str = ""):
    """(dotted key, schema node) of every documented key, in schema order."""
    for name, node in schema.get("properties", {}).items():
        key = f"{prefix}{name}"
        if _is_block(node):
            yield from leaves(node, key + ".")
        else:
            yield key, node


def defaults(schema: dict) -> dict:
    """{dotted key: default} of every documented key."""
    return {key: node["default"] for key, node in leaves(schema)}


def _fmt(value) -> str:
    if isinstance(value, str):
        return f"`{value}`"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, list):
        return "[" + ", ".join(_fmt(v).strip("`") if isinstance(v, str) else _fmt(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_fmt(v)}" for k, v in value.items()) + "}"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def render(schema: dict) -> str:
    rows = []
    for key, node in leaves(schema):
        if "default" not in node or "description" not in node:
            raise ValueError(f"schema key {key} needs a default and a description")
        rows.append(f"| `{key}` | {_fmt(node['default'])} | {node['description']} |")
    return HEADER + "\n".join(rows) + "\n" + FOOTER


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if config/README.md is out of date")
    args = ap.parse_args(argv)
    text = render(load_schema())
    if args.check:
        if README.read_text() != text:
            print(f"{README} is out of date: run python -m vleo.runtime.config_doc", file=sys.stderr)
            return 1
        return 0
    README.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
