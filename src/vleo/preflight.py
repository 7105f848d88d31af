"""CLI pre-flight: every option value and every output path is checked before any work, and a command's
outputs are written as one set (all of them or none).

`OutputSet` stages every output in a hidden directory beside its target (creating that directory is the
writability check) and renames the staged files onto their targets only when the command succeeded; on
any error, Ctrl-C included, the staging directories are removed and no output appears.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from pathlib import Path

from vleo.errors import VleoInputError
from vleo.plausible import check_plausible, fmt  # noqa: F401 - the commands warn through pf.check_plausible

# --- values ------------------------------------------------------------------------------------------

def number(option: str, value, lo=None, hi=None, *, lo_open=False, hi_open=False, unit="", none_ok=True):
    """Reject a non-finite or out-of-range option value (VleoInputError naming the option)."""
    if value is None:
        if none_ok:
            return value
        raise VleoInputError(f"{option} is required")
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise VleoInputError(f"{option} must be a number, got {fmt(value)}") from None
    u = f" {unit}" if unit else ""
    if not math.isfinite(v):
        raise VleoInputError(f"{option} must be finite, got {fmt(value)}")
    x = value if isinstance(value, int) else v  # ints compare exactly (a seed near 2**64)
    too_low = lo is not None and (x <= lo if lo_open else x < lo)
    too_high = hi is not None and (x >= hi if hi_open else x > hi)
    if too_low or too_high:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        lo_s = "-inf" if lo is None else fmt(lo)
        hi_s = "inf" if hi is None else fmt(hi)
        raise VleoInputError(f"{option} must be in {left}{lo_s}, {hi_s}{right}{u}, got {fmt(value)}")
    return value


# --- input files -------------------------------------------------------------------------------------

def read_json_input(option: str, path) -> dict:
    """A JSON object from an input file, or a VleoInputError naming the option."""
    import json

    p = Path(path)
    if not p.is_file():
        raise VleoInputError(f"{option} {str(p)!r} does not exist" if not p.exists()
                             else f"{option} {str(p)!r} is not a file")
    try:
        data = json.loads(p.read_text())
    except (UnicodeDecodeError, ValueError) as exc:
        raise VleoInputError(f"{option} {str(p)!r} is not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise VleoInputError(f"{option} {str(p)!r} must hold a JSON object, got {type(data).__name__}")
    return data


def atmosphere_input(option: str, path):
    """An `Atmosphere` from a JSON file as written by `vleo atmosphere --out`, errors naming the option."""
    from vleo.physics.atmosphere import Atmosphere

    table = read_json_input(option, path)
    missing = [k for k in ("temperature_K", "velocity_m_s", "number_density_m3") if k not in table]
    if missing:
        raise VleoInputError(f"{option} {str(path)!r} lacks {', '.join(missing)} "
                             "(write it with `vleo atmosphere --out`)")
    if not isinstance(table["number_density_m3"], dict):
        raise VleoInputError(f"{option} {str(path)!r}: number_density_m3 must be an object of species")
    try:
        return Atmosphere.from_table(table)
    except VleoInputError as exc:
        raise VleoInputError(f"{option} {str(path)!r}: {exc}") from None
    except (TypeError, ValueError) as exc:
        raise VleoInputError(f"{option} {str(path)!r}: not an atmosphere table ({exc})") from None


# --- outputs -----------------------------------------------------------------------------------------

def _real(p) -> str:
    return os.path.realpath(os.path.abspath(os.fspath(p)))


def _same(a, b) -> bool:
    if _real(a) == _real(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def _existing_ancestor(p: Path) -> Path:
    p = Path(os.path.abspath(p))
    while not p.exists():
        p = p.parent
    return p


class OutputSet:
    """The outputs of one command: checked at construction, staged while the command works, committed
    together. Use as a context manager: `with OutputSet(...) as outs: write to outs.path(option)`.

    inputs:  {option: path} of files the command reads (an output may not replace one).
    outputs: {option: path} of files (or of a directory for options listed in `dirs`) it writes.
    sidecars: {option: [paths]} further files the writer for that option derives from its path (they
    are checked like outputs and land with it).
    """

    def __init__(self, command: str, inputs: dict, outputs: dict, dirs=(), sidecars=None):
        self.command = command
        self.inputs = {k: Path(v) for k, v in inputs.items() if v is not None}
        self.outputs = {k: Path(v) for k, v in outputs.items() if v is not None}
        self.dirs = set(dirs)
        self.sidecars = {k: [Path(p) for p in v] for k, v in (sidecars or {}).items() if k in self.outputs}
        self._stage_roots: dict[str, Path] = {}
        self._staged: dict[str, Path] = {}
        self._check()
        try:
            self._make_stages()
        except BaseException:
            self.discard()
            raise

    # checks
    def _all_targets(self):
        for opt, p in self.outputs.items():
            yield opt, p, opt in self.dirs
            for s in self.sidecars.get(opt, []):
                yield f"{opt} (its {s.suffix or s.name} beside it)", s, False

    def _check(self):
        targets = list(self._all_targets())
        for opt, p, is_dir in targets:
            if str(p) in ("", "."):
                raise VleoInputError(f"{opt} must name a {'directory' if is_dir else 'file'}, got {str(p)!r}")
            if is_dir:
                if p.exists() and not p.is_dir():
                    raise VleoInputError(f"{opt} {str(p)!r} exists and is not a directory")
            else:
                if p.is_dir():
                    raise VleoInputError(f"{opt} {str(p)!r} is a directory; give a file name")
                if p.exists() and not p.is_file():
                    raise VleoInputError(f"{opt} {str(p)!r} is not a regular file")
            anc = _existing_ancestor(p if is_dir else p.parent)
            if not anc.is_dir():
                raise VleoInputError(f"{opt} {str(p)!r}: {str(anc)!r} is not a directory")
            if not os.access(anc, os.W_OK | os.X_OK):
                raise VleoInputError(f"{opt} {str(p)!r}: directory {str(anc)!r} is not writable")
            for iopt, ip in self.inputs.items():
                if ip.exists() and _same(p, ip):
                    raise VleoInputError(f"{opt} {str(p)!r} would replace the input {iopt} {str(ip)!r}")
                if not ip.exists() and _real(p) == _real(ip):
                    raise VleoInputError(f"{opt} {str(p)!r} is also the input {iopt}")
        for i, (opt, p, _) in enumerate(targets):
            for opt2, p2, _ in targets[i + 1:]:
                if _real(p) == _real(p2):
                    raise VleoInputError(f"{opt} and {opt2} are the same path {str(p)!r}")

    def _make_stages(self):
        for opt, p in self.outputs.items():
            final_dir = Path(os.path.abspath(p if opt in self.dirs else p.parent))
            anc = _existing_ancestor(final_dir)
            key = str(anc)
            if key not in self._stage_roots:
                try:
                    self._stage_roots[key] = Path(tempfile.mkdtemp(prefix=".vleo-stage-", dir=anc))
                except OSError as exc:
                    raise VleoInputError(f"{opt} {str(p)!r}: cannot write in {key!r} ({exc.strerror})") from None
            root = self._stage_roots[key]
            rel = final_dir.relative_to(anc)
            staged_dir = root / rel
            staged_dir.mkdir(parents=True, exist_ok=True)
            self._staged[opt] = staged_dir if opt in self.dirs else staged_dir / p.name

    # use
    def path(self, option: str) -> Path:
        """Where the writer for `option` writes (a staged path; it lands on the option's path on commit)."""
        return self._staged[option]

    def final(self, staged) -> Path:
        """The final path of a file written under a staged path."""
        staged = Path(staged)
        for anc, root in self._stage_roots.items():
            try:
                return Path(anc) / staged.relative_to(root)
            except ValueError:
                continue
        return staged

    def commit(self) -> list[Path]:
        """Move every staged file onto its target. If a move fails (a full disk, a vanished directory), the
        files already moved are taken back: a target that existed gets its old file again (kept as a hard link
        in the stage, which costs no space, or moved aside where the file system has no hard links), a new one is
        removed; the stage is removed either way."""
        pairs = [(Path(dirpath) / name, Path(anc) / (Path(dirpath) / name).relative_to(root))
                 for anc, root in self._stage_roots.items() for dirpath, _, files in os.walk(root) for name in files]
        moved = []  # (target, its old file kept in the stage, or None where there was none)
        try:
            for i, (src, dst) in enumerate(pairs):
                dst.parent.mkdir(parents=True, exist_ok=True)
                old = None
                if dst.is_file():
                    old = src.parent / f".vleo-old-{i}"
                    try:
                        os.link(dst, old)
                    except OSError:  # no hard links here: move the old file aside instead
                        os.replace(dst, old)
                moved.append((dst, old))  # before the move, so that a move that fails still gets its old file back
                os.replace(src, dst)
        except BaseException:
            for dst, old in moved:  # all or none: take back what already landed
                try:
                    if old is not None:
                        os.replace(old, dst)
                    else:
                        dst.unlink()
                except OSError:
                    pass
            raise
        finally:
            self.discard()
        return [dst for dst, _ in moved]

    def discard(self) -> None:
        for root in self._stage_roots.values():
            shutil.rmtree(root, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            self.commit()
        else:
            self.discard()
        return False
