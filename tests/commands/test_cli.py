import json
import subprocess
import sys

import pytest

from vleo.cli import main


def test_help_lists_commands(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    assert "atmosphere" in capsys.readouterr().out


def test_atmosphere_json(tmp_path, capsys):
    out = tmp_path / "atm.json"
    assert main(["atmosphere", "--out", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["temperature_K"] == 1056.6
    assert "refill_deg" in capsys.readouterr().out


def test_console_script_runs():
    res = subprocess.run([sys.executable, "-m", "vleo.cli", "--version"], capture_output=True, text=True)
    assert res.returncode == 0 and "vleo" in res.stdout


def test_the_command_line_runs_blas_on_one_thread_unless_told_otherwise():
    """vleo's commands parallelise with numba threads; OpenBLAS's spinning workers would take cores from them."""
    import os

    count = ("import numpy, threadpoolctl; print(sorted({d['num_threads'] for d in threadpoolctl.threadpool_info()"
             " if d['user_api'] == 'blas'}))")
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}

    def blas_threads(code, extra=None):
        res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env | (extra or {}))
        assert res.returncode == 0, res.stderr
        return res.stdout.strip()

    assert blas_threads("import vleo.cli; " + count) == "[1]"
    # a user's own setting is kept: the same count as numpy alone gets with it (OpenBLAS caps it at the cores)
    user = {"OPENBLAS_NUM_THREADS": "2"}
    assert blas_threads("import vleo.cli; " + count, user) == blas_threads(count, user)
