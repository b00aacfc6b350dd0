"""Atomic writes: the old file survives every failure, no temporary file is left behind."""

import os

import pytest

from fsc.io.atomic import atomic_write


def test_replaces_content_and_keeps_permissions(tmp_path):
    path = tmp_path / "d.fsc"
    path.write_bytes(b"old")
    os.chmod(path, 0o640)
    atomic_write(path, b"new")
    assert path.read_bytes() == b"new"
    assert path.stat().st_mode & 0o777 == 0o640
    assert os.listdir(tmp_path) == ["d.fsc"]


def test_new_file_gets_the_umask_default(tmp_path):
    path = tmp_path / "n.fsc"
    atomic_write(path, b"x")
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask


def test_failed_rename_leaves_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "folder.fsc"
    target.mkdir()  # renaming a file over a folder fails
    with pytest.raises(OSError):
        atomic_write(target, b"data")
    assert target.is_dir() and os.listdir(tmp_path) == ["folder.fsc"]


def test_missing_folder_is_an_oserror(tmp_path):
    with pytest.raises(FileNotFoundError):
        atomic_write(tmp_path / "no" / "d.fsc", b"x")


def test_interrupted_write_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "d.fsc"
    path.write_bytes(b"old")

    def crash(*args):
        raise KeyboardInterrupt  # even an interrupt mid-save leaves the old file

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(KeyboardInterrupt):
        atomic_write(path, b"new")
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["d.fsc"]
