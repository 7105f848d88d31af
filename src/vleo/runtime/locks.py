"""Stale Snakemake locks: after SIGKILL or a crash, `.snakemake/locks/` keeps the dead run's lock and the
next run stops with a LockException until `snakemake --unlock`. The Snakefile calls
`reclaim_stale_lock(workflow)` (through `vleo.runtime.config_check.check_before_run`): the main Snakemake process
records itself (host, pid, boot id, process start time) in `.snakemake/vleo-owners/`; if a later run
finds lock files and every recorded owner is a process of this host that no longer runs, the locks are
stale and are removed, so that "run the same command again" holds. A lock whose owner may be alive
(another host, a live process, or no record) is left alone; Snakemake then refuses to run and the hint
printed here says what to run.
"""

from __future__ import annotations

import atexit
import json
import os
import socket
import sys
from pathlib import Path

OWNERS = Path(".snakemake") / "vleo-owners"
LOCKS = Path(".snakemake") / "locks"


def _boot_id() -> str:
    try:
        return Path("/proc/sys/kernel/random/boot_id").read_text().strip()
    except OSError:
        return ""


def _start_ticks(pid: int) -> str:
    """Process start time (clock ticks since boot, /proc/PID/stat field 22): tells a reused pid apart."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        return stat.rsplit(")", 1)[1].split()[19]
    except (OSError, IndexError):
        return ""


def _alive(rec: dict) -> bool:
    """Whether the recorded owner may still run (True unless proven gone)."""
    if rec.get("host") != socket.gethostname():
        return True  # another machine (shared filesystem): cannot tell
    if rec.get("boot_id") and _boot_id() and rec["boot_id"] != _boot_id():
        return False  # this machine rebooted since
    pid = int(rec.get("pid", -1))
    if pid <= 0:
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    start = _start_ticks(pid)
    return not (start and rec.get("start") and start != rec["start"])


def _records(owners: Path):
    out = []
    for p in sorted(owners.glob("*.json")):
        try:
            out.append((p, json.loads(p.read_text())))
        except (OSError, ValueError):
            out.append((p, {}))
    return out


def lock_files(root: Path = Path(".")) -> list[Path]:
    d = root / LOCKS
    return sorted(p for p in d.glob("*.lock") if p.name.split(".")[0].isdigit()) if d.is_dir() else []


def reclaim_stale_lock(workflow=None, root: Path = Path("."), quiet: bool = False) -> bool:
    """Remove the locks of a dead run (True if removed); record this process as an owner. Only in the
    main Snakemake process (job subprocesses and remote jobs leave everything alone)."""
    if workflow is not None and not getattr(workflow, "is_main_process", True):
        return False
    owners = root / OWNERS
    locks = lock_files(root)
    recs = _records(owners) if owners.is_dir() else []
    removed = False
    if locks:
        live = [r for _, r in recs if _alive(r)]
        if recs and not live:
            for p in locks:
                try:
                    p.unlink()
                except FileNotFoundError:
                    pass
            removed = True
            if not quiet:
                gone = ", ".join(f"pid {r.get('pid')}" for _, r in recs)
                print(f"vleo: removed a stale Snakemake lock in {(root / LOCKS)} (its run, {gone} on "
                      f"{socket.gethostname()}, no longer exists); resuming", file=sys.stderr)
        elif not quiet:
            who = "; ".join(f"pid {r.get('pid')} on {r.get('host')}" for r in live) or "an unknown process"
            print(f"vleo: {root / LOCKS} is held by {who}. If no other Snakemake run uses this directory "
                  "(e.g. it was killed on another machine), run `snakemake --unlock` with the same options, "
                  "then the same command again.", file=sys.stderr)
    for p, r in recs:  # forget owners that are gone
        if not _alive(r):
            try:
                p.unlink()
            except FileNotFoundError:
                pass
    _record_self(owners)
    return removed


def _record_self(owners: Path) -> None:
    try:
        owners.mkdir(parents=True, exist_ok=True)
        me = owners / f"{socket.gethostname()}-{os.getpid()}.json"
        me.write_text(json.dumps({"host": socket.gethostname(), "pid": os.getpid(), "boot_id": _boot_id(),
                                  "start": _start_ticks(os.getpid())}))
    except OSError:
        return
    atexit.register(lambda: me.unlink(missing_ok=True))
