"""Saved runs as regression tests, in the designer: Save Run as Test and Run Tests.

While the Run panel runs, a :class:`RunRecorder` reads the robot's fields after every step
(whatever drives them: the manual controls, recorded inputs or a simulator), so the run on
screen can be saved as a test (:mod:`fsc.regression`: the trace plus each step's inputs) into
the design's ``NAME.tests/`` folder. Run Tests replays every test there on the design as it is
now and lists the outcomes; a failed test's replay is shown on the Run panel's timeline with
its first differing step marked (red, the reason as its tooltip) and scrubbed to, so the canvas
shows the configuration where the design now behaves otherwise.
"""

from __future__ import annotations

import weakref
from pathlib import Path
from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QIdentityProxyModel, QModelIndex, QObject, QPersistentModelIndex, Qt
from PySide6.QtGui import QBrush, QColor
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QVBoxLayout,
    QWidget,
)

from fsc.regression import (
    FAILED,
    PASSED,
    InputRecorder,
    TestOutcome,
    find_tests,
    folder_of_tests,
    read_test,
    recorder_for,
    replay,
    write_test,
)
from fsc.regression.testfile import TestFileError

if TYPE_CHECKING:
    from fsc.designer.mainwindow import MainWindow
    from fsc.designer.run_panel import RunPanel
    from fsc.designer.timeline import Timeline

FAILED_STEP = QColor("#f8c9c4")
FAILED_MARK = QColor("#c62828")


class RunRecorder(QObject):
    """The inputs of every step of the Run panel's current run (see the module)."""

    def __init__(self, panel: RunPanel) -> None:
        super().__init__(panel)
        self.panel = panel
        self.inputs: InputRecorder | None = None
        panel.stepped.connect(self._stepped)

    def _stepped(self, record) -> None:
        panel = self.panel
        session = panel.session
        if session is None or session.engine is None or panel.document is None:
            return
        if len(panel.timeline.records) == 1 or self.inputs is None:  # a run starts afresh
            self.inputs = recorder_for(session.machine, session.profile)
        self.inputs.capture(session.engine.robot)

    def lines(self) -> list[dict[str, Any]] | None:
        """One input line per step on the timeline; None when the recording does not cover
        the whole run (it began before the recorder was there)."""
        records = self.panel.timeline.records
        if self.inputs is None or len(self.inputs.lines) != len(records):
            return None
        return self.inputs.lines


_recorders: weakref.WeakKeyDictionary[RunPanel, RunRecorder] = weakref.WeakKeyDictionary()


def attach(panel: RunPanel) -> RunRecorder:
    """Record the inputs of ``panel``'s runs from now on (the Run panel's factory calls it)."""
    recorder = _recorders.get(panel)
    if recorder is None:
        recorder = _recorders[panel] = RunRecorder(panel)
    return recorder


def _panel(window: MainWindow) -> RunPanel:
    from fsc.designer.design_menu import run_panel

    return run_panel(window)


def _tests_folder(window: MainWindow) -> Path | None:
    path = window.document.path
    return folder_of_tests(path) if path is not None else None


def save_run_as_test(window: MainWindow, path: str | Path | None = None) -> Path | None:
    """Save the Run panel's run as a test (asking where, in ``NAME.tests/``, when ``path`` is
    None); the file written, or None (and why, in the status bar)."""
    panel = _panel(window)
    records = panel.timeline.records
    if not records or panel.timeline.source_label != "run":
        window.show_message("Save as test: run the design first (Run or Step); the timeline "
                            "shows no run")
        return None
    lines = attach(panel).lines()
    if lines is None:
        window.show_message("Save as test: this run began before its inputs were recorded: "
                            "Reset and run again")
        return None
    if path is None:
        folder = _tests_folder(window)
        if folder is None:
            window.show_message("Save as test: save the design first (tests live beside it)")
            return None
        folder.mkdir(exist_ok=True)
        name, _ = QFileDialog.getSaveFileName(window, "Save run as test",
                                              str(folder / "run.jsonl"), "Tests (*.jsonl)")
        if not name:
            return None
        path = name
    session = panel.session
    machine = session.machine if session is not None else window.document.machine
    source = panel.source.label
    try:
        write_test(path, machine, records, lines, source=f"designer, {source}")
    except OSError as exc:
        window.show_message(f"Save as test: cannot write {path}: {exc.strerror or exc}")
        return None
    window.show_message(f"Saved {len(records)} steps as the test {Path(path).name}")
    return Path(path)


class MarkedSteps(QIdentityProxyModel):
    """The timeline's trace table with some rows marked: a colour and a tooltip each."""

    def __init__(self, source, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.setSourceModel(source)
        self.marks: dict[int, str] = {}
        # another trace (a new run, a file) replaces the marked one: its rows are not marked
        source.modelReset.connect(self._forget)

    def _forget(self) -> None:
        self.marks = {}

    def data(self, index: QModelIndex | QPersistentModelIndex,
             role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if index.isValid() and index.row() in self.marks:
            if role == Qt.ItemDataRole.BackgroundRole:
                return QBrush(FAILED_STEP)
            if role == Qt.ItemDataRole.DecorationRole and index.column() == 0:
                return FAILED_MARK  # a red square that stays visible on the selected row
            if role == Qt.ItemDataRole.ToolTipRole:
                return self.marks[index.row()]
        return super().data(index, role)


def mark_steps(timeline: Timeline, marks: dict[int, str]) -> MarkedSteps:
    """Mark rows of ``timeline``'s table (index -> why); an empty dict clears the marks."""
    proxy = timeline.table.model()
    if not isinstance(proxy, MarkedSteps):
        proxy = MarkedSteps(timeline.model, timeline.table)
        timeline.table.setModel(proxy)
    proxy.beginResetModel()
    proxy.marks = dict(marks)
    proxy.endResetModel()
    return proxy


def run_tests(window: MainWindow, paths: list[Path] | None = None) -> list[TestOutcome]:
    """Replay the design's tests (``NAME.tests/*.jsonl``, or ``paths``) on the design as it is
    now; list them in a dialog and show the first failed one on the timeline."""
    document = window.document
    if paths is None:
        if document.path is None:
            window.show_message("Run tests: save the design first (its tests live beside it)")
            return []
        paths = find_tests(document.path)
        if not paths:
            window.show_message(f"Run tests: no tests in {folder_of_tests(document.path)} "
                                "(Design ▸ Save Run as Test makes one)")
            return []
    from fsc.designer.run_panel import _runnable

    machine = _runnable(document)
    outcomes = []
    for path in paths:
        try:
            outcomes.append(replay(read_test(path), machine, document.profile,
                                   file=str(document.path) if document.path else None))
        except TestFileError as exc:
            window.show_message(f"Run tests: {exc}")
            return outcomes
    failed = [o for o in outcomes if o.status == FAILED]
    passed = sum(o.status == PASSED for o in outcomes)
    window.show_message(f"Tests: {passed} passed, {len(failed)} failed, "
                        f"{len(outcomes) - passed - len(failed)} refused")
    if failed:
        show_on_timeline(window, failed[0])
    for shown in window.findChildren(TestResultsDialog):  # one list of results at a time
        shown.close()
        shown.setParent(None)
    dialog = TestResultsDialog(outcomes, window)  # the window owns it (its Qt parent)
    dialog.outcomeChosen = lambda o: show_on_timeline(window, o)
    dialog.show()
    return outcomes


def show_on_timeline(window: MainWindow, outcome: TestOutcome) -> None:
    """A failed test's replay on the Run panel's timeline, its first difference marked."""
    from fsc.designer.design_menu import show_panel

    if outcome.status != FAILED or outcome.step is None:
        return
    panel = _panel(window)
    show_panel(window, "run")
    panel.pause()
    timeline = panel.timeline
    timeline.set_records(outcome.records, f"test {outcome.test.name}")
    mark_steps(timeline, {outcome.step: outcome.message()})
    timeline.show_step(outcome.step)
    window.show_message(f"Test {outcome.test.name} fails at {outcome.message()}")


class TestResultsDialog(QDialog):
    """The outcome of each test; a click on a failed one shows it on the timeline."""

    __test__ = False  # not a pytest test class

    def __init__(self, outcomes: list[TestOutcome], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Test results")
        self.setObjectName("testResults")
        self.outcomes = outcomes
        self.outcomeChosen = lambda outcome: None
        self.list = QListWidget()
        self.list.setObjectName("testResultList")
        colours = {PASSED: "#2e7d32", FAILED: "#c62828"}
        for o in outcomes:
            item = QListWidgetItem(f"{o.status.upper()}  {o.test.name}: {o.message()}")
            item.setForeground(QBrush(QColor(colours.get(o.status, "#8d6e00"))))
            item.setToolTip("\n".join(o.explain_lines()) or o.message())
            self.list.addItem(item)
        # a click or Enter shows an outcome (not the list taking focus and picking a row)
        self.list.itemClicked.connect(self._chosen)
        self.list.itemActivated.connect(self._chosen)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        passed = sum(o.status == PASSED for o in outcomes)
        layout.addWidget(QLabel(f"{passed} of {len(outcomes)} test(s) passed; click a failed "
                                "one to see its first differing step on the timeline."))
        layout.addWidget(self.list)
        layout.addWidget(buttons)
        self.resize(720, 320)

    def _chosen(self, item: QListWidgetItem) -> None:
        self.outcomeChosen(self.outcomes[self.list.row(item)])
