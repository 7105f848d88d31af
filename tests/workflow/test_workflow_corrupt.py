"""A truncated intermediate (a DSMC result, a mesh) in a finished study: the next run names it, deletes it and
fails; the run after that rebuilds it, and every table equals the clean run's (vleo.runtime.intermediates)."""
import subprocess

import pandas as pd
import pytest
from test_workflow_e2e import _tables
from workflow_study import SNAKEMAKE, copy_finished_study


@pytest.mark.slow
def test_truncated_dsmc_result_and_mesh_are_named_deleted_and_rebuilt(test_study, tmp_path):
    work = copy_finished_study(test_study, tmp_path / "damaged")
    dsmc = sorted((work / "results/dsmc/ring2").glob("*.json"))[0]
    mesh = sorted((work / "results/meshes").rglob("reference*.stl"))[0]
    for p in (dsmc, mesh):
        data = p.read_bytes()
        p.write_bytes(data[: len(data) // 2])  # a copy cut short, a disk that filled mid-write elsewhere
    cmd = SNAKEMAKE + ["-j2", "--configfile", "config/test.yaml"]
    first = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=1500)
    out = first.stdout + first.stderr
    assert first.returncode != 0, out[-3000:]
    for p in (dsmc, mesh):
        rel = str(p.relative_to(work))
        assert f"input {rel!r}" in out and "deleted it: run snakemake again" in out, (rel, out[-3000:])
        assert not p.exists()
    second = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=1500)
    assert second.returncode == 0, (second.stdout + second.stderr)[-3000:]
    for p in (dsmc, mesh):
        assert p.read_bytes() == (test_study / p.relative_to(work)).read_bytes(), p
    clean, rebuilt = _tables(test_study / "results"), _tables(work / "results")
    assert clean.keys() == rebuilt.keys()
    for name in clean:
        pd.testing.assert_frame_equal(rebuilt[name], clean[name], check_exact=True, obj=name)
