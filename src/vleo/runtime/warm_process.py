"""A warm process for the workflow's jobs: each job is forked from one process that has already imported
numpy, scipy, trimesh, matplotlib, pandas, numba and vleo, instead of starting a Python of its own.

Why: a job of this workflow spends most of its CPU time starting up (docs/speed.md): 0.3-1.7 s of imports
for 0.01-0.5 s of work in the light steps, ~0.9 s before the first particle in a DSMC job; over the study's
~330 jobs on two cores that is minutes. A fork of a warm process starts in milliseconds.

How:
- `snakemake` on the local executor starts the server in its `onstart` hook (Snakefile; never for a cluster
  executor or a job on a cluster node, whose work must run inside its own allocation) and tells the jobs where
  it listens through the environment variable VLEO_WARM_SOCKET. `VLEO_WARM_PROCESS=0` turns it off.
- Each adapter in workflow/scripts starts with `import vleo.runtime.warm_start` (its only work: `delegate()`).
  Run by Snakemake, the adapter is a temporary script (Snakemake's preamble + the adapter); `delegate` sends
  that script's path, the job's working directory, environment and standard streams (as file descriptors) to
  the server and waits. The server forks; the child takes over the streams, the directory and the
  environment, and runs the same script as `__main__` (`runpy`), so the job runs exactly the code it would
  have run in its own interpreter (its imports are found already loaded). The child's exit status becomes
  the job's exit status; a traceback goes to the job's stderr as usual.
- No server, a refused connection, a server that went away: `delegate` returns and the job runs in its own
  process as before. The server leaves when Snakemake does (onsuccess / onerror, or when its parent is gone)
  and when the job's process dies (the child notices the closed connection and exits).
- Only its owner can use it: the socket (mode 0600) lives in a directory of its own (mode 0700, owned by the
  user; the server refuses to listen anywhere else), and each connection's peer credentials (SO_PEERCRED) must
  name the server's own user, else it is closed before a byte is read. Anyone who could connect could otherwise
  run any script as the workflow's user.
- The numbers are the same either way (same code, same inputs, explicit seeds): tests/runtime/test_warm_process.py.
  Snakemake's benchmark files then measure the job's waiting client, not the forked child: their wall time
  `s` is right, their CPU time and memory are not (docs/speed.md).
"""

from __future__ import annotations

import array
import json
import os
import select
import signal
import socket
import struct
import sys
import tempfile
import time

SOCKET_ENV = "VLEO_WARM_SOCKET"
SWITCH_ENV = "VLEO_WARM_PROCESS"  # "0": never use the warm process
CHILD_ENV = "VLEO_WARM_CHILD"  # set in a forked job: it runs in the warm process
PRELOAD = (  # what the workflow's steps import (docs/speed.md, start-up cost of one step)
    "numpy", "scipy.optimize", "scipy.special", "scipy.spatial", "scipy.interpolate", "pandas", "trimesh",
    "manifold3d", "matplotlib", "matplotlib.pyplot", "numba", "snakemake.logging", "snakemake.iocontainers",
    "vleo.dsmc", "vleo.dsmc.precision", "vleo.aero", "vleo.design.optimise", "vleo.geometry.build",
    "vleo.plots.bodies", "vleo.study.aggregate", "vleo.study.tables", "vleo.cli",
)
_HEADER = struct.Struct("!I")


def _send_msg(sock: socket.socket, obj, fds=()) -> None:
    data = json.dumps(obj).encode()
    payload = _HEADER.pack(len(data)) + data
    if fds:
        sock.sendmsg([payload], [(socket.SOL_SOCKET, socket.SCM_RIGHTS, array.array("i", fds))])
    else:
        sock.sendall(payload)


def _recv_exact(sock: socket.socket, n: int, fds: list | None = None) -> bytes:
    buf = b""
    while len(buf) < n:
        if fds is not None:
            chunk, anc, _, _ = sock.recvmsg(n - len(buf), socket.CMSG_SPACE(16 * array.array("i").itemsize))
            for level, kind, data in anc:
                if level == socket.SOL_SOCKET and kind == socket.SCM_RIGHTS:
                    got = array.array("i")
                    got.frombytes(data[: len(data) - (len(data) % got.itemsize)])
                    fds.extend(got)
        else:
            chunk = sock.recv(n - len(buf))
        if not chunk:
            raise ConnectionError("connection closed")
        buf += chunk
    return buf


def _recv_msg(sock: socket.socket, fds: list | None = None):
    (n,) = _HEADER.unpack(_recv_exact(sock, _HEADER.size, fds))
    return json.loads(_recv_exact(sock, n, fds))


# ---------------------------------------------------------------- client (the job's own process)


def delegate() -> None:
    """Run this Snakemake job in the warm process and exit with its status; return (and run here) when
    there is none. Called by `import vleo.runtime.warm_start`, the first line of every workflow adapter."""
    if os.environ.get(CHILD_ENV) or os.environ.get(SWITCH_ENV, "1") == "0":
        return
    path = os.environ.get(SOCKET_ENV)
    main = sys.modules.get("__main__")
    script = getattr(main, "__real_file__", None)  # Snakemake's temporary script: its preamble + the adapter
    if not path or script is None or not hasattr(main, "snakemake"):
        return
    try:
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        sock.connect(path)
        _send_msg(sock, {"script": os.path.abspath(script), "cwd": os.getcwd(), "env": dict(os.environ)},
                  fds=(0, 1, 2))
        child = int(_recv_msg(sock)["pid"])  # the forked child's first message (it is the only writer)
    except (OSError, ConnectionError, ValueError, KeyError):
        return  # no server (yet, or any more): the job has not started anywhere; run it in this process

    def forward(signum, _frame):  # Snakemake stopping the job stops the forked child
        try:
            os.kill(child, signum)
        except ProcessLookupError:
            pass

    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, forward)
    try:
        status = int(_recv_msg(sock)["status"])
    except (OSError, ConnectionError, ValueError, KeyError):
        print(f"vleo: the job's process in the warm process ({child}) ended without an exit status",
              file=sys.stderr)
        status = 1
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


# ---------------------------------------------------------------- server


def _exit_status(exc: SystemExit) -> int:
    """Python's own rule for `raise SystemExit(code)`: None -> 0, an int -> itself, else print it -> 1."""
    code = exc.code
    if code is None:
        return 0
    if isinstance(code, int):
        return code
    print(code, file=sys.stderr)
    return 1


def _run_child(conn: socket.socket, request: dict, fds: list) -> None:
    """In the forked child: become the job (streams, directory, environment), run its script, report."""
    import runpy
    import threading
    import traceback

    for target, fd in zip((0, 1, 2), fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    os.environ[CHILD_ENV] = "1"
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGHUP, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    sys.argv = [request["script"]]
    _send_msg(conn, {"pid": os.getpid()})

    def watch():  # the job's process is gone (killed with Snakemake): stop the job
        try:
            while conn.recv(1):
                pass
        except OSError:
            pass
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()
    try:
        runpy.run_path(request["script"], run_name="__main__")
        status = 0
    except SystemExit as exc:
        status = _exit_status(exc)
    except BaseException:  # what the interpreter would print and exit 1 with
        traceback.print_exc()
        status = 1
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(status)  # the server reports the exit status (also of a job that ends itself with os._exit)


def _preload(modules) -> list[str]:
    """Import what the jobs will import; a module that fails to import is left to the job (it then fails
    there, with its own message)."""
    os.environ.setdefault("MPLBACKEND", "Agg")
    loaded = []
    for name in modules:
        try:
            __import__(name)
            loaded.append(name)
        except Exception:  # noqa: BLE001 - the job reports its own import errors
            pass
    if "vleo.dsmc" in loaded:  # the kernels' machine code from numba's disk cache, loaded, not run
        from vleo.dsmc._cache import load_cached_kernels

        load_cached_kernels(*[m for n, m in list(sys.modules.items()) if n.startswith("vleo.") and m is not None])
    return loaded


def private_dir_problem(directory: str) -> str | None:
    """Why `directory` cannot hold the socket (None: it can): it must be owned by this user and closed to
    everyone else (no group or other permission bits), so that nobody else can reach the socket."""
    try:
        st = os.stat(directory)
    except OSError as exc:
        return f"{directory}: {exc.strerror}"
    if st.st_uid != os.getuid():
        return f"{directory} is owned by uid {st.st_uid}, not by this user (uid {os.getuid()})"
    if st.st_mode & 0o077:
        return f"{directory} has mode {st.st_mode & 0o777:04o}: other users could reach the socket (0700 needed)"
    return None


def _peer_uid(conn: socket.socket) -> int | None:
    """The user id of the process at the other end of a Unix socket (Linux SO_PEERCRED), None where unknown."""
    try:
        creds = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
    except (AttributeError, OSError):
        return None
    return struct.unpack("3i", creds)[1]


def serve(path: str, parent: int | None = None, modules=PRELOAD, idle_s: float = 0.5,
          owner_uid: int | None = None) -> None:
    """Listen on the Unix socket `path` and fork a child per job until told to stop (SIGTERM), or until the
    process `parent` is gone. Only connections whose peer runs as `owner_uid` (default: this process's user)
    are served; the socket's directory must be private (`private_dir_problem`), or the server does not start
    (the jobs then run in their own processes)."""
    owner_uid = os.getuid() if owner_uid is None else owner_uid
    problem = private_dir_problem(os.path.dirname(os.path.abspath(path)))
    if problem is None and not hasattr(socket, "SO_PEERCRED"):
        problem = "this system cannot tell who connects to a Unix socket (no SO_PEERCRED)"
    if problem is not None:
        print(f"vleo: warm process not started: {problem}", file=sys.stderr)
        return
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to Snakemake, which stops us in its hooks
    wake_r, wake_w = os.pipe()  # a finished child wakes the loop at once (SIGCHLD -> a byte on the pipe)
    os.set_blocking(wake_w, False)
    signal.set_wakeup_fd(wake_w)
    signal.signal(signal.SIGCHLD, lambda *_: None)
    _preload(modules)
    tmp = f"{path}.{os.getpid()}.tmp"
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    umask = os.umask(0o177)  # the socket is created 0600, whatever the user's umask
    try:
        server.bind(tmp)
    finally:
        os.umask(umask)
    os.chmod(tmp, 0o600)
    server.listen(64)
    os.replace(tmp, path)  # the socket appears only once the modules are loaded
    inode = os.stat(path).st_ino  # at exit, remove the socket only if it is still ours (a new run may own it)
    jobs: dict[int, socket.socket] = {}  # forked child -> its job's connection, for the exit status
    try:
        while not stop:
            if parent is not None and os.getppid() != parent:
                break
            _reap(jobs)
            ready, _, _ = select.select([server, wake_r], [], [], idle_s)
            if wake_r in ready:
                os.read(wake_r, 4096)
            if server not in ready:
                continue
            conn, _ = server.accept()
            if _peer_uid(conn) != owner_uid:  # another user: nothing is read, nothing runs
                conn.close()
                continue
            fds: list = []
            try:
                request = _recv_msg(conn, fds)
            except (OSError, ConnectionError, ValueError):
                conn.close()
                for fd in fds:
                    os.close(fd)
                continue
            pid = os.fork()
            if pid == 0:
                server.close()
                for c in jobs.values():
                    c.close()
                signal.set_wakeup_fd(-1)
                os.close(wake_r)
                os.close(wake_w)
                _run_child(conn, request, fds)
            for fd in fds:
                os.close(fd)
            jobs[pid] = conn
    finally:
        server.close()
        try:
            if os.stat(path).st_ino == inode:
                os.unlink(path)
        except OSError:
            pass
        for pid in list(jobs):  # jobs still running when Snakemake stopped: stop them, as Snakemake would
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        t_end = time.monotonic() + 10
        while jobs and time.monotonic() < t_end:
            _reap(jobs)
            time.sleep(0.05)


def _reap(jobs: dict) -> None:
    """Collect finished children and send each one's exit status to its job (128 + N for a signal N, as a
    shell reports it)."""
    while True:
        try:
            pid, status = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return
        code = os.waitstatus_to_exitcode(status)
        conn = jobs.pop(pid, None)
        if conn is None:
            continue
        try:
            _send_msg(conn, {"status": code if code >= 0 else 128 - code})
        except OSError:
            pass
        conn.close()


# ---------------------------------------------------------------- Snakemake hooks (Snakefile)


def start(workflow, socket_path: str) -> None:
    """onstart: start the server for a local run (not for a cluster executor: its jobs must run in their own
    allocations) and point the jobs at it. Does not wait: jobs that start before it listens run as before."""
    import subprocess

    if os.environ.get(SWITCH_ENV, "1") == "0" or not workflow.local_exec or workflow.remote_exec:
        return
    # the socket goes into a fresh directory of its own, mode 0700 (mkdtemp), beside `socket_path`, or in the
    # system's temporary directory where that path would pass AF_UNIX's limit of 108 bytes
    base, name = os.path.split(os.path.abspath(socket_path))
    if len(os.path.join(base, "vleo-warm-xxxxxxxx", name)) > 100:
        base = None
    else:
        os.makedirs(base, exist_ok=True)
    private = tempfile.mkdtemp(prefix="vleo-warm-", dir=base)
    socket_path = os.path.join(private, name)
    proc = subprocess.Popen([sys.executable, "-m", "vleo.runtime.warm_process", socket_path, str(os.getpid())],
                            stdin=subprocess.DEVNULL, start_new_session=True)
    os.environ[SOCKET_ENV] = socket_path
    _STARTED.append((proc, socket_path))


def stop() -> None:
    """onsuccess / onerror: stop the server and let later jobs (none) run on their own."""
    os.environ.pop(SOCKET_ENV, None)
    while _STARTED:
        proc, path = _STARTED.pop()
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except Exception:  # noqa: BLE001
            proc.kill()
        for remove, target in ((os.unlink, path), (os.rmdir, os.path.dirname(path))):
            try:
                remove(target)
            except OSError:
                pass


_STARTED: list = []


def wait_ready(path: str, timeout_s: float = 60.0) -> bool:
    """True once a server listens on `path` (for tests and benchmarks)."""
    t_end = time.monotonic() + timeout_s
    while time.monotonic() < t_end:
        if os.path.exists(path):
            try:
                with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
                    s.connect(path)
                return True
            except OSError:
                pass
        time.sleep(0.05)
    return False


if __name__ == "__main__":
    serve(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else None)
