"""Where a workflow run's time goes, per rule: job count, the jobs' own time and CPU time (from their
benchmark TSVs) and their wall time in the Snakemake log (job start to "Finished", 1 s resolution).

    python benchmarks/timing/workflow_breakdown.py .snakemake/log/<run>.snakemake.log [--root DIR] [--md]

The benchmark's `s` is the script process from start to exit (interpreter start, Snakemake's preamble,
imports and the work); `cpu_time` is its CPU time, the figure that stays honest on a shared machine.
"log s" minus "job s" is what Snakemake itself spends per job around the process (writing the script,
checking outputs, metadata), plus waiting for a free core is NOT in it: a job's log start is when it
was started. Speed is measured here, never asserted in tests (docs/benchmarks.md holds the figures)."""

from __future__ import annotations

import argparse
import csv
import re
from collections import defaultdict
from datetime import datetime
from pathlib import Path

_STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
_RULE = re.compile(r"^(?:local)?rule (\w+):$")
_JOBID = re.compile(r"^\s+jobid: (\d+)$")
_BENCH = re.compile(r"^\s+benchmark: (\S+)$")
_DONE = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)$")


def parse_log(path):
    """{jobid: dict(rule, start, end, benchmark)} and the run's first and last time stamp."""
    jobs, stamp, rule, first, last, cur = {}, None, None, None, None, None
    for line in Path(path).read_text().splitlines():
        if m := _STAMP.match(line):
            stamp = datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
            first = first or stamp
            last = stamp
        elif m := _RULE.match(line):
            rule = m.group(1)
        elif (m := _JOBID.match(line)) and rule:
            cur = jobs[int(m.group(1))] = dict(rule=rule, start=stamp, end=None, benchmark=None)
        elif (m := _BENCH.match(line)) and cur is not None:
            cur["benchmark"] = m.group(1)
        elif m := _DONE.match(line):
            if int(m.group(1)) in jobs:
                jobs[int(m.group(1))]["end"] = stamp
            rule = None
    return jobs, first, last


def read_bench(path):
    with open(path) as fh:
        row = next(csv.DictReader(fh, delimiter="\t"))
    return float(row["s"]), float(row["cpu_time"])


def breakdown(log, root="."):
    jobs, first, last = parse_log(log)
    by = defaultdict(lambda: dict(n=0, s=0.0, cpu=0.0, log_s=0.0, n_bench=0))
    for j in jobs.values():
        r = by[j["rule"]]
        r["n"] += 1
        if j["start"] and j["end"]:
            r["log_s"] += (j["end"] - j["start"]).total_seconds()
        if j["benchmark"] and (Path(root) / j["benchmark"]).is_file():
            s, cpu = read_bench(Path(root) / j["benchmark"])
            r["s"] += s
            r["cpu"] += cpu
            r["n_bench"] += 1
    span = (last - first).total_seconds() if first and last else float("nan")
    return dict(sorted(by.items(), key=lambda kv: -kv[1]["s"])), span


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--root", default=".", help="directory the benchmark paths are relative to")
    ap.add_argument("--md", action="store_true", help="Markdown table")
    a = ap.parse_args(argv)
    by, span = breakdown(a.log, a.root)
    head = ["rule", "jobs", "job s", "CPU s", "log s", "job s / job", "CPU s / job"]
    rows = [[k, v["n"], f"{v['s']:.1f}", f"{v['cpu']:.1f}", f"{v['log_s']:.0f}",
             f"{v['s'] / max(v['n_bench'], 1):.2f}", f"{v['cpu'] / max(v['n_bench'], 1):.2f}"] for k, v in by.items()]
    tot = [sum(v[x] for v in by.values()) for x in ("n", "s", "cpu", "log_s")]
    rows.append(["**total**", tot[0], f"{tot[1]:.1f}", f"{tot[2]:.1f}", f"{tot[3]:.0f}", "", ""])
    if a.md:
        print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
        for r in rows:
            print("| " + " | ".join(map(str, r)) + " |")
    else:
        for r in [head] + rows:
            print(f"{r[0]:24s}" + "".join(f"{x!s:>12}" for x in r[1:]))
    print(f"run span (first to last log stamp): {span:.0f} s")


if __name__ == "__main__":
    main()
