"""The Action Selector (the paper's Fig. 2, left): choose and order the actions of a state.

Left, the platform's actions with their descriptions and a filter box; right, the state's
actions in the order they run. Add (button, Enter or double-click on the left; Down leaves the
filter box for the list), Remove (button, Delete on the right), Up/Down (buttons, Ctrl+Up /
Ctrl+Down on the right). An action the
platform does not declare (or any action, in a design without a platform) can be added by typing
its id into the filter box and pressing Enter. Enter in the empty filter box is OK.

Under the state's list, the arguments of the action selected there (SPEC section 8.2): one
field per parameter the platform declares, labelled with its type, unit and range, the
default shown in the empty field (left empty, the default is used), each checked as it is
typed (:class:`ParameterEdit`, the Code Editor's field with the parameter's type) and
completing robot fields, constants and ``state.time``/``state.steps`` (Ctrl+Space, or while
typing a name). Without a platform any parameter can be given by name. OK is refused while a
field has an error.

The dialog only edits a list of actions; :func:`apply_actions` hands the chosen list to
``Document.set_actions``, so OK is one undoable step, arguments included. :func:`edit_actions`
does both for a state of a document.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from PySide6.QtCore import QEvent, QItemSelectionModel, QSortFilterProxyModel, Qt
from PySide6.QtGui import QStandardItem, QStandardItemModel
from PySide6.QtWidgets import (
    QAbstractItemView,
    QDialog,
    QDialogButtonBox,
    QFormLayout,
    QGridLayout,
    QGroupBox,
    QLabel,
    QLineEdit,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QTreeView,
    QVBoxLayout,
    QWidget,
)

from fsc.conditions.analysis import ConditionAnalysis, analyse_expression
from fsc.designer.code_editor import ConditionEdit, Issue
from fsc.designer.items import action_text
from fsc.errors import ModelError
from fsc.model import Action, Param, is_identifier

ID_ROLE = Qt.ItemDataRole.UserRole + 1
PARAMS_ROLE = Qt.ItemDataRole.UserRole + 2
"""The arguments an item of the state's list gives: a list of (name, expr)."""


class ParameterEdit(ConditionEdit):
    """One argument's field: the Code Editor's checking and completion, for an expression of
    ``expected`` type (None: any). Empty is fine when the parameter has a default (or is
    not declared and would be dropped)."""

    def __init__(self, parent: QWidget | None = None, *, context=None,
                 expected: str | None = None, optional: bool = True) -> None:
        self._expected = expected
        self._optional = optional
        super().__init__(parent, context=context)
        self.setPlaceholderText("")
        self.setLineWrapMode(ConditionEdit.LineWrapMode.NoWrap)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setFixedHeight(self.fontMetrics().height() + 12)

    def analyse(self, text: str) -> ConditionAnalysis:
        if not text.strip() and self._optional:
            return ConditionAnalysis(text, "empty")  # left empty: the default is used
        return analyse_expression(text, context=self._context, expected=self._expected)

    def keyPressEvent(self, event) -> None:  # noqa: N802 (Qt's name)
        if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter) \
                and not self._popup().isVisible():
            event.ignore()  # one line: Enter is the dialog's
            return
        super().keyPressEvent(event)


def _param_label(decl) -> str:
    """``x (float, m, -4.5 to 4.5)``: what a declared parameter takes."""
    bits = [decl.type]
    if getattr(decl, "unit", ""):
        bits.append(decl.unit)
    low, high = getattr(decl, "min", None), getattr(decl, "max", None)
    if low is not None or high is not None:
        bits.append(f"{'' if low is None else low} to {'' if high is None else high}")
    return f"{decl.name} ({', '.join(bits)})"


class ActionSelectorDialog(QDialog):
    """Pick the actions of one state from the platform's actions.

    ``available`` maps action id -> description (the profile's actions); ``current`` is the
    state's action ids in order. After OK, :meth:`actions` is the chosen list. With
    ``declared`` (a platform is set), actions the platform does not declare are marked.
    """

    def __init__(self, available: Mapping[str, str], current: Sequence[str | Action], *,
                 declared: bool = True, platform: str | None = None,
                 title: str = "Actions", parent: QWidget | None = None,
                 params: Mapping[str, Mapping] | None = None, context=None) -> None:
        super().__init__(parent)
        self._declared = declared
        self._param_decls = dict(params or {})
        """Action id -> {parameter name: ParamDecl} (the profile's, declaration order)."""
        self._context = context
        self.param_edits: dict[str, ParameterEdit] = {}
        """The fields of the action selected in the state's list, by parameter name."""
        self.setWindowTitle(title)
        self.resize(860, 440)
        self._descriptions = dict(available)

        self.filter_edit = QLineEdit()
        self.filter_edit.setPlaceholderText("Filter actions (Enter adds)")
        self.filter_edit.setClearButtonEnabled(True)

        self.model = QStandardItemModel(0, 2, self)
        self.model.setHorizontalHeaderLabels(["Action", "Description"])
        for action_id in sorted(available, key=str.lower):
            id_item = QStandardItem(action_id)
            id_item.setData(action_id, ID_ROLE)
            id_item.setEditable(False)
            desc_item = QStandardItem(available[action_id])
            desc_item.setEditable(False)
            desc_item.setToolTip(available[action_id])
            self.model.appendRow([id_item, desc_item])
        self.proxy = QSortFilterProxyModel(self)
        self.proxy.setSourceModel(self.model)
        self.proxy.setFilterCaseSensitivity(Qt.CaseSensitivity.CaseInsensitive)
        self.proxy.setFilterKeyColumn(-1)  # match the id or the description

        self.available_view = QTreeView()
        self.available_view.setModel(self.proxy)
        self.available_view.setRootIsDecorated(False)
        self.available_view.setAlternatingRowColors(True)
        self.available_view.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.available_view.header().setStretchLastSection(True)
        self.available_view.resizeColumnToContents(0)
        self.available_view.setColumnWidth(0, self.available_view.columnWidth(0) + 16)
        self.available_view.setAccessibleName("Platform actions")

        self.current_list = QListWidget()
        self.current_list.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.current_list.setAccessibleName("State actions")
        for action in current:
            if isinstance(action, Action):
                self._append_current(action.id, [(p.name, p.expr) for p in action.params])
            else:
                self._append_current(action)

        self.params_box = QGroupBox("Arguments")
        self.params_box.setObjectName("actionArguments")
        self.params_form = QFormLayout(self.params_box)
        self.new_param_name: QLineEdit | None = None
        """Without a platform: the box that names a new parameter of the selected action."""

        self.add_button = QPushButton("Add \u2192")
        self.remove_button = QPushButton("\u2190 Remove")
        self.up_button = QPushButton("Up")
        self.down_button = QPushButton("Down")
        self.message = QLabel()
        self.message.setObjectName("actionMessage")
        self.message.setWordWrap(True)

        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                        | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)

        middle = QVBoxLayout()
        middle.addStretch(1)
        for button in (self.add_button, self.remove_button, self.up_button, self.down_button):
            middle.addWidget(button)
        middle.addStretch(1)
        grid = QGridLayout()
        if not declared:
            heading = "Actions used in this design (no platform):"
        else:
            heading = f"Actions of platform {platform!r}:" if platform else "Platform actions:"
        self.available_label = QLabel(heading)
        grid.addWidget(self.available_label, 0, 0)
        grid.addWidget(QLabel("Actions of the state, in order:"), 0, 2)
        grid.addWidget(self.filter_edit, 1, 0)
        grid.addWidget(self.available_view, 2, 0)
        grid.addLayout(middle, 2, 1)
        grid.addWidget(self.current_list, 1, 2, 2, 1)
        grid.addWidget(self.params_box, 3, 0, 1, 3)
        grid.setColumnStretch(0, 4)
        grid.setColumnStretch(2, 3)
        grid.setRowStretch(2, 1)  # the lists grow, the arguments keep their height
        layout = QVBoxLayout(self)
        layout.addLayout(grid, 1)
        layout.addWidget(self.message)
        layout.addWidget(self.buttons)

        self.filter_edit.textChanged.connect(self._filter)
        self.available_view.doubleClicked.connect(lambda _index: self.add_selected())
        self.add_button.clicked.connect(self.add_selected)
        self.remove_button.clicked.connect(self.remove_current)
        self.up_button.clicked.connect(lambda: self.move_current(-1))
        self.down_button.clicked.connect(lambda: self.move_current(+1))
        self.current_list.currentRowChanged.connect(lambda _row: self._update_buttons())
        self.current_list.currentRowChanged.connect(lambda _row: self._show_params())
        self.available_view.selectionModel().selectionChanged.connect(
            lambda *_: self._update_buttons())
        # Keys are taken in an event filter: the dialog would otherwise treat Enter as OK.
        for widget in (self.filter_edit, self.available_view, self.current_list):
            widget.installEventFilter(self)
        self._update_buttons()
        self._show_params()
        self.filter_edit.setFocus()

    def eventFilter(self, watched, event) -> bool:  # noqa: N802 (Qt's name)
        if event.type() != QEvent.Type.KeyPress:
            return False
        key, ctrl = event.key(), bool(event.modifiers() & Qt.KeyboardModifier.ControlModifier)
        enter = key in (Qt.Key.Key_Return, Qt.Key.Key_Enter)
        if watched is self.filter_edit and enter:
            self._add_from_filter()
        elif watched is self.filter_edit and key == Qt.Key.Key_Down:
            self.available_view.setFocus()  # from the filter down into the list, as in a menu
        elif watched is self.new_param_name and self.new_param_name is not None and enter:
            self.add_parameter(self.new_param_name.text().strip())
        elif watched is self.available_view and enter:
            self.add_selected()
        elif watched is self.current_list and key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace):
            self.remove_current()
        elif watched is self.current_list and ctrl and key in (Qt.Key.Key_Up, Qt.Key.Key_Down):
            self.move_current(-1 if key == Qt.Key.Key_Up else +1)
        else:
            return False
        return True

    # ---- the state's list ----------------------------------------------------------------

    # Shadows QWidget.actions (the widget's QActions, unused here): the dialog's public API.
    def actions(self) -> list[str]:  # type: ignore[override]
        """The chosen action ids, in order."""
        return [self.current_list.item(i).data(ID_ROLE)
                for i in range(self.current_list.count())]

    def chosen(self) -> list[Action]:
        """The chosen actions with the arguments given (empty fields left out), in order."""
        out = []
        for i in range(self.current_list.count()):
            item = self.current_list.item(i)
            params = [Param(n, e) for n, e in item.data(PARAMS_ROLE) if e.strip()]
            out.append(Action(item.data(ID_ROLE), params))
        return out

    def _append_current(self, action_id: str, params: list[tuple[str, str]] | None = None
                        ) -> None:
        item = QListWidgetItem()
        item.setData(ID_ROLE, action_id)
        item.setData(PARAMS_ROLE, list(params or []))
        self._label(item)
        description = self._descriptions.get(action_id)
        if description is None and self._declared:
            item.setForeground(Qt.GlobalColor.darkRed)
            item.setToolTip(f"{action_id}: not declared by the platform")
        else:
            item.setToolTip(description or action_id)
        self.current_list.addItem(item)

    def add_action(self, action_id: str) -> bool:
        """Append ``action_id`` to the state's list (a state may run an action twice)."""
        if not is_identifier(action_id):
            self.message.setText(f"{action_id!r} is not a valid action id: use letters, "
                                 "digits and '_', not starting with a digit")
            return False
        self._append_current(action_id)
        self.current_list.setCurrentRow(self.current_list.count() - 1)
        self.message.clear()
        return True

    def add_selected(self) -> None:
        rows = sorted({index.row() for index in self.available_view.selectedIndexes()})
        if not rows and self.available_view.currentIndex().isValid():
            rows = [self.available_view.currentIndex().row()]
        for row in rows:
            self.add_action(self.proxy.index(row, 0).data(ID_ROLE))

    def _add_from_filter(self) -> None:
        """Enter in the filter box: add the only match, an exact match, or a new id."""
        text = self.filter_edit.text().strip()
        if not text:
            self.accept()  # type, Enter, type, Enter... and Enter on nothing is OK
            return
        matches = [self.proxy.index(r, 0).data(ID_ROLE) for r in range(self.proxy.rowCount())]
        if text in self._descriptions:
            chosen = text
        elif len(matches) == 1:
            chosen = matches[0]
        elif not matches:
            chosen = text  # not a platform action: the checker will say so if it matters
        else:
            self.message.setText(f"{len(matches)} actions match {text!r}: pick one, or type "
                                 "its full id")
            return
        if self.add_action(chosen):
            self.filter_edit.clear()

    def remove_current(self) -> None:
        row = self.current_list.currentRow()
        if row < 0:
            return
        self.current_list.takeItem(row)
        if self.current_list.count():
            self.current_list.setCurrentRow(min(row, self.current_list.count() - 1))
        self._update_buttons()

    def move_current(self, step: int) -> None:
        row = self.current_list.currentRow()
        new = row + step
        if row < 0 or not 0 <= new < self.current_list.count():
            return
        item = self.current_list.takeItem(row)
        self.current_list.insertItem(new, item)
        self.current_list.setCurrentRow(new)

    def _label(self, item: QListWidgetItem) -> None:
        given = [Param(n, e) for n, e in item.data(PARAMS_ROLE) if e.strip()]
        item.setText(action_text(Action(item.data(ID_ROLE), given)))

    # ---- the selected action's arguments -------------------------------------------------

    def _show_params(self) -> None:
        """Rebuild the argument fields for the action selected in the state's list."""
        while self.params_form.rowCount():
            self.params_form.removeRow(0)  # deletes the widgets (the new-name box is re-made)
        self.param_edits = {}
        self.new_param_name = None
        item = self.current_list.currentItem()
        if item is None:
            self.params_box.setTitle("Arguments (select an action of the state)")
            self.params_box.setEnabled(False)
            return
        self.params_box.setEnabled(True)
        action_id = item.data(ID_ROLE)
        self.params_box.setTitle(f"Arguments of {action_id}")
        given = dict(item.data(PARAMS_ROLE))
        decls = self._param_decls.get(action_id, {})
        for name, decl in decls.items():
            optional = decl.default is not None
            edit = self._param_field(name, given.get(name, ""), decl.type, optional)
            if optional:
                default = decl.default
                shown = ("true" if default else "false") if isinstance(default, bool) \
                    else repr(default)
                edit.setPlaceholderText(f"default {shown}")
            else:
                edit.setPlaceholderText("required")
            edit.setToolTip(getattr(decl, "description", "") or _param_label(decl))
            self.params_form.addRow(_param_label(decl) + ":", edit)
        undeclared = [n for n in given if n not in decls]
        for name in undeclared:
            edit = self._param_field(name, given[name], None, True)
            if self._declared:
                edit.setToolTip(f"{name}: not a parameter of {action_id} on this platform")
            self.params_form.addRow(f"{name}:", edit)
        if not self._declared:
            self.new_param_name = QLineEdit()
            self.new_param_name.setObjectName("newParameter")
            self.new_param_name.setPlaceholderText("parameter name, Enter adds")
            self.new_param_name.installEventFilter(self)
            self.params_form.addRow("New:", self.new_param_name)
        elif not decls and not undeclared:
            self.params_form.addRow(QLabel(f"{action_id} takes no parameters."))

    def _param_field(self, name: str, text: str, expected: str | None, optional: bool
                     ) -> ParameterEdit:
        edit = ParameterEdit(context=self._context, expected=expected, optional=optional)
        edit.setObjectName(f"param_{name}")
        edit.setPlainText(text)
        edit.textChanged.connect(lambda: self._param_edited(name))
        edit.issuesChanged.connect(lambda issues: self._show_issue(name, issues))
        self.param_edits[name] = edit
        edit.check()
        return edit

    def _param_edited(self, name: str) -> None:
        item = self.current_list.currentItem()
        if item is None or name not in self.param_edits:
            return
        given = dict(item.data(PARAMS_ROLE))
        given[name] = self.param_edits[name].toPlainText()
        # the design's order stays; a parameter given for the first time goes last
        item.setData(PARAMS_ROLE, list(given.items()))
        self._label(item)

    def _show_issue(self, name: str, issues: list[Issue]) -> None:
        errors = [i for i in issues if i.severity == "error"]
        if errors:
            self.message.setText(f"{name}: {errors[0].message}")
        elif not self.parameter_errors():
            self.message.clear()

    def parameter_errors(self) -> list[str]:
        """``name: message`` of every argument field (of the shown action) with an error."""
        return [f"{name}: {i.message}" for name, edit in self.param_edits.items()
                for i in edit.issues() if i.severity == "error"]

    def add_parameter(self, name: str) -> bool:
        """Without a platform: give the selected action a parameter ``name`` (its field gets
        the focus)."""
        item = self.current_list.currentItem()
        if item is None:
            return False
        if not is_identifier(name):
            self.message.setText(f"{name!r} is not a valid parameter name: use letters, "
                                 "digits and '_', not starting with a digit")
            return False
        if name not in dict(item.data(PARAMS_ROLE)):
            item.setData(PARAMS_ROLE, [*item.data(PARAMS_ROLE), (name, "")])
        self._show_params()
        self.param_edits[name].setFocus()
        return True

    def accept(self) -> None:
        errors = self.parameter_errors()
        if errors:
            self.message.setText(f"Fix the argument first: {errors[0]}")
            return
        super().accept()

    # ---- view state ----------------------------------------------------------------------

    def _filter(self, text: str) -> None:
        self.proxy.setFilterFixedString(text.strip())
        if self.proxy.rowCount():  # the first match is the one Enter adds: select it
            self.available_view.selectionModel().setCurrentIndex(
                self.proxy.index(0, 0), QItemSelectionModel.SelectionFlag.ClearAndSelect
                | QItemSelectionModel.SelectionFlag.Rows)
        self._update_buttons()

    def _update_buttons(self) -> None:
        row = self.current_list.currentRow()
        self.add_button.setEnabled(bool(self.available_view.selectedIndexes()))
        self.remove_button.setEnabled(row >= 0)
        self.up_button.setEnabled(row > 0)
        self.down_button.setEnabled(0 <= row < self.current_list.count() - 1)


def apply_actions(document, state_id: str, new: Sequence[str | Action]) -> bool:
    """Give ``state_id`` the actions ``new`` (ids, or actions with arguments) as one
    undoable step; False if nothing changed."""
    actions = [a if isinstance(a, Action) else Action(a) for a in new]
    for action in actions:
        if not is_identifier(action.id):
            raise ModelError(f"action id {action.id!r} is not a valid identifier")
    if document.machine.state(state_id).actions == actions:
        return False
    document.set_actions(state_id, actions)
    return True


def platform_actions(profile) -> dict[str, str]:
    """Action id -> description of a profile (empty without a platform)."""
    if profile is None:
        return {}
    return {action_id: getattr(decl, "description", "") or ""
            for action_id, decl in profile.actions.items()}


def edit_actions(document, state_id: str, parent: QWidget | None = None,
                 *, exec_dialog=None) -> bool:
    """Open the Action Selector for a state; on OK apply the change as one undoable step.

    ``exec_dialog`` runs the dialog and returns whether it was accepted (tests drive it); by
    default it runs modally. Returns whether anything changed.
    """
    state = document.machine.state(state_id)
    available = platform_actions(document.profile)
    declared = document.profile is not None
    if not declared:
        # No platform: offer the actions the design already uses, so they can be reused.
        used = {a.id for s in document.machine.all_states() for a in s.actions}
        available = {action_id: "" for action_id in used}
    from fsc.designer.code_editor import condition_context

    params = {a: decl.params for a, decl in document.profile.actions.items()} \
        if declared else {}
    dialog = ActionSelectorDialog(available, state.actions,
                                  declared=declared,
                                  platform=getattr(document.profile, "name", None),
                                  title=f"Actions of {state_id}", parent=parent,
                                  params=params, context=condition_context(document))
    accepted = exec_dialog(dialog) if exec_dialog else dialog.exec() == QDialog.DialogCode.Accepted
    if not accepted:
        return False
    return apply_actions(document, state_id, dialog.chosen())
