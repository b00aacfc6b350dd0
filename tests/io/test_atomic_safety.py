"""Atomic writes leave nothing behind and never write through a link."""

from __future__ import annotations

import os
import subprocess
import sys

from fsc.io.atomic import PRIVATE, atomic_open, atomic_write

KILLED_MID_WRITE = """
import os, signal, sys
from fsc.io import atomic
real_fsync = os.fsync
def die(fd):
    os.kill(os.getpid(), signal.SIGKILL)  # as a kill or a power cut would, mid-save
os.fsync = die
atomic.atomic_write(sys.argv[1], b"new" * 1000)
"""


def test_a_killed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "d.fsc"
    path.write_bytes(b"old")
    done = subprocess.run([sys.executable, "-c", KILLED_MID_WRITE, str(path)], check=False)
    assert done.returncode == -9
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["d.fsc"]


def test_a_full_disk_leaves_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "d.fsc"
    path.write_bytes(b"old")

    def full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    try:
        atomic_write(path, b"new")
    except OSError:
        pass
    assert path.read_bytes() == b"old" and os.listdir(tmp_path) == ["d.fsc"]


def test_a_link_at_the_target_is_replaced_not_followed(tmp_path):
    victim = tmp_path / "victim"
    victim.write_bytes(b"precious")
    out = tmp_path / "out"
    out.mkdir()
    (out / "trace.jsonl").symlink_to(victim)
    atomic_write(out / "trace.jsonl", b"data")
    assert victim.read_bytes() == b"precious"
    assert not (out / "trace.jsonl").is_symlink()


def test_streamed_and_private_writes(tmp_path):
    path = tmp_path / "t.jsonl"
    with atomic_open(path, mode=PRIVATE) as handle:
        handle.write(b"a\n")
        assert not path.exists()  # nothing visible until the block ends
        handle.write(b"b\n")
    assert path.read_bytes() == b"a\nb\n"
    assert path.stat().st_mode & 0o777 == 0o600


def test_a_trace_file_is_never_written_through_a_link(tmp_path):
    from fsc.trace import StepRecord, write_trace

    victim = tmp_path / "victim"
    victim.write_bytes(b"precious")
    (tmp_path / "trace.jsonl").symlink_to(victim)
    write_trace([StepRecord(0, "A", ("A",), (), None)], tmp_path / "trace.jsonl")
    assert victim.read_bytes() == b"precious"
    assert (tmp_path / "trace.jsonl").read_text(encoding="utf-8").startswith('{"step": 0')


def test_a_simulator_picture_is_never_written_through_a_link(tmp_path):
    from fsc.sim.frame import Frame
    from fsc.sim.picture import save_png

    victim = tmp_path / "victim"
    victim.write_bytes(b"precious")
    (tmp_path / "episode.png").symlink_to(victim)
    frame = Frame(half_length=32.0, half_width=24.0, field_x=28.0, field_y=20.0,
                  goal_half_width=4.0, goal_depth=2.0)
    save_png(frame, tmp_path / "episode.png", width=120)
    assert victim.read_bytes() == b"precious"
    assert (tmp_path / "episode.png").read_bytes().startswith(b"\x89PNG")
