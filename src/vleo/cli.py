"""`vleo` command line. Each sub-command lives in `vleo.commands.<name>` and exposes
`add_parser(subparsers)`; the parser sets `func(args) -> int`."""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import re
import signal
import sys
import threading

# before numpy loads (nothing above imports it): the commands parallelise with numba threads (--threads), and
# OpenBLAS's own workers, left spinning after each large numpy product, would only take cores from them
# (docs/speed.md, *Threads*); a user's own setting wins
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from vleo import __version__, commands, preflight  # noqa: E402
from vleo.errors import VleoInputError


class CommandParser(argparse.ArgumentParser):
    """A sub-command's parser: a bad option is one line, `vleo CMD: error: ...` (exit 2), like every other
    input error; `vleo CMD --help` has the usage."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="vleo", description=__doc__.split("\n")[0] if __doc__ else None)
    parser.description = "Low-drag VLEO satellite design: atmosphere, optimisation, meshing, DSMC, lifetime."
    parser.add_argument("--version", action="version", version=f"vleo {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=CommandParser)
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{commands.__name__}.{info.name}")
        if hasattr(module, "add_parser"):
            module.add_parser(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:2] == ["mesh", "check"]:  # `vleo mesh check MESH`: the command mesh-check (vleo.commands.meshcheck)
        argv = ["mesh-check"] + argv[2:]
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    sub = _subparser(parser, args)
    _check_single_values(sub, args)
    previous = _catch_termination()
    try:
        preflight.check_parsed(sub, args)  # every option's declared limits, before the command runs
        return int(args.func(args) or 0)
    except VleoInputError as exc:
        name = "mesh check" if args.command == "mesh-check" else args.command
        print(f"vleo {name}: error: {plain_message(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        print(f"vleo {args.command}: interrupted ({signal.Signals(signum).name}); no output written",
              file=sys.stderr)
        return 128 + int(signum)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where the command is, like Ctrl-C's KeyboardInterrupt (a subclass of it, so
    that every cleanup of an interrupt runs: the output set's stage is removed, no output appears)."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


def _raise_terminated(signum, frame):
    raise Terminated(signum)


def _catch_termination() -> dict:
    """SIGTERM and SIGHUP raise `Terminated` while a command runs (the main thread only; a signal the parent
    set to be ignored, as `nohup` does for SIGHUP, stays ignored). Returns the handlers to put back."""
    previous = {}
    if threading.current_thread() is not threading.main_thread():
        return previous
    for sig in (signal.SIGTERM, signal.SIGHUP):
        if signal.getsignal(sig) is signal.SIG_DFL:
            previous[sig] = signal.signal(sig, _raise_terminated)
    return previous


def _subparser(parser, args) -> argparse.ArgumentParser:
    return next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices[args.command]


def _check_single_values(sub, args) -> None:
    """argparse turns `--opt=--` into an empty list; a one-value option must hold one value (exit 2)."""
    for action in sub._actions:
        if action.nargs is None and action.dest != "help" and isinstance(getattr(args, action.dest, None), list):
            sub.error(f"argument {'/'.join(action.option_strings) or action.dest}: expected one value")


def plain_message(exc) -> str:
    """The message with numpy scalar reprs (`np.float64(0.5)`) written as plain numbers."""
    return re.sub(r"np\.(?:float|int|uint|bool_?)\d*\(([^()]*)\)", r"\1", str(exc))


if __name__ == "__main__":
    sys.exit(main())
