"""What the designer remembers between runs (QSettings): recent files and the window layout.

Tests pass their own ``QSettings`` (an INI file in a temporary folder) so they never touch the
user's settings.
"""

from __future__ import annotations

from pathlib import Path
from typing import cast

from PySide6.QtCore import QByteArray, QSettings

ORGANIZATION = "FSC Designer"
APPLICATION = "designer"
MAX_RECENT = 8


def default_settings() -> QSettings:
    return QSettings(ORGANIZATION, APPLICATION)


class DesignerSettings:
    def __init__(self, settings: QSettings | None = None) -> None:
        self.qsettings = settings if settings is not None else default_settings()

    def recent_files(self) -> list[Path]:
        value = self.qsettings.value("recentFiles", [])
        if isinstance(value, str):  # QSettings gives a lone string for a one-item list
            value = [value]
        # QSettings.value is typed object: here a list of strings, a string or nothing
        return [Path(v) for v in (cast(list[str], value) or []) if v]

    def add_recent(self, path: Path) -> list[Path]:
        path = Path(path).resolve()
        files = [path] + [p for p in self.recent_files() if p != path]
        files = files[:MAX_RECENT]
        self.qsettings.setValue("recentFiles", [str(p) for p in files])
        self.qsettings.sync()
        return files

    def remove_recent(self, path: Path) -> None:
        path = Path(path).resolve()
        files = [p for p in self.recent_files() if p != path]
        self.qsettings.setValue("recentFiles", [str(p) for p in files])
        self.qsettings.sync()

    def clear_recent(self) -> None:
        self.qsettings.setValue("recentFiles", [])
        self.qsettings.sync()

    def save_layout(self, geometry: QByteArray, state: QByteArray) -> None:
        self.qsettings.setValue("window/geometry", geometry)
        self.qsettings.setValue("window/state", state)
        self.qsettings.sync()

    def layout(self) -> tuple[QByteArray | None, QByteArray | None]:
        geometry = self.qsettings.value("window/geometry")
        state = self.qsettings.value("window/state")
        return (geometry if isinstance(geometry, QByteArray) else None,
                state if isinstance(state, QByteArray) else None)
