"""run_dsmc keeps BLAS on one thread for the run (threadpoolctl) and gives the caller's setting back: OpenBLAS's
spinning workers would otherwise take a core from the kernel's threads (docs/speed.md, *Threads*)."""

import pytest
import trimesh
from threadpoolctl import threadpool_info, threadpool_limits

import vleo.dsmc.api as api
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface


def _blas_threads():
    return [d["num_threads"] for d in threadpool_info() if d["user_api"] == "blas"]


def test_a_run_sees_one_blas_thread_and_restores_the_callers(monkeypatch):
    seen = []
    trace = api._trace

    def spy(*args, **kwargs):
        seen.append(_blas_threads())
        return trace(*args, **kwargs)

    monkeypatch.setattr(api, "_trace", spy)
    box = trimesh.creation.box([0.3, 0.1, 0.1])
    with threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        if not before or set(before) != {2}:  # OpenBLAS caps its threads at the machine's cores
            pytest.skip(f"BLAS cannot run on two threads here (threadpoolctl reports {before})")
        api.run_dsmc(box, Atmosphere.paper_350km(), Surface(0.9, 0.7), 4_000, seed=1, threads=1, batches=4)
        assert _blas_threads() == before
    assert seen and all(set(s) == {1} for s in seen)
