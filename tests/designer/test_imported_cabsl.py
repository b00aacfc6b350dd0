"""An imported CABSL behaviour opens in the designer readable: laid out with no state drawn over
another, every transition drawn, the notes of unmapped code beside the states, not over them."""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMessageBox

from fsc.designer.mainwindow import MainWindow
from fsc.io.cabsl import import_cabsl, write_import

DATA = Path(__file__).parents[1] / "data" / "import" / "cabsl"
SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


def test_imported_options_open_laid_out_with_their_notes_beside(qtbot, tmp_path):
    written = []
    for source in (DATA / "striker", DATA / "keeper", DATA / "constructs" / "raw_code.cpp"):
        written += write_import(import_cabsl(source), tmp_path / source.stem)[1:]
    settings = QSettings(str(tmp_path / "designer.ini"), QSettings.Format.IniFormat)
    window = MainWindow(settings=settings, recovery_dir=tmp_path / "recovery",
                        autosave_ms=3_600_000)
    window.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
    qtbot.addWidget(window)
    window.resize(1200, 800)
    window.show()
    qtbot.waitExposed(window)
    SHOTS.mkdir(parents=True, exist_ok=True)
    notes_seen = 0
    for design in written:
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
        notes = window.scene.notes.items
        assert sorted(notes) == sorted(n.id for n in machine.notes)
        for note in notes.values():
            assert not any(note.sceneBoundingRect().intersects(b) for b in boxes), design.name
        notes_seen += len(notes)
        window.grab().save(str(SHOTS / f"imported_cabsl_{design.stem}.png"))
    assert notes_seen >= 3  # keeper's Dive argument, raw_code's two states and the option
