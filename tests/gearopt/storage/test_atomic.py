"""``gearopt.storage.atomic``: a target appears only whole, a failed write leaves the old file
and no temporary behind, run folders are never reused."""

from __future__ import annotations

import os
import re
import time

import pytest

from gearopt.storage.atomic import atomic_path, new_run_dir, write_text


def _leftovers(folder, name):
    return [p.name for p in folder.iterdir() if p.name.startswith(f".{name}.")]


def test_target_appears_only_when_the_context_ends(tmp_path):
    target = tmp_path / "sub" / "result.txt"            # the parent is created
    with atomic_path(target) as tmp:
        assert tmp.parent == target.parent and tmp != target
        tmp.write_text("half")
        assert not target.exists()                       # nothing visible mid-write
        tmp.write_text("whole")
    assert target.read_text() == "whole"
    assert _leftovers(target.parent, "result.txt") == []


def test_replacing_keeps_the_old_file_until_the_end(tmp_path):
    target = tmp_path / "a.txt"
    write_text(target, "old")
    with atomic_path(target) as tmp:
        tmp.write_text("new")
        assert target.read_text() == "old"
    assert target.read_text() == "new"


def test_an_exception_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "a.txt"
    write_text(target, "old")
    with pytest.raises(RuntimeError, match="boom"):
        with atomic_path(target) as tmp:
            tmp.write_text("partial")
            raise RuntimeError("boom")
    assert target.read_text() == "old"
    assert _leftovers(tmp_path, "a.txt") == []
    with pytest.raises(RuntimeError):                    # also when nothing existed before
        with atomic_path(tmp_path / "b.txt"):
            raise RuntimeError
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_write_text_is_utf8_and_honours_the_umask(tmp_path):
    path = write_text(tmp_path / "u.txt", "Δp = 20 bar\n")
    assert path == tmp_path / "u.txt"
    assert path.read_bytes() == "Δp = 20 bar\n".encode("utf-8")
    umask = os.umask(0o022)
    try:
        p2 = write_text(tmp_path / "v.txt", "x")
    finally:
        os.umask(umask)
    assert p2.stat().st_mode & 0o777 == 0o644            # not mkstemp's 0600


def test_new_run_dir_never_reuses_a_folder(tmp_path):
    first = new_run_dir(tmp_path / "runs", "camp")
    second = new_run_dir(tmp_path / "runs", "camp")
    assert first != second and first.is_dir() and second.is_dir()
    assert re.fullmatch(r"camp-\d{8}-\d{6}(-\d+)?", first.name)


def test_new_run_dir_counts_up_within_one_second(tmp_path, monkeypatch):
    monkeypatch.setattr(time, "strftime", lambda fmt, *a: "20240102-030405")
    names = [new_run_dir(tmp_path, "r").name for _ in range(3)]
    assert names == ["r-20240102-030405", "r-20240102-030405-1", "r-20240102-030405-2"]
    (tmp_path / "q-20240102-030405").write_text("a file, not a folder")
    assert new_run_dir(tmp_path, "q").name == "q-20240102-030405-1"
