"""A truncated intermediate (a DSMC result, a mesh) in a finished study: the next run names it, deletes it and
fails; the run after that rebuilds it, and every table equals the clean run's (vleo.runtime.intermediates)."""
import json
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
    # Which damaged file a run reads first depends on the job order: a run stops at the first one it finds (it
    # names it and deletes it), so each run names at least one, and at most three runs (two damaged files, then a
    # clean one) rebuild everything.
    named, runs = set(), []
    for _ in range(3):
        run = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=1500)
        out = run.stdout + run.stderr
        runs.append(run.returncode)
        if run.returncode == 0:
            break
        found = {p for p in (dsmc, mesh) if f"input {str(p.relative_to(work))!r}" in out}
        assert found and "deleted it: run snakemake again" in out, out[-3000:]
        assert not any(p.exists() for p in found - named), out[-3000:]  # deleted, so that the next run rebuilds it
        named |= found
    assert runs[-1] == 0 and len(runs) >= 2, runs
    assert named == {dsmc, mesh}, named
    assert mesh.read_bytes() == (test_study / mesh.relative_to(work)).read_bytes()
    timings = {"wall_s", "trace_s", "pilot_s", "pilot_wall_s"}  # the run's own clock: what a rebuilt result may change

    def drop_timings(d):
        return {k: drop_timings(v) if isinstance(v, dict) else v for k, v in d.items() if k not in timings}

    def result(path):
        return drop_timings(json.loads(path.read_text()))

    assert result(dsmc) == result(test_study / dsmc.relative_to(work))
    clean, rebuilt = _tables(test_study / "results"), _tables(work / "results")
    assert clean.keys() == rebuilt.keys()
    for name in clean:
        pd.testing.assert_frame_equal(rebuilt[name], clean[name], check_exact=True, obj=name)
