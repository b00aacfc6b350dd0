"""The designer's panels: one list the window docks, one interface each panel implements.

Each :class:`PanelSpec` says where its panel goes (key, title, dock area, the dock to share a
tab with) and how to make it: ``factory(window)`` builds the widget and wires its signals to
the window. Every panel implements :class:`Panel`: the window calls ``set_document`` when New
or Open replaces the document. Adding a panel is one module with the widget plus one entry in
:data:`PANELS`; a panel whose module is broken fails the window's construction (and its tests)
instead of silently missing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QWidget

if TYPE_CHECKING:
    from fsc.designer.document import Document
    from fsc.designer.mainwindow import MainWindow


@runtime_checkable
class Panel(Protocol):
    """What the window asks of a panel."""

    def set_document(self, document: Document) -> None:
        """Show ``document`` from now on (New and Open replace the window's document)."""


@dataclass(frozen=True)
class PanelSpec:
    key: str
    """The panel's id: ``window.panels[key]``, ``window.docks[key]``, the dock's object name."""
    title: str
    area: Qt.DockWidgetArea
    factory: Callable[[MainWindow], QWidget]
    tabify_with: str | None = None
    """A panel (listed before) whose dock this one shares as a tab; that one stays in front."""
    shown: bool = True
    """Shown on a first start (a hidden one is opened from View ▸ Panels)."""


def _toolbox(window: MainWindow) -> QWidget:
    return window.toolbox


def _object_browser(window: MainWindow) -> QWidget:
    from fsc.designer.object_browser import ObjectBrowser

    return ObjectBrowser(window.document)


def _property_browser(window: MainWindow) -> QWidget:
    from fsc.designer.property_browser import PropertyBrowser

    browser = PropertyBrowser(window.document)
    browser.placement = window.scene.spot_for
    browser.drawn_rect = window.scene.state_rect
    return browser


def _problems(window: MainWindow) -> QWidget:
    from fsc.designer.problems_panel import ProblemsPanel

    panel = ProblemsPanel(window.document)
    panel.diagnosticActivated.connect(lambda d: window.reveal(d.element))
    panel.diagnosticOpened.connect(window.open_problem)
    return panel


def _build(window: MainWindow) -> QWidget:
    from fsc.designer.build_panel import BuildPanel
    from fsc.designer.design_menu import open_diagnostic

    panel = BuildPanel()
    panel.finished.connect(lambda result: window.show_message(result.summary))
    panel.diagnosticActivated.connect(
        lambda d: open_diagnostic(window, d, panel.result.machine
                                  if panel.result is not None else None))
    return panel


def _overview(window: MainWindow) -> QWidget:
    from fsc.designer.overview import Overview

    return Overview(window.scene, window.view)


def _run(window: MainWindow) -> QWidget:
    from fsc.designer.regression_tests import attach
    from fsc.designer.run_panel import RunPanel

    panel = RunPanel(window.document, window.scene)
    attach(panel)  # records each step's inputs, for Save Run as Test
    return panel


Area = Qt.DockWidgetArea
PANELS: tuple[PanelSpec, ...] = (
    PanelSpec("toolbox", "Toolbox", Area.LeftDockWidgetArea, _toolbox),
    PanelSpec("object_browser", "Object Browser", Area.LeftDockWidgetArea, _object_browser),
    PanelSpec("property_browser", "Properties", Area.RightDockWidgetArea, _property_browser),
    PanelSpec("problems", "Problems", Area.BottomDockWidgetArea, _problems),
    PanelSpec("build", "Build", Area.BottomDockWidgetArea, _build, tabify_with="problems"),
    PanelSpec("run", "Run", Area.RightDockWidgetArea, _run, tabify_with="property_browser"),
    PanelSpec("overview", "Overview", Area.RightDockWidgetArea, _overview, shown=False),
)
"""Every panel of the window, in docking order."""
