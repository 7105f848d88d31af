"""The config files themselves (vleo.runtime.config_check.config_file_errors): alias bombs, keys given twice,
size and depth, checked on the YAML nodes without building the values."""
import time
from pathlib import Path

import pytest

from vleo.runtime.config_check import MAX_CONFIG_VALUES, config_file_errors, main

ROOT = Path(__file__).resolve().parents[2]


def bomb(levels: int = 9, width: int = 10, mapping: bool = False) -> str:
    """A billion-laughs config: width**levels values once its aliases are expanded (1e9 for 9 levels)."""
    def node(i):
        items = ["x"] * width if i == 0 else [f"*a{i - 1}"] * width
        if mapping:
            return "{" + ", ".join(f"k{j}: {v}" for j, v in enumerate(items)) + "}"
        return "[" + ", ".join(items) + "]"
    return "\n".join([f"a{i}: &a{i} {node(i)}" for i in range(levels)] + [f"bomb: *a{levels - 1}"]) + "\n"


@pytest.mark.parametrize("mapping", [False, True])
def test_alias_bomb_refused_without_building_it(tmp_path, mapping):
    p = tmp_path / "bomb.yaml"
    p.write_text(bomb(mapping=mapping))
    t0 = time.perf_counter()
    errors = config_file_errors(p)
    assert time.perf_counter() - t0 < 5
    assert len(errors) == 1 and str(p) in errors[0] and "alias" in errors[0], errors
    assert f"more than {MAX_CONFIG_VALUES} values" in errors[0]


def test_aliases_within_the_limit_pass(tmp_path):
    p = tmp_path / "ok.yaml"
    p.write_text("base: &b {length_m: 0.5}\nbody: *b\nother: {<<: *b, volume_m3: 0.004}\n")
    assert config_file_errors(p) == []


@pytest.mark.parametrize("text, key, lines", [
    ("a: 1\nb:\n  c: 2\n  c: 3\n", "b.c", "lines 3 and 4"),
    ("grid:\n  surfaces: [1.0]\ngrid:\n  tails: [0]\n", "grid", "lines 1 and 3"),
    ('{"dsmc": {"batches": 8,\n "batches": 16}}', "dsmc.batches", "lines 1 and 2"),
])
def test_key_given_twice_is_named(tmp_path, text, key, lines):
    p = tmp_path / "dup.yaml"
    p.write_text(text)
    errors = config_file_errors(p)
    assert len(errors) == 1 and str(p) in errors[0] and repr(key) in errors[0] and lines in errors[0], errors


def test_too_large_too_deep_not_text(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_text("a: [" + "1, " * 2_000_000 + "1]\n")
    assert "bytes, more than" in config_file_errors(big)[0]
    deep = tmp_path / "deep.yaml"
    deep.write_text("a: " + "[" * 100 + "]" * 100 + "\n")
    assert "deep" in config_file_errors(deep)[0]
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    assert "not UTF-8" in config_file_errors(binary)[0]
    bad = tmp_path / "bad.yaml"
    bad.write_text("a: [1, 2\n")
    assert "not valid YAML" in config_file_errors(bad)[0]


def test_shipped_configs_pass():
    for p in sorted((ROOT / "config").glob("*.yaml")) + sorted((ROOT / "config").glob("examples/**/*.yaml")):
        assert config_file_errors(p) == [], p


def test_command_line_check(tmp_path, capsys):
    p = tmp_path / "dup.yaml"
    p.write_text("a: 1\na: 2\n")
    assert main([str(p)]) == 2 and str(p) in capsys.readouterr().err
    assert main([str(ROOT / "config/test.yaml")]) == 0
