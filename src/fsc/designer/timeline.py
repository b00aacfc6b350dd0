"""The timeline: a run's trace as a table and a slider to scrub back through its steps.

:class:`TraceModel` is a table model over :class:`~fsc.trace.StepRecord` rows (step, state,
actions with their arguments, transition, each active state's time and steps in state, SPEC
section 8.1, when the run kept them, then one column per robot input field with the value the
step's conditions read, when the run or the controller gave them; appended to as a run goes
on, so a long run costs one row per step).
:class:`Timeline` puts the table and a ``QSlider`` together: moving the slider (or clicking a
row) emits :attr:`Timeline.stepShown` with that step's record, and the Run panel shows it on
the diagram (the chain active during that step, the transition taken, each condition evaluated
with its value). :meth:`Timeline.open_trace` loads a saved SPEC section 7 trace into the same
view.
"""

from __future__ import annotations

import functools
from pathlib import Path

from PySide6.QtCore import QAbstractTableModel, QModelIndex, QPersistentModelIndex, Qt, Signal
from PySide6.QtGui import QFont
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHBoxLayout,
    QLabel,
    QSlider,
    QTableView,
    QVBoxLayout,
    QWidget,
)

from fsc.trace import StepRecord, read_trace

COLUMNS = ("Step", "State", "Actions", "Transition", "Time in state")
"""The fixed columns; the robot's input fields follow them."""

Clock = tuple[tuple[str, float, int], ...]
"""Each active state's (id, state.time, state.steps) during a step, outermost first."""
Inputs = dict[str, bool | int | float]
"""The robot's input fields during a step: dotted name -> value."""


def actions_text(record: StepRecord) -> str:
    """``Walk(x=1.5, speed=0.5), Kick``: the step's actions with their arguments' values."""
    args = record.args or ()
    out = []
    for i, action in enumerate(record.actions):
        given = args[i] if i < len(args) else {}
        out.append(f"{action}({', '.join(f'{k}={value_text(v)}' for k, v in given.items())})"
                   if given else action)
    return ", ".join(out)


def clock_text(clock: Clock | None) -> str:
    """``Play 0.05 s / 5, Seek 0.01 s / 1``: time (seconds) and steps in each active state."""
    return ", ".join(f"{state} {value_text(time)} s / {steps}"
                     for state, time, steps in clock or ())


def value_text(value) -> str:
    """A trace value as the run shows it: true/false, 0.5, 0.0 (a float reads as one)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = repr(value)  # 0.5, 0.0: a float still reads as one
        return text if len(text) <= 8 else f"{value:.6g}"
    return str(value)
AnyIndex = QModelIndex | QPersistentModelIndex
_DISPLAY, _FONT, _TOOLTIP = (int(Qt.ItemDataRole.DisplayRole), int(Qt.ItemDataRole.FontRole),
                             int(Qt.ItemDataRole.ToolTipRole))
"""What Qt passes a model's methods (its stubs type the parameters so)."""


@functools.cache
def _bold() -> QFont:
    """Made on first use: a font needs the application to exist."""
    font = QFont()
    font.setBold(True)
    return font


class TraceModel(QAbstractTableModel):
    """Trace records as table rows; the robot's inputs as columns after :data:`COLUMNS`."""

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.records: list[StepRecord] = []
        self.clocks: list[Clock | None] = []
        """Parallel to :attr:`records`: the step's clock (None: not known, e.g. a file)."""
        self.timed = False
        """Whether any step has a clock (else the time column is left out of sight)."""
        self.inputs: list[Inputs | None] = []
        """Parallel to :attr:`records`: the step's input values (None: not known)."""
        self.input_names: list[str] = []
        """The input columns, in the order first seen."""
        self._input_column: dict[str, int] = {}

    def rowCount(self, parent: AnyIndex = QModelIndex()) -> int:  # noqa: B008 (Qt's API)
        return 0 if parent.isValid() else len(self.records)

    def columnCount(self, parent: AnyIndex = QModelIndex()) -> int:  # noqa: B008
        return 0 if parent.isValid() else len(COLUMNS) + len(self.input_names)

    def data(self, index: AnyIndex, role: int = Qt.ItemDataRole.DisplayRole):
        # the view asks for a dozen roles per cell at every repaint, while steps come in:
        # the ones answered are tested first and cheaply, the others return at once
        if role == _DISPLAY:
            if not index.isValid():
                return None
            row, column = index.row(), index.column()
            record = self.records[row]
            if column == 0:
                return record.step
            if column == 1:
                return " / ".join(record.active)
            if column == 2:
                return actions_text(record)
            if column == 3:
                return record.transition or ""
            if column == 4:
                return clock_text(self.clocks[row])
            given = self.inputs[row]
            name = self.input_names[column - len(COLUMNS)]
            return value_text(given[name]) if given is not None and name in given else ""
        if role == _FONT:
            row, column = index.row(), index.column()
            if column < len(COLUMNS) or row <= 0:
                return None
            # an input that changed since the step before stands out from those that hold
            name = self.input_names[column - len(COLUMNS)]
            if self.input_value(row, name) != self.input_value(row - 1, name):
                return _bold()
            return None
        if role == _TOOLTIP and index.isValid():
            checked = self.records[index.row()].checked
            if checked is not None:
                return "\n".join(f"{tid}: {value}" for tid, value in checked) or \
                    "no condition evaluated"
        return None

    def headerData(self, section: int, orientation, role: int = Qt.ItemDataRole.DisplayRole):
        if orientation == Qt.Orientation.Horizontal:
            if role == Qt.ItemDataRole.DisplayRole:
                return COLUMNS[section] if section < len(COLUMNS) else \
                    self.input_names[section - len(COLUMNS)]
            if role == Qt.ItemDataRole.ToolTipRole and section >= len(COLUMNS):
                return f"robot.{self.input_names[section - len(COLUMNS)]}: its value in each step"
        return None

    def input_value(self, row: int, name: str):
        """The value of input ``name`` in row ``row`` (None when not known)."""
        given = self.inputs[row]
        return given.get(name) if given is not None else None

    def set_records(self, records: list[StepRecord],
                    clocks: list[Clock | None] | None = None,
                    inputs: list[Inputs | None] | None = None) -> None:
        self.beginResetModel()
        self.records = list(records)
        self.clocks = list(clocks) if clocks is not None else [None] * len(self.records)
        self.timed = any(self.clocks)
        self.inputs = list(inputs) if inputs is not None else [None] * len(self.records)
        if not self.records:
            self.input_names, self._input_column = [], {}
        for given in self.inputs:
            self._add_names(given)
        self.endResetModel()

    def append(self, records: list[StepRecord], clocks: list[Clock | None] | None = None,
               inputs: list[Inputs | None] | None = None) -> None:
        if not records:
            return
        for given in inputs or ():
            new = [n for n in given or () if n not in self._input_column]
            if new:
                first = len(COLUMNS) + len(self.input_names)
                self.beginInsertColumns(QModelIndex(), first, first + len(new) - 1)
                self._add_names(given)
                self.endInsertColumns()
        first = len(self.records)
        self.beginInsertRows(QModelIndex(), first, first + len(records) - 1)
        self.records.extend(records)
        self.clocks.extend(clocks if clocks is not None else [None] * len(records))
        self.timed = self.timed or any(clocks or ())
        self.inputs.extend(inputs if inputs is not None else [None] * len(records))
        self.endInsertRows()

    def _add_names(self, given: Inputs | None) -> None:
        for name in given or ():
            if name not in self._input_column:
                self._input_column[name] = len(self.input_names)
                self.input_names.append(name)


class Timeline(QWidget):
    """Trace table and step slider; see the module docstring."""

    stepShown = Signal(object)
    """The record of the step the user scrubbed to (None: the trace is empty)."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.model = TraceModel(self)
        self.source_label = "run"
        """What the trace shows: ``run`` (the live run) or a trace file's name."""
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setObjectName("timelineSlider")
        self.slider.setRange(0, 0)
        self.slider.setEnabled(False)
        self.slider.setPageStep(10)
        self.slider.valueChanged.connect(self._slider_moved)
        self.label = QLabel("no steps yet")
        self.label.setObjectName("timelineLabel")
        # one width whatever it says: a label that grew or shrank at every step re-laid the
        # whole panel out each time (a robot followed at hundreds of steps a second)
        self.label.setFixedWidth(self.label.fontMetrics().horizontalAdvance(
            "step 0000000 of 0000000") + 8)
        self.table = QTableView()
        self.table.setObjectName("traceTable")
        self.table.setModel(self.model)
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.table.verticalHeader().setVisible(False)
        self.table.verticalHeader().setDefaultSectionSize(20)
        header = self.table.horizontalHeader()
        # no column sized to its contents as rows come: that reads every row at each step
        # (a robot followed at 500 steps/s waited for it); see _update_range
        header.setStretchLastSection(True)
        self.table.clicked.connect(lambda index: self.show_step(index.row()))
        self._following = True
        self._sized = False

        row = QHBoxLayout()
        row.addWidget(QLabel("Timeline:"))
        row.addWidget(self.slider, 1)
        row.addWidget(self.label)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(row)
        layout.addWidget(self.table, 1)

    @property
    def records(self) -> list[StepRecord]:
        return self.model.records

    @property
    def position(self) -> int | None:
        """The step shown (an index into :attr:`records`), None when empty."""
        return self.slider.value() if self.records else None

    @property
    def at_end(self) -> bool:
        return not self.records or self.slider.value() == len(self.records) - 1

    def set_records(self, records: list[StepRecord], source_label: str = "run",
                    inputs: list[Inputs | None] | None = None) -> None:
        self.source_label = source_label
        self.model.set_records(records, inputs=inputs)
        self._update_range(follow=True)

    def append(self, records: list[StepRecord], clocks: list[Clock | None] | None = None,
               inputs: list[Inputs | None] | None = None) -> None:
        """New steps of the live run (with each step's clock and inputs, when known); the
        view follows them unless scrubbed back."""
        follow = self.at_end
        self.model.append(records, clocks, inputs)
        self._update_range(follow=follow)

    def clear(self) -> None:
        self.set_records([])

    def open_trace(self, path: str | Path) -> list[StepRecord]:
        """Show a saved trace; raises TraceError (with FILE:LINE) for a bad file."""
        records = read_trace(path)
        self.set_records(records, Path(path).name)
        return records

    def show_step(self, index: int) -> None:
        """Scrub to step ``index`` (clamped)."""
        if not self.records:
            return
        index = max(0, min(index, len(self.records) - 1))
        if self.slider.value() != index:
            self.slider.setValue(index)  # emits through _slider_moved
        else:
            self._slider_moved(index)

    def _update_range(self, follow: bool) -> None:
        n = len(self.records)
        self.table.setColumnHidden(COLUMNS.index("Time in state"), not self.model.timed)
        if n and not self._sized:
            # once, on the first steps: the columns as wide as what they hold (state names,
            # input values) instead of cut off; after that the user's widths stay
            self._sized = True
            self.table.resizeColumnsToContents()
            steps = self.table.fontMetrics().horizontalAdvance("0000000") + 12
            self.table.setColumnWidth(0, max(self.table.columnWidth(0), steps))
        elif not n:
            self._sized = False
        self.slider.blockSignals(True)
        self.slider.setRange(0, max(0, n - 1))
        self.slider.setEnabled(n > 0)
        self.slider.blockSignals(False)
        if n == 0:
            self.label.setText("no steps yet")
            self.stepShown.emit(None)
        elif follow:
            self.slider.blockSignals(True)
            self.slider.setValue(n - 1)
            self.slider.blockSignals(False)
            self._label(n - 1)
            self.table.scrollToBottom()
        else:
            self._label(self.slider.value())

    def _label(self, index: int) -> None:
        text = f"step {self.records[index].step} of {len(self.records)}"
        if self.source_label != "run":
            text += f" ({self.source_label})"
        metrics = self.label.fontMetrics()
        self.label.setText(metrics.elidedText(text, Qt.TextElideMode.ElideRight,
                                              self.label.width()))
        self.label.setToolTip(text)

    def _slider_moved(self, index: int) -> None:
        if not self.records:
            return
        self._label(index)
        self.table.selectRow(index)
        self.stepShown.emit(self.records[index])
