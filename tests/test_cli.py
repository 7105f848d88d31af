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
