"""benchmarks/README.md maps every benchmark script, and every path to a benchmark script that the documentation,
the source or the tests name exists (scripts move between the kind folders; retired ones are named at the
revision that last held them, `29be7b7:benchmarks/...`)."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "benchmarks"
KINDS = {"timing", "ab", "identity", "variance", "accuracy"}


def scripts() -> set[str]:
    return {p.relative_to(BENCH).as_posix() for p in BENCH.rglob("*.py") if "out" not in p.parts}


def test_every_script_is_in_a_kind_folder_and_in_the_map():
    found = scripts()
    assert len(found) > 10
    assert {s.split("/")[0] for s in found} <= KINDS, "a script outside the kind folders"
    mapped = set(re.findall(r"^\| `([a-z]+/[a-z_0-9]+\.py)` \|", (BENCH / "README.md").read_text(), re.MULTILINE))
    assert mapped == found


def test_every_named_benchmark_path_exists():
    texts = [ROOT / "README.md", BENCH / "README.md", *(ROOT / "docs").glob("*.md"),
             *(ROOT / "src").rglob("*.py"), *(ROOT / "tests").rglob("*.py"), *BENCH.rglob("*.py")]
    # a path with a git revision before it (rev:benchmarks/...) names a file of that revision, not of this tree
    path = re.compile(r"(?<![\w:/])benchmarks/((?:[a-z_]+/)*[a-z_0-9]+\.py)")
    named = {(m.group(1), t.relative_to(ROOT).as_posix()) for t in texts for m in path.finditer(t.read_text())}
    assert named, "no benchmark path found: the pattern is wrong"
    missing = sorted(f"{where}: benchmarks/{p}" for p, where in named if not (BENCH / p).is_file())
    assert not missing, missing
