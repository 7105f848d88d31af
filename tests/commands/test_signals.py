"""SIGINT, SIGTERM and SIGHUP stop a command the same way: exit 128 + the signal's number, one line naming it,
no output and no `.vleo-stage-*` directory left (vleo.cli)."""
import os
import pty
import re
import select
import signal
import subprocess
import sys
import threading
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


STOP_WITHIN_S = 5.0  # docs/dsmc.md: kernel calls of about 0.25 s (api.CALL_S), then ~1 s of interpreter shutdown


def test_ctrl_c_stops_a_long_run_within_seconds(tmp_path):
    """Ctrl-C in the middle of a run of minutes (its progress bar, on a terminal, shows it tracing): exit 130
    within STOP_WITHIN_S, the one-line message, no output and no .vleo-stage-* directory left."""
    trimesh.creation.icosphere(subdivisions=3, radius=0.1).export(tmp_path / "body.stl")
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    argv = ["dsmc", str(tmp_path / "body.stl"), "--alpha-t", "1", "--g", "1", "--particles", "2000000000",
            "--seed", "1", "--out", str(out_dir / "r.json"), "--surface-out", str(out_dir / "s.csv")]
    master, slave = pty.openpty()  # stderr a terminal: the progress bar is drawn
    proc = subprocess.Popen([sys.executable, "-c", f"import sys; from vleo.cli import main; sys.exit(main({argv!r}))"],
                            stdin=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    seen = bytearray()

    def drain():  # read the terminal to its end, so that the bar never blocks the run
        while True:
            if select.select([master], [], [], 0.1)[0]:
                try:
                    data = os.read(master, 4096)
                except OSError:
                    return
                if not data:
                    return
                seen.extend(data)
            elif proc.poll() is not None:
                return

    reader = threading.Thread(target=drain, daemon=True)
    reader.start()
    bar = re.compile(rb"vleo dsmc \[#* *\] +([0-9.]+)% +([0-9.]+) s")
    try:
        deadline = time.time() + 300  # a cold numba cache compiles first
        while not (steps := bar.findall(bytes(seen))) or float(steps[-1][1]) < 2.0:
            assert proc.poll() is None and time.time() < deadline, bytes(seen).decode(errors="replace")
            time.sleep(0.05)
        percent, elapsed = (float(v) for v in bar.findall(bytes(seen))[-1])
        # the run had far to go: left alone it would not have ended within the time allowed to stop
        assert elapsed * (100.0 - percent) / max(percent, 1e-3) > 10 * STOP_WITHIN_S, (percent, elapsed)
        t_sig = time.monotonic()
        proc.send_signal(signal.SIGINT)
        rc = proc.wait(timeout=120)
        stopped_s = time.monotonic() - t_sig
    finally:
        proc.kill()
        proc.wait()
        reader.join(timeout=5)
        os.close(master)
    err = bytes(seen).decode(errors="replace")
    assert rc == 130, err
    assert stopped_s < STOP_WITHIN_S, (stopped_s, err)
    assert "vleo dsmc: interrupted (SIGINT); no output written" in err
    assert "Traceback" not in err
    assert list(out_dir.iterdir()) == []
