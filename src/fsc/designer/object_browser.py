"""The object browser: the machine as a tree, with a filter, in step with the selection.

The tree shows the machine, its states (composite states holding their children), and under
each state its actions (in order) and its outgoing transitions (in priority order); then the
notes on the canvas. The filter
keeps the rows whose name or details match, with their ancestors. Selecting rows selects their
elements through ``Document.select`` (an action row selects its state); when the document's
selection changes (the scene, the problems panel...), the tree follows.

After an edit the tree changes only the rows that differ from what the design now shows
(:func:`_tree`, compared with the rows shown): rows are inserted, removed, moved or relabelled
in place, so an edit of a big design costs about what it touched, and rows the edit left alone
keep their expansion and selection. The rows of states the edit did not change are reused, and
after an edit of some states' content only those states are looked at. An edit that inserts or
removes many rows fills the tree anew, which is cheaper then. Moving states, which happens on
every step of a drag, changes nothing the tree shows.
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
from fsc.io.xmlsafe import gc_paused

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


# A row of the tree, as a comparable value: (key, label, children). The key tells a row from
# its siblings across edits: (kind, id) for the machine, states, transitions and notes;
# (kind, id, n) for the n-th action of that name. The label is what the row shows:
# (text, details, element, tooltip, kind, bold).
Node = tuple
_REGISTERED = ("machine", "state", "transition", "note")
"""The kinds of row looked up by element id (for the selection)."""


def _tree(machine, profile, memo: dict | None = None, owners: dict | None = None,
          dirty: set[int] | None = None) -> Node:
    """The rows that show ``machine`` (``profile`` describes its actions), from the machine
    row down.

    ``memo`` (id of a state -> the state, what its rows depend on, its rows, its parent) is
    the last call's and becomes this one's: a state whose own fields and rows below are as
    then reuses its rows, so the tree of an edited big design is mostly not made again.
    ``owners`` (a state's or transition's id -> the state whose rows show it) is kept with
    it. ``dirty``: after an edit that changed only the content of some states (no state or
    transition added, removed, renamed or moved), the ids of those states and their
    ancestors: only they are looked at, the others are taken from ``memo`` as they are."""
    declared = getattr(profile, "actions", None)
    # (only the states looked at are written, each after its last read: no copy needed)
    old = memo if dirty is not None and memo is not None else dict(memo or {})
    if memo is not None and dirty is None:
        memo.clear()
        if owners is not None:
            owners.clear()

    def state(s, initial: bool, parent) -> Node:
        if dirty is not None and id(s) not in dirty and id(s) in old:
            return old[id(s)][2]
        child_initial = s.initial_child
        children = tuple(state(c, c is child_initial, s) for c in s.children)
        transitions = tuple((t.id, t.target, t.cond, t.lang) for t in s.transitions)
        depends = (s.id, initial, declared, tuple(a.id for a in s.actions), transitions,
                   children)
        cached = old.get(id(s))
        if cached is not None and cached[0] is s and cached[1] == depends:
            node = cached[2]
        else:
            node = _state_rows(s, initial, declared, children)
        if memo is not None:
            memo[id(s)] = (s, depends, node, parent)
        if owners is not None:
            owners[s.id] = s
            for t in transitions:
                owners[t[0]] = s
        return node

    initial = machine.initial_state
    rows = [state(s, s is initial, None) for s in machine.states]
    rows.extend((("note", note.id), (note.id, f"note: {note_summary(note.text) or '(empty)'}",
                                     note.id, note.text or "(an empty note)", "note", False), ())
                for note in machine.notes)
    name = machine.name or "(unnamed machine)"
    return (("machine", ""), (name, "machine", "", "", "machine", False), tuple(rows))


def _rows_moved(old: tuple, new: tuple, limit: int) -> int:
    """About how many rows an update from the rows ``old`` to ``new`` inserts or removes
    (counting stops once past ``limit``)."""
    if old == new:
        return 0
    count = 0
    old_keys = [n[0] for n in old]
    new_keys = [n[0] for n in new]
    if old_keys != new_keys:
        count = len(set(old_keys).symmetric_difference(new_keys))
    by_key = {n[0]: n for n in old}
    for node in new:
        if count > limit:
            break
        was = by_key.get(node[0])
        if was is not None and was is not node and was[2] != node[2]:
            count += _rows_moved(was[2], node[2], limit - count)
    return count


def _state_rows(s, initial: bool, declared, children: tuple) -> Node:
    """The row of state ``s`` with its actions, transitions and then ``children``'s rows."""
    details = ("composite " if s.is_composite else "") + "state" + \
        (", initial" if initial else "")
    rows: list[Node] = []
    seen: dict[str, int] = {}
    for action in s.actions:
        description = ""
        if declared is not None:
            decl = declared.get(action.id)
            description = decl.description if decl else "not declared by the platform"
        n = seen[action.id] = seen.get(action.id, -1) + 1
        rows.append((("action", action.id, n), (
            action.id, f"action: {description}" if description else "action", s.id,
            f"action {action.id} of {s.id}" + (f": {description}" if description else ""),
            "action", False), ()))
    for priority, transition in enumerate(s.transitions, start=1):
        target = transition.target or "(no target)"
        cond = f"[{transition.lang}] {transition.cond}" if transition.lang else \
            transition.cond or "always"
        rows.append((("transition", transition.id), (
            f"{transition.id} \u2192 {target}", f"#{priority}  {cond}", transition.id,
            f"{transition.id}: {s.id} \u2192 {target}, priority {priority}, when {cond}",
            "transition", False), ()))
    rows.extend(children)
    return (("state", s.id), (s.id, details, s.id, "", "state", initial), tuple(rows))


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
        self._shown: Node | None = None  # the rows the model holds (None: none yet)
        self._notes: tuple = ()
        self._memo: dict = {}  # see _tree
        self._owners: dict = {}
        self._syncing = False
        self._restoring = False
        self._collapsed: set[str] = set()
        self._items: dict[str, QStandardItem] = {}
        # what one update did so far (see _update)
        self._renamed: list[QStandardItem] = []
        self._placed: list[QStandardItem] = []
        self._gone: set[str] = set()
        self._made: set[str] = set()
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
        self._collapsed.clear()
        self._clear()
        if document is not None:
            document.modelChanged.connect(self._model_changed)
            document.selectionChanged.connect(self.sync_selection)
        if document is not None and fills_later(document.machine):
            # a big design: the canvas paints first, the tree is filled just after
            self._fill_timer.start()
            return
        self.refresh()

    def _model_changed(self, change) -> None:
        if change.structure or change.renamed:
            self.refresh()
        elif change.content:
            self.refresh(self._content_of(change.content))
        # (a move or resize changes nothing the tree shows)
        elif change.view and self.document is not None and self._shown is not None \
                and _notes_outline(self.document.machine) != self._notes:
            self.refresh()  # a note added, deleted or written

    MOST_ROWS_MOVED = 60
    """An edit that would insert or remove more rows than this (a paste or delete of many
    states) fills the tree anew: each insertion or removal costs the filter and the view
    a walk of the rows, about a 100th of a fill."""

    def _content_of(self, ids: set[str]) -> set[int] | None:
        """The states (ids of the objects) whose rows show the elements ``ids``, with their
        ancestors; None if one is not known (the machine's own content: the platform may
        describe every action anew)."""
        if self._shown is None:
            return None
        states: set[int] = set()
        for element in ids:
            state = self._owners.get(element)
            if state is None:
                return None
            while state is not None and id(state) not in states:
                states.add(id(state))
                known = self._memo.get(id(state))
                if known is None:
                    return None
                state = known[3]
        return states

    def refresh(self, dirty: set[int] | None = None) -> None:
        """Bring the rows in line with the design (only those that differ), then show the
        document's selection. ``dirty``: only these states' content changed (see
        :func:`_tree`)."""
        self._fill_timer.stop()
        if self.document is None:
            self._clear()
            return
        machine = self.document.machine
        if self._shown is None:
            dirty = None
        # (the rows and what they show are made of many objects, none garbage: the
        # collector's passes over them and the kept tree cost a third of a big fill)
        with gc_paused():
            self._bring_in_line(machine, self.document.profile, dirty)
        self.sync_selection()

    def _bring_in_line(self, machine, profile, dirty: set[int] | None) -> None:
        """Update the rows that differ from ``machine``'s, or fill them all anew when that
        is cheaper (the first fill, an edit of many states)."""
        tree = _tree(machine, profile, self._memo, self._owners, dirty)
        self._notes = _notes_outline(machine)
        if tree != self._shown:
            self._syncing = True
            try:
                if self._shown is None or \
                        _rows_moved(self._shown[2], tree[2], self.MOST_ROWS_MOVED) > \
                        self.MOST_ROWS_MOVED:
                    self._fill(tree)
                    self._fit_columns()
                else:
                    self._widen_for(self._update(tree))
            finally:
                self._syncing = False

    def _clear(self) -> None:
        self._fill_timer.stop()
        self.model.removeRows(0, self.model.rowCount())
        self._items.clear()
        self._shown = None
        self._notes = ()
        self._memo.clear()
        self._owners.clear()

    def _fill(self, tree: Node) -> None:
        """Every row anew (expansion as the user left it)."""
        self.model.removeRows(0, self.model.rowCount())
        self._items = {}
        self.model.invisibleRootItem().appendRow(self._built(tree))
        self._shown = tree
        self._apply_expansion()

    def _built(self, node: Node) -> list[QStandardItem]:
        """The row of ``node`` with all its rows below, made outside the model, which then
        takes them at once: one insertion for the filter and the view to follow, not one a
        row (10,000 states: 35,000 rows, 2 s)."""
        holder = QStandardItem()
        self._add(holder, node)
        return holder.takeRow(0)

    def _add(self, parent: QStandardItem, node: Node) -> None:
        item = self._row(parent, node[1])
        for child in node[2]:
            self._add(item, child)

    def _update(self, tree: Node) -> list[QStandardItem]:
        """Change the rows shown into ``tree``'s: rows whose key stays are kept (relabelled
        if their label changed), others are inserted, removed or moved. Returns the rows
        with a new name in the Element column, or new there (with the rows below them)."""
        self._renamed = []  # rows whose text changed
        self._placed = []  # rows inserted or moved: expanded anew
        self._gone = set()  # elements whose rows were removed
        self._made = set()  # elements whose rows were made
        root = self.model.item(0)
        assert self._shown is not None
        self._relabel(root, self._shown[1], tree[1])
        self._update_rows(root, self._shown[2], tree[2])
        for element in self._gone - self._made:
            self._items.pop(element, None)
        self._shown = tree
        self._expand_placed(self._placed)
        return self._renamed + self._placed

    def _update_rows(self, item: QStandardItem, old: tuple, new: tuple) -> None:
        """Make ``item``'s rows, which show ``old``, show ``new``."""
        if old == new:
            return
        current = list(old)  # what item's rows show, row for row, as the edits go
        if [n[0] for n in current] == [n[0] for n in new]:
            for row, (was, node) in enumerate(zip(current, new, strict=True)):
                if was != node:
                    self._update_row(item, row, was, node)
            return
        if not old:
            self._placed.append(item)  # rows under a row that had none: expanded as new
        wanted = {n[0] for n in new}
        present = {n[0] for n in current}
        parked: dict[tuple, tuple[Node, list[QStandardItem]]] = {}
        row = 0
        while row < len(new):
            node = new[row]
            key = node[0]
            here = current[row] if row < len(current) else None
            if here is not None and here[0] == key:
                if here != node:
                    self._update_row(item, row, here, node)
                row += 1
            elif here is not None and here[0] not in wanted:
                if key not in present and key not in parked and here[0][0] == key[0]:
                    # the same kind of row in the same place under a new key (a rename):
                    # relabelled, not made again
                    present.discard(here[0])
                    present.add(key)
                    if key[0] in _REGISTERED:
                        self._gone.add(here[1][2])
                        self._made.add(node[1][2])
                        self._items[node[1][2]] = item.child(row)
                        if here[1][2] in self._collapsed:  # collapsed under its new name
                            self._collapsed.discard(here[1][2])
                            self._collapsed.add(node[1][2])
                    current[row] = node
                    self._update_row(item, row, here, node)
                    row += 1
                else:
                    self._remove(item, row, here)
                    present.discard(current.pop(row)[0])
            elif key in parked:
                was, cells = parked.pop(key)
                item.insertRow(row, cells)
                current.insert(row, was)
                present.add(key)
                self._placed.append(cells[0])
                if was != node:
                    self._update_row(item, row, was, node)
                row += 1
            elif key in present:
                ahead = next(i for i in range(row + 1, len(current)) if current[i][0] == key)
                if ahead == row + 1 and here is not None:
                    # the row here went further down: set it aside until its place comes
                    parked[here[0]] = (current.pop(row), item.takeRow(row))
                    present.discard(here[0])
                    continue
                cells = item.takeRow(ahead)
                item.insertRow(row, cells)
                current.insert(row, current.pop(ahead))
                self._placed.append(cells[0])
                if current[row] != node:
                    self._update_row(item, row, current[row], node)
                row += 1
            else:
                cells = self._built_here(node)
                item.insertRow(row, cells)
                current.insert(row, node)
                present.add(key)
                self._placed.append(cells[0])
                row += 1
        while len(current) > len(new):
            self._remove(item, len(current) - 1, current.pop())

    def _update_row(self, parent: QStandardItem, row: int, old: Node, new: Node) -> None:
        item = parent.child(row, 0)
        if old[1] != new[1]:
            self._relabel(item, old[1], new[1], parent.child(row, 1))
        self._update_rows(item, old[2], new[2])

    def _relabel(self, item: QStandardItem, old: tuple, new: tuple,
                 detail: QStandardItem | None = None) -> None:
        text, details, element, tooltip, kind, bold = new
        if detail is None:
            detail = self.model.item(item.row(), 1)
        if text != old[0]:
            item.setText(text)
            self._renamed.append(item)
        if element != old[2]:
            item.setData(element, ID_ROLE)
        if (tooltip or text) != (old[3] or old[0]):
            item.setData(tooltip or text, TOOLTIP_ROLE)
        if details != old[1]:
            detail.setText(details)
        if (tooltip or details) != (old[3] or old[1]):
            detail.setData(tooltip or details, TOOLTIP_ROLE)
        if bold != old[5]:
            self._set_bold(item, bold)

    @staticmethod
    def _set_bold(item: QStandardItem, bold: bool) -> None:
        if bold:
            font = item.font()
            font.setBold(True)
            item.setFont(font)
        else:
            item.setData(None, Qt.ItemDataRole.FontRole)  # as a row made plain

    def _built_here(self, node: Node) -> list[QStandardItem]:
        self._made.update(self._made_below(node))
        return self._built(node)

    @staticmethod
    def _made_below(node: Node) -> list[str]:
        """The looked-up elements of ``node``'s rows."""
        found: list[str] = []
        stack = [node]
        while stack:
            key, label, children = stack.pop()
            if label[4] in _REGISTERED:
                found.append(label[2])
            stack.extend(children)
        return found

    def _remove(self, parent: QStandardItem, row: int, node: Node) -> None:
        self._gone.update(self._made_below(node))
        parent.removeRow(row)

    def _expand_placed(self, placed: list[QStandardItem]) -> None:
        """Expand the rows just inserted or moved (and theirs) as the whole tree is: all but
        what the user collapsed; everything while a filter is typed (rows an edit makes
        match are shown expanded too)."""
        filtering = bool(self.filter_edit.text().strip())
        self._restoring = True
        try:
            if filtering:
                self.view.expandAll()
                return
            stack = list(placed)
            while stack:
                item = stack.pop()
                if not item.hasChildren():
                    continue
                index = self.proxy.mapFromSource(item.index())
                if index.isValid():
                    self.view.setExpanded(index, item.data(ID_ROLE) not in self._collapsed)
                stack.extend(item.child(row) for row in range(item.rowCount()))
        finally:
            self._restoring = False

    ELEMENT_SHARE = 0.6
    """The most of the panel's width the Element column takes (the Details beside it)."""

    def _fit_columns(self) -> None:
        """The Element column as wide as its names but at most :data:`ELEMENT_SHARE` of the
        panel, the Details column the rest: both show, without scrolling sideways (what is
        cut is elided, and each row's tooltip has it whole)."""
        room = self.view.viewport().width()
        wanted = self.view.sizeHintForColumn(0)
        self.view.setColumnWidth(0, max(60, min(wanted, int(room * self.ELEMENT_SHARE))))

    def _widen_for(self, items: list[QStandardItem]) -> None:
        """Widen the Element column, within :data:`ELEMENT_SHARE`, for new names after an
        edit: measured on those rows alone, as :meth:`_fit_columns` measures every row (it
        runs again when the panel is resized; a column left wider after a delete is fine)."""
        width = self.view.columnWidth(0)
        room = int(self.view.viewport().width() * self.ELEMENT_SHARE)
        if width >= room:
            return
        indent = self.view.indentation()
        wanted = 0
        stack = list(items)
        while stack:
            item = stack.pop()
            index = self.proxy.mapFromSource(item.index())
            if not index.isValid():
                continue  # filtered out
            depth, above = 1, index.parent()
            while above.isValid():
                depth, above = depth + 1, above.parent()
            wanted = max(wanted, self.view.sizeHintForIndex(index).width() + indent * depth)
            stack.extend(item.child(row) for row in range(item.rowCount()))
        if wanted > width:
            self.view.setColumnWidth(0, min(wanted, room))

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 (Qt's name)
        if watched is self.view.viewport() and event.type() == QEvent.Type.Resize:
            self._fit_columns()
        return super().eventFilter(watched, event)

    def _row(self, parent: QStandardItem, label: tuple) -> QStandardItem:
        # (setData and setFlags: half the time of setToolTip and setEditable, 35,000 rows)
        text, details, element, tooltip, kind, bold = label
        flags = _read_only_flags()
        item = QStandardItem(text)
        item.setData(element, ID_ROLE)
        item.setData(kind, KIND_ROLE)
        item.setData(tooltip or text, TOOLTIP_ROLE)
        item.setFlags(flags)
        if bold:
            self._set_bold(item, True)
        detail = QStandardItem(details)
        detail.setFlags(flags)
        detail.setData(tooltip or details, TOOLTIP_ROLE)
        parent.appendRow([item, detail])
        if kind in _REGISTERED:
            self._items[element] = item
        return item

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
