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


# --- option specs: every option's limits on its parser action ------------------------------------------
#
# A command declares an option with `add_number`, `add_text`, `add_input` or `add_output` (or `add_checked`
# with a Spec); the spec rides on the argparse action (`action.vleo_spec`), `check_parsed` (called by
# `vleo.cli.main` before the command runs) checks every given value against it, and the fuzz suite
# (tests/commands/test_fuzz_inputs.py) draws its bad values from the same specs. A new option declared this
# way is checked and fuzzed by construction.

# Stated limits (docs/cli.md, *Limits*)
LENGTH_LIMIT_M = 1e3  # a body, a reference length or a radius: up to 1 km (bodies beyond 50 m are warned about)
VOLUME_LIMIT_M3 = 1e6  # a body volume: up to 10^6 m^3
AREA_LIMIT_M2 = 1e6  # a reference area
POSITION_LIMIT_M = 1e7  # a point (--cg): each coordinate within 10^4 km of the mesh origin
WALL_TEMPERATURE_LIMIT_K = 1e4  # above: no wall material, and the panel model's exp(-s^2) terms lose meaning
AOA_LIMIT_DEG = 180.0  # angle of attack: the flow turns through a full circle in x-y
SIDESLIP_LIMIT_DEG = 90.0  # sideslip: the flow's elevation out of x-y (+-90 deg reach the poles)
MAX_ATTITUDES = 1_000_000  # attitudes of one `vleo aero` run (about 0.1-1 s per 1000 at 1000 panels)
MSIS_YEARS = (1950, 2100)  # dates: F10.7 is measured from 1947; no solar forecast reaches beyond 2100
MASS_LIMIT_KG = 1e6  # a spacecraft (the ISS is 4.2e5 kg)
MAX_YEARS = 100.0  # decay runs stop without re-entry after at most 100 years (seconds of work per year)


def max_threads() -> int:
    """numba's thread count on this machine (the upper limit of --threads)."""
    import numba

    return int(numba.config.NUMBA_NUM_THREADS)


max_threads.about = "the machine's cores"


class Spec:
    """What an option accepts. `check(option, value)` returns the value to use (converted) or raises
    VleoInputError naming the option; `fuzz(rng)` lists bad values (strings as a user would type them)."""

    def check(self, option, value):  # pragma: no cover - interface
        return value

    def fuzz(self, rng) -> list:
        return []

    def describe(self) -> str:
        return ""


def _fmt_bound(b):
    return fmt(b() if callable(b) else b)


class Number(Spec):
    """A finite int or float in [lo, hi] (either end open or absent); hi may be a callable (evaluated at
    check time, e.g. the thread count)."""

    def __init__(self, lo=None, hi=None, *, lo_open=False, hi_open=False, unit="", integer=False):
        self.lo, self.hi, self.lo_open, self.hi_open = lo, hi, lo_open, hi_open
        self.unit, self.integer = unit, integer

    def bounds(self):
        return self.lo, (self.hi() if callable(self.hi) else self.hi)

    def parse(self, option, value):
        if isinstance(value, str):
            text = value.strip()
            try:
                if self.integer:
                    try:
                        return int(text, 10)
                    except ValueError:
                        value = float(text)  # 1e6 is an integer too; a bound check follows
                else:
                    return float(text)
            except ValueError:
                kind = "an integer" if self.integer else "a number"
                raise VleoInputError(f"{option} must be {kind}, got {value!r}") from None
        if self.integer and isinstance(value, float):
            if not math.isfinite(value):
                return value  # `number` says it must be finite
            if value != int(value):
                raise VleoInputError(f"{option} must be an integer, got {fmt(value)}")
            return int(value)
        return value

    def check(self, option, value):
        if isinstance(value, (list, tuple)):
            return [self.check(option, v) for v in value]
        v = self.parse(option, value)
        lo, hi = self.bounds()
        number(option, v, lo, hi, lo_open=self.lo_open, hi_open=self.hi_open, unit=self.unit)
        return v

    def describe(self) -> str:
        lo, hi = self.lo, self.hi
        if callable(hi):  # no import at `vleo --help` (the thread count needs numba)
            hi = getattr(hi, "about", "max")
        left, right = "(" if self.lo_open or lo is None else "[", ")" if self.hi_open or hi is None else "]"
        u = f" {self.unit}" if self.unit else ""
        hi_s = "inf" if hi is None else hi if isinstance(hi, str) else fmt(hi)
        return f"{left}{'-inf' if lo is None else fmt(lo)}, {hi_s}{right}{u}"

    def fuzz(self, rng) -> list:
        vals = ["nan", "inf", "-inf", "abc", "", "1e400", "0x1p3"]
        lo, hi = self.bounds()
        if self.integer:
            vals += ["1.5", "2.5e0"]
            if lo is not None:
                vals += [str(int(lo) - 1), str(int(lo) - rng.randint(2, 10**6))] + ([str(int(lo))] if self.lo_open else [])
            if hi is not None:
                vals += [str(int(hi) + 1), str(10 ** rng.randint(25, 60))] + ([str(int(hi))] if self.hi_open else [])
        else:
            if lo is not None:
                vals += [f"{lo - 10 ** rng.uniform(-3, 300):.6g}"] + ([f"{lo:g}"] if self.lo_open else [])
            if hi is not None:
                vals += [f"{hi + 10 ** rng.uniform(-3, 300):.6g}", "1e308"] + ([f"{hi:g}"] if self.hi_open else [])
        return vals


class Check(Spec):
    """A text value checked by `func(option, value)` (which raises VleoInputError); `bad` lists fuzz values."""

    def __init__(self, func, bad=(), about=""):
        self.func, self.bad, self.about = func, list(bad), about

    def check(self, option, value):
        if value is None:
            return value
        self.func(option, value)
        return value

    def fuzz(self, rng) -> list:
        return list(self.bad)

    def describe(self) -> str:
        return self.about


class Choice(Spec):
    """One of a fixed set of words (a one-line message naming the option, exit 2, like every other check)."""

    def __init__(self, choices):
        self.choices = tuple(choices)

    def check(self, option, value):
        if value is not None and value not in self.choices:
            raise VleoInputError(f"{option} must be one of {', '.join(self.choices)}, got {value!r}")
        return value

    def fuzz(self, rng) -> list:
        words = [str(c) for c in self.choices]
        return ["not-a-choice", "", words[0].upper() + "x", ",".join(words[:2])]

    def describe(self) -> str:
        return " | ".join(str(c) for c in self.choices)


class Output(Spec):
    """An output file (or a directory, `directory=True`) with one of `suffixes` (case-insensitive). Its path
    is checked again by `OutputSet` (writable, not a directory, not an input, not twice)."""

    def __init__(self, suffixes=(), directory=False):
        self.suffixes, self.directory = tuple(s.lower() for s in suffixes), directory

    def check(self, option, value):
        if value is None or value is True:
            return value
        if str(value).strip() == "":
            raise VleoInputError(f"{option} must name a {'directory' if self.directory else 'file'}, got ''")
        p = Path(os.fspath(value))
        if not self.directory and p.is_dir():  # said first: the suffix is then beside the point
            raise VleoInputError(f"{option} {str(p)!r} is a directory; give a file name")
        if self.suffixes and not self.directory and p.suffix.lower() not in self.suffixes:
            raise VleoInputError(f"{option} must name a {' or '.join(self.suffixes)} file (that is what it "
                                 f"writes), got {str(value)!r}")
        check_target(option, p, self.directory)
        return value

    def fuzz(self, rng) -> list:
        if self.directory:
            return ["FILEPATH", "UNDERFILE", "PROC", ""]
        return ["DIRPATH", "UNDERFILE", "PROC", ""] + (["wrong.txt"] if self.suffixes else [])

    def describe(self) -> str:
        return "a directory" if self.directory else f"a {' or '.join(self.suffixes)} file" if self.suffixes else ""


class Input(Spec):
    """An input file that must exist; kind 'json' must hold a JSON object, 'atmosphere' an atmosphere table,
    'text' readable text; 'file' is opened by the command's own reader (meshes)."""

    def __init__(self, kind="file"):
        self.kind = kind

    def check(self, option, value):
        if value is None:
            return value
        if isinstance(value, (list, tuple)):
            return [self.check(option, v) for v in value]
        p = Path(value)
        if str(value).strip() == "":
            raise VleoInputError(f"{option} must name a file, got ''")
        if not p.is_file():
            raise VleoInputError(f"{option} {str(p)!r} does not exist" if not p.exists()
                                 else f"{option} {str(p)!r} is not a file")
        if not os.access(p, os.R_OK):
            raise VleoInputError(f"{option} {str(p)!r} is not readable")
        if self.kind == "json":
            read_json_input(option, p)
        elif self.kind == "atmosphere":
            atmosphere_input(option, p)
        elif self.kind == "text":
            try:
                p.read_text()
            except UnicodeDecodeError:
                raise VleoInputError(f"{option} {str(p)!r} is not a text file (binary content)") from None
        return value

    def fuzz(self, rng) -> list:
        vals = ["MISSING", "DIRPATH", ""]
        if self.kind in ("json", "atmosphere", "text"):
            vals += ["BINARY"]
        if self.kind in ("json", "atmosphere"):
            vals += ["GARBAGE", "LIST"]
        if self.kind == "atmosphere":
            vals += ["EMPTY", "BADATM"]
        return vals


def _angles_text(lo, hi, max_count):
    def check(option, text):
        angles(option, text, lo, hi, max_count)
    return check


def angles(option: str, text, lo: float, hi: float, max_count: int = MAX_ATTITUDES):
    """Degrees from 'start:stop:step' (stop included when on the grid), one value or a comma list; every
    value in [lo, hi], at most max_count values (counted before any array is made)."""
    import numpy as np

    text = str(text).strip()
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) != 3:
                raise ValueError
            start, stop, step = parts
        else:
            values = np.array([float(p) for p in text.split(",")])
            start = stop = step = None
    except ValueError:
        raise VleoInputError(f"{option} must be 'start:stop:step', a number or a comma list, got {text!r}") from None
    if start is not None:
        if not all(math.isfinite(v) for v in (start, stop, step)):
            raise VleoInputError(f"{option} range must be finite, got {text!r}")
        for v in (start, stop):
            if not lo <= v <= hi:
                raise VleoInputError(f"{option} must lie in [{fmt(lo)}, {fmt(hi)}] deg, got {text!r}")
        if step == 0 or (stop - start) * step < 0:
            raise VleoInputError(f"{option} range {text!r} has no values (step 0 or pointing away from stop)")
        count = (stop - start) / step  # finite (|stop - start| <= 360) or inf for a denormal step
        if not count < max_count:
            raise VleoInputError(f"{option} range {text!r} has more than {max_count} values "
                                 f"(at most {max_count}; use a larger step)")
        n = int(math.floor(count + 1e-9)) + 1
        values = np.round(start + step * np.arange(n), 12)
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise VleoInputError(f"{option} must be finite, got {text!r}")
    if values.size > max_count:
        raise VleoInputError(f"{option} has {values.size} values (at most {max_count})")
    if np.any(values < lo) or np.any(values > hi):
        raise VleoInputError(f"{option} must lie in [{fmt(lo)}, {fmt(hi)}] deg, got {text!r}")
    return values


def Angles(lo, hi, max_count=MAX_ATTITUDES) -> Check:
    """Spec of an angle list option ('start:stop:step', a value or a comma list, degrees in [lo, hi])."""
    return Check(_angles_text(lo, hi, max_count),
                 bad=["720", f"{-hi - 1:g}", "0:1e308:1e-300", "0:10:1e-300", "0:10:0", "10:0:1", "a:b:c", "1,,2",
                      "nan", "0:inf:1", "1:2", ""],
                 about=f"degrees in [{fmt(lo)}, {fmt(hi)}], at most {max_count} values")


def species_list(option: str, text) -> list:
    """Species names from a comma list: each a species of the paper's set (O, N2, He, N, O2, H, Ar), none
    empty, none twice."""
    from vleo.physics.atmosphere import SPECIES_MASS_KG

    names = [s.strip() for s in str(text).split(",")]
    if not any(names):
        raise VleoInputError(f"{option} names no species, got {text!r}")
    if any(not s for s in names):
        raise VleoInputError(f"{option} has an empty species name in {text!r}")
    unknown = [s for s in names if s not in SPECIES_MASS_KG]
    if unknown:
        raise VleoInputError(f"{option}: unknown species {', '.join(unknown)} (known: {', '.join(SPECIES_MASS_KG)})")
    dup = sorted({s for s in names if names.count(s) > 1})
    if dup:
        raise VleoInputError(f"{option} names {', '.join(dup)} more than once, got {text!r}")
    return names


SPECIES = Check(species_list, bad=["", " ", ",", "O,O", "O,,N2", "Xe", "o", "O;N2"],
                about="comma list of O, N2, He, N, O2, H, Ar, each once")


def date(option: str, text, years=MSIS_YEARS):
    """A UTC epoch (ISO 8601) within the years the atmosphere model is used for."""
    import numpy as np

    try:
        d = np.datetime64(str(text).strip(), "s")
        if np.isnat(d):
            raise ValueError
    except (ValueError, TypeError, OverflowError):
        raise VleoInputError(f"{option} must be an ISO 8601 date such as 2020-06-21T12:00, got {text!r}") from None
    year = d.astype("datetime64[Y]").astype(int) + 1970
    if not years[0] <= year <= years[1]:
        raise VleoInputError(f"{option} must lie in the years {years[0]}-{years[1]} (NRLMSISE-00 with measured or "
                             f"scenario solar indices), got {text!r}")
    return d


DATE = Check(date, bad=["notadate", "2020-13-45", "", "yesterday", "12:00", "99999-01-01", "1800-01-01",
                        "2101-01-01"], about=f"ISO 8601 date in the years {MSIS_YEARS[0]}-{MSIS_YEARS[1]}")


def point(option: str, text, limit=POSITION_LIMIT_M):
    """Three finite numbers x,y,z in metres, each within +-limit."""
    import numpy as np

    try:
        p = np.array([float(v) for v in str(text).split(",")])
    except ValueError:
        p = np.array([])
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise VleoInputError(f"{option} must be three finite numbers x,y,z in metres, got {text!r}")
    if np.any(np.abs(p) > limit):
        raise VleoInputError(f"{option} must lie within +-{fmt(limit)} m of the origin, got {text!r}")
    return p


POINT = Check(point, bad=["1,2", "nan,0,0", "1e308,0,0", "a,b,c", "", "1,2,3,4", "0,inf,0"],
              about=f"x,y,z in metres, each within +-{fmt(POSITION_LIMIT_M)} m")


def add_checked(parser, *names, spec: Spec, **kw):
    """`parser.add_argument(*names, **kw)` with `spec` on the action (checked by `check_parsed`)."""
    d = spec.describe()
    if d and kw.get("help"):
        kw["help"] = f"{kw['help']} [{d.replace('%', '%%')}]"
    action = parser.add_argument(*names, **kw)
    action.vleo_spec = spec
    return action


def add_number(parser, *names, lo=None, hi=None, lo_open=False, hi_open=False, unit="", integer=False, **kw):
    """A numeric option with its limits (no argparse `type`: `check_parsed` converts and checks it, so a bad
    value gets one line naming the option)."""
    kw.pop("type", None)
    return add_checked(parser, *names, spec=Number(lo, hi, lo_open=lo_open, hi_open=hi_open, unit=unit,
                                                   integer=integer), **kw)


def add_choice(parser, *names, choices, **kw):
    """An option that takes one of `choices` (argparse refuses any other word in one line, exit 2)."""
    return add_checked(parser, *names, spec=Choice(choices), choices=choices, **kw)


def add_output(parser, *names, suffixes=(), directory=False, **kw):
    return add_checked(parser, *names, spec=Output(suffixes, directory), **kw)


def add_input(parser, *names, kind="file", **kw):
    return add_checked(parser, *names, spec=Input(kind), **kw)


def add_units(parser, **kw):
    """--units auto|m|cm|mm of every command that reads a body mesh (vleo.geometry.mesh_checks.resolve_units)."""
    return add_choice(parser, "--units", choices=("auto", "m", "cm", "mm"), default="m",
                      help="unit of the mesh file: m (default), cm, mm, or auto (metres when 0.01-50 m across, "
                           "else mm when that makes it so, warned)", **kw)


def option_name(action) -> str:
    """The name messages use: the long option string, or the positional's dest in capitals (MESH)."""
    return max(action.option_strings, key=len) if action.option_strings else action.dest.upper()


def check_parsed(parser, args) -> None:
    """Every option of `parser` (a sub-command's) that carries a spec: its value checked (and converted in
    `args`); VleoInputError naming the first bad one."""
    for action in parser._actions:
        spec = getattr(action, "vleo_spec", None)
        if spec is None:
            continue
        value = getattr(args, action.dest, None)
        if value is None:
            continue
        setattr(args, action.dest, spec.check(option_name(action), value))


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


KERNEL_DIRS = ("/proc", "/sys")  # kernel interfaces: writing there is never a result file


def check_target(opt: str, p: Path, is_dir: bool = False) -> None:
    """One output path on its own: a file name (or a directory for `is_dir`), not under /proc or /sys, in a
    directory that exists or can be made and is writable (VleoInputError naming `opt`)."""
    if str(p) in ("", "."):
        raise VleoInputError(f"{opt} must name a {'directory' if is_dir else 'file'}, got {str(p)!r}")
    real = _real(p)
    for k in KERNEL_DIRS:
        if real == k or real.startswith(k + "/"):
            raise VleoInputError(f"{opt} {str(p)!r} is under {k} (a kernel interface, not a place for results)")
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
            check_target(opt, p, is_dir)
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
