"""The property browser: the properties of the selected state, transition or the machine.

A form per kind of element, on a stacked widget:

- state: id, initial, parent (a choice: moving it there places it inside), actions (the
  Action Selector edits them), position, size (composite states), colour (a colour dialog;
  Default puts the standard colours back);
- transition: id, source, target (a choice of states, or none), condition (the Code Editor
  edits it), priority with up/down buttons;
- machine: name, platform, constants (add, edit, remove).

The browser holds no truth: it fills its fields from ``document.machine`` whenever the document
or its selection changes, and every edit goes through a ``Document`` method (one undoable
command). An edit the model refuses (``ModelError``: a duplicate or invalid id, a value that is
not a literal...) shows the model's message under the form and puts the field back; nothing
changes.
The Parent, Target and Platform boxes apply a choice once it is made (:class:`ChoiceComboBox`), not
each entry the arrow keys pass.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, cast

from PySide6.QtCore import QEvent, QRectF, Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QAbstractItemView,
    QCheckBox,
    QColorDialog,
    QDoubleSpinBox,
    QFormLayout,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QLineEdit,
    QListWidget,
    QPushButton,
    QStackedWidget,
    QTableWidget,
    QTableWidgetItem,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from fsc.designer.action_selector import edit_actions
from fsc.designer.choice_box import ChoiceComboBox
from fsc.designer.code_editor import edit_condition
from fsc.designer.items import action_text
from fsc.errors import FscError, ModelError
from fsc.model import ACT_DECIDE, DECIDE_ACT, END_ABORTED, END_TARGET, is_identifier
from fsc.platform import builtin_profile_names

if TYPE_CHECKING:
    from fsc.designer.document import Document

NO_TARGET = "(none: stay in the state)"
TOP_LEVEL = "(top level)"


def _spin() -> QDoubleSpinBox:
    spin = QDoubleSpinBox()
    spin.setRange(-1e6, 1e6)
    spin.setDecimals(1)
    spin.setKeyboardTracking(False)  # one edit per value, not one per digit typed
    return spin


def _form(page: QWidget) -> QFormLayout:
    """A form at the top of ``page``; the space below stays empty instead of spreading it."""
    outer = QVBoxLayout(page)
    outer.setContentsMargins(0, 0, 0, 0)
    form = QFormLayout()
    form.setLabelAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
    outer.addLayout(form)
    outer.addStretch(1)
    return form


def _text_for(color: str) -> str:
    return "#1b1f23" if QColor(color).lightnessF() > 0.45 else "white"


def _row(*widgets: QWidget) -> QWidget:
    box = QWidget()
    layout = QHBoxLayout(box)
    layout.setContentsMargins(0, 0, 0, 0)
    for widget in widgets:
        layout.addWidget(widget)
    return box


class PropertyBrowser(QWidget):
    """Shows and edits the selected element's properties through the document.

    ``exec_dialog``, when set, runs the Action Selector and Code Editor dialogs instead of
    ``QDialog.exec`` (tests drive the dialogs with it).
    """

    def __init__(self, document: Document | None = None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document: Document | None = None
        self.element_id: str = ""
        self.kind: str = "machine"
        self.exec_dialog: Callable[[QWidget], bool] | None = None
        self.placement: Callable[[str, str | None], tuple[float, float]] | None = None
        self.drawn_rect: Callable[[str], QRectF] | None = None
        """``drawn_rect(state_id) -> QRectF``: a state's box as drawn (the scene's
        :meth:`~DiagramScene.state_rect`), for a size typed on one side only."""
        """``placement(state_id, parent_id) -> (x, y)``: where a state moved to another parent
        goes (the window gives the scene's :meth:`~DiagramScene.spot_for`); None: it stays."""
        self._filling = False
        self._target_choices: list[str] | None = None
        self.color_dialog: QColorDialog | None = None
        """The open colour dialog (non-modal: the canvas stays usable), if any."""

        self.title = QLabel()
        self.title.setObjectName("propertyTitle")
        font = self.title.font()
        font.setBold(True)
        self.title.setFont(font)
        self.stack = QStackedWidget()
        self.message = QLabel()
        self.message.setObjectName("propertyMessage")
        self.message.setWordWrap(True)
        self.message.setStyleSheet("color: #c62828;")
        self.message.setTextFormat(Qt.TextFormat.PlainText)

        self._build_state_page()
        self._build_transition_page()
        self._build_machine_page()
        self.multi_page = QLabel()
        self.multi_page.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.stack.addWidget(self.multi_page)

        layout = QVBoxLayout(self)
        layout.addWidget(self.title)
        layout.addWidget(self.stack, 1)
        layout.addWidget(self.message)
        for line_edit in (self.state_id, self.transition_id, self.machine_name):
            line_edit.installEventFilter(self)  # Escape puts back the model's value
        self.set_document(document)

    def eventFilter(self, watched, event) -> bool:  # noqa: N802 (Qt's name)
        if event.type() == QEvent.Type.KeyPress and event.key() == Qt.Key.Key_Escape:
            self.message.clear()
            self.refresh()
            watched.selectAll()
            return True
        return False

    # ---- pages ---------------------------------------------------------------------------

    def _build_state_page(self) -> None:
        self.state_page = QWidget()
        form = _form(self.state_page)
        self.state_id = QLineEdit()
        self.state_initial = QCheckBox("initial state")
        self.state_initial.setToolTip("Entered first (of the machine, or of its parent state). "
                                      "To change it, make another state initial.")
        self.state_parent = ChoiceComboBox()
        self.state_parent.setMaxVisibleItems(20)
        self.state_parent.setToolTip("The composite state holding this one; moving it there "
                                     "places it inside (one undo step)")
        self.state_actions = QListWidget()
        self.state_actions.setMaximumHeight(110)
        self.state_actions.setSelectionMode(QAbstractItemView.SelectionMode.NoSelection)
        self.edit_actions_button = QPushButton("Edit actions\u2026")
        self.state_x, self.state_y = _spin(), _spin()
        self.state_w, self.state_h = _spin(), _spin()
        self.state_w.setRange(0, 1e6)
        self.state_h.setRange(0, 1e6)
        for spin in (self.state_w, self.state_h):
            # 0: the container is sized to hold its children
            spin.setSpecialValueText("auto")
            spin.setToolTip("The container's size; auto (0): just big enough for its children")
        self.state_size_label = QLabel("Size:")
        self.state_size = _row(QLabel("w"), self.state_w, QLabel("h"), self.state_h)
        # SPEC section 8.3: a design reused as this state, and its constants overridden
        self.state_src = QLineEdit()
        self.state_src.setObjectName("stateSrc")
        self.state_src.setPlaceholderText("(none) or a .fsc path beside this design")
        self.state_src.setToolTip("Reuse another design as this state: it behaves as a "
                                  "composite whose states are that file's (read only here; "
                                  "Design > Open Included Design edits it)")
        self.state_overrides = QTableWidget(0, 2)
        self.state_overrides.setObjectName("stateOverrides")
        self.state_overrides.setHorizontalHeaderLabels(["Constant", "Value here"])
        self.state_overrides.horizontalHeader().setSectionResizeMode(
            QHeaderView.ResizeMode.Stretch)
        self.state_overrides.verticalHeader().hide()
        self.state_overrides.setMaximumHeight(110)
        self.state_overrides_label = QLabel("Overrides:")
        self.state_color = QPushButton()
        self.state_color.setObjectName("stateColor")
        self.state_color.setToolTip("The colour the state is drawn in (one undo step)")
        self.state_color_reset = QToolButton()
        self.state_color_reset.setText("Default")
        self.state_color_reset.setToolTip("Draw the state in the standard colours again")
        form.addRow("Id:", self.state_id)
        form.addRow("", self.state_initial)
        form.addRow("Parent:", self.state_parent)
        form.addRow("Actions:", self.state_actions)
        form.addRow("", self.edit_actions_button)
        form.addRow("Position:", _row(QLabel("x"), self.state_x, QLabel("y"), self.state_y))
        form.addRow(self.state_size_label, self.state_size)
        form.addRow("Colour:", _row(self.state_color, self.state_color_reset))
        form.addRow("Reuses design:", self.state_src)
        form.addRow(self.state_overrides_label, self.state_overrides)
        # ChoiceComboBox: browsing the closed box is not an edit
        self.state_end = ChoiceComboBox()
        self.state_end.setObjectName("stateEnd")
        self.state_end.addItem("no", "")
        self.state_end.addItem("target (done)", END_TARGET)
        self.state_end.addItem("aborted", END_ABORTED)
        self.state_end.setToolTip(
            "Reaching this state ends its design (CABSL's target_state / aborted_state): the "
            "transitions of a state that includes the design, or of a composite above, read "
            "it as state.done / state.aborted.")
        form.addRow("Ends its design:", self.state_end)
        self.stack.addWidget(self.state_page)
        self.state_end.committed.connect(lambda _i: self._end_chosen())
        self.state_src.editingFinished.connect(self._src_edited)
        self.state_overrides.cellChanged.connect(self._override_edited)

        self.state_id.editingFinished.connect(self._rename_from(self.state_id))
        self.state_initial.toggled.connect(self._initial_toggled)
        self.state_parent.committed.connect(self._parent_chosen)
        self.edit_actions_button.clicked.connect(self.open_action_selector)
        self.state_color.clicked.connect(lambda: self.choose_color([self.element_id]))
        self.state_color_reset.clicked.connect(
            lambda: self._apply(self._doc().set_state_color, [self.element_id], None))
        for spin in (self.state_x, self.state_y):
            spin.editingFinished.connect(self._position_edited)
        for spin in (self.state_w, self.state_h):
            spin.editingFinished.connect(self._size_edited)

    def _build_transition_page(self) -> None:
        self.transition_page = QWidget()
        form = _form(self.transition_page)
        self.transition_id = QLineEdit()
        self.transition_source = QLabel()
        self.transition_target = ChoiceComboBox()
        self.transition_target.setMaxVisibleItems(20)
        self.transition_condition = QLineEdit()
        self.transition_condition.setReadOnly(True)
        self.transition_condition.setPlaceholderText("(empty: always true)")
        self.edit_condition_button = QToolButton()
        self.edit_condition_button.setText("\u2026")
        self.edit_condition_button.setToolTip("Edit the condition in the Code Editor")
        self.transition_priority = QLabel()
        self.priority_up = QToolButton()
        self.priority_up.setArrowType(Qt.ArrowType.UpArrow)
        self.priority_up.setToolTip("Higher priority (checked earlier)")
        self.priority_down = QToolButton()
        self.priority_down.setArrowType(Qt.ArrowType.DownArrow)
        self.priority_down.setToolTip("Lower priority (checked later)")
        form.addRow("Id:", self.transition_id)
        form.addRow("Source:", self.transition_source)
        form.addRow("Target:", self.transition_target)
        form.addRow("Condition:", _row(self.transition_condition, self.edit_condition_button))
        priority = _row(self.transition_priority, self.priority_up, self.priority_down)
        cast(QHBoxLayout, priority.layout()).addStretch(1)  # _row lays out with a QHBoxLayout
        form.addRow("Priority:", priority)
        self.stack.addWidget(self.transition_page)

        self.transition_id.editingFinished.connect(self._rename_from(self.transition_id))
        self.transition_target.committed.connect(self._target_chosen)
        self.edit_condition_button.clicked.connect(self.open_code_editor)
        self.priority_up.clicked.connect(lambda: self.shift_priority(-1))
        self.priority_down.clicked.connect(lambda: self.shift_priority(+1))

    def _build_machine_page(self) -> None:
        self.machine_page = QWidget()
        form = _form(self.machine_page)
        self.machine_name = QLineEdit()
        # browsing the closed box only shows a profile; a real choice (or a typed path on
        # Enter / focus-out, through the line edit) applies, one undo step each
        self.machine_platform = ChoiceComboBox()
        self.machine_platform.setEditable(True)
        platform_edit = self.machine_platform.lineEdit()
        assert platform_edit is not None  # an editable combo box has a line edit
        platform_edit.setPlaceholderText("(none) or a .platform.toml path")
        self.constants = QTableWidget(0, 2)
        self.constants.setHorizontalHeaderLabels(["Constant", "Value"])
        self.constants.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Stretch)
        self.constants.verticalHeader().hide()
        self.constants.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.constants.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.add_constant_button = QPushButton("Add")
        self.remove_constant_button = QPushButton("Remove")
        form.addRow("Name:", self.machine_name)
        form.addRow("Platform:", self.machine_platform)
        self.platform_info = QLabel()
        self.platform_info.setWordWrap(True)
        form.addRow("", self.platform_info)
        # SPEC section 8.4: ChoiceComboBox, so browsing the closed box is not an edit
        self.machine_order = ChoiceComboBox()
        self.machine_order.setObjectName("machineOrder")
        self.machine_order.addItem("act, then decide", ACT_DECIDE)
        self.machine_order.addItem("decide, then act", DECIDE_ACT)
        self.machine_order.setToolTip(
            "The step order. act-decide (the paper's): a step runs the active states' actions, "
            "then takes a transition. decide-act (CABSL, XABSL): a step takes a transition "
            "first, then runs the actions of the states now active.")
        form.addRow("Step order:", self.machine_order)
        form.addRow("Constants:", self.constants)
        form.addRow("", _row(self.add_constant_button, self.remove_constant_button))
        self.stack.addWidget(self.machine_page)

        self.machine_name.editingFinished.connect(self._name_edited)
        self.machine_platform.committed.connect(lambda _i: self._platform_edited())
        platform_edit.editingFinished.connect(self._platform_edited)
        self.machine_order.committed.connect(lambda _i: self._order_chosen())
        self.constants.cellChanged.connect(self._constant_cell_changed)
        self.add_constant_button.clicked.connect(self.add_constant)
        self.remove_constant_button.clicked.connect(self.remove_constant)

    # ---- document ------------------------------------------------------------------------

    def set_document(self, document: Document | None) -> None:
        if self.document is not None:
            self.document.changed.disconnect(self.refresh)
            self.document.selectionChanged.disconnect(self._selection_changed)
            self.document.profileChanged.disconnect(self.refresh)
        self.document = document
        if document is not None:
            document.changed.connect(self.refresh)
            document.selectionChanged.connect(self._selection_changed)
            document.profileChanged.connect(self.refresh)
        self.message.clear()
        self.refresh()

    def _selection_changed(self) -> None:
        self.message.clear()
        self.refresh()

    def _current(self) -> tuple[str, str]:
        """(kind, id) of what the form shows: one selected element, else the machine."""
        if self.document is None:
            return "machine", ""
        ids = self.document.selected_ids()
        if len(ids) > 1:
            return "multiple", ""
        if len(ids) == 1 and ids[0]:
            kind = self.document.kind_of(ids[0])
            if kind in ("state", "transition"):
                return kind, ids[0]
        return "machine", ""

    def refresh(self) -> None:
        """Fill the form from the model (after any change or selection change)."""
        self._filling = True
        try:
            if self.document is None:
                self.setEnabled(False)
                self.title.setText("No design")
                return
            self.setEnabled(True)
            self.kind, self.element_id = self._current()
            if self.kind == "state":
                self._fill_state(self.document)
            elif self.kind == "transition":
                self._fill_transition(self.document)
            elif self.kind == "multiple":
                count = len(self.document.selected_ids())
                self.title.setText(f"{count} elements selected")
                self.multi_page.setText("Select one element to see its properties.")
                self.stack.setCurrentWidget(self.multi_page)
            else:
                self._fill_machine(self.document)
        finally:
            self._filling = False

    def _fill_state(self, document: Document) -> None:
        machine = document.machine
        state = machine.state(self.element_id)
        parent = machine.parent_of(state.id)
        self.title.setText(f"State {state.id}")
        self.state_id.setText(state.id)
        initial = (parent.initial_child if parent else machine.initial_state)
        is_initial = initial is state
        self.state_initial.setChecked(is_initial)
        self.state_initial.setEnabled(not is_initial)
        # any state but itself and its own descendants can hold it
        inside = {s.id for s in state.walk()}
        combo = self.state_parent
        combo.clear()
        combo.addItem(TOP_LEVEL, None)
        for state_id in sorted(machine.state_ids() - inside, key=str.lower):
            combo.addItem(state_id, state_id)
        combo.setCurrentIndex(max(0, combo.findData(parent.id if parent else None)))
        combo.settle()
        self.state_actions.clear()
        self.state_actions.addItems([action_text(a) for a in state.actions] or ["(no actions)"])
        self.state_x.setValue(state.x)
        self.state_y.setValue(state.y)
        composite = state.is_composite or state.w is not None
        self.state_size_label.setVisible(composite)
        self.state_size.setVisible(composite)
        self.state_w.setValue(state.w or 0.0)
        self.state_h.setValue(state.h or 0.0)
        color = state.color
        self.state_color.setText(color or "default")
        self.state_color.setStyleSheet(
            f"background-color: {color}; color: {_text_for(color)};" if color else "")
        self.state_color_reset.setEnabled(color is not None)
        self.state_src.setText(state.src or "")
        self.state_src.setEnabled(not state.children)  # its contents would be the file's
        self.state_end.setCurrentIndex(self.state_end.findData(state.end or ""))
        self.state_end.settle()
        self._fill_overrides(document, state)
        self.stack.setCurrentWidget(self.state_page)

    def _fill_overrides(self, document: Document, state) -> None:
        """One row per constant of the reused design: its own value as the placeholder, the
        override (if any) as the cell."""
        path = document.included_path(state.id)
        sub = document.includes.get(path)[0] if path is not None else None
        names = [c.id for c in sub.constants] if sub is not None else []
        names += [p.name for p in state.overrides if p.name not in names]
        given = {p.name: p.expr for p in state.overrides}
        own = {c.id: c.expr for c in sub.constants} if sub is not None else {}
        shown = state.src is not None
        self.state_overrides_label.setVisible(shown)
        self.state_overrides.setVisible(shown)
        self.state_overrides.setRowCount(len(names))
        for row, name in enumerate(names):
            key = QTableWidgetItem(name)
            key.setFlags(key.flags() & ~Qt.ItemFlag.ItemIsEditable)
            key.setToolTip(f"{name} = {own[name]} in {state.src}" if name in own
                           else f"{name}: not a constant of {state.src}")
            self.state_overrides.setItem(row, 0, key)
            value = QTableWidgetItem(given.get(name, ""))
            value.setToolTip(f"empty: {own.get(name, '?')}, the design's own value")
            self.state_overrides.setItem(row, 1, value)

    def _fill_transition(self, document: Document) -> None:
        machine = document.machine
        source, transition = machine.transition(self.element_id)
        self.title.setText(f"Transition {transition.id}")
        self.transition_id.setText(transition.id)
        self.transition_source.setText(source.id)
        combo = self.transition_target
        choices = sorted(machine.state_ids(), key=str.lower)
        if choices != self._target_choices:  # refilled only when states come or go
            self._target_choices = choices
            combo.clear()
            combo.addItem(NO_TARGET, None)
            for state_id in choices:
                combo.addItem(state_id, state_id)
        combo.setCurrentIndex(max(0, combo.findData(transition.target)))
        combo.settle()
        lang = f"[{transition.lang}] " if transition.lang else ""
        self.transition_condition.setText(lang + transition.cond)
        self.transition_condition.setToolTip(transition.cond)
        index = source.transitions.index(transition)
        count = len(source.transitions)
        rank = " (highest)" if index == 0 and count > 1 else ""
        self.transition_priority.setText(f"{index + 1} of {count}{rank}")
        self.priority_up.setEnabled(index > 0)
        self.priority_down.setEnabled(index < count - 1)
        self.stack.setCurrentWidget(self.transition_page)

    def _fill_machine(self, document: Document) -> None:
        machine = document.machine
        self.title.setText("Machine")
        self.machine_name.setText(machine.name)
        combo = self.machine_platform
        combo.clear()
        combo.addItem("", None)
        for name in builtin_profile_names():
            combo.addItem(name, name)
        if machine.platform and combo.findText(machine.platform) < 0:
            combo.addItem(machine.platform, machine.platform)
        combo.setCurrentIndex(combo.findText(machine.platform or ""))
        combo.settle()
        profile = document.profile
        if profile is not None:
            self.platform_info.setText(profile.description or profile.name)
        elif machine.platform:
            self.platform_info.setText("not loaded: see the Problems panel")
        else:
            self.platform_info.setText("none: conditions are checked for syntax only")
        self.machine_order.setCurrentIndex(self.machine_order.findData(machine.step_order))
        self.machine_order.settle()
        self.constants.setRowCount(len(machine.constants))
        for row, constant in enumerate(machine.constants):
            for column, text in ((0, constant.id), (1, constant.expr)):
                item = self.constants.item(row, column)
                if item is None:
                    self.constants.setItem(row, column, QTableWidgetItem(text))
                else:  # reuse: this may run inside the item's own setData (a cell edit)
                    item.setText(text)
        self.remove_constant_button.setEnabled(bool(machine.constants))
        self.stack.setCurrentWidget(self.machine_page)

    # ---- applying edits ------------------------------------------------------------------

    def _doc(self) -> Document:
        assert self.document is not None
        return self.document

    def choose_color(self, state_ids: list[str]) -> QColorDialog:
        """Open the colour dialog for ``state_ids``; its OK colours them (one undo step)."""
        if self.color_dialog is not None:
            self.color_dialog.close()
        current = self._doc().machine.state(state_ids[0]).color
        dialog = self.color_dialog = QColorDialog(QColor(current or "#eaf2fb"), self)
        dialog.setObjectName("stateColorDialog")
        dialog.setWindowTitle(f"Colour of {', '.join(state_ids)}")
        dialog.setOption(QColorDialog.ColorDialogOption.DontUseNativeDialog)
        dialog.colorSelected.connect(
            lambda c: self._apply(self._doc().set_state_color, state_ids, c.name()))
        dialog.open()
        return dialog

    def _apply(self, edit, *args, **kwargs) -> bool:
        """Run one document edit; on refusal show why and put the form back."""
        try:
            edit(*args, **kwargs)
        except FscError as exc:
            self.message.setText(str(exc))
            self.refresh()
            return False
        self.message.clear()
        return True

    def _rename_from(self, line_edit: QLineEdit):
        def rename() -> None:
            if self._filling or self.document is None:
                return
            old, new = self.element_id, line_edit.text().strip()
            if not old or new == old:
                return
            self._apply(self.document.rename, old, new)  # the document renames the selection
        return rename

    def _initial_toggled(self, checked: bool) -> None:
        if self._filling or self.kind != "state" or self.document is None:
            return
        if checked:
            self._apply(self.document.set_initial, self.element_id)
        else:
            self.refresh()

    def _position_edited(self) -> None:
        if self._filling or self.kind != "state" or self.document is None:
            return
        state = self.document.machine.state(self.element_id)
        x, y = self.state_x.value(), self.state_y.value()
        if (x, y) != (state.x, state.y):
            self._apply(self.document.move_states, {self.element_id: (x, y)})

    def _size_edited(self) -> None:
        if self._filling or self.kind != "state" or self.document is None:
            return
        state = self.document.machine.state(self.element_id)
        w, h = self.state_w.value() or None, self.state_h.value() or None
        if (w is None) != (h is None) and self.drawn_rect is not None:
            # one side typed, the other still auto: keep the other as it is drawn now
            drawn = self.drawn_rect(self.element_id)
            w, h = w or drawn.width(), h or drawn.height()
        if (w, h) != (state.w, state.h):
            self._apply(self.document.resize_state, self.element_id, w, h)

    def _parent_chosen(self, index: int) -> None:
        if self._filling or self.kind != "state" or self.document is None:
            return
        state_id = self.element_id
        parent = self.document.machine.parent_of(state_id)
        new_parent = self.state_parent.itemData(index)
        if new_parent == (parent.id if parent else None):
            return
        state = self.document.machine.state(state_id)
        spot = (self.placement(state_id, new_parent) if self.placement is not None
                else (state.x, state.y))
        self._apply(self.document.move_states, {state_id: spot}, None, {state_id: new_parent})

    def _target_chosen(self, index: int) -> None:
        if self._filling or self.kind != "transition" or self.document is None:
            return
        _, transition = self.document.machine.transition(self.element_id)
        target = self.transition_target.itemData(index)
        if target != transition.target:
            self._apply(self.document.set_target, self.element_id, target)

    def shift_priority(self, step: int) -> None:
        """Move the selected transition up (-1: higher priority) or down (+1)."""
        if self.kind != "transition" or self.document is None:
            return
        source, transition = self.document.machine.transition(self.element_id)
        new_index = source.transitions.index(transition) + step
        self._apply(self.document.move_transition, self.element_id, new_index)

    def open_code_editor(self) -> None:
        if self.kind != "transition":
            return
        self._apply(edit_condition, self.document, self.element_id, self,
                    exec_dialog=self.exec_dialog)

    def open_action_selector(self) -> None:
        if self.kind != "state":
            return
        self._apply(edit_actions, self.document, self.element_id, self,
                    exec_dialog=self.exec_dialog)

    def _name_edited(self) -> None:
        if self._filling or self.document is None:
            return
        name = self.machine_name.text().strip()
        if name != self.document.machine.name:
            self._apply(self.document.set_machine_name, name)

    def _platform_edited(self) -> None:
        if self._filling or self.document is None:
            return
        ref = self.machine_platform.currentText().strip() or None
        if ref != self.document.machine.platform:
            self._apply(self.document.set_platform, ref)

    def _src_edited(self) -> None:
        if self._filling or self.document is None or self.kind != "state":
            return
        src = self.state_src.text().strip() or None
        if src != self.document.machine.state(self.element_id).src:
            self._apply(self.document.set_state_src, self.element_id, src)

    def _override_edited(self, row: int, column: int) -> None:
        if self._filling or self.document is None or self.kind != "state" or column != 1:
            return
        name_item, value_item = self.state_overrides.item(row, 0), \
            self.state_overrides.item(row, 1)
        if name_item is None or value_item is None:
            return
        self._apply(self.document.set_override, self.element_id, name_item.text(),
                    value_item.text().strip() or None)

    def _end_chosen(self) -> None:
        if self._filling or self.document is None:
            return
        chosen = self.state_end.currentData() or None
        if chosen != self.document.machine.state(self.element_id).end:
            self._apply(self.document.set_state_end, self.element_id, chosen)

    def _order_chosen(self) -> None:
        if self._filling or self.document is None:
            return
        chosen = self.machine_order.currentData()
        if chosen != self.document.machine.step_order:
            # the default is not written into the file: act-decide is "no order attribute"
            self._apply(self.document.set_order, None if chosen == ACT_DECIDE else chosen)

    def _constant_cell_changed(self, row: int, column: int) -> None:
        if self._filling or self.document is None:
            return
        item = self.constants.item(row, column)
        if item is None:  # a cell changes only once it has an item
            return
        constant = self.document.machine.constants[row]
        text = item.text().strip()
        if column == 1:
            if text != constant.expr:
                self._apply(self.document.set_constant, constant.id, text)
            return
        if text != constant.id:
            self._apply(self._rename_constant, constant.id, text, constant.expr)

    def _rename_constant(self, old: str, new: str, expr: str) -> None:
        """No model operation renames a constant: remove and re-add, as one undo step."""
        if self.document is None:
            return
        if not is_identifier(new):
            raise ModelError(f"constant id {new!r} is not a valid identifier: use letters, "
                             "digits and '_', not starting with a digit")
        if any(c.id == new for c in self.document.machine.constants):
            raise ModelError(f"a constant with id {new!r} already exists")
        stack = self.document.undo_stack
        stack.beginMacro(f"Rename constant {old} to {new}")
        try:
            self.document.remove_constant(old)
            self.document.set_constant(new, expr)
        finally:
            stack.endMacro()

    def add_constant(self) -> None:
        if self.document is None:
            return
        machine = self.document.machine
        taken = {c.id for c in machine.constants}
        n = 1
        while f"constant{n}" in taken:
            n += 1
        if self._apply(self.document.set_constant, f"constant{n}", "0"):
            row = len(self.document.machine.constants) - 1
            self.constants.setCurrentCell(row, 0)
            item = self.constants.item(row, 0)
            if item is not None:  # refresh filled the new row
                self.constants.editItem(item)

    def remove_constant(self) -> None:
        if self.document is None:
            return
        row = self.constants.currentRow()
        constants = self.document.machine.constants
        if 0 <= row < len(constants):
            self._apply(self.document.remove_constant, constants[row].id)
