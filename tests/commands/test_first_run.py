"""The first run says what it does: numba's cache for a command's kernels is read (not compiled) to tell a cold
run from a warm one (vleo.first_run), a cold `vleo dsmc` prints one line before compiling, and `vleo compile`
exists (issue 36 item 7)."""

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from vleo.cli import main
from vleo.first_run import DSMC_ENTRY_POINTS, cache_dir, cold_kernels, entry_points, is_cold

ROOT = Path(__file__).resolve().parents[2]
KERNEL = "from numba import njit\n\n\n@njit(cache=True)\ndef twice(x):\n    return 2.0 * x\n"


def _fresh_module(path: Path, name: str):
    """Import the kernel file at `path` as a new module (a fresh dispatcher, as a new process has)."""
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_detector_reads_numbas_cache_index(tmp_path):
    """A kernel is cold until its index for this machine is written; a changed source makes it cold again; a
    kernel without a disk cache is always cold. The next call after "cold" compiles, after "warm" it loads."""
    src = tmp_path / "tiny_kernel.py"
    src.write_text(KERNEL)
    first = _fresh_module(src, "tiny_kernel_a")
    assert is_cold(first.twice)
    assert cache_dir(first.twice) == str(tmp_path / "__pycache__")
    assert not list(tmp_path.rglob("*.nbi"))
    assert first.twice(2.0) == 4.0  # compiles and writes tiny_kernel.twice-5.pyXY.nbi
    assert [p.name.split("-")[0] for p in (tmp_path / "__pycache__").glob("*.nbi")] == ["tiny_kernel.twice"]
    second = _fresh_module(src, "tiny_kernel_b")
    assert not is_cold(second.twice)
    assert second.twice(3.0) == 6.0
    assert second.twice.stats.cache_hits and not second.twice.stats.cache_misses  # loaded, as "warm" said
    # a new source stamp (numba compares the file's mtime and size): stale, so cold
    src.write_text(KERNEL + "\n# changed\n")
    os.utime(src, (1e9, 1e9))
    third = _fresh_module(src, "tiny_kernel_c")
    assert is_cold(third.twice)
    assert cold_kernels([second.twice, third.twice]) == [third.twice]
    from numba.core.caching import NullCache

    third.twice._cache = NullCache()  # what vleo.dsmc._cache does when the disk cache is stale and in use
    assert is_cold(third.twice) and cache_dir(third.twice) is None


_NOTICE = """import sys
from vleo.first_run import DSMC_ENTRY_POINTS, notice_if_cold
print(notice_if_cold("dsmc", "the DSMC kernels", DSMC_ENTRY_POINTS))
"""


def test_empty_cache_dir_is_cold_and_named(tmp_path):
    """With NUMBA_CACHE_DIR an empty directory every DSMC entry point is cold: one line on stderr, naming the
    directory the kernels will be cached in (nothing is compiled to find that out)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path), PYTHONPATH=str(ROOT / "src"))
    res = subprocess.run([sys.executable, "-c", _NOTICE], capture_output=True, text=True, env=env, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "True"
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vleo dsmc: compiling the DSMC kernels once for this machine")
    assert str(tmp_path) in lines[0] and "vleo compile" in lines[0]
    assert not list(tmp_path.rglob("*.nbi"))


def test_entry_points_are_what_a_run_compiles(tmp_path, capsys):
    """The entry points are kernels a plain `vleo dsmc` calls: after one run in this process each has
    machine code, and the disk cache is warm for all of them (a second run prints no notice)."""
    assert main(["mesh", "--reference", "--n-around", "16", "--out", str(tmp_path / "ref.stl")]) == 0
    argv = ["dsmc", str(tmp_path / "ref.stl"), "--alpha-t", "1", "--g", "1", "--particles", "500", "--seed", "3",
            "--batches", "2", "--out", str(tmp_path / "r.json")]
    assert main(argv) == 0
    kernels = entry_points(DSMC_ENTRY_POINTS)
    assert kernels and all(k.overloads for k in kernels)
    if any(cache_dir(k) is None for k in kernels):
        pytest.skip("the kernel cache is in use by a process of another version: compiled in memory")
    assert cold_kernels(kernels) == []
    capsys.readouterr()
    assert main(argv) == 0
    assert "compiling" not in capsys.readouterr().err
    assert json.loads((tmp_path / "r.json").read_text())["n_particles"] > 0


@pytest.mark.slow
def test_cold_dsmc_prints_one_notice(tmp_path):
    """A real cold run (NUMBA_CACHE_DIR empty): `vleo dsmc` prints the notice once, then compiles and runs
    (40-90 s on 2 cores: it compiles the DSMC kernels)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(ROOT / "src"))
    code = "import sys\nfrom vleo.cli import main\nsys.exit(main(sys.argv[1:]))"
    vleo = [sys.executable, "-c", code]
    subprocess.run([*vleo, "mesh", "--reference", "--n-around", "16", "--out", str(tmp_path / "ref.stl")],
                   check=True, capture_output=True, env=env)
    res = subprocess.run([*vleo, "dsmc", str(tmp_path / "ref.stl"), "--alpha-t", "1", "--g", "1", "--particles",
                          "500", "--seed", "3", "--batches", "2", "--out", str(tmp_path / "r.json")],
                         capture_output=True, text=True, env=env, timeout=600)
    assert res.returncode == 0, res.stderr
    notices = [line for line in res.stderr.splitlines() if "compiling" in line]
    assert len(notices) == 1 and str(tmp_path / "cache") in notices[0]
    assert list((tmp_path / "cache").rglob("trace.trace_chunk-*.nbi"))
    # the run compiled every entry point the detector reads: the next process finds them warm
    again = subprocess.run([sys.executable, "-c", _NOTICE], capture_output=True, text=True, env=env, timeout=120)
    assert again.returncode == 0 and again.stdout.strip() == "False" and again.stderr == "", again.stderr


def test_cold_aero_prints_one_notice_then_none(tmp_path):
    """`vleo aero` (Maxwell wall) on an empty NUMBA_CACHE_DIR: one notice, then it compiles its kernel (a few
    seconds); a second run in the same cache prints none."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(ROOT / "src"))
    code = "import sys\nfrom vleo.cli import main\nsys.exit(main(sys.argv[1:]))"
    vleo = [sys.executable, "-c", code]
    subprocess.run([*vleo, "mesh", "--reference", "--n-around", "16", "--out", str(tmp_path / "ref.stl")],
                   check=True, capture_output=True, env=env)
    notices = []
    for i in range(2):
        res = subprocess.run([*vleo, "aero", str(tmp_path / "ref.stl"), "--alpha-t", "1", "--g", "1", "--out",
                              str(tmp_path / f"db{i}.csv")], capture_output=True, text=True, env=env, timeout=300)
        assert res.returncode == 0, res.stderr
        notices.append([line for line in res.stderr.splitlines() if "compiling" in line])
    assert len(notices[0]) == 1 and notices[0][0].startswith("vleo aero: compiling the panel model's kernel")
    assert notices[1] == []


def test_large_mesh_entry_points_extend_the_plain_ones():
    """The large meshes' check reads every plain entry point and the four first-flight kernels (a dict merge
    that dropped trace_chunk would let a cold large-mesh run pass as warm)."""
    from vleo.first_run import DSMC_LARGE_MESH_ENTRY_POINTS

    plain = {(m, n) for m, names in DSMC_ENTRY_POINTS.items() for n in names}
    large = {(m, n) for m, names in DSMC_LARGE_MESH_ENTRY_POINTS.items() for n in names}
    assert plain < large and len(large - plain) == 4
    assert all(callable(k) for k in entry_points(DSMC_LARGE_MESH_ENTRY_POINTS))


def test_compile_help(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["compile", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "usage: vleo compile" in out and "--threads" in out
