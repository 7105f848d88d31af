"""vleo.runtime.intermediates: a damaged input of a workflow job is named, deleted when the workflow made it
(under results/), and left alone otherwise."""
import json
import types

import pytest
import trimesh

from vleo.runtime.intermediates import CorruptIntermediate, check_inputs, corrupt_reason


@pytest.fixture
def study(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "results/dsmc").mkdir(parents=True)
    return tmp_path


def _stl(path, ascii=False):
    mesh = trimesh.creation.box((0.1, 0.2, 0.3))
    path.write_bytes(trimesh.exchange.stl.export_stl_ascii(mesh).encode() if ascii
                     else trimesh.exchange.stl.export_stl(mesh))
    return path


def test_whole_files_pass(study):
    good = study / "results/dsmc/a.json"
    good.write_text(json.dumps({"F_d_N": 1.0}))
    files = [good, _stl(study / "results/b.stl"), _stl(study / "results/c.stl", ascii=True)]
    assert [corrupt_reason(p) for p in files] == [None, None, None]
    check_inputs(types.SimpleNamespace(input=[str(p) for p in files]))
    assert all(p.exists() for p in files)


@pytest.mark.parametrize("name, cut", [("a.json", 0.5), ("a.json", 0.0), ("b.stl", 0.5), ("c.stl", 0.9),
                                        ("b.stl", 0.01)])
def test_truncated_intermediate_is_named_and_deleted(study, name, cut):
    p = study / "results/dsmc" / name
    if name.endswith(".json"):
        p.write_text(json.dumps({"F_d_N": 1.0, "C_D": 2.2, "particles": list(range(50))}, indent=2))
    else:
        _stl(p, ascii=name == "c.stl")
    data = p.read_bytes()
    p.write_bytes(data[:int(len(data) * cut)])
    with pytest.raises(CorruptIntermediate) as exc:
        check_inputs(types.SimpleNamespace(input=["config/test.yaml", str(p.relative_to(study))]))
    msg = str(exc.value)
    assert f"results/dsmc/{name}" in msg and "deleted it" in msg and "run snakemake again" in msg, msg
    assert not p.exists()


def test_damaged_file_outside_results_is_left_alone(study):
    p = study / "my-satellite.stl"
    p.write_bytes(_stl(study / "whole.stl").read_bytes()[:200])
    with pytest.raises(CorruptIntermediate) as exc:
        check_inputs(types.SimpleNamespace(input=[str(p)]))
    assert "my-satellite.stl" in str(exc.value) and "left alone" in str(exc.value)
    assert p.exists() and p.stat().st_size == 200


def test_unchecked_suffixes_and_missing_files_pass(study):
    (study / "results/t.csv").write_text("a,b\n1,")
    assert corrupt_reason(study / "results/t.csv") is None
    assert corrupt_reason(study / "results/missing.json") is None
