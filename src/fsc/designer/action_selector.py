"""The Action Selector (the paper's Fig. 2, left): choose and order the actions of a state.

Left, the platform's actions with their descriptions and a filter box; right, the state's
actions in the order they run. Add (button, Enter or double-click on the left), Remove (button,
Delete on the right), Up/Down (buttons, Ctrl+Up / Ctrl+Down on the right). An action the
platform does not declare (or any action, in a design without a platform) can be added by typing
its id into the filter box and pressing Enter.

The dialog only edits a list of ids; :func:`apply_actions` turns the difference into
``Document.remove_action/add_action/move_action`` calls inside one undo macro, so OK is one
undoable step. :func:`edit_actions` does both for a state of a document.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping

from PySide6.QtCore import QSortFilterProxyModel, Qt
from PySide6.QtGui import QKeySequence, QShortcut, QStandardItem, QStandardItemModel
from PySide6.QtWidgets import (
    QAbstractItemView,
    QDialog,
    QDialogButtonBox,
    QGridLayout,
    QLabel,
    QLineEdit,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QTreeView,
    QVBoxLayout,
    QWidget,
)

from fsc.errors import ModelError
from fsc.model import is_identifier

ID_ROLE = Qt.ItemDataRole.UserRole + 1


class ActionSelectorDialog(QDialog):
    """Pick the actions of one state from the platform's actions.

    ``available`` maps action id -> description (the profile's actions); ``current`` is the
    state's action ids in order. After OK, :meth:`actions` is the chosen list. With
    ``declared`` (a platform is set), actions the platform does not declare are marked.
    """

    def __init__(self, available: Mapping[str, str], current: list[str], *,
                 declared: bool = True, title: str = "Actions",
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._declared = declared
        self.setWindowTitle(title)
        self.resize(720, 420)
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
        self.available_view.setColumnWidth(0, 150)
        self.available_view.setAccessibleName("Platform actions")

        self.current_list = QListWidget()
        self.current_list.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.current_list.setAccessibleName("State actions")
        for action_id in current:
            self._append_current(action_id)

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
        grid.addWidget(QLabel("Platform actions:"), 0, 0)
        grid.addWidget(QLabel("Actions of the state, in order:"), 0, 2)
        grid.addWidget(self.filter_edit, 1, 0)
        grid.addWidget(self.available_view, 2, 0)
        grid.addLayout(middle, 2, 1)
        grid.addWidget(self.current_list, 1, 2, 2, 1)
        grid.setColumnStretch(0, 3)
        grid.setColumnStretch(2, 2)
        layout = QVBoxLayout(self)
        layout.addLayout(grid, 1)
        layout.addWidget(self.message)
        layout.addWidget(self.buttons)

        self.filter_edit.textChanged.connect(self._filter)
        self.filter_edit.returnPressed.connect(self._add_from_filter)
        self.available_view.doubleClicked.connect(lambda _index: self.add_selected())
        self.add_button.clicked.connect(self.add_selected)
        self.remove_button.clicked.connect(self.remove_current)
        self.up_button.clicked.connect(lambda: self.move_current(-1))
        self.down_button.clicked.connect(lambda: self.move_current(+1))
        self.current_list.currentRowChanged.connect(lambda _row: self._update_buttons())
        self.available_view.selectionModel().selectionChanged.connect(
            lambda *_: self._update_buttons())
        self._shortcut(self.available_view, Qt.Key.Key_Return, self.add_selected)
        self._shortcut(self.available_view, Qt.Key.Key_Enter, self.add_selected)
        self._shortcut(self.current_list, Qt.Key.Key_Delete, self.remove_current)
        self._shortcut(self.current_list, Qt.Key.Key_Backspace, self.remove_current)
        self._shortcut(self.current_list, QKeySequence("Ctrl+Up"), lambda: self.move_current(-1))
        self._shortcut(self.current_list, QKeySequence("Ctrl+Down"),
                       lambda: self.move_current(+1))
        self._update_buttons()
        self.filter_edit.setFocus()

    @staticmethod
    def _shortcut(widget: QWidget, key, slot) -> None:
        shortcut = QShortcut(QKeySequence(key), widget)
        shortcut.setContext(Qt.ShortcutContext.WidgetShortcut)
        shortcut.activated.connect(slot)

    # ---- the state's list ----------------------------------------------------------------

    def actions(self) -> list[str]:
        """The chosen action ids, in order."""
        return [self.current_list.item(i).data(ID_ROLE)
                for i in range(self.current_list.count())]

    def _append_current(self, action_id: str) -> None:
        item = QListWidgetItem(action_id)
        item.setData(ID_ROLE, action_id)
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

    # ---- view state ----------------------------------------------------------------------

    def _filter(self, text: str) -> None:
        self.proxy.setFilterFixedString(text.strip())
        if self.proxy.rowCount():
            self.available_view.setCurrentIndex(self.proxy.index(0, 0))
        self._update_buttons()

    def _update_buttons(self) -> None:
        row = self.current_list.currentRow()
        self.add_button.setEnabled(bool(self.available_view.selectedIndexes()))
        self.remove_button.setEnabled(row >= 0)
        self.up_button.setEnabled(row > 0)
        self.down_button.setEnabled(0 <= row < self.current_list.count() - 1)


def edit_script(old: list[str], new: list[str]) -> list[tuple]:
    """Model edits turning the action list ``old`` into ``new``.

    Returns ``("remove", index)``, ``("move", old_index, new_index)`` and ``("add", id,
    index)`` steps, applied in order: remove what is gone, reorder what stays, add what is new.
    Actions that merely move keep their identity (a move, not a remove + add).
    """
    steps: list[tuple] = []
    wanted = Counter(new)
    seen: Counter[str] = Counter()
    kept = []
    for action_id in old:
        seen[action_id] += 1
        kept.append(seen[action_id] <= wanted[action_id])
    work = list(old)
    for i in range(len(work) - 1, -1, -1):  # from the end, so earlier indexes stay valid
        if not kept[i]:
            steps.append(("remove", i))
            del work[i]
    # What stays, in the order it has in ``new``; then bring ``work`` into that order.
    available = Counter(work)
    order = []
    for action_id in new:
        if available[action_id] > 0:
            available[action_id] -= 1
            order.append(action_id)
    for i, action_id in enumerate(order):
        j = work.index(action_id, i)
        if j != i:
            steps.append(("move", j, i))
            work.insert(i, work.pop(j))
    # ``work`` is now a subsequence of ``new``: insert the rest where it belongs.
    for i, action_id in enumerate(new):
        if i >= len(work) or work[i] != action_id:
            steps.append(("add", action_id, i))
            work.insert(i, action_id)
    return steps


def apply_actions(document, state_id: str, new: list[str]) -> bool:
    """Give ``state_id`` the actions ``new`` as one undoable step; False if nothing changed."""
    for action_id in new:
        if not is_identifier(action_id):
            raise ModelError(f"action id {action_id!r} is not a valid identifier")
    old = [action.id for action in document.machine.state(state_id).actions]
    steps = edit_script(old, new)
    if not steps:
        return False
    stack = document.undo_stack
    stack.beginMacro(f"Change actions of {state_id}")
    try:
        for step in steps:
            if step[0] == "remove":
                document.remove_action(state_id, step[1])
            elif step[0] == "move":
                document.move_action(state_id, step[1], step[2])
            else:
                document.add_action(state_id, step[1], step[2])
    finally:
        stack.endMacro()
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
    dialog = ActionSelectorDialog(available, [a.id for a in state.actions],
                                  declared=declared, title=f"Actions of {state_id}", parent=parent)
    accepted = exec_dialog(dialog) if exec_dialog else dialog.exec() == QDialog.DialogCode.Accepted
    if not accepted:
        return False
    return apply_actions(document, state_id, dialog.actions())
