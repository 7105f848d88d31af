"""Warnings for legal but implausible values (printed and recorded in the output's `warnings`), and the value
formatting of every checked-value message. A base module: the CLI's pre-flight (vleo.preflight) and the library's
own checks (e.g. a mesh's size, vleo.geometry.mesh_checks) warn alike."""

from __future__ import annotations

import math
import sys


def fmt(v) -> str:
    """A value for a message: plain Python repr (never `np.float64(...)`)."""
    if hasattr(v, "item") and not isinstance(v, (list, tuple, dict)):
        try:
            v = v.item()
        except (TypeError, ValueError):
            pass
    if isinstance(v, float):
        return f"{v:g}" if math.isfinite(v) else str(v)
    return repr(v) if isinstance(v, str) else str(v)


def warn(warnings: list, option: str, value, lo, hi, unit: str, why: str) -> None:
    """Record and print a warning for a legal but implausible value (outside [lo, hi])."""
    msg = (f"{option} = {fmt(value)}{' ' + unit if unit else ''} is outside the plausible range "
           f"[{fmt(lo)}, {fmt(hi)}]{' ' + unit if unit else ''}: {why}")
    warnings.append(msg)
    print(f"warning: {msg}", file=sys.stderr)


def check_plausible(warnings: list, option: str, value, lo, hi, unit: str = "", why: str = "") -> None:
    if value is not None and not lo <= float(value) <= hi:
        warn(warnings, option, value, lo, hi, unit, why)
