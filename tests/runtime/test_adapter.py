"""vleo.runtime.adapter: the thread count an adapter hands to numba and run_dsmc."""

import os
import subprocess
import sys


def test_rule_threads_is_clamped_to_numba_num_threads():
    # A rule declaring 2 threads, run where NUMBA_NUM_THREADS=1 (CI, the tests): the adapter must pass 1,
    # which run_dsmc accepts, not 2, which it refuses ("threads must be in 1..1, got 2").
    code = ("import types; from vleo.runtime.adapter import rule_threads; "
            "print(rule_threads(types.SimpleNamespace(threads=2)), rule_threads(types.SimpleNamespace(threads=1)))")
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["1", "1"]
