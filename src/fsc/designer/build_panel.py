"""The Build panel: Generate and Build from the designer, without freezing the window.

:class:`BuildJob` runs in a worker thread what ``fsc generate`` / ``fsc build`` do (the same
check-and-generate step, the same build command, :class:`fsc.codegen.Build` for streaming,
cancel and mapping compiler errors back to the design) and reports each output line through a
signal, so the event loop goes on while gcc runs. :class:`BuildPanel` streams that output,
has Cancel, shows the exit status and lists the diagnostics; clicking one emits
:attr:`BuildPanel.diagnosticActivated` (the window selects the element and opens the Code
Editor at the error, see :func:`fsc.designer.design_menu.open_diagnostic`). The output is in
a fixed-width font, wrapped to the pane (Wrap lines off: one line a row, scrolled); its
error and warning lines are coloured, and a click on one of them does what a click on its
row of the list does.
"""

from __future__ import annotations

import atexit
import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

from PySide6.QtCore import QEvent, QObject, Qt, QTimer, Signal, Slot
from PySide6.QtGui import QBrush, QColor, QFontDatabase, QTextCharFormat, QTextCursor
from PySide6.QtWidgets import (
    QCheckBox,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QPlainTextEdit,
    QPushButton,
    QSplitter,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from fsc.designer.threads import start_thread
from fsc.diagnostics import Diagnostic

GENERATE, BUILD = "generate", "build"


@dataclass
class JobResult:
    kind: str
    status: str
    """``ok``, ``failed``, ``design-errors`` (nothing generated), ``cancelled``, ``timeout``,
    ``error`` (could not start)."""
    summary: str
    diagnostics: list[Diagnostic] = field(default_factory=list)
    machine: object = None
    """The design as the generator read it (its source positions match the file compiled)."""

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def run_job(kind: str, design: Path, emit: Callable[[str], None],
            cancelled: threading.Event, on_build: Callable[[object], None] | None = None
            ) -> JobResult:
    """Generate (and, for ``build``, build) ``design`` through :mod:`fsc.app.codegen`, as the
    command line does; Qt-free.
    Output lines go to ``emit`` as they come; ``on_build`` receives the running Build."""
    from fsc.app.codegen import (
        Stop,
        build_command,
        build_command_origin,
        generate,
        prepare,
        report,
    )
    from fsc.codegen import Build

    try:
        prepared = prepare(design)
        for d in prepared.warnings:
            emit(d.format())
        generated = generate(prepared)
    except Stop as stop:
        for line in stop.lines:
            emit(line)
        found, machine = ([], None) if stop.unusable else _design_errors(design)
        return JobResult(kind, "design-errors", "not generated: the design has errors",
                         found, machine)
    emit(report(generated))
    if kind == GENERATE:
        return JobResult(kind, "ok", f"generated {len(generated.written)} file(s) in "
                         f"{generated.outdir}", machine=prepared.machine)
    if cancelled.is_set():
        return JobResult(kind, "cancelled", "build cancelled", machine=prepared.machine)
    command, cwd = build_command(prepared, generated)
    if not command.strip():
        return JobResult(kind, "ok", "the target has nothing to build", machine=prepared.machine)
    emit(f"$ {command}  (in {cwd}; {build_command_origin(prepared)})")
    build = Build(command, cwd, design_path=prepared.design, machine=prepared.machine)
    if on_build is not None:
        on_build(build)
    if cancelled.is_set():
        build.cancel()
    for line in build.lines():
        emit(line)
    result = build.wait()  # the lines have all been read: the result is there at once
    return JobResult(kind, result.status, result.summary(), list(result.diagnostics),
                     prepared.machine)


def _design_errors(design: Path) -> tuple[list[Diagnostic], object]:
    """The errors that stopped generation, as diagnostics naming their elements (the lines
    printed say only where), and the design as read (for the places in its conditions)."""
    from fsc.app.design import open_design
    from fsc.errors import FscError

    try:
        opened = open_design(design)
    except FscError:
        return [], None
    return opened.refusal(), opened.design


def condition_offset(machine, diagnostic: Diagnostic) -> int | None:
    """Where in its transition's condition text a diagnostic points (0-based), if it does."""
    if machine is None or not diagnostic.element or diagnostic.line is None:
        return None
    found = machine.find_transition(diagnostic.element)
    transition = found[1] if found is not None else None
    if transition is None or transition.source is None \
            or "cond" not in transition.source.attributes:
        return None
    wanted = (diagnostic.line, diagnostic.column or transition.source.of("cond")[1])
    for offset in range(len(transition.cond) + 1):
        if transition.source.locate("cond", offset) == wanted:
            return offset
    return None


class _Work:
    """What a job's worker thread runs and all it touches: plain Python, nothing of Qt (see
    :mod:`fsc.designer.threads`)."""

    def __init__(self, kind: str, design: Path) -> None:
        self.kind = kind
        self.design = design
        self.cancelled = threading.Event()
        self.build = None
        self.queue: queue.SimpleQueue[tuple[str, object]] = queue.SimpleQueue()

    def run(self) -> None:  # the worker thread
        try:
            result = run_job(self.kind, self.design, self.emit, self.cancelled, self.set_build)
        except Exception as exc:  # reported in the panel rather than lost in a thread
            result = JobResult(self.kind, "error", f"{self.kind} failed: {exc}")
        self.queue.put(("done", result))

    def emit(self, line: str) -> None:
        self.queue.put(("line", line))

    def set_build(self, build) -> None:
        self.build = build

    def cancel(self) -> None:
        self.cancelled.set()
        build = self.build
        if build is not None:
            build.cancel()  # Build.cancel is safe from any thread


class BuildJob(QObject):
    """Runs :func:`run_job` in a worker thread (a plain Python thread, with no Qt in it,
    started by :func:`fsc.designer.threads.start_thread`).

    The worker only puts its lines and its result on a queue; a timer in the GUI thread
    drains the queue and emits :attr:`output`, :attr:`done` and :attr:`finished` there. No Qt
    signal crosses threads, and the thread holds no reference to the job."""

    output = Signal(str)
    done = Signal(object)
    finished = Signal()
    POLL_MS = 30

    def __init__(self, kind: str, design: Path, parent=None) -> None:
        super().__init__(parent)
        self.kind = kind
        self.design = design
        self.result: JobResult | None = None
        self._work = _Work(kind, design)
        self._thread: threading.Thread | None = None
        self._timer = QTimer(self)
        self._timer.setInterval(self.POLL_MS)
        self._timer.timeout.connect(self._drain)

    def start(self) -> None:
        self._thread = start_thread(self._work.run, name=f"fsc-{self.kind}")
        self._timer.start()

    def isRunning(self) -> bool:  # noqa: N802 (as QThread says it)
        return self._thread is not None and self._thread.is_alive()

    def wait(self, timeout_ms: int | None = None) -> bool:
        """Wait for the worker thread to end (at most ``timeout_ms``); whether it has."""
        if self._thread is not None:
            self._thread.join(None if timeout_ms is None else timeout_ms / 1000)
        return not self.isRunning()

    @Slot()
    def _drain(self) -> None:  # the GUI thread
        while True:
            try:
                what, value = self._work.queue.get_nowait()
            except queue.Empty:
                return
            if what == "line":
                self.output.emit(value)
            else:
                self._timer.stop()
                self.wait()  # it has put its last item: it ends at once
                self.result = cast(JobResult, value)
                self.done.emit(value)
                self.finished.emit()
                # let go of the job only once this slot has returned: dropping the last
                # reference here would delete the job, and its timer, in the middle of the
                # timer's own signal (a crash)
                QTimer.singleShot(0, self._forget)
                return

    @Slot()
    def _forget(self) -> None:
        _LIVE_JOBS.discard(self)

    def cancel(self) -> None:
        self._work.cancel()


_LIVE_JOBS: set[BuildJob] = set()
"""Jobs not yet done: a job outlives a closed panel until its thread ends and its result
has been delivered."""


@atexit.register
def stop_all_jobs(timeout_ms: int = 10_000) -> None:
    """Cancel every running job and wait for its thread (at exit, or from a test)."""
    for job in list(_LIVE_JOBS):
        job.cancel()
        job.wait(timeout_ms)


_STATUS_COLOURS = {"ok": "#2e7d32", "running": "#0b5cad", "cancelled": "#9a6700"}


class BuildPanel(QWidget):
    """Output, status, Cancel and the list of diagnostics of the last Generate or Build."""

    diagnosticActivated = Signal(object)
    """A :class:`Diagnostic` the user clicked."""
    finished = Signal(object)
    """The :class:`JobResult` of a job that ended."""

    def set_document(self, document) -> None:
        """Nothing to do: a job works on the design file given when it starts, and its
        output stays until the next one."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.job: BuildJob | None = None
        self.result: JobResult | None = None
        self.status = QLabel("Nothing built yet: Design ▸ Generate (Ctrl+G) or Build (Ctrl+B)")
        self.status.setObjectName("buildStatus")
        self.status.setWordWrap(True)
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.setObjectName("buildCancel")
        self.cancel_button.setEnabled(False)
        self.cancel_button.clicked.connect(self.cancel)
        self.errors = QTreeWidget()
        self.errors.setObjectName("buildErrors")
        self.errors.setHeaderLabels(["", "Location", "Element", "Message"])
        self.errors.setRootIsDecorated(False)
        header = self.errors.header()
        for column in (0, 1, 2):  # as wide as what they hold; the message takes the rest
            header.setSectionResizeMode(column, QHeaderView.ResizeMode.ResizeToContents)
        header.setStretchLastSection(True)
        self.errors.itemClicked.connect(self._activated)
        self.errors.itemActivated.connect(self._activated)
        self.output = QPlainTextEdit()
        self.output.setObjectName("buildOutput")
        self.output.setReadOnly(True)
        self.output.setMaximumBlockCount(20_000)
        self.output.setFont(QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont))
        self.output.viewport().installEventFilter(self)
        self.output.viewport().setMouseTracking(True)
        self.wrap = QCheckBox("Wrap lines")
        self.wrap.setObjectName("buildWrap")
        self.wrap.setToolTip("Wrap long lines to the pane; off: one line a row, scroll "
                             "sideways")
        self.wrap.toggled.connect(self._wrap_toggled)
        self.wrap.setChecked(True)
        self._links: dict[int, Diagnostic] = {}
        """Output line (block) number -> the diagnostic it reports (clickable)."""

        top = QHBoxLayout()
        top.addWidget(self.status, 1)
        top.addWidget(self.wrap)
        top.addWidget(self.cancel_button)
        split = QSplitter(Qt.Orientation.Vertical)
        split.addWidget(self.errors)
        split.addWidget(self.output)
        split.setSizes([120, 200])
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(top)
        layout.addWidget(split, 1)

    # ---- running ---------------------------------------------------------------------------

    @property
    def running(self) -> bool:
        return self.job is not None

    def start(self, kind: str, design: Path) -> BuildJob:
        """Start generating or building ``design`` (saved already) in a worker thread."""
        if self.job is not None:
            raise RuntimeError("a build is running")
        self.output.clear()
        self.errors.clear()
        self._links.clear()
        self.result = None
        self._set_status("running", f"{'Building' if kind == BUILD else 'Generating'} "
                         f"{design.name}…")
        job = BuildJob(kind, design)  # no parent: see _LIVE_JOBS
        job.output.connect(self.append_line)
        job.done.connect(self._done)
        _LIVE_JOBS.add(job)
        self.job = job
        self.cancel_button.setEnabled(True)
        job.start()
        return job

    def cancel(self) -> None:
        if self.job is not None:
            self.job.cancel()
            self._set_status("running", "Cancelling…")

    @Slot(str)
    def append_line(self, line: str) -> None:
        self.output.appendPlainText(line)
        # follow the output down, but keep the line starts in view (not the last line's end)
        self.output.verticalScrollBar().setValue(self.output.verticalScrollBar().maximum())
        self.output.horizontalScrollBar().setValue(0)

    @Slot(object)
    def _done(self, result: JobResult) -> None:
        job, self.job = self.job, None
        if job is not None:
            job.wait()  # (Python owns the job: it goes when nothing holds it any more)
        self.result = result
        self.cancel_button.setEnabled(False)
        self._set_status(result.status, result.summary[:1].upper() + result.summary[1:])
        self.show_diagnostics(result.diagnostics)
        self.link_output(result.diagnostics)
        self.finished.emit(result)

    def show_diagnostics(self, diagnostics: list[Diagnostic]) -> None:
        """List diagnostics (those in the design first); each row keeps its Diagnostic."""
        self.errors.clear()
        ordered = sorted(diagnostics, key=lambda d: (d.element is None, not d.is_error))
        for d in ordered:
            where = Path(d.file).name if d.file else ""
            if d.line is not None:
                where += f":{d.line}" + (f":{d.column}" if d.column else "")
            item = QTreeWidgetItem([str(d.severity), where, d.element or "", d.message])
            item.setData(0, Qt.ItemDataRole.UserRole, d)
            item.setToolTip(3, d.message)
            if d.is_error:
                item.setForeground(0, QBrush(QColor("#c62828")))
            self.errors.addTopLevelItem(item)

    def link_output(self, diagnostics: list[Diagnostic]) -> None:
        """Colour each output line that reports one of ``diagnostics`` and make it a link to
        it (the compiler's own line, or the checker's ``FILE:LINE:COL: error: ...``)."""
        self._links.clear()
        document = self.output.document()
        block = document.begin()
        while block.isValid():
            text = block.text()
            found = next((d for d in diagnostics if _reports(text, d)), None)
            # an error the list does not hold is coloured, but not a link
            loose = found is None and (": error:" in text or text.startswith("error:"))
            if found is not None or loose:
                if found is not None:
                    self._links[block.blockNumber()] = found
                colour = "#9a6700" if found is not None and not found.is_error else "#c62828"
                paint = QTextCharFormat()
                paint.setForeground(QBrush(QColor(colour)))
                paint.setFontUnderline(found is not None)
                cursor = QTextCursor(block)
                cursor.select(QTextCursor.SelectionType.BlockUnderCursor)
                cursor.mergeCharFormat(paint)
            block = block.next()

    def linked_lines(self) -> dict[int, Diagnostic]:
        return dict(self._links)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 (Qt's name)
        if watched is self.output.viewport() and event.type() in (
                QEvent.Type.MouseButtonRelease, QEvent.Type.MouseMove):
            pos = event.position().toPoint()  # type: ignore[attr-defined]
            block = self.output.cursorForPosition(pos).block().blockNumber()
            diagnostic = self._links.get(block)
            if event.type() == QEvent.Type.MouseMove:
                shape = (Qt.CursorShape.PointingHandCursor if diagnostic is not None
                         else Qt.CursorShape.IBeamCursor)
                self.output.viewport().setCursor(shape)
            elif diagnostic is not None and not self.output.textCursor().hasSelection() \
                    and event.button() == Qt.MouseButton.LeftButton:  # type: ignore[attr-defined]
                self.diagnosticActivated.emit(diagnostic)
        return super().eventFilter(watched, event)

    def _wrap_toggled(self, wrap: bool) -> None:
        self.output.setLineWrapMode(QPlainTextEdit.LineWrapMode.WidgetWidth if wrap
                                    else QPlainTextEdit.LineWrapMode.NoWrap)

    def diagnostic_items(self) -> list[QTreeWidgetItem]:
        return [item for i in range(self.errors.topLevelItemCount())
                if (item := self.errors.topLevelItem(i)) is not None]

    def _activated(self, item: QTreeWidgetItem, _column: int = 0) -> None:
        diagnostic = item.data(0, Qt.ItemDataRole.UserRole)
        if diagnostic is not None:
            self.diagnosticActivated.emit(diagnostic)

    def _set_status(self, status: str, text: str) -> None:
        colour = _STATUS_COLOURS.get(status, "#c62828")
        self.status.setStyleSheet(f"color: {colour}; font-weight: bold;")
        self.status.setText(text)


def _reports(line: str, diagnostic: Diagnostic) -> bool:
    """Whether an output line is the report of ``diagnostic``: its formatted text, or a
    compiler line with its message."""
    if line == diagnostic.format():
        return True
    message = diagnostic.message.strip()
    return len(message) >= 8 and message[:60] in line and (
        "error" in line or "warning" in line)
