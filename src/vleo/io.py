"""Small I/O helpers: atomic writes so that a failed step never leaves a partial output file."""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path):
    """Yield a temporary path beside `path`; rename it onto `path` only if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    os.chmod(tmp, 0o666 & ~current_umask())  # mkstemp makes 0600; outputs get the mode open() would give
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def current_umask() -> int:
    """The process umask (read without changing it for longer than two calls)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _numpy():
    """numpy if it is loaded: a value can only be a numpy object then (so `vleo --help` and the commands'
    option checks, which write no arrays, do not load it)."""
    return sys.modules.get("numpy")


def _default(o):
    np = _numpy()
    if np is not None and isinstance(o, np.generic):
        return o.item()
    if np is not None and isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def json_safe(o):
    """`o` with numpy scalars/arrays as Python values and every non-finite float (NaN, +-inf) as None,
    so that the result is standard JSON (RFC 8259 has no NaN)."""
    if isinstance(o, dict):
        return {str(k) if not isinstance(k, str) else k: json_safe(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [json_safe(v) for v in o]
    np = _numpy()
    if np is not None and isinstance(o, np.ndarray):
        return json_safe(o.tolist())
    if np is not None and isinstance(o, np.generic):
        o = o.item()
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, Path):
        return str(o)
    return o


def dumps_json(data) -> str:
    """Standard JSON text (non-finite floats as null), indented."""
    return json.dumps(json_safe(data), indent=2, default=_default, allow_nan=False) + "\n"


def write_json(path, data) -> None:
    text = dumps_json(data)  # serialise first: a value that cannot be written leaves no file
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def read_json(path) -> dict:
    return json.loads(Path(path).read_text())
