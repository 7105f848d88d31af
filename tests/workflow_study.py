"""The workflow's files in a scratch directory, and the one shared run of config/test.yaml (tests/conftest.py).

Running the reduced study is most of the test suite's time, so it runs once per session: tests that only read
its outputs share it; a test that reruns or changes something works on a copy of the finished directory
(results and Snakemake's metadata included, file times kept), so only its own jobs run."""
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
STUDY_FILES = ("Snakefile", "workflow", "config", "profiles")


def copy_study(dst: Path) -> Path:
    """The workflow's files (no results) in dst."""
    dst.mkdir(parents=True, exist_ok=True)
    for item in STUDY_FILES:
        src = ROOT / item
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dst / item)
    return dst


def run_test_study(work: Path) -> Path:
    """snakemake -j2 on config/test.yaml in a fresh copy of the workflow; fails with Snakemake's stderr."""
    copy_study(work)
    res = subprocess.run(SNAKEMAKE + ["-j2", "--configfile", "config/test.yaml"], cwd=work,
                         capture_output=True, text=True, timeout=1800)
    assert res.returncode == 0, res.stderr[-4000:]
    return work


def copy_finished_study(src: Path, dst: Path) -> Path:
    """A finished study directory copied whole (results, .snakemake metadata, modification times), so that
    Snakemake finds it as complete as the original and reruns only what a test changes."""
    assert not list((src / ".snakemake/locks").glob("*")), "the shared study is locked (a run in progress?)"
    shutil.copytree(src, dst, symlinks=True)
    return dst
