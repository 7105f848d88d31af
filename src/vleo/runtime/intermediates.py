"""The workflow's intermediates checked when a job reads them (every adapter's `setup(snakemake)` calls
`check_inputs`): a DSMC result, a mesh sidecar or a mesh that is truncated or otherwise unreadable is named,
deleted when the workflow made it (a file under `results/`), so that the next `snakemake` run rebuilds it, and
the job stops with that message instead of a JSONDecodeError or "no triangles" far from the cause. A damaged
file outside `results/` (a user's own mesh, a config) is named and left alone: the message says to replace it.

What is checked, without importing numpy: `.json` parses as standard JSON (an object or a list); `.stl` is a
whole binary STL (80-byte header, triangle count, 50 bytes per triangle, at least one) or an ASCII STL from
`solid` to `endsolid`. CSV tables are not checked (a table cut at a line end cannot be told from a whole one)."""

from __future__ import annotations

import json
import os
from pathlib import Path

RESULTS_DIR = "results"  # where the workflow writes everything it makes (relative to its working directory)


class CorruptIntermediate(RuntimeError):
    """An input file of a job that cannot be read; the message names it and says what was done."""


def corrupt_reason(path) -> str | None:
    """Why the intermediate `path` cannot be what its suffix says (None if it can, or if the suffix is not
    checked)."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".json", ".stl") or not p.is_file():
        return None
    try:
        data = p.read_bytes()
    except OSError as exc:
        return f"cannot be read ({exc.strerror})"
    if not data:
        return "is empty"
    if suffix == ".json":
        try:
            value = json.loads(data.decode("utf-8"))
        except (UnicodeDecodeError, ValueError) as exc:
            return f"is not valid JSON (truncated?): {exc}"
        if not isinstance(value, (dict, list)):
            return f"holds a JSON {type(value).__name__}, not an object or a list"
        return None
    return _stl_reason(data)


def _stl_reason(data: bytes) -> str | None:
    if len(data) >= 84:
        n = int.from_bytes(data[80:84], "little")
        if n > 0 and len(data) == 84 + 50 * n:
            return None  # a whole binary STL
    head = data[:512].lstrip().lower()
    if head.startswith(b"solid") and b"facet" in head:  # ASCII (a binary header may start with "solid" too)
        tail = data[-512:].rstrip().lower()
        if tail.rsplit(b"\n", 1)[-1].lstrip().startswith(b"endsolid"):
            return None
        return "is an ASCII STL without its closing `endsolid` line (truncated?)"
    if len(data) < 84:
        return f"is {len(data)} bytes, shorter than a binary STL's 84-byte header (truncated?)"
    n = int.from_bytes(data[80:84], "little")
    if n == 0:
        return "is a binary STL with no triangles"
    return (f"is {len(data)} bytes, but its header announces {n} triangles ({84 + 50 * n} bytes): truncated "
            "or not a binary STL")


def made_by_workflow(path, workdir=None) -> bool:
    """Whether `path` lies under the workflow's results/ directory (its own output, safe to delete)."""
    root = Path(os.path.abspath(os.path.join(workdir or os.getcwd(), RESULTS_DIR)))
    try:
        Path(os.path.abspath(path)).relative_to(root)
    except ValueError:
        return False
    return True


def check_file(path, log=None) -> None:
    """Raise CorruptIntermediate if `path` is damaged, deleting it first when the workflow made it."""
    reason = corrupt_reason(path)
    if reason is None:
        return
    if made_by_workflow(path):
        try:
            os.unlink(path)
            what = "deleted it: run snakemake again and it is rebuilt"
        except OSError as exc:
            what = f"could not delete it ({exc.strerror}): delete it and run snakemake again"
    else:
        what = "it is not a file of the workflow's results/, so it is left alone: replace or repair it"
    msg = f"input {str(path)!r} {reason}; {what}"
    if log is not None:
        log.error("%s", msg)
    raise CorruptIntermediate(msg)


def check_inputs(snakemake, log=None) -> None:
    """Every input file of the job (snakemake.input) that `corrupt_reason` checks, checked before the adapter
    reads any."""
    for path in snakemake.input:
        for p in ([path] if isinstance(path, (str, os.PathLike)) else path):
            check_file(p, log)
