import os

import pytest
from workflow_study import run_test_study  # tests/ is on sys.path (rootdir conftest, no __init__.py)

# One BLAS thread per test process: the optimiser's small dense problems only lose from threading, and the
# DSMC tests set numba's threads explicitly.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
# figures go to files; vleo.plots leaves the backend to the caller (the workflow exports the same)
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def test_study(tmp_path_factory):
    """The workflow run once on config/test.yaml (snakemake -j2) for the whole session, shared by every test
    that only reads its outputs (tests/workflow_study.py). To rerun or change anything, work on
    copy_finished_study(test_study, tmp_path / "...") instead."""
    return run_test_study(tmp_path_factory.mktemp("study"))
