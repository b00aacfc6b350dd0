"""Documents as a user meets them: a design built with the mouse and saved equals a file
written by hand; reopening shows the same diagram; title and modified mark; the prompt before
closing unsaved work; atomic save; recent files and window layout; crash recovery."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QMessageBox

from fsc.designer.document import Document
from fsc.designer.mainwindow import MainWindow
from fsc.designer.recovery import RecoveryStore
from fsc.designer.toolbox import tool_mime_data
from helpers.designer_ui import double_click, drag, send_drop, state_centre, state_edge

DATA = Path(__file__).parent / "data"
REPO = Path(__file__).resolve().parents[2]


def rename_inline(window, state_or_transition: str, new_id: str) -> None:
    scene = window.scene
    if state_or_transition in scene.state_items:
        item = scene.state_items[state_or_transition]
        p = item.mapRectToScene(item.title_rect()).center()
    else:
        p = scene.transition_items[state_or_transition].label_rect().center()
    double_click(window, p.x(), p.y())
    QTest.keyClicks(window.view.viewport(), new_id)
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Return)


def type_condition(text: str):
    """An exec_dialog for the Code Editor: select all, type ``text``, OK."""
    def run(dialog) -> bool:
        dialog.editor.selectAll()
        QTest.keyClicks(dialog.editor, text)
        return True
    return run


def pick_action(action_id: str):
    """An exec_dialog for the Action Selector: filter for the action and press Enter."""
    def run(dialog) -> bool:
        QTest.keyClicks(dialog.filter_edit, action_id)
        QTest.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
        return True
    return run


def open_condition(window, tid: str, text: str) -> None:
    window.exec_dialog = type_condition(text)
    p = window.scene.transition_items[tid].path().pointAtPercent(0.15)
    double_click(window, p.x(), p.y())


def open_actions(window, sid: str, action_id: str) -> None:
    window.exec_dialog = pick_action(action_id)
    r = window.scene.state_rect(sid)
    double_click(window, r.center().x(), r.bottom() - 12)  # on the action list


def build_striker(window) -> None:
    doc = window.document
    doc.set_machine_name("Striker")  # the property browser's part, tested with it
    doc.set_platform("soccer")
    names = [("SearchBallState", (100, 100)), ("GoToBallState", (400, 100)),
             ("KickState", (400, 300))]
    for name, (x, y) in names:
        send_drop(window, x + 3, y - 2, tool_mime_data("state"))
        rename_inline(window, doc.selected_ids()[0], name)
    edges = [("SearchBallState", "GoToBallState", "BallKnownT", "robot.ballknown"),
             ("GoToBallState", "KickState", "CloseEnoughT", "robot.ball.distance < 0.3"),
             ("KickState", "SearchBallState", "BallUnknownT", "!robot.ballknown")]
    for source, target, tid, cond in edges:
        drag(window, state_edge(window, source), state_centre(window, target))
        rename_inline(window, doc.selected_ids()[0], tid)
        open_condition(window, tid, cond)
    for sid, action in [("SearchBallState", "SearchObject"), ("GoToBallState", "GoToPose"),
                        ("KickState", "Kick")]:
        open_actions(window, sid, action)


def test_design_built_with_the_mouse_saves_as_the_file_written_by_hand(make_window, tmp_path):
    window = make_window()
    build_striker(window)
    doc = window.document
    assert window.isWindowModified()
    out = tmp_path / "striker.fsc"
    assert window.save_as(out)
    assert out.read_bytes() == (DATA / "built_by_hand.fsc").read_bytes()
    assert not window.isWindowModified()
    assert window.windowTitle() == "striker.fsc[*] — FSC Designer"
    # every step was undoable: undo all of it, then redo all of it
    n = doc.undo_stack.count()
    assert n >= 17
    while doc.undo_stack.canUndo():
        window.actions["undo"].trigger()
    assert doc.machine.states == [] and window.scene.state_items == {}
    while doc.undo_stack.canRedo():
        window.actions["redo"].trigger()
    assert window.document.machine == Document.open(out).machine
    assert not window.isWindowModified()


def diagram(window) -> dict:
    scene = window.scene
    boxes = {i: scene.state_rect(i).getRect() for i in scene.state_items}
    arrows = {i: (item._label, item.path().boundingRect().getRect())
              for i, item in scene.transition_items.items()}
    return {"boxes": boxes, "arrows": arrows}


def test_reopening_shows_exactly_the_same_diagram(make_window, tmp_path):
    window = make_window(DATA / "built_by_hand.fsc")
    window.document.add_state(700, 300, state_id="Box")
    window.document.add_state(700, 340, parent_id="Box", state_id="Inner")
    window.document.add_transition("Inner", "KickState")
    window.document.add_transition("KickState", "Inner")
    window.document.add_transition("KickState", None)
    out = tmp_path / "again.fsc"
    assert window.save_as(out)
    again = make_window(out)
    assert diagram(again) == diagram(window)
    assert again.document.machine == window.document.machine


def test_title_shows_the_file_and_a_modified_mark(striker_window):
    w = striker_window
    assert w.windowTitle() == "striker.fsc[*] — FSC Designer"
    assert not w.isWindowModified()
    w.document.move_states({"KickState": (820, 460)})
    assert w.isWindowModified()
    w.actions["undo"].trigger()
    assert not w.isWindowModified()


def test_closing_unsaved_work_asks_and_cancel_keeps_the_window(striker_window, tmp_path):
    w = striker_window
    w.document.rename("KickState", "Kick2")
    asked = []
    w.ask_save_changes = lambda: asked.append(1) or QMessageBox.StandardButton.Cancel
    assert not w.close()
    assert asked and w.isVisible()
    assert not w.new_file() and w.document.kind_of("Kick2") == "state"
    # Save: written where it came from, then closed
    copy = tmp_path / "mine.fsc"
    copy.write_bytes((REPO / "examples" / "striker.fsc").read_bytes())
    assert w.open_file(copy) is False  # still cancelled: nothing replaced
    w.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
    assert w.open_file(copy)
    w.document.rename("KickState", "Kick3")
    w.ask_save_changes = lambda: QMessageBox.StandardButton.Save
    assert w.close()
    assert 'id="Kick3"' in copy.read_text()


def test_a_failed_save_keeps_the_file_and_the_modified_mark(make_window, tmp_path, monkeypatch):
    target = tmp_path / "keep.fsc"
    target.write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    w = make_window(target)
    w.document.rename("KickState", "Changed")

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", full_disk)
    monkeypatch.setattr(os, "rename", full_disk)
    assert not w.save()
    assert w.errors and "No space left" in w.errors[-1]
    assert target.read_bytes() == (DATA / "built_by_hand.fsc").read_bytes()
    assert w.isWindowModified()
    assert [p.name for p in tmp_path.iterdir() if p.suffix != ".ini"] == ["keep.fsc"]


def test_recent_files_and_window_layout_are_remembered(make_window, settings, tmp_path):
    first = make_window(DATA / "built_by_hand.fsc")
    first.docks["problems"].hide()
    first.resize(760, 560)  # within the offscreen screen (800 x 600); docks may need more
    size = (first.width(), first.height())
    assert size != (1200, 800)
    first.close()
    second = make_window(size=None)
    recent = [a.data() for a in second.recent_menu.actions() if a.data()]
    assert recent == [str((DATA / "built_by_hand.fsc").resolve())]
    assert second.docks["problems"].isHidden()
    assert (second.width(), second.height()) == size
    # choosing the recent file opens it
    next(a for a in second.recent_menu.actions() if a.data()).trigger()
    assert second.document.path == (DATA / "built_by_hand.fsc").resolve()


CRASHING_EDITOR = """
import os, sys
from pathlib import Path
from PySide6.QtCore import QCoreApplication
app = QCoreApplication([])
from fsc.designer.document import Document
from fsc.designer.mainwindow import MainWindow
from fsc.designer.recovery import Autosaver, RecoveryStore
doc = Document.open(Path(sys.argv[1]))
saver = Autosaver(RecoveryStore(Path(sys.argv[2])), interval_ms=50)
saver.set_document(doc)
doc.rename("KickState", "KickHard")
doc.add_state(900, 900, state_id="Celebrate")
doc.add_transition("KickHard", "Celebrate", "robot.ballknown")
for _ in range(40):          # let the autosave timer fire
    app.processEvents()
    if list(Path(sys.argv[2]).glob("*.fsc")):
        break
    import time; time.sleep(0.05)
os._exit(9)                  # crash: no clean-up, the recovery copy stays behind
"""


def test_after_a_crash_the_next_start_offers_to_restore(make_window, recovery_dir, tmp_path):
    design = tmp_path / "striker.fsc"
    design.write_bytes((REPO / "examples" / "striker.fsc").read_bytes())
    proc = subprocess.run([sys.executable, "-c", CRASHING_EDITOR, str(design),
                           str(recovery_dir)], env={**os.environ, "QT_QPA_PLATFORM": "offscreen"},
                          capture_output=True, timeout=60)
    assert proc.returncode == 9, proc.stderr.decode()
    assert design.read_bytes() == (REPO / "examples" / "striker.fsc").read_bytes()
    pending = RecoveryStore(recovery_dir).pending()
    assert len(pending) == 1 and pending[0].original == design

    window = make_window()
    offered = []
    window.ask_restore = lambda r, *_: offered.append(r) or QMessageBox.StandardButton.Yes
    assert window.offer_recovery()
    assert offered[0].describe().startswith(str(design))
    doc = window.document
    assert doc.kind_of("KickHard") == "state" and doc.kind_of("Celebrate") == "state"
    assert doc.path == design and window.isWindowModified()
    assert "KickHard" in window.scene.state_items
    # the copy stays until the user saves; then it goes
    assert list(recovery_dir.glob("*.fsc"))
    assert window.save()
    assert list(recovery_dir.glob("*.fsc")) == []
    assert 'id="KickHard"' in design.read_text()
    assert RecoveryStore(recovery_dir).pending() == []


def test_declining_keeps_the_copy_and_discard_deletes_it(make_window, recovery_dir):
    store = RecoveryStore(recovery_dir)
    store.write("99999999-1-1", (DATA / "built_by_hand.fsc").read_bytes(), None)
    meta = recovery_dir / "99999999-1-1.json"
    meta.write_text(meta.read_text().replace(f'"pid": {os.getpid()}', '"pid": 999999999'))
    window = make_window()
    assert not window.offer_recovery()  # the fixture answers No
    assert len(store.pending()) == 1
    window.ask_restore = lambda r, *_: QMessageBox.StandardButton.Discard
    assert not window.offer_recovery()
    assert store.pending() == []


def left_by_a_crash(store: RecoveryStore, key: str, data: bytes, original: Path | None,
                    saved_at: float) -> None:
    """A recovery copy as a designer that died (a process id no one has) left it."""
    store.write(key, data, original)
    meta = store.directory / f"{key}.json"
    fields = json.loads(meta.read_text())
    fields.update(pid=999999999, saved_at=saved_at)
    meta.write_text(json.dumps(fields))


def answer_message_box(button: QMessageBox.StandardButton, seen: list[str]) -> None:
    """Answer the next modal message box with ``button`` (recording its title and text)."""
    def poke() -> None:
        box = QApplication.activeModalWidget()
        if isinstance(box, QMessageBox):
            seen.append(f"{box.windowTitle()}\n{box.text()}")
            box.button(button).click()
        else:
            QTimer.singleShot(10, poke)
    QTimer.singleShot(0, poke)


def test_start_opens_the_command_line_file_and_asks_per_copy_by_name_and_time(
        make_window, recovery_dir, tmp_path, qtbot):
    design = tmp_path / "striker.fsc"
    design.write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    other = tmp_path / "goalie.fsc"
    other.write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    store = RecoveryStore(recovery_dir)
    edited = (DATA / "built_by_hand.fsc").read_bytes().replace(b'"KickState"', b'"KickHard"')
    left_by_a_crash(store, "99999999-1-1", edited, other, time.time() - 60)
    left_by_a_crash(store, "99999999-1-2", edited, None, time.time() - 3600)
    window = make_window()
    asked = []

    def ask(recovery, number, total):
        asked.append((recovery.name(), number, total, window.windowTitle()))
        return (QMessageBox.StandardButton.Yes if recovery.original == other
                else QMessageBox.StandardButton.No)

    window.ask_restore = ask
    others = window.start(design)
    # asked over the command line's file (not an empty untitled design), once per copy
    assert asked == [("goalie.fsc", 1, 2, "striker.fsc[*] — FSC Designer"),
                     ("an unsaved design", 2, 2, "striker.fsc[*] — FSC Designer")]
    # the file asked for stays open here; the restored copy has a window of its own
    assert window.document.path == design and not window.document.is_modified()
    assert len(others) == 1
    restored = others[0]
    qtbot.addWidget(restored)
    restored.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
    assert restored.isVisible() and restored.document.path == other
    assert restored.document.is_modified() and "KickHard" in restored.scene.state_items
    assert [r.original for r in store.pending()] == [None]  # "No" kept that copy

    # the real question names the file, its folder and when it was saved
    seen: list[str] = []
    answer_message_box(QMessageBox.StandardButton.No, seen)
    pending = store.pending()[0]
    assert MainWindow.ask_restore(window, pending, 2, 3) == QMessageBox.StandardButton.No
    assert "copy (2 of 3) of an unsaved design" in seen[0]
    assert f"autosaved {time.strftime('%Y-%m-%d %H:%M', time.localtime(pending.saved_at))}" \
        in seen[0]
    left_by_a_crash(store, "99999999-1-3", edited, other, time.time())
    seen.clear()
    answer_message_box(QMessageBox.StandardButton.No, seen)
    goalie = next(r for r in store.pending() if r.original == other)
    MainWindow.ask_restore(window, goalie)
    assert seen[0].startswith("Restore goalie.fsc?")
    assert f"of goalie.fsc\nin {tmp_path}\n" in seen[0]


def test_a_copy_of_the_command_line_file_is_restored_in_its_place(make_window, recovery_dir,
                                                                   tmp_path):
    design = tmp_path / "striker.fsc"
    design.write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    edited = (DATA / "built_by_hand.fsc").read_bytes().replace(b'"KickState"', b'"KickHard"')
    left_by_a_crash(RecoveryStore(recovery_dir), "99999999-1-1", edited, design, time.time())
    window = make_window()
    window.ask_restore = lambda r, *_: QMessageBox.StandardButton.Yes
    assert window.start(design) == []  # no second window: the copy replaces the file here
    assert window.document.path == design and window.document.is_modified()
    assert "KickHard" in window.scene.state_items and "KickState" not in window.scene.state_items
    assert window.windowTitle() == "striker.fsc[*] — FSC Designer" and window.isWindowModified()


def test_problems_of_a_restored_copy_do_not_point_into_the_recovery_file(make_window,
                                                                         recovery_dir, tmp_path):
    design = tmp_path / "striker.fsc"
    design.write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    # the copy has the problem on another line than the file would (lines added above it)
    edited = (DATA / "built_by_hand.fsc").read_bytes().replace(
        b'cond="robot.ballknown"', b'cond="robot.nosuchfield"').replace(
        b'<state id="SearchBallState"', b'\n\n\n<state id="SearchBallState"')
    store = RecoveryStore(recovery_dir)
    left_by_a_crash(store, "99999999-1-1", edited, design, time.time())
    copy = store.pending()[0].design
    window = make_window()
    window.ask_restore = lambda r, *_: QMessageBox.StandardButton.Yes
    assert window.offer_recovery() == [window]
    problems = [d for d in window.document.diagnostics() if d.element == "BallKnownT"]
    assert problems and "nosuchfield" in problems[0].message
    assert all(d.file != str(copy) for d in window.document.diagnostics())
    assert all(d.line is None for d in problems)
    panel = window.panels["problems"]
    panel.refresh()
    rows = [[panel.model.index(r, c).data() for c in range(4)]
            for r in range(panel.model.rowCount())]
    row = next(r for r in rows if r[1] == "BallKnownT")
    assert row[2] == "" and "nosuchfield" in row[3]  # no line of the recovery copy


def test_autosave_writes_only_unsaved_work_and_a_save_removes_it(make_window, recovery_dir,
                                                                 tmp_path):
    target = tmp_path / "d.fsc"
    target.write_bytes((DATA / "built_by_hand.fsc").read_bytes())
    w = make_window(target)
    assert w.autosaver.autosave() is None  # nothing unsaved
    w.document.rename("KickState", "K")
    copy = w.autosaver.autosave()
    assert copy is not None and b'id="K"' in copy.read_bytes()
    assert RecoveryStore(recovery_dir).pending() == []  # our own process is alive
    assert w.save()
    assert not copy.exists()


@pytest.mark.parametrize("env_change", [{"DISPLAY": None, "WAYLAND_DISPLAY": None,
                                         "QT_QPA_PLATFORM": None}])
def test_fsc_designer_without_a_display_says_so(env_change):
    env = {k: v for k, v in os.environ.items() if k not in env_change}
    proc = subprocess.run([sys.executable, "-m", "fsc.cli.main", "designer"], env=env,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "no display available" in proc.stderr
    assert "Traceback" not in proc.stderr and "Aborted" not in proc.stderr


def test_fsc_designer_screenshot_renders_offscreen(tmp_path):
    from PySide6.QtGui import QImage

    out = tmp_path / "shot.png"
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    env["DISPLAY"] = ":97"  # no X server there: a screenshot must not need one
    env["FSC_DESIGNER_RECOVERY_DIR"] = str(tmp_path / "rec")
    env["XDG_CONFIG_HOME"] = str(tmp_path / "config")
    proc = subprocess.run([sys.executable, "-m", "fsc.cli.main", "designer",
                           str(REPO / "examples" / "striker.fsc"), "--screenshot", str(out)],
                          env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    image = QImage(str(out))
    assert image.width() >= 1000 and image.height() >= 600
    # a broken design is reported on the terminal with exit 2
    bad = tmp_path / "bad.fsc"
    bad.write_text("this is not XML")
    proc = subprocess.run([sys.executable, "-m", "fsc.cli.main", "designer", str(bad),
                           "--screenshot", str(tmp_path / "x.png")],
                          env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "bad.fsc" in proc.stderr
