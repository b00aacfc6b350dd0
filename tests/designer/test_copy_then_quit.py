"""The designer quits cleanly after a Copy: the clipboard deletes its data at exit, after the
interpreter has gone, so the data must be Qt's own (one made from Python crashed the process
there, exit status -11, and every pytest run of the designer tests with it)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

COPY_AND_QUIT = r"""
import sys
from pathlib import Path
from PySide6.QtCore import QSettings, QTimer
from fsc.designer.app import application
from fsc.designer.mainwindow import MainWindow

app = application()
folder = Path(sys.argv[1])
window = MainWindow(settings=QSettings(str(folder / "designer.ini"), QSettings.Format.IniFormat),
                    recovery_dir=folder / "recovery", autosave_ms=3_600_000)
window.show()
assert window.open_file(folder / "striker.fsc")

def copy_paste_and_quit():
    window.document.select(["SearchBallState"])
    assert window.copy()
    print("pasted", window.paste(), flush=True)
    window.document.undo_stack.setClean()  # nothing to ask about on close
    window.close()
    app.quit()

QTimer.singleShot(0, copy_paste_and_quit)
sys.exit(app.exec())
"""


def test_the_designer_exits_cleanly_with_its_states_on_the_clipboard(tmp_path):
    shutil.copy(REPO / "examples" / "striker.fsc", tmp_path / "striker.fsc")
    proc = subprocess.run([sys.executable, "-c", COPY_AND_QUIT, str(tmp_path)],
                          env={**os.environ, "QT_QPA_PLATFORM": "offscreen"},
                          capture_output=True, text=True, timeout=60)
    assert "pasted ['SearchBallState" in proc.stdout, proc.stderr  # the copy was real
    assert proc.returncode == 0, proc.stderr
