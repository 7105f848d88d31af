"""vleo.runtime.warm_process: a job forked from the warm process behaves as the same script run on its own:
same exit status, streams, working directory and environment; errors and kills reach the job; no server
means the job runs in its own process. (The workflow's outputs with and without it: test_workflow_e2e.)"""

import os
import signal
import stat
import subprocess
import sys
import textwrap
import time
import types
from pathlib import Path

import pytest

from vleo.runtime import warm_process
from vleo.runtime.warm_process import CHILD_ENV, SOCKET_ENV, wait_ready

ROOT = Path(__file__).resolve().parents[2]
PRELOAD_FOR_TEST = "numpy"  # the server's preload list is a parameter; the mechanism does not depend on it


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    directory = tmp_path_factory.mktemp("warm")
    directory.chmod(0o700)
    sock, proc = _start_server(directory / "w.sock")
    assert wait_ready(sock, 60), "the warm process did not start listening"
    yield sock
    proc.terminate()
    proc.wait(timeout=10)
    assert not os.path.exists(sock)  # it removes its socket when it stops


def _start_server(sock, owner_uid=None, umask=None, **popen):
    code = (f"import os, vleo.runtime.warm_process as w; {'' if umask is None else f'os.umask({umask}); '}"
            f"w.serve({str(sock)!r}, {os.getpid()}, modules=({PRELOAD_FOR_TEST!r},), owner_uid={owner_uid!r})")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    return str(sock), subprocess.Popen([sys.executable, "-c", code], env=env, **popen)


def _job(tmp_path, body: str) -> Path:
    """A script shaped like Snakemake's: its preamble defines `snakemake` and `__real_file__`, then the adapter,
    whose first line is `import vleo.runtime.warm_start`."""
    script = tmp_path / "job.py"
    script.write_text("__real_file__ = __file__\nsnakemake = object()\nimport vleo.runtime.warm_start\n"
                      + textwrap.dedent(body))
    return script


def _run(script, sock, cwd, **extra_env):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]),
               **extra_env)
    env.pop(CHILD_ENV, None)
    if sock is not None:
        env[SOCKET_ENV] = sock
    return subprocess.run([sys.executable, str(script)], cwd=cwd, env=env, capture_output=True, text=True,
                          input="from stdin\n", timeout=120)


BODY = """
import os, sys
print("child", os.environ.get("VLEO_WARM_CHILD"), "pid", os.getpid(), "cwd", os.getcwd(), "foo", os.environ["FOO"])
print("stdin", sys.stdin.readline().strip())
print("to stderr", file=sys.stderr)
raise SystemExit(3)
"""


def test_the_job_runs_in_a_fork_with_its_own_streams_cwd_env_and_status(server, tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    res = _run(_job(tmp_path, BODY), server, work, FOO="bar")
    assert res.returncode == 3, res.stderr
    words = res.stdout.split()
    assert words[:2] == ["child", "1"], res.stdout  # it ran in the warm process...
    assert words[words.index("cwd") + 1] == str(work) and words[words.index("foo") + 1] == "bar"
    assert "stdin from stdin" in res.stdout and "to stderr" in res.stderr  # ...with the job's streams


def test_without_a_server_the_job_runs_in_its_own_process(tmp_path):
    res = _run(_job(tmp_path, BODY), str(tmp_path / "none.sock"), tmp_path, FOO="baz")
    assert res.returncode == 3 and res.stdout.split()[:2] == ["child", "None"], res.stdout + res.stderr
    off = _run(_job(tmp_path, BODY), None, tmp_path, FOO="baz")
    assert off.returncode == 3 and off.stdout.split()[:2] == ["child", "None"]


def test_switched_off_by_the_environment(server, tmp_path):
    res = _run(_job(tmp_path, BODY), server, tmp_path, FOO="x", VLEO_WARM_PROCESS="0")
    assert res.returncode == 3 and res.stdout.split()[:2] == ["child", "None"]


@pytest.mark.parametrize("body, status, text", [
    ("raise ValueError('bad alpha_T 1.5')\n", 1, "ValueError: bad alpha_T 1.5"),
    ("raise SystemExit('vleo: refusing the mesh')\n", 1, "vleo: refusing the mesh"),
    ("pass\n", 0, ""),
    ("import os; os._exit(7)\n", 7, ""),
])
def test_errors_reach_the_job_as_in_its_own_process(server, tmp_path, body, status, text):
    forked = _run(_job(tmp_path, "import sys; print('x', file=sys.stderr)\n" + body), server, tmp_path)
    alone = _run(_job(tmp_path, "import sys; print('x', file=sys.stderr)\n" + body), None, tmp_path)
    assert forked.returncode == alone.returncode == status
    assert text in forked.stderr and text in alone.stderr


def test_a_killed_job_stops_its_fork(server, tmp_path):
    pidfile = tmp_path / "pid"
    script = _job(tmp_path, f"""
        import os, time
        open({str(pidfile)!r}, "w").write(str(os.getpid()))
        time.sleep(120)
        """)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    env[SOCKET_ENV] = server
    env.pop(CHILD_ENV, None)
    for sig in (signal.SIGTERM, signal.SIGKILL):  # Snakemake's stop, and a hard kill of the job's process
        pidfile.unlink(missing_ok=True)
        client = subprocess.Popen([sys.executable, str(script)], env=env)
        t_end = time.monotonic() + 60
        while not pidfile.exists() or not pidfile.read_text():
            assert time.monotonic() < t_end and client.poll() is None
            time.sleep(0.05)
        child = int(pidfile.read_text())
        assert child != client.pid  # the work runs in the fork
        client.send_signal(sig)
        client.wait(timeout=30)
        t_end = time.monotonic() + 30
        while _alive(child):
            assert time.monotonic() < t_end, f"fork {child} still running after {sig!r} of its job"
            time.sleep(0.05)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie (exited, not yet reaped by the server) is not running
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


def test_the_dsmc_kernels_load_without_starting_numba_threads():
    """The warm process loads the DSMC's kernels from numba's disk cache before it forks; a kernel whose loading
    started numba's threading layer (OpenMP) would make every fork unsafe, so those are left to the jobs."""
    code = textwrap.dedent("""
        import sys
        import numba.np.ufunc.parallel as par
        import vleo.dsmc
        from vleo.dsmc import run_dsmc  # noqa: F401
        from vleo.dsmc._cache import load_cached_kernels
        load_cached_kernels(*[m for n, m in list(sys.modules.items()) if n.startswith("vleo.") and m is not None])
        print(par._is_initialized)
        """)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.split()[-1] == "False"


def test_the_socket_is_the_owners_alone_whatever_the_umask(tmp_path):
    """Under umask 002 the socket is still 0600 in its 0700 directory."""
    tmp_path.chmod(0o700)
    sock, proc = _start_server(tmp_path / "w.sock", umask=0o002)
    try:
        assert wait_ready(sock, 60)
        assert stat.S_IMODE(os.stat(sock).st_mode) == 0o600
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def test_no_server_in_a_directory_others_can_enter(tmp_path):
    tmp_path.chmod(0o755)
    sock, proc = _start_server(tmp_path / "w.sock", stderr=subprocess.PIPE, text=True)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0 and not os.path.exists(sock)
    assert "warm process not started" in err and "0755" in err, err


def test_a_connection_from_another_user_runs_nothing(tmp_path):
    """The peer's credentials decide: a server that belongs to another uid closes our connection unread,
    and the job runs in its own process."""
    tmp_path.chmod(0o700)
    sock, proc = _start_server(tmp_path / "w.sock", owner_uid=os.getuid() + 4242)
    try:
        assert wait_ready(sock, 60)
        res = _run(_job(tmp_path, BODY), sock, tmp_path, FOO="x")
        assert res.returncode == 3 and res.stdout.split()[:2] == ["child", "None"], res.stdout + res.stderr
    finally:
        proc.terminate()
        proc.wait(timeout=10)


@pytest.mark.skipif(os.geteuid() != 0, reason="dropping to another user needs root")
def test_another_user_cannot_reach_the_socket(server):
    """A process of another user (nobody) cannot even connect: the directory and the socket are closed to it."""
    code = textwrap.dedent("""
        import os, socket, sys
        os.setgid(65534)
        os.setuid(65534)
        try:
            socket.socket(socket.AF_UNIX).connect(sys.argv[1])
        except PermissionError:
            sys.exit(7)
    """)
    res = subprocess.run([sys.executable, "-c", code, server], capture_output=True, text=True, timeout=60)
    assert res.returncode == 7, res.stdout + res.stderr


def test_the_workflow_hook_puts_the_socket_in_a_private_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    monkeypatch.delenv(SOCKET_ENV, raising=False)
    workflow = types.SimpleNamespace(local_exec=True, remote_exec=False)
    warm_process.start(workflow, ".snakemake/vleo-warm.sock")
    try:
        sock = os.environ[SOCKET_ENV]
        assert wait_ready(sock, 60)
        directory = os.path.dirname(sock)
        assert warm_process.private_dir_problem(directory) is None
        assert stat.S_IMODE(os.stat(directory).st_mode) == 0o700
    finally:
        warm_process.stop()
    assert not os.path.exists(directory)  # socket and directory go with the run
