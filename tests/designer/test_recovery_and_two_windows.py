"""The designer starts whatever the recovery folder holds (a malformed file is reported once
and set aside), keeps recovery copies private, and notices a file saved by another window."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from fsc.designer.recovery import RecoveryStore

DATA = Path(__file__).parent / "data"

MALFORMED = {
    "saved_at_text": {"original": None, "pid": 999999999, "saved_at": "yesterday"},
    "huge_pid": {"original": None, "pid": 10**30, "saved_at": 1.0},
    "original_number": {"original": 123, "pid": 999999999, "saved_at": 1.0},
    "a_list": [1, 2, 3],
    "not_json": "{ cut short",
    "deep": "[" * 100_000,
}


@pytest.mark.parametrize("kind", sorted(MALFORMED))
def test_a_malformed_recovery_file_is_reported_once_and_set_aside(
        make_window, recovery_dir, kind):
    recovery_dir.mkdir()
    content = MALFORMED[kind]
    (recovery_dir / "999999999-1-1.json").write_text(
        content if isinstance(content, str) else json.dumps(content), encoding="utf-8")
    (recovery_dir / "999999999-1-1.fsc").write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    window = make_window()
    messages: list[str] = []
    window.show_message = messages.append
    assert window.offer_recovery() == []  # started, nothing offered, no crash
    assert len([m for m in messages if "could not be read" in m]) == 1
    assert sorted(p.name for p in recovery_dir.iterdir()) == [
        "999999999-1-1.fsc.bad", "999999999-1-1.json.bad"]
    messages.clear()
    assert window.offer_recovery() == []
    assert not messages  # once: the file is set aside


def test_recovery_copies_are_private(tmp_path):
    folder = tmp_path / "recovery"
    folder.mkdir(mode=0o755)
    os.chmod(folder, 0o755)
    store = RecoveryStore(folder)
    store.write("1-1-1", b"<scxml/>", None)
    assert stat.S_IMODE(folder.stat().st_mode) == 0o700
    for path in folder.iterdir():
        assert stat.S_IMODE(path.stat().st_mode) == 0o600, path.name


def _edit(window, name: str) -> None:
    window.document.add_state(400.0, 400.0)
    window.document.rename(window.document.machine.states[-1].id, name)


def test_a_file_saved_by_another_window_is_not_overwritten_silently(make_window, tmp_path):
    design = tmp_path / "d.fsc"
    design.write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    first, second = make_window(design), make_window(design)
    _edit(first, "FromFirst")
    assert first.save()
    _edit(second, "FromSecond")
    asked: list[Path] = []
    second.ask_overwrite_changed = lambda path: asked.append(path) or False
    assert not second.save()
    assert asked == [design]
    assert b"FromFirst" in design.read_bytes() and b"FromSecond" not in design.read_bytes()
    second.ask_overwrite_changed = lambda path: True  # the user says replace it
    assert second.save()
    assert b"FromSecond" in design.read_bytes()
    asked.clear()
    _edit(second, "Again")
    second.ask_overwrite_changed = lambda path: asked.append(path) or False
    assert second.save() and asked == []  # its own last save: no question


@pytest.mark.parametrize("suffix", [".png", ".svg", ".pdf"])
def test_an_image_export_never_writes_through_a_link(make_window, tmp_path, suffix):
    design = tmp_path / "d.fsc"
    design.write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    window = make_window(design)
    victim = tmp_path / "victim"
    victim.write_bytes(b"precious")
    out = tmp_path / f"picture{suffix}"
    out.symlink_to(victim)
    assert window.export_image(out)
    assert victim.read_bytes() == b"precious"
    assert not out.is_symlink() and out.stat().st_size > 100
