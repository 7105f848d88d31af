"""DSMC benchmark (not a test): `python benchmarks/timing/bench_dsmc.py [--particles N] [--threads T]`.

Same as `vleo bench`; prints a markdown table for docs/dsmc.md."""

import sys

from vleo.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
