"""The main window (the paper's Fig. 1): menu bar, toolbox, scene, property browser, object
browser, and a Problems panel.

The window owns one :class:`~fsc.designer.document.Document` at a time; New and Open replace it
(after asking about unsaved work). Menus follow Qt's standard shortcuts (QKeySequence).
Dialogs that would block a test are reached through small methods (``ask_save_changes``,
``ask_open_path``, ``ask_save_path``, ``ask_restore``) that tests replace.
"""

from __future__ import annotations

from pathlib import Path
from typing import cast

from PySide6.QtCore import QBuffer, QIODevice, QPointF, QRectF, QSize, Qt, QTimer
from PySide6.QtGui import (
    QAction,
    QCloseEvent,
    QImage,
    QKeySequence,
    QPainter,
    QUndoGroup,
)
from PySide6.QtWidgets import (
    QApplication,
    QDockWidget,
    QFileDialog,
    QLabel,
    QLineEdit,
    QMainWindow,
    QMenu,
    QMessageBox,
    QToolBar,
    QWidget,
)

from fsc.designer import canvas_menu, help_menu, presentation, printing
from fsc.designer.clipboard import mime_data
from fsc.designer.design_menu import DESIGN_ACTIONS, DESIGN_MENU, DESIGN_TOOLBAR
from fsc.designer.disk_stamp import DiskStamp, changed_since
from fsc.designer.document import CLIPBOARD_MIME, Document, forget_sources
from fsc.designer.items import GRID, snap
from fsc.designer.panels import PANELS, Panel
from fsc.designer.problems_panel import summary as problem_summary
from fsc.designer.progress import Progress, fills_later
from fsc.designer.recovery import Autosaver, Recovery, RecoveryStore
from fsc.designer.scene import BuildCancelled, DiagramScene
from fsc.designer.settings import DesignerSettings
from fsc.designer.toolbox import Toolbox
from fsc.designer.view import DiagramView
from fsc.errors import FscError, ModelError
from fsc.io.atomic import atomic_write
from fsc.io.xmlsafe import gc_paused

APP_NAME = "FSC Designer"
CLIPBOARD_SPAN_MIME = "application/x-fsc-fragment-span"
"""The width of the copied states on the canvas: each paste goes that far to the right."""
CLIPBOARD_PARENT_MIME = "application/x-fsc-fragment-parent"
"""The id of the state the copied states were in (absent: top level); a paste goes there."""
BIG_FILE = 2_000_000
"""A design file this large (bytes) shows its progress dialog from the start."""
FILE_FILTER = "FSC designs (*.fsc);;All files (*)"


def _build_condition_parser() -> None:
    from fsc.conditions.parser import parse_condition

    parse_condition("true")


class MainWindow(QMainWindow):
    def __init__(self, document: Document | None = None, *, settings=None,
                 recovery_dir: Path | None = None, autosave_ms: int = 30_000,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.settings = DesignerSettings(settings)
        self.undo_group = QUndoGroup(self)
        self.document = document if document is not None else Document()
        self.scene = DiagramScene(self.document, self)
        self.view = DiagramView(self.scene)
        self.view.setObjectName("diagramView")
        self.setCentralWidget(self.view)
        self.toolbox = Toolbox(self.scene)
        self.panels: dict[str, QWidget] = {}
        """Every panel of :data:`fsc.designer.panels.PANELS` by key."""
        self.docks: dict[str, QDockWidget] = {}
        self.menus: dict[str, QMenu] = {}
        """The menus by id: ``file``, ``recent``, ``edit``, ``view``, ``panels``, ``design``."""
        # the window's actions by key (the designer's API since its first version): shadows
        # QWidget.actions(), which nothing here calls
        self.actions: dict[str, QAction] = {}  # type: ignore[assignment]
        self._paste_count = 0
        self.exec_dialog = None
        """When set, runs the Code Editor and Action Selector dialogs instead of their modal
        ``exec()`` (tests type into them with it)."""
        self.zoom_label = QLabel("100 %")
        self.problems_label = QLabel("")
        # the checker runs on the whole design: count problems once typing or a drag pauses
        self._problem_timer = QTimer(self)
        self._problem_timer.setSingleShot(True)
        self._problem_timer.setInterval(200)
        self._problem_timer.timeout.connect(self._update_problem_count)

        self._create_actions()
        self._create_menus()
        self._create_toolbar()
        # the side panels run the full height (Run's controls and the object tree need it);
        # Problems and Build sit under the canvas only
        self.setCorner(Qt.Corner.BottomLeftCorner, Qt.DockWidgetArea.LeftDockWidgetArea)
        self.setCorner(Qt.Corner.BottomRightCorner, Qt.DockWidgetArea.RightDockWidgetArea)
        self._create_panels()
        self.statusBar().addPermanentWidget(self.problems_label)
        self.statusBar().addPermanentWidget(self.zoom_label)

        self.recovery_store = RecoveryStore(recovery_dir)
        self.autosaver = Autosaver(self.recovery_store, autosave_ms, self)
        # the condition parser is built while the new window waits for the user (once per
        # process), not when the first design is checked
        QTimer.singleShot(0, self, _build_condition_parser)

        self.scene.message.connect(self.show_message)
        self.scene.transitionActivated.connect(self.edit_condition)
        self.scene.stateActivated.connect(self.edit_actions)
        self.scene.includeActivated.connect(self.open_included)
        canvas_menu.install(self)  # right-click menus, View > Arrow Labels
        presentation.install(self)  # Edit > Add Note, View > Collapse or Expand
        printing.install(self)  # File > Print…
        help_menu.install(self)
        # a click (no drag) on the toolbox's State adds one where the user is looking
        self.toolbox.state_button.clicked.connect(
            lambda: self.scene.add_state_at(self.centre_of_view()))
        self.view.zoomChanged.connect(lambda z: self.zoom_label.setText(f"{z * 100:.0f} %"))
        self.resize(1400, 880)
        self._default_layout()
        self._restore_layout()
        self._attach(self.document)

    # ---- building the window -------------------------------------------------------------

    def _action(self, key: str, text: str, slot, shortcut=None, tip: str = "") -> QAction:
        action = QAction(text, self)
        if isinstance(shortcut, QKeySequence.StandardKey):
            action.setShortcuts(shortcut)  # every binding of the platform (Ctrl+Y, Ctrl+Shift+Z)
        elif shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
        if tip:
            action.setStatusTip(tip)
        action.triggered.connect(lambda checked=False: slot())
        self.actions[key] = action
        return action

    def _create_actions(self) -> None:
        S = QKeySequence.StandardKey
        a = self._action
        a("new", "&New", self.new_file, S.New, "Start a new design")
        a("open", "&Open…", self.open_file, S.Open, "Open a design")
        a("save", "&Save", self.save, S.Save, "Save the design")
        a("save_as", "Save &As…", self.save_as, S.SaveAs, "Save the design under a new name")
        a("export", "&Export Image…", self.export_image, "Ctrl+E", "Save the diagram as PNG/SVG")
        a("quit", "&Quit", self.close, S.Quit)
        undo = self.undo_group.createUndoAction(self, "&Undo")
        undo.setShortcuts(S.Undo)
        redo = self.undo_group.createRedoAction(self, "&Redo")
        redo.setShortcuts(S.Redo)
        self.actions["undo"], self.actions["redo"] = undo, redo
        a("cut", "Cu&t", self.cut, S.Cut)
        a("copy", "&Copy", self.copy, S.Copy)
        a("paste", "&Paste", self.paste, S.Paste)
        a("delete", "&Delete", self.delete_selection, S.Delete)
        a("rename", "Re&name", self.rename_selection, "F2",
          "Rename the selected state or transition on the canvas")
        a("select_all", "Select &All", self.scene.select_all, S.SelectAll)
        a("find", "&Find…", self.focus_find, S.Find)
        zoom_in = a("zoom_in", "Zoom &In", self.view.zoom_in, S.ZoomIn)
        # Ctrl+= too: on most layouts "+" needs Shift, and browsers and editors take Ctrl+=
        zoom_in.setShortcuts([*zoom_in.shortcuts(), QKeySequence("Ctrl+=")])
        a("zoom_out", "Zoom &Out", self.view.zoom_out, S.ZoomOut)
        a("zoom_reset", "&Actual Size", self.view.reset_zoom, "Ctrl+0")
        a("fit", "&Fit to Window", self.view.fit, "Ctrl+1")
        for spec in DESIGN_ACTIONS:
            a(spec.key, spec.text, lambda s=spec: s.slot(self), spec.shortcut, spec.tip)

    def _create_menus(self) -> None:
        bar = self.menuBar()
        acts = self.actions
        menus = self.menus
        file_menu = menus["file"] = bar.addMenu("&File")
        file_menu.addActions([acts["new"], acts["open"]])
        self.recent_menu = menus["recent"] = file_menu.addMenu("Open &Recent")
        file_menu.addSeparator()
        file_menu.addActions([acts["save"], acts["save_as"], acts["export"]])
        file_menu.addSeparator()
        file_menu.addAction(acts["quit"])
        edit = menus["edit"] = bar.addMenu("&Edit")
        edit.addActions([acts["undo"], acts["redo"]])
        edit.addSeparator()
        edit.addActions([acts["cut"], acts["copy"], acts["paste"], acts["delete"],
                         acts["rename"]])
        edit.addSeparator()
        edit.addActions([acts["select_all"], acts["find"]])
        view = menus["view"] = bar.addMenu("&View")
        view.addActions([acts["zoom_in"], acts["zoom_out"], acts["zoom_reset"], acts["fit"]])
        view.addSeparator()
        menus["panels"] = view.addMenu("&Panels")
        design = menus["design"] = bar.addMenu("&Design")
        for key in DESIGN_MENU:
            if key is None:
                design.addSeparator()
            else:
                design.addAction(acts[key])
        design.addSeparator()
        design.addAction(self._action(
            "open_included", "Open &Included Design", self.open_included, "Ctrl+Shift+I",
            "Open the design the selected state reuses (src=) in a window of its own"))
        self._rebuild_recent_menu()

    def _create_toolbar(self) -> None:
        bar = QToolBar("Main", self)
        bar.setObjectName("mainToolbar")
        bar.setIconSize(QSize(16, 16))
        for key in ("new", "open", "save", None, "undo", "redo", None, "zoom_in", "zoom_out",
                    "fit", None, "check", None, *DESIGN_TOOLBAR):
            if key is None:
                bar.addSeparator()
            elif key in ("undo", "redo"):
                bar.addAction(self._steady_undo_action(key))
            else:
                bar.addAction(self.actions[key])
        bar.addSeparator()
        self.find_edit = QLineEdit()
        self.find_edit.setObjectName("findEdit")
        self.find_edit.setPlaceholderText("Find state, transition or note")
        self.find_edit.setClearButtonEnabled(True)
        self.find_edit.setMaximumWidth(240)
        self.find_edit.returnPressed.connect(lambda: self.find(self.find_edit.text()))
        bar.addWidget(self.find_edit)
        self.addToolBar(bar)

    def _steady_undo_action(self, key: str) -> QAction:
        """A toolbar twin of Undo or Redo that always reads "Undo"/"Redo": the menu's action
        names the command ("Undo Add state State1"), which would resize the button and shift
        every tool after it on each edit. The full text goes to the tooltip."""
        menu_action = self.actions[key]
        label = "Undo" if key == "undo" else "Redo"
        twin = QAction(label, self)
        twin.setObjectName(f"toolbar{label}")
        twin.triggered.connect(self.undo_group.undo if key == "undo" else self.undo_group.redo)

        def follow() -> None:
            twin.setEnabled(menu_action.isEnabled())
            text = menu_action.text().replace("&", "")
            shortcut = menu_action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
            twin.setToolTip(f"{text} ({shortcut})" if shortcut else text)

        menu_action.changed.connect(follow)
        follow()
        self.actions[f"toolbar_{key}"] = twin
        return twin

    def _create_panels(self) -> None:
        """Every panel of :data:`~fsc.designer.panels.PANELS` in its dock."""
        for spec in PANELS:
            widget = spec.factory(self)
            dock = QDockWidget(spec.title, self)
            dock.setObjectName(f"{spec.key}Dock")
            dock.setWidget(widget)
            self.addDockWidget(spec.area, dock)
            if not spec.shown:
                dock.hide()
            if spec.tabify_with is not None:
                front = self.docks[spec.tabify_with]
                self.tabifyDockWidget(front, dock)
                front.raise_()
            self.panels[spec.key] = widget
            self.docks[spec.key] = dock
            self.menus["panels"].addAction(dock.toggleViewAction())

    # ---- the document --------------------------------------------------------------------

    def _attach(self, document: Document, fitted: bool = False) -> None:
        """Make ``document`` the window's; ``fitted``: the canvas was fitted to it while it
        was drawn."""
        old = getattr(self, "_attached", None)
        if old is not None:
            old.modifiedChanged.disconnect(self._update_title)
            old.pathChanged.disconnect(self._update_title)
            old.changed.disconnect(self._problem_timer.start)
            old.diagnosticsChanged.disconnect(self._problem_timer.start)
            self.undo_group.removeStack(old.undo_stack)
            if old is not document:
                old.retire()
        self.document = document
        self._attached = document
        self._disk_stamp: DiskStamp | None = None  # the file as this window last read it
        self.undo_group.addStack(document.undo_stack)
        self.undo_group.setActiveStack(document.undo_stack)
        if self.scene.document is not document:
            self.scene.set_document(document)
        for panel in self.panels.values():
            if getattr(panel, "document", None) is not document:
                cast(Panel, panel).set_document(document)
        document.modifiedChanged.connect(self._update_title)
        document.pathChanged.connect(self._update_title)
        document.changed.connect(self._problem_timer.start)
        document.diagnosticsChanged.connect(self._problem_timer.start)
        self.autosaver.set_document(document)
        self._paste_count = 0
        self._update_title()
        if fills_later(document.machine):
            # a big design: drawn first, counted once the window has painted
            self.problems_label.setText("Checking\u2026")
            self._problem_timer.start()
        else:
            self._update_problem_count()
        if not fitted:
            self.view.fit()

    def _update_title(self, *_) -> None:
        self.setWindowTitle(f"{self.document.display_name()}[*] — {APP_NAME}")
        self.setWindowModified(self.document.is_modified())

    def _update_problem_count(self) -> None:
        self.problems_label.setText(problem_summary(self.document.diagnostics()))

    def show_message(self, text: str) -> None:
        self.statusBar().showMessage(text, 6000)

    # ---- files ---------------------------------------------------------------------------

    def ask_save_changes(self) -> QMessageBox.StandardButton:
        buttons = (QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
                   | QMessageBox.StandardButton.Cancel)
        return QMessageBox.question(
            self, APP_NAME, f"{self.document.display_name()} has unsaved changes. Save them?",
            buttons, QMessageBox.StandardButton.Save)

    def ask_open_path(self) -> Path | None:
        name, _ = QFileDialog.getOpenFileName(self, "Open design", self._dialog_folder(),
                                              FILE_FILTER)
        return Path(name) if name else None

    def ask_save_path(self, title: str = "Save design as", filters: str = FILE_FILTER,
                      suffix: str = ".fsc") -> Path | None:
        name, _ = QFileDialog.getSaveFileName(self, title, str(self.proposed_path(suffix)),
                                              filters)
        return Path(name) if name else None

    def proposed_path(self, suffix: str = ".fsc") -> Path:
        """What a save dialog offers: the design's own file with ``suffix`` (an exported image
        is never offered the design's name), else the machine's name in the last folder."""
        if self.document.path is not None:
            return self.document.path.with_suffix(suffix)
        name = self.document.machine.name.strip()
        stem = name if name and all(c.isalnum() or c in "_-." for c in name) else "untitled"
        return Path(self._dialog_folder()) / f"{stem}{suffix}"

    def show_error(self, text: str) -> None:
        QMessageBox.warning(self, APP_NAME, text)

    def _dialog_folder(self) -> str:
        recent = self.settings.recent_files()
        return str(recent[0].parent) if recent else str(Path.cwd())

    def maybe_save(self) -> bool:
        """Before unsaved work is closed: ask; True when it is fine to go on."""
        if not self.document.is_modified():
            return True
        answer = self.ask_save_changes()
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

    def new_file(self) -> bool:
        if not self.maybe_save():
            return False
        self.autosaver.discard()
        self._attach(Document())
        return True

    def open_file(self, path: Path | str | None = None) -> bool:
        if not self.maybe_save():
            return False
        path = Path(path) if path is not None else self.ask_open_path()
        if path is None:
            return False
        progress = Progress(self, "Open", f"Reading {Path(path).name}…")
        try:
            if Path(path).is_file() and Path(path).stat().st_size > BIG_FILE:
                progress.show_now()  # a huge design: say so before the reading starts
            document = Document.open(path)
        except (FscError, OSError) as exc:
            progress.close()
            if not Path(path).exists():
                self.settings.remove_recent(Path(path))  # a recent file since deleted
                self._rebuild_recent_menu()
            self.show_error(f"Cannot open {path}:\n{exc}")
            return False
        # the progress steps let events through (the dialog's Cancel): no view of the scene
        # paints it until it is drawn whole and fitted (10,000 states: three quarters of the
        # open went on painting the half-drawn scene at the old zoom)
        views = self.scene.views()
        for view in views:
            view.setUpdatesEnabled(False)
        try:
            # drawing makes some twenty Python objects an item and none is garbage: the
            # collector's passes over them cost a fifth of the drawing of 10,000 states
            # (the design shown keeps it until the new one is drawn: its proof waits meanwhile)
            with gc_paused(), self.document.background_waits():
                if not self._draw_with_progress(document, progress):
                    return False
                self.autosaver.discard()
                self._attach(document, fitted=True)
        finally:
            for view in views:
                view.setUpdatesEnabled(True)
            progress.close()
        self._remember(path)
        self._disk_stamp = DiskStamp.of(path)
        if fills_later(document.machine):
            self.show_message(f"Opened {path}; checking it\u2026")  # the count follows
            # drawn now, before the event loop runs the panels' fill (its timers are due)
            self.repaint()
        else:
            repairs = [d for d in document.diagnostics() if d.line is not None]
            self.show_message(f"Opened {path}" + (f" ({len(repairs)} notes)" if repairs
                                                  else ""))
        return True

    def _draw_with_progress(self, document: Document, progress: Progress) -> bool:
        """Draw a just-opened design on the canvas, telling ``progress`` (a huge design
        takes a while); Cancel keeps the design the window had."""
        old = self.document
        total = sum(1 for _ in document.machine.all_states())
        try:
            # fitted before the items' pictures are chosen: chosen once, at the zoom shown
            self.scene.set_document(document, lambda done, of: progress.step(
                done, of, f"Drawing {total} states of {document.display_name()}…"),
                fit=self.view.fit)
        except BuildCancelled:
            self.scene.set_document(old)
            self.show_message(f"Opening {document.display_name()} cancelled")
            return False
        # (no step after the drawing: its events would run the search for the labels'
        # places, which is to follow the window's first paint)
        return True

    def save(self) -> bool:
        if self.document.path is None:
            return self.save_as()
        return self._save_to(self.document.path)

    def save_as(self, path: Path | str | None = None) -> bool:
        path = Path(path) if path is not None else self.ask_save_path()
        if path is None:
            return False
        if path.suffix == "":
            path = path.with_suffix(".fsc")
        return self._save_to(path)

    def ask_overwrite_changed(self, path: Path) -> bool:
        answer = QMessageBox.question(
            self, APP_NAME, f"{path.name} was changed on disk since this window opened or "
            "saved it (another window or program wrote it).\n\nReplace it with this design? "
            "(No leaves the file as it is; use Save As to keep both.)",
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
            QMessageBox.StandardButton.No)
        return answer == QMessageBox.StandardButton.Yes

    def _save_to(self, path: Path) -> bool:
        same = self.document.path is not None and _same_file(path, self.document.path)
        if same and changed_since(path, self._disk_stamp) and \
                not self.ask_overwrite_changed(path):
            self.show_message(f"Not saved: {path.name} changed on disk")
            return False
        try:
            self.document.save(path)
        except (FscError, OSError) as exc:
            self.show_error(f"Cannot save {path}:\n{exc}\nThe file on disk is unchanged.")
            return False
        self._disk_stamp = DiskStamp.of(path)
        self.autosaver.discard()
        self._remember(path)
        self._update_title()
        self.show_message(f"Saved {path}")
        return True

    def _remember(self, path: Path) -> None:
        self.settings.add_recent(path)
        self._rebuild_recent_menu()

    def _clear_recent(self) -> None:
        self.settings.clear_recent()
        self._rebuild_recent_menu()

    def _rebuild_recent_menu(self) -> None:
        self.recent_menu.clear()
        files = self.settings.recent_files()
        for i, path in enumerate(files, 1):
            action = self.recent_menu.addAction(f"&{i} {path.name}")
            action.setStatusTip(str(path))
            action.setData(str(path))
            action.triggered.connect(lambda checked=False, p=path: self.open_file(p))
        self.recent_menu.setEnabled(bool(files))
        if files:
            self.recent_menu.addSeparator()
            clear = self.recent_menu.addAction("Clear Recent Files")
            clear.triggered.connect(self._clear_recent)

    def render_image(self, scale: float = 2.0) -> QImage:
        """The whole diagram as an image (selection not drawn)."""
        rect = self.scene.items_rect().adjusted(-20, -20, 20, 20)
        if rect.isEmpty():
            rect = QRectF(0, 0, 200, 100)
        image = QImage(int(rect.width() * scale), int(rect.height() * scale),
                       QImage.Format.Format_ARGB32)
        image.fill(Qt.GlobalColor.white)
        selection = self.document.selected_ids()
        self.document.select([])
        painter = QPainter(image)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        self.scene.exporting = True
        try:
            self.scene.render(painter, QRectF(image.rect()), rect)
        finally:
            self.scene.exporting = False
            painter.end()
        self.document.select(selection)
        return image

    def export_image(self, path: Path | str | None = None) -> bool:
        path = Path(path) if path is not None else self.ask_save_path(
            "Export image", "PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)",
            ".png")
        if path is None:
            return False
        buffer = QBuffer()
        buffer.open(QIODevice.OpenModeFlag.WriteOnly)
        if path.suffix.lower() == ".svg":
            self._export_svg(buffer)
        elif path.suffix.lower() == ".pdf":
            self._export_pdf(buffer)
        else:
            self.render_image().save(buffer, "PNG")  # type: ignore[call-overload]
        data = bytes(buffer.data().data())
        ok = bool(data)
        try:  # drawn in memory, then written atomically: never through a link at ``path``
            if ok:
                atomic_write(path, data)
        except OSError:
            ok = False
        if not ok:
            self.show_error(f"Cannot write {path}")
            return False
        self.show_message(f"Exported {path}")
        return True

    def _export_pdf(self, device: QIODevice) -> None:
        """The diagram on one PDF page of its own size (vector text and lines: it prints
        sharp at any size)."""
        from PySide6.QtCore import QMarginsF, QSizeF
        from PySide6.QtGui import QPageLayout, QPageSize, QPdfWriter

        rect = self.scene.items_rect().adjusted(-20, -20, 20, 20)
        if rect.isEmpty():
            rect = QRectF(0, 0, 200, 100)
        writer = QPdfWriter(device)
        writer.setTitle(self.document.machine.name or self.document.display_name())
        writer.setResolution(72)  # one scene unit a point
        writer.setPageLayout(QPageLayout(
            QPageSize(QSizeF(rect.width(), rect.height()), QPageSize.Unit.Point),
            QPageLayout.Orientation.Portrait, QMarginsF(0, 0, 0, 0)))
        selection = self.document.selected_ids()
        self.document.select([])
        try:
            self._paint_diagram(writer, rect)
        finally:
            self.document.select(selection)

    def _export_svg(self, device: QIODevice) -> None:
        from PySide6.QtSvg import QSvgGenerator

        rect = self.scene.items_rect().adjusted(-20, -20, 20, 20)
        generator = QSvgGenerator()
        generator.setOutputDevice(device)
        generator.setSize(rect.size().toSize())
        generator.setViewBox(QRectF(0, 0, rect.width(), rect.height()))
        generator.setTitle(self.document.machine.name or self.document.display_name())
        self._paint_diagram(generator, rect)

    def _paint_diagram(self, device, rect: QRectF) -> None:
        """Draw the diagram's ``rect`` onto a file's painting device (white behind, each
        item painted itself: vectors, not the canvas's cached pictures)."""
        painter = QPainter(device)
        self.scene.exporting = True
        try:
            self.scene.render(painter, QRectF(0, 0, rect.width(), rect.height()), rect)
        finally:
            self.scene.exporting = False
            painter.end()

    # ---- recovery ------------------------------------------------------------------------

    def ask_restore(self, recovery: Recovery, number: int = 1, total: int = 1
                    ) -> QMessageBox.StandardButton:
        buttons = (QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No
                   | QMessageBox.StandardButton.Discard)
        count = f" ({number} of {total})" if total > 1 else ""
        folder = f"\nin {recovery.original.parent}" if recovery.original else ""
        return QMessageBox.question(
            self, f"Restore {recovery.name()}? — {APP_NAME}",
            "FSC Designer did not close properly last time.\n\n"
            f"A recovery copy{count} of {recovery.name()}{folder}\n"
            f"autosaved {recovery.when()} exists.\n\n"
            "Restore it? (No keeps the copy for next time; Discard deletes it.)",
            buttons, QMessageBox.StandardButton.Yes)

    def start(self, path: Path | str | None = None) -> list[MainWindow]:
        """At start: open ``path`` (the command line's file), then offer each recovery copy
        over it (:meth:`offer_recovery`). Returns the other windows that restoring opened."""
        if path is not None:
            self.open_file(Path(path))
        return [w for w in self.offer_recovery() if w is not self]

    def offer_recovery(self) -> list[MainWindow]:
        """Offer each copy left by a crashed designer, one question per copy; returns the
        windows that got a restored design (empty: none restored).

        A copy of the file this window holds (unchanged) replaces it here, and so does any
        copy while this window holds an empty untitled design; any other copy opens in a
        window of its own, so restoring never closes the file the user asked for.
        "No" keeps the copy for next time; "Discard" deletes it."""
        pending = self.recovery_store.pending()
        for problem in self.recovery_store.problems:  # said once: the file is set aside
            self.show_message(f"A recovery file could not be read: {problem}")
        self.recovery_store.problems.clear()
        restored: list[MainWindow] = []
        for number, recovery in enumerate(pending, 1):
            answer = self.ask_restore(recovery, number, len(pending))
            if answer == QMessageBox.StandardButton.Discard:
                self.recovery_store.discard(recovery.key)
            elif answer == QMessageBox.StandardButton.Yes:
                target = self if self._may_restore_here(recovery, restored) else None
                if target is None:
                    target = MainWindow(settings=self.settings.qsettings,
                                        recovery_dir=self.recovery_store.directory,
                                        autosave_ms=self.autosaver.timer.interval())
                if self.restore(recovery, target):
                    restored.append(target)
                    target.show()
                elif target is not self:
                    target.deleteLater()
        return restored

    def _may_restore_here(self, recovery: Recovery, restored: list[MainWindow]) -> bool:
        doc = self.document
        if self in restored or doc.is_modified():
            return False
        if doc.path is None:
            return not doc.machine.states
        return recovery.original is not None and _same_file(recovery.original, doc.path)

    def restore(self, recovery: Recovery, window: MainWindow | None = None) -> bool:
        """Put the recovery copy into ``window`` (this one by default) as an unsaved design
        named after its original file; its source lines are dropped, since they are lines
        of the recovery copy and not of that file."""
        from fsc.io.fsc_format import read_fsc_bytes

        window = window if window is not None else self
        try:
            result = read_fsc_bytes(recovery.design.read_bytes(), file=str(recovery.design))
        except (FscError, OSError) as exc:
            self.show_error(f"Cannot restore {recovery.describe()}:\n{exc}")
            return False
        forget_sources(result.machine)
        document = Document(result.machine, recovery.original)
        document.undo_stack.resetClean()  # it differs from the file on disk: unsaved
        window._attach(document)
        # the copy is meant to replace its original as that file is now
        window._disk_stamp = DiskStamp.of(recovery.original) if recovery.original else None
        self.recovery_store.discard(recovery.key)
        window.autosaver.autosave()  # keep a copy until the user saves
        window.show_message(f"Restored {recovery.describe()}; save it to keep it")
        return True

    # ---- editing -------------------------------------------------------------------------

    def delete_selection(self) -> None:
        try:
            self.document.remove_elements(self.document.selected_ids())
        except ModelError as exc:
            self.show_message(str(exc))

    def rename_selection(self) -> bool:
        """Open the inline editor on the one selected state or transition (F2)."""
        ids = self.document.selected_ids()
        if len(ids) != 1 or self.document.kind_of(ids[0]) not in ("state", "transition"):
            self.show_message("Select one state or transition to rename")
            return False
        self.reveal(ids[0])
        self.view.setFocus(Qt.FocusReason.ShortcutFocusReason)  # the editor needs the keys
        self.scene.start_rename(ids[0])
        return True

    def copy(self) -> bool:
        data = self.document.copy_fragment(self.document.selected_ids())
        if data is None:
            self.show_message("Select states or notes to copy")
            return False
        formats = {CLIPBOARD_MIME: data}
        parent = self.document.copy_parent(self.document.selected_ids())
        if parent is not None:
            formats[CLIPBOARD_PARENT_MIME] = parent.encode("utf-8")
        # how wide the copied states are drawn: a paste lands beside them, not over them
        span = QRectF()
        for element_id in self.document.selected_ids():
            if self.scene.has_state(element_id):
                span = span.united(self.scene.state_rect(element_id))
            elif element_id in self.scene.notes.items:
                span = span.united(self.scene.notes.items[element_id].sceneBoundingRect())
        formats[CLIPBOARD_SPAN_MIME] = f"{span.width():g}".encode()
        # Qt's own QMimeData: the clipboard deletes it after the interpreter has gone
        QApplication.clipboard().setMimeData(mime_data(formats, data.decode("utf-8")))
        self._paste_count = 0
        return True

    def cut(self) -> None:
        if self.copy():
            self.delete_selection()
            self._paste_count = -1  # the first paste puts them back where they were

    def paste(self) -> list[str]:
        mime = QApplication.clipboard().mimeData()
        if mime is None or not mime.hasFormat(CLIPBOARD_MIME):
            self.show_message("Nothing to paste")
            return []
        self._paste_count += 1
        try:
            span = float(bytes(mime.data(CLIPBOARD_SPAN_MIME).data()).decode())
        except ValueError:  # from another program or an older designer: a small step
            offset = (GRID * 4 * self._paste_count,) * 2
        else:
            offset = (snap((span + 2 * GRID) * self._paste_count), 0.0)
        parent = (bytes(mime.data(CLIPBOARD_PARENT_MIME).data()).decode("utf-8")
                  if mime.hasFormat(CLIPBOARD_PARENT_MIME) else None)
        try:
            ids = self.document.paste_fragment(bytes(mime.data(CLIPBOARD_MIME).data()),
                                               offset, parent_id=parent)
        except (FscError, ValueError) as exc:
            self.show_message(f"Cannot paste: {exc}")
            return []
        self.document.select(ids)
        where = f" into {parent}" if parent is not None and self.document.kind_of(
            parent) == "state" else ""
        self.show_message(f"Pasted {', '.join(ids)}{where}")
        return ids

    def focus_find(self) -> None:
        self.find_edit.setFocus()
        self.find_edit.selectAll()

    # Find (the designer's API) hides the static QWidget.find(window id), unused here
    def find(self, text: str) -> str | None:  # type: ignore[override]
        """Select the next state or transition whose id contains ``text``, or note whose id
        or text does; returns its id."""
        needle = text.strip().lower()
        if not needle:
            return None
        machine = self.document.machine
        ids = [s.id for s in machine.all_states()]
        ids += [t.id for _, t in machine.all_transitions()]
        matches = [i for i in ids if needle in i.lower()]
        matches += [n.id for n in machine.notes
                    if needle in n.id.lower() or needle in n.text.lower()]
        if not matches:
            self.show_message(f"No state, transition or note matches {text!r}")
            return None
        current = self.document.selected_ids()
        start = matches.index(current[0]) + 1 if current and current[0] in matches else 0
        found = matches[start % len(matches)]
        self.reveal(found)
        return found

    def reveal(self, element_id: str | None) -> None:
        """Select an element and scroll it into view."""
        if not element_id or self.document.kind_of(element_id) in (None, "machine"):
            return
        self.document.select([element_id])
        item = (self.scene.state_items.get(element_id)
                or self.scene.transition_items.get(element_id)
                or self.scene.notes.items.get(element_id))
        if item is not None:
            self.view.ensureVisible(item.sceneBoundingRect(), 40, 40)

    NOT_ABOUT_CONDITIONS = frozenset({
        "duplicate-id", "invalid-id", "underscore-name", "unknown-target",
        "targetless-transition", "unreachable-state", "shadowed-transition"})
    """Codes of transition diagnostics that the Code Editor cannot help with."""

    def open_problem(self, diagnostic) -> None:
        """A double-clicked problem: its element selected and, when it is about a
        transition's condition, the Code Editor open on it (the error underlined)."""
        self.reveal(diagnostic.element)
        if (diagnostic.element and self.document.kind_of(diagnostic.element) == "transition"
                and diagnostic.code not in self.NOT_ABOUT_CONDITIONS):
            from fsc.designer.design_menu import open_diagnostic

            open_diagnostic(self, diagnostic, self.document.machine)

    def edit_condition(self, transition_id: str) -> None:
        from fsc.designer.code_editor import edit_condition

        try:
            edit_condition(self.document, transition_id, self, exec_dialog=self.exec_dialog)
        except ModelError as exc:
            self.show_message(str(exc))

    def open_included(self, state_id: str | None = None) -> MainWindow | None:
        """Open the design a state reuses (the selected one by default) in a window of its
        own, or bring up the window that has it already. Saving it there redraws this
        window's including states (:data:`fsc.designer.included.DESIGNS`)."""
        if state_id is None:
            chosen = [i for i in self.document.selected_ids()
                      if self.document.kind_of(i) == "state"]
            state_id = chosen[0] if len(chosen) == 1 else None
        path = self.document.included_path(state_id) if state_id is not None else None
        if path is None:
            self.show_message("Select a state that reuses a design (src=) to open it")
            return None
        for widget in QApplication.topLevelWidgets():
            if isinstance(widget, MainWindow) and widget.document.path is not None \
                    and widget.document.path.resolve() == path:
                widget.show()
                widget.raise_()
                widget.activateWindow()
                return widget
        window = MainWindow(settings=self.settings.qsettings,
                            recovery_dir=self.recovery_store.directory,
                            autosave_ms=self.autosaver.timer.interval())
        window.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        if not window.open_file(path):
            window.deleteLater()
            return None
        window.show()
        return window

    def edit_actions(self, state_id: str) -> None:
        from fsc.designer.action_selector import edit_actions

        try:
            edit_actions(self.document, state_id, self, exec_dialog=self.exec_dialog)
        except ModelError as exc:
            self.show_message(str(exc))

    # ---- design --------------------------------------------------------------------------

    def check(self) -> None:
        diagnostics = self.document.diagnostics()
        self._update_problem_count()
        dock = self.docks["problems"]
        dock.show()
        dock.raise_()
        self.show_message("The design is clean" if not diagnostics
                          else problem_summary(diagnostics))

    # ---- layout and closing --------------------------------------------------------------

    def _default_layout(self) -> None:
        """Dock sizes for a first start (a saved layout replaces them)."""
        vertical, horizontal = Qt.Orientation.Vertical, Qt.Orientation.Horizontal
        docks = self.docks
        self.resizeDocks([docks["toolbox"], docks["object_browser"]], [150, 600], vertical)
        self.resizeDocks([docks["toolbox"], docks["property_browser"]], [260, 330], horizontal)
        self.resizeDocks([docks["problems"]], [150], vertical)

    def _restore_layout(self) -> None:
        geometry, state = self.settings.layout()
        if geometry is not None:
            self.restoreGeometry(geometry)
        if state is not None:
            self.restoreState(state)

    def closeEvent(self, event: QCloseEvent) -> None:
        if not self.maybe_save():
            event.ignore()
            return
        self.settings.save_layout(self.saveGeometry(), self.saveState())
        self.autosaver.discard()
        self.autosaver.timer.stop()
        event.accept()

    def centre_of_view(self) -> QPointF:
        return self.view.mapToScene(self.view.viewport().rect().center())


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve()
    except OSError:
        return a == b
