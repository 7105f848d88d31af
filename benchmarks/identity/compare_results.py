"""Two study runs' tables compared cell by cell: every CSV under results/tables (all_cases.csv included) of a
run before a change against the same file after it, the runs' own clocks aside.

A refactoring that should change no number is checked this way: run the full study at both revisions (each in
its own clean clone, `snakemake -j2`), then

    python benchmarks/identity/compare_results.py BEFORE/results AFTER/results

Prints one line per table (identical, or which columns and how many rows differ; columns added or removed are
named) and exits 1 if any table differs. Clock columns (wall and CPU seconds, memory, job counts) and
`runtimes.csv`, the table of the run's own timings, are left out: they differ between any two runs.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

CLOCK_COLUMNS = {"wall_s", "cpu_s", "trace_s", "pilot_wall_s", "max_rss_mb"}
CLOCK_TABLES = {"runtimes.csv"}


def compare(before: Path, after: Path, allow_new_columns: bool = False) -> int:
    tables = sorted(p.relative_to(before) for p in (before / "tables").glob("*.csv") if p.name not in CLOCK_TABLES)
    if not tables:
        print(f"no tables under {before / 'tables'}", file=sys.stderr)
        return 2
    differing = 0
    for rel in tables:
        a_path, b_path = before / rel, after / rel
        if not b_path.exists():
            print(f"missing after: {rel}")
            differing += 1
            continue
        a, b = pd.read_csv(a_path), pd.read_csv(b_path)
        added, removed = [c for c in b.columns if c not in a.columns], [c for c in a.columns if c not in b.columns]
        note = ""
        if added or removed:
            note = f" (columns added {added}, removed {removed})"
            if removed or not allow_new_columns:
                differing += 1
        keep = [c for c in a.columns if c in b.columns and c not in CLOCK_COLUMNS]
        a, b = a[keep], b[keep]
        if a.shape != b.shape:
            print(f"rows differ: {rel} {a.shape[0]} -> {b.shape[0]}{note}")
            differing += 1
        elif not a.equals(b):
            diff = a.compare(b)
            print(f"values differ: {rel}: columns {sorted({c[0] for c in diff.columns})}, {len(diff)} rows{note}")
            differing += 1
        else:
            print(f"identical: {rel} ({a.shape[0]} rows x {a.shape[1]} columns){note}")
    new = sorted(p.name for p in (after / "tables").glob("*.csv") if not (before / "tables" / p.name).exists())
    if new:
        print(f"new tables after: {', '.join(new)}")
    print(f"{len(tables)} tables compared, {differing} differ")
    return 1 if differing else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("before", type=Path, help="results/ of the run before the change")
    ap.add_argument("after", type=Path, help="results/ of the run after it")
    ap.add_argument("--allow-new-columns", action="store_true",
                    help="columns added after the change (a versioned, additive contract) do not count as a difference")
    args = ap.parse_args(argv)
    return compare(args.before, args.after, args.allow_new_columns)


if __name__ == "__main__":
    sys.exit(main())
