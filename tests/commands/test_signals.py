"""SIGINT, SIGTERM and SIGHUP stop a command the same way: exit 128 + the signal's number, one line naming it,
no output and no `.vleo-stage-*` directory left (vleo.cli)."""
import signal
import subprocess
import sys
import time

import pytest
import trimesh

from vleo.cli import main


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_signal_mid_run_leaves_nothing(tmp_path, sig):
    trimesh.creation.icosphere(subdivisions=3, radius=0.1).export(tmp_path / "body.stl")
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    argv = ["dsmc", str(tmp_path / "body.stl"), "--alpha-t", "1", "--g", "1", "--particles", "400000000",
            "--seed", "1", "--no-progress", "--out", str(out_dir / "r.json"),
            "--profile-out", str(out_dir / "p.csv")]
    proc = subprocess.Popen([sys.executable, "-c", f"import sys; from vleo.cli import main; sys.exit(main({argv!r}))"],
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while not list(out_dir.glob(".vleo-stage-*")):  # the output set is staged: the command is at work
        assert proc.poll() is None and time.time() < deadline, proc.stderr.read() if proc.poll() is not None else ""
        time.sleep(0.05)
    time.sleep(1.0)
    proc.send_signal(sig)
    try:
        rc = proc.wait(timeout=120)
    finally:
        proc.kill()
    err = proc.stderr.read()
    assert rc == 128 + sig, err
    assert f"vleo dsmc: interrupted ({signal.Signals(sig).name}); no output written" in err
    assert "Traceback" not in err
    assert list(out_dir.iterdir()) == []


def test_handlers_put_back_and_ignored_signals_stay_ignored(tmp_path):
    before = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        term = signal.getsignal(signal.SIGTERM)
        assert main(["dsmc", str(tmp_path / "missing.stl"), "--alpha-t", "1", "--g", "1", "--particles", "1000",
                     "--seed", "1", "--out", str(tmp_path / "r.json")]) == 2
        assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
        assert signal.getsignal(signal.SIGTERM) is term
    finally:
        signal.signal(signal.SIGHUP, before)
