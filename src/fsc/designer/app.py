"""Starting the designer: the QApplication, the main window, the crash-recovery offer, and the
offscreen screenshot mode used by ``fsc designer FILE --screenshot OUT.png``."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

HEADLESS_PLATFORMS = {"offscreen", "minimal", "vnc", "eglfs", "linuxfb", "vkkhrdisplay"}


def display_available() -> bool:
    """Whether Qt can open windows here (it aborts the process otherwise)."""
    platform = os.environ.get("QT_QPA_PLATFORM", "").split(":")[0]
    if platform in HEADLESS_PLATFORMS or platform in {"windows", "cocoa"}:
        return True
    if sys.platform in ("win32", "darwin"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


_PROBE = "from PySide6.QtGui import QGuiApplication; QGuiApplication(['fsc-probe'])"


def probe_platform(timeout: float = 30.0) -> str | None:
    """Whether Qt can start its window system here; None if so, else what Qt said.

    Qt aborts the whole process when its platform plugin cannot start (no X server, a missing
    xcb library); a child process takes the abort instead, so the designer can say why.
    """
    try:
        proc = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True,
                              timeout=timeout)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"the window system did not answer ({exc})"
    if proc.returncode == 0:
        return None
    lines = [line.strip() for line in proc.stderr.splitlines() if line.strip()]
    useful = [line for line in lines if "qt.qpa" in line or "platform plugin" in line
              or "display" in line.lower()]
    return " ".join(useful[:3] or lines[-2:]) or f"exit status {proc.returncode}"


def application():
    """The running QApplication, created on first use."""
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance()
    if app is None:
        app = QApplication(sys.argv[:1])
        app.setApplicationName("FSC Designer")
        app.setOrganizationName("FSC Designer")
    return app


OFFSCREEN_NOISE = ("This plugin does not support propagateSizeHints()",)
"""Qt messages the offscreen plugin prints for every window; they say nothing to the user."""


def _filter_offscreen_noise(mode, context, message: str) -> None:
    """Qt message handler: drop only :data:`OFFSCREEN_NOISE`, print everything else as Qt
    would (``category: message`` on standard error)."""
    if message in OFFSCREEN_NOISE:
        return
    category = getattr(context, "category", None)
    prefix = f"{category}: " if category and category != "default" else ""
    sys.stderr.write(f"{prefix}{message}\n")
    sys.stderr.flush()


def screenshot(window, out: Path, size: tuple[int, int] = (1400, 880)) -> bool:
    """Render the whole window (menus, docks, scene fitted) to an image file."""
    from PySide6.QtCore import qInstallMessageHandler

    previous = qInstallMessageHandler(_filter_offscreen_noise)
    try:
        app = application()
        window.resize(*size)
        window.show()
        for _ in range(3):
            app.processEvents()
        window.view.fit()
        app.processEvents()
        return window.grab().save(str(out))
    finally:
        qInstallMessageHandler(previous)


ATTACH_WAIT_S = 5.0
"""How long a screenshot waits for the controllers given with ``attach`` to connect."""


def _attach(window, addresses, wait: float = 0.0) -> None:
    """The Run panel in front, following ``addresses``; with ``wait``, until each one has
    connected and sent a step (or ``wait`` seconds passed), and a moment more for its steps."""
    import time

    from fsc.designer.attach import FOLLOWING

    window.docks["run"].raise_()
    panel = window.panels["run"]
    controllers = panel.attach(addresses)
    app = application()
    deadline = time.monotonic() + wait
    while time.monotonic() < deadline and not all(
            c.state == FOLLOWING and c.last_record is not None for c in controllers):
        app.processEvents()
        time.sleep(0.01)
    settle = time.monotonic() + (0.3 if wait else 0.0)
    while time.monotonic() < settle:
        app.processEvents()
        time.sleep(0.01)


def _detach(window) -> None:
    window.panels["run"].detach_all()


def main(path: str | os.PathLike | None = None, screenshot_path: str | os.PathLike | None = None,
         *, recovery_dir: Path | None = None, settings=None, attach=()) -> int:
    """Open the designer (on ``path``); with ``screenshot_path``, render offscreen and exit.
    ``attach``: ``HOST:PORT`` of running controllers the Run panel follows from the start (a
    screenshot waits a few seconds for them to connect and send their steps).

    Returns the process exit status: 0, or 2 when the design cannot be opened for a
    screenshot.
    """
    if screenshot_path is not None:
        from PySide6.QtWidgets import QApplication

        if QApplication.instance() is None:
            # a screenshot never opens a window on the user's screen
            os.environ["QT_QPA_PLATFORM"] = "offscreen"
    app = application()
    from fsc.designer.mainwindow import MainWindow

    if screenshot_path is not None and settings is None:
        # a screenshot neither follows nor changes the user's saved layout and recent files
        import tempfile

        from PySide6.QtCore import QSettings

        scratch = tempfile.mkdtemp(prefix="fsc-designer-shot-")
        settings = QSettings(str(Path(scratch) / "settings.ini"), QSettings.Format.IniFormat)
    window = MainWindow(settings=settings, recovery_dir=recovery_dir)
    if screenshot_path is not None:
        if path is not None and not window.open_file(Path(path)):
            return 2
        if attach:
            _attach(window, attach, wait=ATTACH_WAIT_S)
        ok = screenshot(window, Path(screenshot_path))
        _detach(window)
        window.autosaver.timer.stop()
        window.deleteLater()
        return 0 if ok else 2
    window.show()
    # the command line's file first, so the recovery question is asked over it; restoring
    # another design opens a window of its own (kept here while the application runs)
    others = window.start(Path(path) if path is not None else None)
    if attach:
        _attach(window, attach)
    status = app.exec()
    del others
    return status
