"""The Design menu: Check, Generate, Build, Run, Step, Pause, Reset, Toggle Breakpoint and
Auto Layout, as actions the window creates by id from :data:`DESIGN_ACTIONS`.

Generate and Build work on the design file (the generated C++ points its ``#line`` directives
into it), so an unsaved design is saved first, as an IDE saves before it builds. A clicked
build error selects its state or transition and opens the Code Editor with the cursor at the
error (:func:`open_diagnostic`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, cast

from PySide6.QtGui import QTextCursor
from PySide6.QtWidgets import QDialog

from fsc.designer.build_panel import BUILD, GENERATE, condition_offset
from fsc.errors import ModelError

if TYPE_CHECKING:
    from fsc.designer.build_panel import BuildPanel
    from fsc.designer.mainwindow import MainWindow
    from fsc.designer.run_panel import RunPanel


@dataclass(frozen=True)
class ActionSpec:
    key: str
    text: str
    shortcut: str
    tip: str
    slot: Callable[[MainWindow], object]


def build_panel(window: MainWindow) -> BuildPanel:
    return cast("BuildPanel", window.panels["build"])


def run_panel(window: MainWindow) -> RunPanel:
    return cast("RunPanel", window.panels["run"])


def show_panel(window: MainWindow, key: str) -> None:
    dock = window.docks[key]
    dock.show()
    dock.raise_()


def start_job(window: MainWindow, kind: str) -> None:
    """Generate or Build (``kind``) the saved design in the Build panel."""
    panel = build_panel(window)
    if panel.running:
        window.show_message("A build is running: wait for it or Cancel it")
        return
    design = design_file(window)
    if design is None:
        return
    show_panel(window, "build")
    panel.start(kind, design)


def run(window: MainWindow) -> None:
    show_panel(window, "run")
    run_panel(window).run()


def step(window: MainWindow) -> None:
    show_panel(window, "run")
    run_panel(window).step()


DESIGN_ACTIONS: tuple[ActionSpec, ...] = (
    ActionSpec("check", "&Check", "F7", "Check the design and list its problems",
               lambda w: w.check()),
    ActionSpec("generate", "&Generate", "Ctrl+G", "Generate code for the design",
               lambda w: start_job(w, GENERATE)),
    ActionSpec("build", "&Build", "Ctrl+B", "Generate, then build with the platform's command",
               lambda w: start_job(w, BUILD)),
    ActionSpec("run", "&Run", "F5", "Run the design in the Run panel", run),
    ActionSpec("step", "S&tep", "F10", "Run one planner step", step),
    ActionSpec("pause", "&Pause", "F6", "Pause the run", lambda w: run_panel(w).pause()),
    ActionSpec("reset", "R&eset Run", "Shift+F5",
               "Back to the initial state with an empty trace",
               lambda w: run_panel(w).reset()),
    ActionSpec("breakpoint", "Toggle Brea&kpoint", "F9",
               "Pause when the selected state is entered or the selected transition is taken",
               lambda w: run_panel(w).toggle_breakpoint_on_selection()),
    ActionSpec("auto_layout", "&Auto Layout", "Ctrl+Shift+L",
               "Lay the states out automatically (one undo step)",
               lambda w: auto_layout(w)),
    ActionSpec("save_test", "Save Run as Te&st…", "",
               "Save the run on the timeline as a regression test beside the design",
               lambda w: _regression().save_run_as_test(w)),
    ActionSpec("run_tests", "Run &Tests", "Ctrl+T",
               "Replay the design's saved tests; a failure is marked on the timeline",
               lambda w: _regression().run_tests(w)),
    ActionSpec("compare", "Co&mpare With…", "",
               "Show what changed against another version of the design",
               lambda w: _compare().compare_with(w)),
)
DESIGN_MENU = ("check", "generate", "build", "run", "step", "pause", "reset", "breakpoint",
               None, "save_test", "run_tests", "compare", None, "auto_layout")
"""The Design menu's actions in order (None: a separator)."""
DESIGN_TOOLBAR = ("generate", "build", "run", "step", "pause", "reset")


def _regression():
    from fsc.designer import regression_tests

    return regression_tests


def _compare():
    from fsc.designer import compare_view

    return compare_view


def design_file(window: MainWindow) -> Path | None:
    """The design's file, saved now if it has unsaved changes (None: the user declined)."""
    document = window.document
    if document.path is None or document.is_modified():
        if not window.save():
            return None
        window.show_message(f"Saved {document.path} before building")
    return document.path


def open_diagnostic(window: MainWindow, diagnostic, built_machine=None) -> None:
    """Select the element a diagnostic names; for a transition, open the Code Editor with the
    cursor where the error is."""
    element = diagnostic.element
    if not element or window.document.kind_of(element) is None:
        window.show_message(diagnostic.format())
        return
    window.reveal(element)
    if window.document.kind_of(element) != "transition":
        return
    offset = condition_offset(built_machine, diagnostic)
    open_condition_at(window, element, offset)


def open_condition_at(window: MainWindow, transition_id: str, offset: int | None) -> None:
    from fsc.designer.code_editor import edit_condition

    def run_dialog(dialog) -> bool:
        if offset is not None:
            text = dialog.editor.toPlainText()
            cursor = dialog.editor.textCursor()
            # Qt counts UTF-16 code units
            cursor.setPosition(len(text[:offset].encode("utf-16-le")) // 2)
            cursor.movePosition(QTextCursor.MoveOperation.EndOfWord,
                                QTextCursor.MoveMode.KeepAnchor)
            dialog.editor.setTextCursor(cursor)
        if window.exec_dialog is not None:
            return window.exec_dialog(dialog)
        return dialog.exec() == QDialog.DialogCode.Accepted

    try:
        edit_condition(window.document, transition_id, window, exec_dialog=run_dialog)
    except ModelError as exc:
        window.show_message(str(exc))


def auto_layout(window: MainWindow) -> bool:
    """Auto layout of the selection (one composite: its children; sibling states: those) or
    of the whole design, with progress and Cancel, as one undo step; returns whether anything
    moved (see :mod:`fsc.designer.auto_layout`)."""
    from fsc.designer import presentation
    from fsc.designer.auto_layout import lay_out

    moved = lay_out(window.document, window, message=window.show_message, scene=window.scene)
    if moved:
        presentation.route_after_layout(window)  # arrows go around the states
    if moved and not window.document.selected_ids():
        window.view.fit()
    return moved
