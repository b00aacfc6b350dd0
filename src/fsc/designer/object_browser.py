"""The object browser: the machine as a tree, with a filter, in step with the selection.

The tree shows the machine, its states (composite states holding their children), and under
each state its actions (in order) and its outgoing transitions (in priority order); then the
notes on the canvas. The filter
keeps the rows whose name or details match, with their ancestors. Selecting rows selects their
elements through ``Document.select`` (an action row selects its state); when the document's
selection changes (the scene, the problems panel...), the tree follows.

The tree is rebuilt from the model after a change only when what it shows changed: moving
states, which happens on every step of a drag, costs one cheap comparison.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import (
    QEvent,
    QItemSelection,
    QItemSelectionModel,
    QObject,
    QSortFilterProxyModel,
    Qt,
    QTimer,
    Signal,
)
from PySide6.QtGui import QStandardItem, QStandardItemModel
from PySide6.QtWidgets import QAbstractItemView, QLineEdit, QTreeView, QVBoxLayout, QWidget

from fsc.designer.progress import FILL_DELAY_MS, fills_later

if TYPE_CHECKING:
    from fsc.designer.document import Document

ID_ROLE = Qt.ItemDataRole.UserRole + 1
"""The element a row selects: a state, transition or note id ("" for the machine)."""
KIND_ROLE = Qt.ItemDataRole.UserRole + 2
"""``"machine"``, ``"state"``, ``"action"``, ``"transition"`` or ``"note"``."""
TOOLTIP_ROLE = Qt.ItemDataRole.ToolTipRole
_READ_ONLY: list[Qt.ItemFlag] = []


def _read_only_flags() -> Qt.ItemFlag:
    """A row's flags: an item's own, but not editable."""
    if not _READ_ONLY:
        _READ_ONLY.append(QStandardItem().flags() & ~Qt.ItemFlag.ItemIsEditable)
    return _READ_ONLY[0]


def _outline(machine) -> tuple:
    """What the tree shows, as a comparable value (positions excluded)."""

    def state(s) -> tuple:
        return (s.id, s.initial, tuple(a.id for a in s.actions),
                tuple((t.id, t.target, t.cond, t.lang) for t in s.transitions),
                tuple(state(c) for c in s.children))

    return (machine.name, machine.initial, tuple(state(s) for s in machine.states),
            _notes_outline(machine))


def _notes_outline(machine) -> tuple:
    return tuple((note.id, note.text) for note in machine.notes)


def note_summary(text: str, limit: int = 40) -> str:
    """A note's text on one line, cut at ``limit`` characters."""
    line = " ".join(text.split())
    return line if len(line) <= limit else line[:limit - 1] + "\u2026"


class ObjectBrowser(QWidget):
    """A filterable tree of the machine whose selection is the document's selection."""

    elementActivated = Signal(str)
    """A row was double-clicked or Enter pressed on it: the element's id ("" the machine), so
    the main window can bring it into view."""

    def __init__(self, document: Document | None = None, parent: QWidget | None = None
                 ) -> None:
        super().__init__(parent)
        self.document: Document | None = None
        self._outline: tuple | None = None
        self._syncing = False
        self._restoring = False
        self._collapsed: set[str] = set()
        self._items: dict[str, QStandardItem] = {}
        self._fill_timer = QTimer(self)
        self._fill_timer.setSingleShot(True)
        self._fill_timer.setInterval(FILL_DELAY_MS)
        self._fill_timer.timeout.connect(self.refresh)

        self.filter_edit = QLineEdit()
        self.filter_edit.setPlaceholderText("Filter states, transitions, actions, notes")
        self.filter_edit.setClearButtonEnabled(True)
        self.model = QStandardItemModel(0, 2, self)
        self.model.setHorizontalHeaderLabels(["Element", "Details"])
        self.proxy = QSortFilterProxyModel(self)
        self.proxy.setSourceModel(self.model)
        self.proxy.setRecursiveFilteringEnabled(True)  # keep ancestors of matching rows
        self.proxy.setFilterCaseSensitivity(Qt.CaseSensitivity.CaseInsensitive)
        self.proxy.setFilterKeyColumn(-1)
        self.view = QTreeView()
        self.view.setModel(self.proxy)
        self.view.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.view.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.view.setUniformRowHeights(True)
        self.view.setColumnWidth(0, 200)
        self.view.viewport().installEventFilter(self)  # the columns follow the panel's width

        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.filter_edit)
        layout.addWidget(self.view, 1)

        self.filter_edit.textChanged.connect(self._filter)
        self.view.selectionModel().selectionChanged.connect(self._view_selection_changed)
        self.view.activated.connect(lambda index: self.elementActivated.emit(
            index.siblingAtColumn(0).data(ID_ROLE)))
        self.view.collapsed.connect(lambda index: self._expansion_changed(index, False))
        self.view.expanded.connect(lambda index: self._expansion_changed(index, True))
        self.set_document(document)

    # ---- document ------------------------------------------------------------------------

    def set_document(self, document: Document | None) -> None:
        if self.document is not None:
            self.document.modelChanged.disconnect(self._model_changed)
            self.document.selectionChanged.disconnect(self.sync_selection)
        self.document = document
        self._outline = None
        self._collapsed.clear()
        if document is not None:
            document.modelChanged.connect(self._model_changed)
            document.selectionChanged.connect(self.sync_selection)
        if document is not None and fills_later(document.machine):
            # a big design: the canvas paints first, the tree is filled just after
            self.model.removeRows(0, self.model.rowCount())
            self._items.clear()
            self._fill_timer.start()
            return
        self.refresh()

    def _model_changed(self, change) -> None:
        if change.structure or change.content or change.renamed:
            # (a move or resize changes nothing the tree shows)
            if self.document is not None and fills_later(self.document.machine):
                # a big design: the canvas shows the edit first, the tree follows (its
                # rebuild took longer than the drop into a composite it shows)
                self._fill_timer.start()
            else:
                self.refresh()
        elif change.view and self.document is not None and self._outline is not None \
                and _notes_outline(self.document.machine) != self._outline[0][-1]:
            self.refresh()  # a note added, deleted or written

    def refresh(self) -> None:
        """Rebuild the tree if what it shows changed, then show the document's selection."""
        self._fill_timer.stop()
        if self.document is None:
            self.model.removeRows(0, self.model.rowCount())
            self._items.clear()
            self._outline = None
            return
        # the profile gives the actions' descriptions: a new one means a rebuild too
        outline = (_outline(self.document.machine), id(self.document.profile))
        if outline != self._outline:
            self._outline = outline
            self._rebuild()
        self.sync_selection()

    def _rebuild(self) -> None:
        if self.document is None:
            return
        machine = self.document.machine
        self._syncing = True
        try:
            self.model.removeRows(0, self.model.rowCount())
            self._items = {}
            # the rows are made under a machine row outside the model, which then takes the
            # whole tree at once: one insertion for the filter and the view to follow, not one
            # a row (10,000 states: 35,000 rows, 2 s)
            top = QStandardItem()
            root = self._row(top, machine.name or "(unnamed machine)", "machine", "", "",
                             "machine")
            initial = machine.initial_state
            for state in machine.states:
                self._add_state(root, state, state is initial)
            self._add_notes(root, machine.notes)
            self.model.invisibleRootItem().appendRow(top.takeRow(0))
            self._apply_expansion()
            self._fit_columns()
        finally:
            self._syncing = False

    ELEMENT_SHARE = 0.6
    """The most of the panel's width the Element column takes (the Details beside it)."""

    def _fit_columns(self) -> None:
        """The Element column as wide as its names but at most :data:`ELEMENT_SHARE` of the
        panel, the Details column the rest: both show, without scrolling sideways (what is
        cut is elided, and each row's tooltip has it whole)."""
        room = self.view.viewport().width()
        wanted = self.view.sizeHintForColumn(0)
        self.view.setColumnWidth(0, max(60, min(wanted, int(room * self.ELEMENT_SHARE))))

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 (Qt's name)
        if watched is self.view.viewport() and event.type() == QEvent.Type.Resize:
            self._fit_columns()
        return super().eventFilter(watched, event)

    def _row(self, parent: QStandardItem, text: str, details: str, element: str,
             tooltip: str, kind: str) -> QStandardItem:
        # (setData and setFlags: half the time of setToolTip and setEditable, 35,000 rows)
        flags = _read_only_flags()
        item = QStandardItem(text)
        item.setData(element, ID_ROLE)
        item.setData(kind, KIND_ROLE)
        item.setData(tooltip or text, TOOLTIP_ROLE)
        item.setFlags(flags)
        detail = QStandardItem(details)
        detail.setFlags(flags)
        detail.setData(tooltip or details, TOOLTIP_ROLE)
        parent.appendRow([item, detail])
        if kind in ("machine", "state", "transition"):
            self._items[element] = item
        return item

    def _add_state(self, parent: QStandardItem, state, initial: bool) -> None:
        details = ("composite " if state.is_composite else "") + "state" + \
            (", initial" if initial else "")
        item = self._row(parent, state.id, details, state.id, "", "state")
        if initial:
            font = item.font()
            font.setBold(True)
            item.setFont(font)
        profile = self.document.profile if self.document is not None else None
        declared = getattr(profile, "actions", None)
        for action in state.actions:
            description = ""
            if declared is not None:
                decl = declared.get(action.id)
                description = decl.description if decl else "not declared by the platform"
            self._row(item, action.id, f"action: {description}" if description else "action",
                      state.id, f"action {action.id} of {state.id}"
                      + (f": {description}" if description else ""), "action")
        for priority, transition in enumerate(state.transitions, start=1):
            target = transition.target or "(no target)"
            cond = f"[{transition.lang}] {transition.cond}" if transition.lang else \
                transition.cond or "always"
            self._row(item, f"{transition.id} \u2192 {target}", f"#{priority}  {cond}",
                      transition.id, f"{transition.id}: {state.id} \u2192 {target}, "
                      f"priority {priority}, when {cond}", "transition")
        child_initial = state.initial_child
        for child in state.children:
            self._add_state(item, child, child is child_initial)

    def _add_notes(self, parent: QStandardItem, notes) -> None:
        """A row per note, after the states (a note is on the canvas, not in a state)."""
        for note in notes:
            self._items[note.id] = self._row(parent, note.id,
                                             f"note: {note_summary(note.text) or '(empty)'}",
                                             note.id, note.text or "(an empty note)", "note")

    def _expansion_changed(self, index, expanded: bool) -> None:
        """Remember what the user collapsed, to keep it so across rebuilds."""
        if self._restoring:
            return
        (self._collapsed.discard if expanded else self._collapsed.add)(index.data(ID_ROLE))

    def _apply_expansion(self) -> None:
        self._restoring = True  # expandAll reports every row as expanded
        try:
            self.view.expandAll()
            for element in self._collapsed:
                item = self._items.get(element)
                if item is not None:
                    self.view.collapse(self.proxy.mapFromSource(item.index()))
        finally:
            self._restoring = False

    def _filter(self, text: str) -> None:
        self.proxy.setFilterFixedString(text.strip())
        if text.strip():
            self._restoring = True  # show every match, wherever it is, without forgetting
            try:
                self.view.expandAll()
            finally:
                self._restoring = False
        else:
            self._apply_expansion()
        self.sync_selection()

    # ---- selection, both ways ------------------------------------------------------------

    def selected_elements(self) -> list[str]:
        """Element ids of the selected rows, in tree order, each once."""
        ids: list[str] = []
        for index in self.view.selectionModel().selectedRows(0):
            element = index.data(ID_ROLE)
            if element is not None and element not in ids:
                ids.append(element)
        return ids

    def _view_selection_changed(self, *_args) -> None:
        if self._syncing or self.document is None:
            return
        ids = self.selected_elements()
        if len(ids) > 1 and "" in ids:
            ids.remove("")  # the machine row with others selected: the others count
        if ids != self.document.selected_ids():
            self._syncing = True
            try:
                self.document.select(ids)
            finally:
                self._syncing = False

    def sync_selection(self) -> None:
        """Select the rows of the document's selected elements (not an action row)."""
        if self._syncing or self.document is None:
            return
        selection = QItemSelection()
        first = None
        for element in self.document.selected_ids():
            item = self._items.get(element)
            if item is None:
                continue
            index = self.proxy.mapFromSource(item.index())
            if not index.isValid():
                continue  # filtered out
            last = index.siblingAtColumn(self.proxy.columnCount() - 1)
            selection.select(index, last)
            first = first or index
        self._syncing = True
        try:
            self.view.selectionModel().select(
                selection, QItemSelectionModel.SelectionFlag.ClearAndSelect)
            if first is not None:
                self.view.selectionModel().setCurrentIndex(
                    first, QItemSelectionModel.SelectionFlag.NoUpdate)
                self.view.scrollTo(first)
        finally:
            self._syncing = False
