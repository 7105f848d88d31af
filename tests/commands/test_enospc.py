"""A full disk (ENOSPC) mid-write leaves nothing partial: vleo.io's atomic writers and the output set's stage
and commit remove what they had written, and a file that was already there keeps its old content."""
import errno
import os
from pathlib import Path

import pytest

from vleo import io, preflight


def _full_disk(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def _half_then_full(self, data, *args, **kwargs):
    with open(self, "w") as f:
        f.write(data[: len(data) // 2])
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_write_json_on_a_full_disk_leaves_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "r.json"
    io.write_json(target, {"a": 1})
    monkeypatch.setattr(Path, "write_text", _half_then_full)
    with pytest.raises(OSError) as exc:
        io.write_json(target, {"a": 2, "b": list(range(100))})
    assert exc.value.errno == errno.ENOSPC
    monkeypatch.undo()
    assert io.read_json(target) == {"a": 1}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


def test_output_set_on_a_full_disk_writes_none(tmp_path, monkeypatch):
    (tmp_path / "b.csv").write_text("old\n")
    with pytest.raises(OSError):
        with preflight.OutputSet("x", {}, {"--out": tmp_path / "a.json", "--table": tmp_path / "b.csv"}) as outs:
            io.write_json(outs.path("--out"), {"a": 1})  # the first output staged whole
            monkeypatch.setattr(Path, "write_text", _half_then_full)
            outs.path("--table").write_text("new\n" * 1000)  # the disk fills on the second
    monkeypatch.undo()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.csv"]
    assert (tmp_path / "b.csv").read_text() == "old\n"


def _two_dir_set(tmp_path):
    """--out over a previous run's file in one directory, --table new in another: two stages, committed in
    that order, so that the failure on the second finds the first already landed."""
    (tmp_path / "d1").mkdir()
    (tmp_path / "d2").mkdir()
    (tmp_path / "d1" / "a.json").write_text("{}\n")
    outs = preflight.OutputSet("x", {}, {"--out": tmp_path / "d1" / "a.json", "--table": tmp_path / "d2" / "b.csv"})
    io.write_json(outs.path("--out"), {"a": 1})
    outs.path("--table").write_text("t\n")
    return outs


def _left(tmp_path):
    return sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*"))


@pytest.mark.parametrize("hard_links", [True, False], ids=["hard-links", "no-hard-links"])
def test_output_set_commit_that_fails_takes_back_what_landed(tmp_path, monkeypatch, hard_links):
    outs = _two_dir_set(tmp_path)
    real = os.replace
    landed = []

    def replace_full_on_table(src, dst):
        if Path(dst).name == "b.csv":
            _full_disk()
        real(src, dst)
        landed.append(Path(dst).name)

    def no_link(*args, **kwargs):
        raise OSError(errno.EPERM, os.strerror(errno.EPERM))

    monkeypatch.setattr(os, "replace", replace_full_on_table)
    if not hard_links:
        monkeypatch.setattr(os, "link", no_link)
    with pytest.raises(OSError) as exc:
        outs.commit()
    monkeypatch.undo()
    assert exc.value.errno == errno.ENOSPC
    assert "a.json" in landed  # the new a.json did land before the disk filled, and was taken back
    assert _left(tmp_path) == ["d1", "d1/a.json", "d2"]
    assert (tmp_path / "d1" / "a.json").read_text() == "{}\n"


def test_output_set_commit_replaces_old_files_and_leaves_no_stage(tmp_path):
    _two_dir_set(tmp_path).commit()
    assert _left(tmp_path) == ["d1", "d1/a.json", "d2", "d2/b.csv"]
    assert io.read_json(tmp_path / "d1" / "a.json") == {"a": 1}
    assert (tmp_path / "d2" / "b.csv").read_text() == "t\n"
