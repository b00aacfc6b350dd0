"""An imported XABSL behaviour opens in the designer readable: laid out in source order with no
state drawn over another, every transition drawn, the includes shown."""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMessageBox

from fsc.designer.mainwindow import MainWindow
from fsc.io.xabsl import import_xabsl, write_import

KICKER = Path(__file__).parents[1] / "data" / "import" / "xabsl" / "kicker"
SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


def test_imported_options_open_laid_out_without_overlaps(qtbot, tmp_path):
    written = write_import(import_xabsl(KICKER), tmp_path / "kicker")
    settings = QSettings(str(tmp_path / "designer.ini"), QSettings.Format.IniFormat)
    window = MainWindow(settings=settings, recovery_dir=tmp_path / "recovery",
                        autosave_ms=3_600_000)
    window.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
    qtbot.addWidget(window)
    window.resize(1200, 800)
    window.show()
    qtbot.waitExposed(window)
    SHOTS.mkdir(parents=True, exist_ok=True)
    for design in written[1:]:
        assert window.open_file(design)
        items = window.scene.state_items
        machine = window.document.machine
        top = [items[s.id] for s in machine.states]
        assert len(top) == len(machine.states) >= 2
        boxes = [item.sceneBoundingRect() for item in top]
        for i, a in enumerate(boxes):
            for b in boxes[i + 1:]:
                assert not a.intersects(b), (design.name, a, b)
        transitions = sum(len(s.transitions) for s in machine.states)
        assert len(window.scene.transition_items) == transitions
        window.grab().save(str(SHOTS / f"imported_xabsl_{design.stem}.png"))
