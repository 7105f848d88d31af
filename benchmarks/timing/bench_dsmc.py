"""DSMC benchmark (not a test): `python benchmarks/timing/bench_dsmc.py [--particles N] [--threads T]`.

Same as `vleo bench`; prints a markdown table (figures in docs/benchmarks.md)."""

import sys

from vleo.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
