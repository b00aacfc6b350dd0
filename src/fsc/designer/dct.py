"""Design, code, test in one window: wires Generate, Build, Run and Auto layout into the
main window.

:func:`install` adds the Build panel and the Run panel as docks, connects the window's Design
actions (Generate Ctrl+G, Build Ctrl+B, Run F5) through ``register_design_hook`` and adds Step
(F10), Pause (F6), Reset (Shift+F5), Toggle Breakpoint (F9) and Auto Layout (Ctrl+Shift+L) to
the Design menu and the toolbar. A clicked build error selects its state or transition and
opens the Code Editor with the cursor at the error.

Generate and Build work on the design file (the generated C++ points its ``#line`` directives
into it), so an unsaved design is saved first, as an IDE saves before it builds.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QKeySequence, QTextCursor
from PySide6.QtWidgets import QDialog, QToolBar

from fsc.designer.build_panel import BUILD, GENERATE, BuildPanel, condition_offset
from fsc.designer.run_panel import RunPanel
from fsc.errors import ModelError


def install(window) -> None:
    """Add the design-code-test tools to a :class:`~fsc.designer.mainwindow.MainWindow`."""
    Area = Qt.DockWidgetArea
    build_panel = BuildPanel()
    run_panel = RunPanel(window.document, window.scene)
    window.panels["build"] = build_panel
    window.panels["run"] = run_panel
    build_dock = window._dock("build", "Build", build_panel, Area.BottomDockWidgetArea)
    run_dock = window._dock("run", "Run", run_panel, Area.RightDockWidgetArea)
    problems = window.docks.get("problems")
    if problems is not None:
        window.tabifyDockWidget(problems, build_dock)
        problems.raise_()
    properties = window.docks.get("property_browser")
    if properties is not None:
        window.tabifyDockWidget(properties, run_dock)
        properties.raise_()

    def show(dock) -> None:
        dock.show()
        dock.raise_()

    def start(kind: str) -> None:
        if build_panel.running:
            window.show_message("A build is running: wait for it or Cancel it")
            return
        design = design_file(window)
        if design is None:
            return
        show(build_dock)
        build_panel.start(kind, design)

    def run() -> None:
        show(run_dock)
        run_panel.run()

    window.register_design_hook("generate", lambda w: start(GENERATE))
    window.register_design_hook("build", lambda w: start(BUILD))
    window.register_design_hook("run", lambda w: run())
    build_panel.finished.connect(lambda result: window.show_message(result.summary))
    build_panel.diagnosticActivated.connect(
        lambda d: open_diagnostic(window, d, build_panel.result.machine
                                  if build_panel.result is not None else None))

    def show_and_step() -> None:
        show(run_dock)
        run_panel.step()

    acts = window.actions
    new_actions = [
        ("step", "S&tep", show_and_step, "F10",
         "Run one planner step"),
        ("pause", "&Pause", run_panel.pause, "F6", "Pause the run"),
        ("reset", "R&eset Run", run_panel.reset, "Shift+F5",
         "Back to the initial state with an empty trace"),
        ("breakpoint", "Toggle Brea&kpoint", run_panel.toggle_breakpoint_on_selection, "F9",
         "Pause when the selected state is entered or the selected transition is taken"),
        ("auto_layout", "&Auto Layout", lambda: auto_layout(window), "Ctrl+Shift+L",
         "Lay the states out automatically (one undo step)"),
    ]
    for key, text, slot, shortcut, tip in new_actions:
        action = QAction(text, window)
        action.setShortcut(QKeySequence(shortcut))
        action.setStatusTip(tip)
        action.triggered.connect(lambda checked=False, s=slot: s())
        acts[key] = action
    menu = _design_menu(window)
    if menu is not None:
        menu.addActions([acts["step"], acts["pause"], acts["reset"], acts["breakpoint"]])
        menu.addSeparator()
        menu.addAction(acts["auto_layout"])
    else:
        window.addActions([acts[k] for k, *_ in new_actions])
    toolbar = window.findChild(QToolBar, "mainToolbar")
    if toolbar is not None:
        toolbar.addSeparator()
        toolbar.addActions([acts["generate"], acts["build"], acts["run"], acts["step"],
                            acts["pause"], acts["reset"]])


def _design_menu(window):
    for action in window.menuBar().actions():
        if action.text().replace("&", "") == "Design" and action.menu() is not None:
            return action.menu()
    return None


def design_file(window) -> Path | None:
    """The design's file, saved now if it has unsaved changes (None: the user declined)."""
    document = window.document
    if document.path is None or document.is_modified():
        if not window.save():
            return None
        window.show_message(f"Saved {document.path} before building")
    return document.path


def open_diagnostic(window, diagnostic, built_machine=None) -> None:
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


def open_condition_at(window, transition_id: str, offset: int | None) -> None:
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


def auto_layout(window) -> bool:
    """Apply :func:`fsc.layout.auto_layout` through the document as one undo step; returns
    whether anything moved."""
    from fsc.layout import auto_layout as compute

    document = window.document
    machine = document.machine
    boxes = compute(machine)
    # outermost first (document order): moving a composite moves its children, which are
    # then put where the layout wants them
    positions = {s.id: (boxes[s.id].x, boxes[s.id].y) for s in machine.all_states()
                 if s.id in boxes}
    sizes = {s.id: (boxes[s.id].w, boxes[s.id].h) for s in machine.all_states()
             if s.is_composite and s.id in boxes}
    same = all((s.x, s.y) == positions.get(s.id, (s.x, s.y)) for s in machine.all_states()) \
        and all((s.w, s.h) == sizes[s.id] for s in machine.all_states() if s.id in sizes)
    if same:
        window.show_message("The layout is already the automatic one")
        return False
    stack = document.undo_stack
    stack.beginMacro("Auto layout")
    try:
        document.move_states(positions)
        for state_id, (w, h) in sizes.items():
            document.resize_state(state_id, w, h)
    finally:
        stack.endMacro()
    window.view.fit()
    window.show_message(f"Laid out {len(positions)} states (Undo puts them back)")
    return True
