"""The Run panel: run the design on the engine, live, against a robot source.

Sources (:mod:`fsc.run.sources`): manual controls made from the platform profile's
robot fields (a check box per ``bool``, a spin box per number; changed while it runs), a
recorded INPUTS.jsonl, or any simulator of :mod:`fsc.run.simulator`'s registry (one that
draws a ``"pitch"`` gets the live :class:`~fsc.designer.sim_view.SimView`). Step, Run at a
chosen rate (a ``QTimer``), Pause, Reset. After each step the diagram highlights the active
chain, the taken transition flashes and each evaluated condition shows its value; the trace
table and the timeline (:mod:`fsc.designer.timeline`) keep every step, scrub back through
them and save them as a SPEC section 7 trace. Breakpoints on states (pause when entered) and
transitions (pause when taken).

Edits made while paused take effect on resume: the engine is rebuilt from the current model in
the active state (:meth:`RunSession.update_design`); when that is impossible the panel says why
and does not step. File dialogs go through ``ask_*`` methods that tests replace.

Attach to robot… follows running controllers over the live link (SPEC section 9,
:mod:`fsc.designer.attach`): each one gets a row (its colour, connection state, a warning when
it runs another design file than the open one, Detach), a trace tab of its own with its input
values per step, and its active chain framed in its colour on the diagram
(:mod:`fsc.designer.attach_overlay`); the tab in front also drives the diagram's run marks and
condition values. Attaching never edits the design.
"""

from __future__ import annotations

import copy
import time
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QColor, QIcon, QPixmap
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QInputDialog,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QScrollArea,
    QSizePolicy,
    QSpinBox,
    QSplitter,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from fsc.conditions.fields import infer_fields
from fsc.designer.attach import COLOURS, AttachedController
from fsc.designer.attach_overlay import AttachOverlay
from fsc.designer.choice_box import ChoiceComboBox
from fsc.designer.timeline import Timeline, actions_text, value_text
from fsc.errors import FscError
from fsc.includes import resolve_includes
from fsc.link import parse_address
from fsc.link.protocol import file_sha256
from fsc.link.viewer import LinkError
from fsc.run import (
    ManualSource,
    RecordedSource,
    RobotSource,
    RunBlocked,
    RunSession,
    SimulatorSource,
    get_simulator,
    simulator_names,
)

if TYPE_CHECKING:
    from fsc.designer.document import Document
    from fsc.designer.sim_view import SimView

MANUAL, RECORDED = "manual", "recorded"
MANUAL_INFO = "Set the robot's fields; they hold until changed"
ACHIEVED_WINDOW_S = 2.0
"""The achieved step rate is measured over the steps of this last stretch of time."""
ACHIEVED_MIN_STEPS = 10
"""Steps timed before a rate is shown: over two or three, one late tick reads as a burst."""
FieldWidget = QCheckBox | QSpinBox | QDoubleSpinBox
REFRESH_MS = 250
ROWS_MS = 100
"""How often an attached robot's new steps are put in its trace table."""
"""How often an attached controller's row says its step count while steps come."""


class RunPanel(QWidget):
    """See the module docstring. ``document`` and ``scene`` are the window's."""

    stepped = Signal(object)
    """The StepRecord of each step made."""
    paused = Signal(str)
    """The run stopped (the reason: "paused", a breakpoint, the end, an error)."""

    def __init__(self, document: Document, scene, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document: Document | None = None
        self._design_sha: str | None = None
        """The SHA-256 of the open design's file, which attached controllers are compared to."""
        self.scene = scene
        self.session: RunSession | None = None
        self.source: RobotSource = ManualSource()
        self.source_kind = MANUAL
        self.breakpoints: set[str] = set()
        self._pending_renames: dict[str, str] = {}
        self._design_changed = False
        self._field_widgets: dict[str, FieldWidget] = {}
        self._fields_due: str | None = None
        """The manual controls are made when the panel shows (parsing a big design's
        conditions for their fields costs time the window's first paint should not wait):
        ``"rebuild"`` (a new document or profile), ``"check"`` (an edit may have changed the
        fields the conditions read) or None (up to date)."""
        self._shown_fields: dict[str, tuple] = {}
        self.sim_view: SimView | None = None
        self.timer = QTimer(self)
        # coarse timers may fire 5 % early or late: the requested rate would not be the one run
        self.timer.setTimerType(Qt.TimerType.PreciseTimer)
        self.timer.timeout.connect(self._tick)

        # source
        # a choice applies once made: arrow keys on the closed box only show the entries
        # (each one applied would open a file dialog or start a simulator)
        self.source_combo = ChoiceComboBox()
        self.source_combo.setObjectName("runSource")
        self.source_combo.addItem("Manual controls", MANUAL)
        self.source_combo.addItem("Recorded inputs (JSONL)…", RECORDED)
        for name in simulator_names():
            self.source_combo.addItem(f"Simulator: {name}", f"sim:{name}")
        self.source_combo.committed.connect(self._source_chosen)
        # as narrow as a dozen letters (the entries' full text shows when it opens): the row
        # also holds Attach to robot…, and the dock must not grow wider for it
        self.source_combo.setSizeAdjustPolicy(
            QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.source_combo.setMinimumContentsLength(12)
        self.source_combo.settle()
        self.source_info = QLabel("")
        self.source_info.setObjectName("runSourceInfo")
        self.source_info.setWordWrap(True)  # a team's line is long: it must not widen the dock

        # controls
        self.step_button = QPushButton("Step")
        self.step_button.setObjectName("runStep")
        self.step_button.setToolTip("One planner step (F10)")
        self.run_button = QPushButton("Run")
        self.run_button.setObjectName("runRun")
        self.run_button.setToolTip("Run at the chosen rate (F5)")
        self.pause_button = QPushButton("Pause")
        self.pause_button.setObjectName("runPause")
        self.pause_button.setEnabled(False)
        self.reset_button = QPushButton("Reset")
        self.reset_button.setObjectName("runReset")
        self.rate = QSpinBox()
        self.rate.setObjectName("runRate")
        self.rate.setRange(1, 200)
        self.rate.setValue(5)
        self.rate.setSuffix(" steps/s")
        self.rate.valueChanged.connect(self._rate_changed)
        # the rate the run keeps up, beside the one asked for (a slow simulator or design
        # may fall behind); the times of the last steps made while running
        self.achieved = QLabel("")
        self.achieved.setObjectName("runAchieved")
        self._step_times: list[float] = []
        self.step_button.clicked.connect(self.step)
        self.run_button.clicked.connect(self.run)
        self.pause_button.clicked.connect(self.pause)
        self.reset_button.clicked.connect(self.reset)
        self.status = QLabel("Not started: Step (F10) or Run (F5)")
        self.status.setObjectName("runStatus")
        self.status.setWordWrap(True)
        # SPEC section 8: each active state's time and steps in state, the actions' arguments
        self.clock_label = QLabel("")
        self.clock_label.setObjectName("runClock")
        self.clock_label.setWordWrap(True)
        self.clock_label.setTextFormat(Qt.TextFormat.PlainText)
        self.clock_label.setVisible(False)

        # manual fields
        self.fields_box = QWidget()
        self.fields_form = QFormLayout(self.fields_box)
        self.fields_form.setContentsMargins(2, 2, 2, 2)
        fields_scroll = QScrollArea()
        fields_scroll.setWidgetResizable(True)
        fields_scroll.setWidget(self.fields_box)
        self.fields_scroll = fields_scroll

        # breakpoints
        self.breakpoint_button = QPushButton("Toggle breakpoint on selection")
        self.breakpoint_button.setObjectName("runBreakpoint")
        self.breakpoint_button.setToolTip("Pause when the selected state is entered or the "
                                          "selected transition is taken (F9)")
        self.breakpoint_button.clicked.connect(self.toggle_breakpoint_on_selection)
        self.breakpoint_list = QListWidget()
        self.breakpoint_list.setObjectName("runBreakpoints")
        self.breakpoint_list.setMaximumHeight(56)
        self.breakpoint_list.itemDoubleClicked.connect(
            lambda item: self.toggle_breakpoint(item.data(Qt.ItemDataRole.UserRole)))

        # trace and timeline
        self.timeline = Timeline()
        self.timeline.stepShown.connect(self._show_record)
        self.save_button = QPushButton("Save trace…")
        self.save_button.setObjectName("runSaveTrace")
        self.save_button.clicked.connect(lambda: self.save_trace())
        self.open_button = QPushButton("Open trace…")
        self.open_button.setObjectName("runOpenTrace")
        self.open_button.clicked.connect(lambda: self.open_trace())

        # attached controllers (SPEC section 9): a row each, a trace tab each
        self.attach_button = QPushButton("Attach to robot…")
        self.attach_button.setObjectName("runAttach")
        self.attach_button.setToolTip("Follow running controllers over the live link "
                                      "(HOST:PORT each): their steps in their own colour")
        self.attach_button.clicked.connect(lambda: self.attach_dialog())
        self.attached: dict[str, AttachedController] = {}
        self.attached_timelines: dict[str, Timeline] = {}
        self._attached_rows: dict[str, _AttachedRow] = {}
        self._pending_rows: dict[str, tuple[list, list]] = {}
        self._rows_timer = QTimer(self)
        self._rows_timer.setSingleShot(True)
        self._rows_timer.setInterval(ROWS_MS)
        self._rows_timer.timeout.connect(self._flush_rows)
        self.attached_box = QWidget()
        self.attached_box.setObjectName("runAttached")
        self.attached_layout = QVBoxLayout(self.attached_box)
        self.attached_layout.setContentsMargins(0, 0, 0, 0)
        self.attached_layout.setSpacing(2)
        self.attached_box.setVisible(False)
        self.attach_overlay = AttachOverlay(scene)
        self.traces = QTabWidget()
        self.traces.setObjectName("runTraces")
        self.traces.setDocumentMode(True)
        self.traces.addTab(self.timeline, "This run")
        self.traces.currentChanged.connect(self._trace_tab_changed)

        for w in (self.step_button, self.run_button, self.pause_button, self.reset_button,
                  self.attach_button, self.save_button, self.open_button,
                  self.breakpoint_button):
            # the style's minimum push-button width made a row (and so the whole right
            # dock) ~450 px wide, taken from the canvas; the text and a margin are enough
            w.setMinimumWidth(w.fontMetrics().horizontalAdvance(w.text()) + 20)
        source_row = QHBoxLayout()
        source_row.addWidget(QLabel("Robot:"))
        source_row.addWidget(self.source_combo, 1)
        source_row.addWidget(self.attach_button)
        buttons = QHBoxLayout()
        for w in (self.step_button, self.run_button, self.pause_button, self.reset_button):
            buttons.addWidget(w)
        buttons.addWidget(self.rate)
        buttons.addWidget(self.achieved, 1)
        breakpoint_row = QHBoxLayout()
        breakpoint_row.addWidget(self.breakpoint_button)
        breakpoint_row.addStretch(1)
        trace_row = QHBoxLayout()
        trace_row.addWidget(self.save_button)
        trace_row.addWidget(self.open_button)
        trace_row.addStretch(1)

        # what stays put at the top: where the robot comes from and how the run goes; below
        # it a splitter between the source's own view (manual fields or the simulator; none
        # for recorded inputs) and the traces, so neither leaves empty room the other needs
        controls = QWidget()
        controls.setObjectName("runControls")
        controls_layout = QVBoxLayout(controls)
        controls_layout.setContentsMargins(0, 0, 0, 0)
        controls_layout.setSpacing(4)
        controls_layout.addLayout(source_row)
        controls_layout.addWidget(self.source_info)
        controls_layout.addWidget(self.attached_box)
        controls_layout.addLayout(buttons)
        controls_layout.addWidget(self.status)
        controls_layout.addWidget(self.clock_label)
        controls_layout.addLayout(breakpoint_row)
        controls_layout.addWidget(self.breakpoint_list)
        # its own height, always: the splitter below gives and takes, the controls never
        # get squeezed into each other
        controls.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)
        self.source_view = QWidget()
        self.source_view.setObjectName("runSourceView")
        self.sim_holder = QVBoxLayout(self.source_view)
        self.sim_holder.setContentsMargins(0, 0, 0, 0)
        self.sim_holder.addWidget(fields_scroll)
        bottom = QWidget()
        bottom_layout = QVBoxLayout(bottom)
        bottom_layout.setContentsMargins(0, 0, 0, 0)
        bottom_layout.addWidget(self.traces, 1)
        bottom_layout.addLayout(trace_row)
        self.split = QSplitter(Qt.Orientation.Vertical)
        self.split.setObjectName("runSplit")
        self.split.setChildrenCollapsible(False)
        self.split.addWidget(self.source_view)
        self.split.addWidget(bottom)
        self.split.setStretchFactor(0, 3)
        self.split.setStretchFactor(1, 2)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(controls)
        layout.addWidget(self.split, 1)
        self.breakpoint_list.setVisible(False)

        self.set_document(document)

    # ---- the document ----------------------------------------------------------------------

    def set_document(self, document: Document) -> None:
        if self.document is document:
            return
        if self.document is not None:
            self.document.modelChanged.disconnect(self._model_changed)
            self.document.profileChanged.disconnect(self._profile_changed)
            self.document.modifiedChanged.disconnect(self._file_may_have_changed)
            self.document.pathChanged.disconnect(self._file_may_have_changed)
        self.pause()
        self._close_session()
        self.document = document
        document.modelChanged.connect(self._model_changed)
        document.profileChanged.connect(self._profile_changed)
        # saved (no longer modified) or saved elsewhere: the file to compare hashes with
        document.modifiedChanged.connect(self._file_may_have_changed)
        document.pathChanged.connect(self._file_may_have_changed)
        self.breakpoints.clear()
        self._refresh_breakpoints()
        self.source = ManualSource()
        self.source_kind = MANUAL
        self.source_combo.setCurrentIndex(0)
        self.source_info.setText(MANUAL_INFO)
        self.fields_scroll.setVisible(True)
        self.source_view.setVisible(True)
        self._fields_changed("rebuild")
        self._show_sim_view(False)
        self._design_sha = _design_sha(document)
        for controller in self.attached.values():
            controller.recheck()  # another design is open now
        self.attach_overlay.redraw()  # on the new diagram, where its states are (if at all)
        self.timeline.clear()
        self.scene.clear_run_state()
        self._set_status("Not started: Step (F10) or Run (F5)")

    def _model_changed(self, change) -> None:
        if self.document is None:
            return
        if self.document.profile is None and (change.structure or change.content):
            self._fields_changed("check")
        if self.session is not None:
            self._design_changed = True
            for old, new in change.renamed.items():
                self._pending_renames[old] = new
        if change.renamed:
            renamed = {change.renamed.get(i, i) for i in self.breakpoints}
            if renamed != self.breakpoints:
                self.breakpoints = renamed
        self.breakpoints = {i for i in self.breakpoints
                            if self.document.kind_of(i) in ("state", "transition")}
        self._refresh_breakpoints()
        self._redraw(change.renamed)
        self.attach_overlay.redraw()
        if self.session is not None and self._design_changed and not self.running:
            self._set_status("The design changed: the run goes on with it on Step or Run")

    def _redraw(self, renamed: dict[str, str]) -> None:
        """After an edit: the run marks again, where the (maybe renamed) elements are now."""
        shown = self.scene.run_overlay()
        if not shown.active_ids and not shown.values:
            return

        def ids(values):
            return [renamed.get(i, i) for i in values]

        checked = [(renamed.get(t, t), v) for t, v in shown.values.items()]
        self.scene.show_run_state(ids(shown.active_ids),
                                  renamed.get(shown.taken_id, shown.taken_id),
                                  checked if (checked or shown.unchecked) else None,
                                  evaluated_in=ids(shown.evaluated_in))

    def _profile_changed(self) -> None:
        self._fields_changed("rebuild")

    # ---- sources ---------------------------------------------------------------------------

    def ask_inputs_path(self) -> Path | None:
        name, _ = QFileDialog.getOpenFileName(self, "Recorded inputs", "",
                                              "Inputs (*.jsonl *.json);;All files (*)")
        return Path(name) if name else None

    def ask_trace_path(self, save: bool) -> Path | None:
        filters = "Traces (*.jsonl);;All files (*)"
        if save:
            name, _ = QFileDialog.getSaveFileName(self, "Save trace", "trace.jsonl", filters)
        else:
            name, _ = QFileDialog.getOpenFileName(self, "Open trace", "", filters)
        return Path(name) if name else None

    def _source_chosen(self, index: int) -> None:
        kind = self.source_combo.itemData(index)
        if kind == MANUAL:
            self.use_manual()
        elif kind == RECORDED:
            path = self.ask_inputs_path()
            if path is None or not self.use_recorded(path):
                self._select_combo(self.source_kind)
        else:
            if not self.use_simulator(kind.split(":", 1)[1]):
                self._select_combo(self.source_kind)

    def _select_combo(self, kind: str) -> None:
        index = self.source_combo.findData(kind)
        if index >= 0:
            self.source_combo.setCurrentIndex(index)
            self.source_combo.settle()

    def use_manual(self) -> None:
        self._switch(ManualSource(), MANUAL, MANUAL_INFO)

    def use_recorded(self, path: str | Path) -> bool:
        try:
            source = RecordedSource(path)
        except FscError as exc:
            self._set_status(f"Cannot use {path}: {exc}", error=True)
            return False
        self._switch(source, RECORDED, f"{source.path.name}: {len(source.lines)} input lines")
        return True

    def use_simulator(self, name: str, **options) -> bool:
        try:
            source = SimulatorSource(get_simulator(name), **options)
        except FscError as exc:
            self._set_status(str(exc), error=True)
            return False
        self._switch(source, f"sim:{name}", source.label)
        return True

    def _switch(self, source: RobotSource, kind: str, info: str) -> None:
        self.pause()
        self._close_session()
        self.source = source
        self.source_kind = kind
        self._select_combo(kind)
        self.source_info.setText(info)
        self.fields_scroll.setVisible(kind == MANUAL)
        self._show_sim_view(source.draws == "pitch")
        # recorded inputs have nothing to show here: the traces get the room
        self.source_view.setVisible(kind == MANUAL or source.draws == "pitch")
        # the simulator's view is worth more room than the manual fields' long list
        share = 3 if source.draws == "pitch" else 2
        self.split.setSizes([share * self.height() // 5, (5 - share) * self.height() // 5])
        if kind == MANUAL:
            self._fields_changed("rebuild")
        self.timeline.clear()
        self.scene.clear_run_state()
        self._set_status("Ready: Step (F10) or Run (F5)")

    def _show_sim_view(self, on: bool) -> None:
        if on and self.sim_view is None:
            from fsc.designer.sim_view import SimView

            self.sim_view = SimView()
            self.sim_holder.addWidget(self.sim_view, 1)
        if self.sim_view is not None:
            self.sim_view.setVisible(on)
            if not on:
                self.sim_view.update_frame(None)

    # ---- manual controls -------------------------------------------------------------------

    @property
    def field_widgets(self) -> dict[str, FieldWidget]:
        """Field name -> its manual control (made now if they are due)."""
        self._fill_fields()
        return self._field_widgets

    def _fields_changed(self, due: str) -> None:
        if self._fields_due != "rebuild":
            self._fields_due = due
        self.update()  # on screen, the paint that follows makes them (see paintEvent)

    def _fill_fields(self) -> None:
        due, self._fields_due = self._fields_due, None
        if due is None:
            return
        fields = self._fields()
        # after an edit only when the fields differ: the values set by hand stay
        if due == "rebuild" or fields != self._shown_fields:
            self._build_field_controls(fields)

    def paintEvent(self, event) -> None:  # noqa: N802 (Qt's name)
        """Painted means on screen (a dock tab behind another is not painted): the manual
        controls that are due are made right after this paint, not before the window's."""
        super().paintEvent(event)
        if self._fields_due is not None:
            QTimer.singleShot(0, self._fill_fields)

    def _build_field_controls(self, fields) -> None:
        while self.fields_form.rowCount():
            self.fields_form.removeRow(0)
        self._field_widgets.clear()
        self._shown_fields = fields
        if not self._shown_fields:
            note = QLabel("No robot fields: the platform declares none and no condition "
                          "reads one")
            note.setObjectName("runNoFields")
            note.setWordWrap(True)  # read whole in a narrow dock, not cut off
            self.fields_form.addRow(note)
        for name, (type_, initial, description) in self._shown_fields.items():
            widget: FieldWidget
            if type_ == "bool":
                # the name is the check box's own text: a click on it toggles the field
                widget = QCheckBox(name)
                widget.setChecked(bool(initial))
                widget.toggled.connect(lambda on, n=name: self.set_field(n, bool(on)))
            elif type_ == "int":
                widget = QSpinBox()
                widget.setRange(-2_000_000_000, 2_000_000_000)
                widget.setValue(int(initial))
                widget.valueChanged.connect(lambda v, n=name: self.set_field(n, int(v)))
            else:
                widget = QDoubleSpinBox()
                widget.setRange(-1e9, 1e9)
                widget.setDecimals(3)
                widget.setSingleStep(0.1)
                widget.setValue(float(initial))
                widget.valueChanged.connect(lambda v, n=name: self.set_field(n, float(v)))
            widget.setObjectName(f"field:{name}")
            widget.setToolTip(f"robot.{name} ({type_}): {description}")
            self._field_widgets[name] = widget
            if isinstance(widget, QCheckBox):
                self.fields_form.addRow("", widget)
            else:
                self.fields_form.addRow(f"{name}:", widget)

    def _fields(self) -> dict[str, tuple[str, bool | int | float, str]]:
        """name -> (type, initial value, description) of the manual controls: the
        platform's robot fields, or without one the fields the conditions read."""
        if self.document is None:
            return {}
        profile = self.document.profile
        if profile is not None:
            return {f.name: (f.type, f.initial, f.description) for f in profile.fields.values()}
        return {name: (type_, False if type_ == "bool" else 0.0,
                       "read by the design's conditions (no platform)")
                for name, type_ in infer_fields(self.document.machine).items()}

    def set_field(self, name: str, value) -> None:
        """A manual control changed: the robot has the new value from the next step on."""
        if isinstance(self.source, ManualSource):
            if self.source.robot is None:
                return  # not opened yet: it starts with the controls' values
            try:
                self.source.set(name, value)
            except (ValueError, FscError) as exc:
                self._set_status(str(exc), error=True)

    def _apply_controls(self) -> None:
        """Give a freshly opened manual robot the values the controls show."""
        if not isinstance(self.source, ManualSource) or self.source.robot is None:
            return
        for name, widget in self.field_widgets.items():
            value = widget.isChecked() if isinstance(widget, QCheckBox) else widget.value()
            try:
                self.source.set(name, value)
            except (ValueError, FscError):
                pass  # a field the robot does not have (the profile changed): left out

    # ---- running ---------------------------------------------------------------------------

    @property
    def running(self) -> bool:
        return self.timer.isActive()

    def _ensure_session(self) -> bool:
        """A session to step, on the design as it is now; False (and why, shown) if none."""
        document = self.document
        if document is None:
            return False
        if self.session is None:
            try:
                self.session = RunSession(_runnable(document), document.profile,
                                          self.source, file=_file(document))
            except RunBlocked as exc:
                self.session = None
                self._set_status(f"Cannot run: {exc}", error=True)
                return False
            self.session.breakpoints = self.breakpoints
            if self.timeline.source_label != "run":
                self.timeline.clear()  # a trace file was shown: the new run starts afresh
            self._design_changed = False
            self._pending_renames.clear()
            self._apply_controls()
        elif self._design_changed:
            renames, self._pending_renames = dict(self._pending_renames), {}
            self._design_changed = False
            try:
                self.session.update_design(_runnable(document), document.profile, renames)
            except RunBlocked as exc:
                self._design_changed = True  # try again on the next Step or Run
                self._set_status(f"Cannot go on: {exc}", error=True)
                return False
        elif self.session.blocked is not None:
            self._set_status(f"Cannot go on: {self.session.blocked}", error=True)
            return False
        return True

    def step(self) -> bool:
        """One planner step; False when none was made (the panel says why)."""
        if not self._ensure_session() or self.session is None:  # True: it made a session
            self.pause()
            return False
        if self.source_kind.startswith("sim:") and self.session.last_record is None:
            # the first step builds the simulation (seconds for the soccer one): say so
            # before the window stops answering for that long
            self._set_status(f"Starting {self.source.describe()}: the first step builds the "
                             "simulation, a few seconds…")
            self.status.repaint()
        try:
            outcome = self.session.step()
        except (RunBlocked, FscError) as exc:
            self.pause(f"Stopped: {exc}", error=True)
            return False
        record = outcome.record
        if record is None:  # outcome.finished
            self.pause(f"The robot source has nothing left ({self.source.describe()}): "
                       "Reset to run again")
            return False
        clock = self.session.state_clock()
        self.timeline.append([record], [clock], [self.session.input_values()])
        if self.timeline.at_end and self.traces.currentIndex() == 0:
            # (not while the user looks at an earlier step or at an attached robot)
            self._show_live(record)
            self._show_clock(record, clock)
        self.stepped.emit(record)
        if outcome.breakpoint is not None:
            what = "taken" if outcome.breakpoint == record.transition else "entered"
            self.pause(f"Breakpoint: {outcome.breakpoint} {what} at step {record.step}")
            return True
        if not self.running:
            self._set_status(self._describe(record))
        return True

    def run(self) -> None:
        """Step at the chosen rate until Pause, a breakpoint, the end or an error."""
        if self.running or not self._ensure_session():
            return
        self._rate_changed(self.rate.value())
        self._step_times = []
        self.achieved.setText("")
        self.timer.start()
        self.run_button.setEnabled(False)
        self.step_button.setEnabled(False)
        self.pause_button.setEnabled(True)
        self._set_status(f"Running at {self.rate.value()} steps/s")

    def pause(self, reason: str = "", error: bool = False) -> None:
        was_running = self.running
        self.timer.stop()
        self.run_button.setEnabled(True)
        self.step_button.setEnabled(True)
        self.pause_button.setEnabled(False)
        if reason:
            self._set_status(reason, error=error)
        elif was_running and self.session is not None:
            record = self.session.last_record
            self._set_status("Paused" + (f" after {self._describe(record)}" if record else ""))
        if was_running or reason:
            self.paused.emit(reason or "paused")

    def reset(self) -> None:
        """Back to the initial state with an empty trace (the design as it is now)."""
        self.pause()
        self._close_session()
        self.timeline.clear()
        self.scene.clear_run_state()
        if self._ensure_session():
            self._show_live(None)
            self._set_status("Reset: in the initial state")

    def _tick(self) -> None:
        if not self.step():
            self.pause()
            return
        now = time.perf_counter()
        self._step_times = [t for t in self._step_times if now - t < ACHIEVED_WINDOW_S]
        self._step_times.append(now)
        if len(self._step_times) >= ACHIEVED_MIN_STEPS:
            span = self._step_times[-1] - self._step_times[0]
            rate = (len(self._step_times) - 1) / span if span > 0 else 0.0
            self.achieved.setText(f"achieved {rate:.0f}/s")

    def _rate_changed(self, value: int) -> None:
        self.timer.setInterval(max(1, round(1000 / value)))

    def _close_session(self) -> None:
        if self.session is not None:
            self.session.close()
            self.session = None

    # ---- showing ---------------------------------------------------------------------------

    def _show_live(self, record) -> None:
        """The configuration now (after the last step): active chain, the transition just
        taken (flashing) and the conditions the step evaluated."""
        chain = self.session.active_chain if self.session is not None else ()
        if record is None:
            self.scene.show_run_state(chain)
        else:
            self.scene.show_run_state(chain, record.transition, record.checked, flash=True,
                                      evaluated_in=record.active)
        self.source_info.setText(self.source.describe() or self.source_info.text())
        if self.sim_view is not None and self.sim_view.isVisible():
            self.sim_view.update_frame(self.source.frame)

    def _show_record(self, record) -> None:
        """The timeline moved: show that step as it ran (its chain, its transition, its
        evaluated conditions)."""
        if record is None:
            return
        self.scene.show_run_state(record.active, record.transition, record.checked)
        self._set_status(self._describe(record) + ("" if self.timeline.at_end else
                                                    " (scrubbed back)"))
        position = self.timeline.position
        clocks = self.timeline.model.clocks
        self._show_clock(record, clocks[position] if position is not None
                         and position < len(clocks) else None)

    def _show_clock(self, record, clock) -> None:
        """Each active state's time and steps in state during the step, and the arguments its
        actions got (SPEC section 8), under the status line."""
        lines = []
        if clock:
            lines.append("In state: " + "; ".join(
                f"{state} {value_text(time)} s, {steps} step{'' if steps == 1 else 's'}"
                for state, time, steps in clock))
        if record is not None and record.args:
            lines.append("Arguments: " + actions_text(record))
        self.clock_label.setText("\n".join(lines))
        self.clock_label.setVisible(bool(lines))  # no empty line in a design without time

    @staticmethod
    def _describe(record) -> str:
        if record is None:
            return ""
        took = f", took {record.transition}" if record.transition else ", no transition"
        return f"Step {record.step}: in {record.state}{took}"

    def _set_status(self, text: str, error: bool = False) -> None:
        self.status.setStyleSheet("color: #c62828; font-weight: bold;" if error else "")
        self.status.setText(text)

    # ---- breakpoints -----------------------------------------------------------------------

    def toggle_breakpoint(self, element_id: str) -> bool:
        if element_id in self.breakpoints:
            self.breakpoints.discard(element_id)
        elif self.document is not None and \
                self.document.kind_of(element_id) in ("state", "transition"):
            self.breakpoints.add(element_id)
        self._refresh_breakpoints()
        return element_id in self.breakpoints

    def toggle_breakpoint_on_selection(self) -> None:
        if self.document is None:
            return
        selected = [i for i in self.document.selected_ids() if i]
        if not selected:
            self._set_status("Select a state or a transition to put a breakpoint on it")
            return
        for element_id in selected:
            self.toggle_breakpoint(element_id)

    def _refresh_breakpoints(self) -> None:
        if self.session is not None:
            self.session.breakpoints = self.breakpoints
        self.breakpoint_list.clear()
        for element_id in sorted(self.breakpoints):
            kind = self.document.kind_of(element_id) if self.document else None
            what = "entered" if kind == "state" else "taken"
            item = QListWidgetItem(f"● {element_id} ({kind}: pause when {what})")
            item.setData(Qt.ItemDataRole.UserRole, element_id)
            self.breakpoint_list.addItem(item)
        self.breakpoint_list.setVisible(bool(self.breakpoints))
        self.scene.set_breakpoints(self.breakpoints)

    # ---- attached controllers (the live link) ----------------------------------------------

    def ask_addresses(self) -> str | None:
        text, ok = QInputDialog.getText(
            self, "Attach to robot",
            "Controllers to follow, HOST:PORT each (several: separated by spaces or commas):",
            text="127.0.0.1:")
        return text if ok and text.strip() else None

    def attach_dialog(self) -> list[AttachedController]:
        text = self.ask_addresses()
        if text is None:
            return []
        return self.attach(text.replace(",", " ").split())

    def attach(self, addresses, *, retry: float = 0.2,
               silence: float = 3.0) -> list[AttachedController]:
        """Follow the controllers at ``addresses`` (``HOST:PORT`` each; one already attached
        is kept as it is). A bad address is reported on the status line and left out."""
        made, refused = [], []
        for text in addresses:
            try:
                host, port = parse_address(text)
            except LinkError as exc:
                refused.append(str(exc))
                continue
            address = f"{host}:{port}"
            if address in self.attached:
                continue
            used = {c.colour for c in self.attached.values()}
            colour = next((c for c in COLOURS if c not in used),
                          COLOURS[len(self.attached) % len(COLOURS)])
            controller = AttachedController(host, port, colour, lambda: self._design_sha,
                                            retry=retry, silence=silence, parent=self)
            self.attached[address] = controller
            timeline = Timeline()
            timeline.setObjectName(f"attachedTimeline:{address}")
            self.attached_timelines[address] = timeline
            timeline.stepShown.connect(
                lambda record, a=address: self._show_attached_record(a, record))
            tab = self.traces.addTab(timeline, _swatch(colour), short_address(host, port))
            self.traces.setTabToolTip(tab, f"The steps of the controller at {address}")
            row = _AttachedRow(controller, lambda a=address: self.detach(a))
            self._attached_rows[address] = row
            self.attached_layout.addWidget(row)
            self.attached_box.setVisible(True)
            controller.received.connect(
                lambda records, inputs, a=address: self._received(a, records, inputs))
            controller.changed.connect(row.changed)
            controller.restarted.connect(lambda a=address: self._restarted(a))
            made.append(controller)
        said = []
        if made:
            said.append("Attached to " + ", ".join(c.address for c in made)
                        + ": their steps show in their colours as they come")
        if refused:
            said.append("Cannot attach: " + "; ".join(refused))
        if said:
            self._set_status(". ".join(said), error=bool(refused))
        return made

    def detach(self, address: str) -> None:
        """Stop following one controller; its row, trace tab and marks go."""
        controller = self.attached.pop(address, None)
        if controller is None:
            return
        controller.detach()
        self._pending_rows.pop(address, None)
        self.attach_overlay.remove(address)
        timeline = self.attached_timelines.pop(address)
        front = self.traces.currentWidget() is timeline
        self.traces.removeTab(self.traces.indexOf(timeline))
        timeline.deleteLater()
        row = self._attached_rows.pop(address)
        self.attached_layout.removeWidget(row)
        row.deleteLater()
        self.attached_box.setVisible(bool(self.attached))
        controller.deleteLater()
        if front:
            self.traces.setCurrentIndex(0)
        self._set_status(f"Detached from {address}")

    def detach_all(self) -> None:
        for address in list(self.attached):
            self.detach(address)

    def _received(self, address: str, records, inputs) -> None:
        controller = self.attached.get(address)
        if controller is None:
            return  # detached while the batch was on its way
        timeline = self.attached_timelines[address]
        pending = self._pending_rows.setdefault(address, ([], []))
        pending[0].extend(records)
        pending[1].extend(inputs)
        if not self._rows_timer.isActive():
            self._rows_timer.start()
        last = records[-1]
        self.attach_overlay.show(address, controller.colour,
                                 short_address(controller.host, controller.port),
                                 last.active, last.transition)
        if self.traces.currentWidget() is timeline and timeline.at_end:
            # the diagram at once; the table follows (see _flush_rows)
            overlay = self.scene.run_overlay()
            if (overlay.active_ids, overlay.taken_id, overlay.values) != \
                    (last.active, last.transition, dict(last.checked or ())):
                # (a step that looks like the one shown redraws nothing)
                self.scene.show_run_state(last.active, last.transition, last.checked,
                                          evaluated_in=last.active)

    def _flush_rows(self) -> None:
        """The attached robots' steps that came since the last time, into their tables: a
        few times a second, not at the robot's rate (a table scrolled and repainted for
        every step held up the diagram's highlight)."""
        pending, self._pending_rows = self._pending_rows, {}
        for address, (records, inputs) in pending.items():
            timeline = self.attached_timelines.get(address)
            if timeline is not None and records:
                timeline.append(records, None, inputs)

    def _restarted(self, address: str) -> None:
        """The controller started again: its trace starts afresh (the old one is gone, as
        the controller's own would be)."""
        self._pending_rows.pop(address, None)
        self.attached_timelines[address].clear()

    def _show_attached_record(self, address: str, record) -> None:
        timeline = self.attached_timelines.get(address)
        if record is None or timeline is None or self.traces.currentWidget() is not timeline:
            return
        self.scene.show_run_state(record.active, record.transition, record.checked)
        self._set_status(f"{address}: " + self._describe(record)
                         + ("" if timeline.at_end else " (scrubbed back)"))

    def _trace_tab_changed(self, index: int) -> None:
        """The diagram's run marks follow the trace in front."""
        self._flush_rows()

        timeline = self.traces.widget(index)
        if not isinstance(timeline, Timeline):
            return
        position = timeline.position
        if timeline.at_end:
            timeline.table.scrollToBottom()  # it followed its steps while out of sight
        if position is None:
            self.scene.clear_run_state()
        elif timeline is self.timeline:
            self._show_record(timeline.records[position])
        else:
            address = next(a for a, t in self.attached_timelines.items() if t is timeline)
            self._show_attached_record(address, timeline.records[position])

    def _file_may_have_changed(self, *_) -> None:
        sha = _design_sha(self.document)
        if sha != self._design_sha:
            self._design_sha = sha
            for controller in self.attached.values():
                controller.recheck()

    # ---- traces ----------------------------------------------------------------------------

    def save_trace(self, path: str | Path | None = None) -> bool:
        """Save the trace in front (this run's, or an attached robot's)."""
        self._flush_rows()
        front = self.traces.currentWidget()
        records = (front if isinstance(front, Timeline) else self.timeline).records
        if not records:
            self._set_status("No steps to save yet")
            return False
        path = Path(path) if path is not None else self.ask_trace_path(save=True)
        if path is None:
            return False
        from fsc.trace import write_trace

        try:
            write_trace(records, path)
        except OSError as exc:
            self._set_status(f"Cannot save {path}: {exc}", error=True)
            return False
        self._set_status(f"Saved {len(records)} steps to {path}")
        return True

    def open_trace(self, path: str | Path | None = None) -> bool:
        """Show a saved trace in the timeline (the run, if any, is paused)."""
        path = Path(path) if path is not None else self.ask_trace_path(save=False)
        if path is None:
            return False
        self.pause()
        try:
            records = self.timeline.open_trace(path)
        except FscError as exc:
            self._set_status(str(exc), error=True)
            return False
        self._close_session()  # the trace replaces the run: Reset starts a new one
        self._set_status(f"Opened {path.name}: {len(records)} steps; scrub the timeline")
        if records:
            self.timeline.show_step(0)
        return True


class _AttachedRow(QWidget):
    """One attached controller in the Run panel: its colour, address and connection state, a
    warning when it runs another design, and Detach."""

    def __init__(self, controller: AttachedController, detach) -> None:
        super().__init__()
        self.controller = controller
        self.setObjectName(f"attached:{controller.address}")
        self.swatch = QLabel()
        self.swatch.setPixmap(_swatch(controller.colour).pixmap(14, 14))
        self.label = QLabel()
        self.label.setObjectName("attachedState")
        self.label.setTextFormat(Qt.TextFormat.PlainText)
        self.warning = QLabel()
        self.warning.setObjectName("attachedWarning")
        self.warning.setWordWrap(True)
        self.warning.setStyleSheet("color: #b26a00; font-weight: bold;")
        self.warning.setTextFormat(Qt.TextFormat.PlainText)
        self.warning.setVisible(False)
        self.detach_button = QPushButton("Detach")
        self.detach_button.setObjectName("attachedDetach")
        self.detach_button.setMinimumWidth(
            self.detach_button.fontMetrics().horizontalAdvance("Detach") + 20)
        self.detach_button.clicked.connect(lambda: detach())
        top = QHBoxLayout()
        top.setContentsMargins(0, 0, 0, 0)
        top.addWidget(self.swatch)
        top.addWidget(self.label, 1)
        top.addWidget(self.detach_button)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addLayout(top)
        layout.addWidget(self.warning)
        self._shown: tuple = ()
        # a new text re-lays the panel out: the step count follows a few times a second,
        # not at the robot's rate (which would hold up the diagram's highlight)
        self._later = QTimer(self)
        self._later.setSingleShot(True)
        self._later.setInterval(REFRESH_MS)
        self._later.timeout.connect(self.refresh)
        self.refresh()

    def changed(self) -> None:
        """The controller changed: its connection state or warning now, its steps soon."""
        controller = self.controller
        if (controller.state, controller.reason, controller.mismatch, controller.machine) \
                != self._shown:
            self.refresh()
        elif not self._later.isActive():
            self._later.start()

    def refresh(self) -> None:
        controller = self.controller
        self._shown = (controller.state, controller.reason, controller.mismatch,
                       controller.machine)
        self.label.setText(f"{controller.address}: {controller.describe()}")
        warning = controller.mismatch
        self.warning.setText(f"⚠ {warning}" if warning else "")
        self.warning.setVisible(bool(warning))
        self.setToolTip(f"{controller.address}: {controller.describe()}"
                        + (f"\n{warning}" if warning else ""))


def short_address(host: str, port: int) -> str:
    """``:5001`` for a controller on this machine, else ``HOST:PORT``: what tells robots
    apart on a tab or a tag."""
    return f":{port}" if host in ("127.0.0.1", "localhost", "::1") else f"{host}:{port}"


def _swatch(colour: str) -> QIcon:
    pixmap = QPixmap(14, 14)
    pixmap.fill(QColor(colour))
    return QIcon(pixmap)


def _design_sha(document) -> str | None:
    """The SHA-256 of the open design's file as saved (None: never saved)."""
    return file_sha256(document.path) if document is not None else None


def _runnable(document):
    """A copy of the document's design to run: its includes resolved (SPEC section 8.3), so
    a reused design runs as the composite it stands for."""
    resolution = resolve_includes(copy.deepcopy(document.machine), document.path,
                                  profile=document.profile)
    return resolution.machine


def _file(document) -> str | None:
    return str(document.path) if document.path is not None else None
