"""Autosave and crash recovery.

While a design has unsaved changes, :class:`Autosaver` writes a copy of it every so often to a
recovery folder (``<key>.fsc`` plus ``<key>.json`` naming the original file and the process).
Saving the design or closing it normally removes the copy. A copy left by a process that is no
longer running means the designer did not close properly: the next start lists it
(:meth:`RecoveryStore.pending`) and offers to restore it.
"""

from __future__ import annotations

import itertools
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import QObject, QStandardPaths, QTimer

from fsc.io.atomic import atomic_write

ENV_DIR = "FSC_DESIGNER_RECOVERY_DIR"
_keys = itertools.count(1)


def default_directory() -> Path:
    override = os.environ.get(ENV_DIR)
    if override:
        return Path(override)
    base = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation)
    return Path(base or Path.home() / ".fsc-designer") / "recovery"


def _process_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's live process
    return True


@dataclass
class Recovery:
    """A copy left behind by a designer that did not close properly."""

    key: str
    design: Path
    """The recovery copy (an .fsc file)."""
    original: Path | None
    """The file the design was being edited as (None: never saved)."""
    saved_at: float

    def name(self) -> str:
        """The file name the copy was being edited as ("an unsaved design": none)."""
        return self.original.name if self.original else "an unsaved design"

    def when(self) -> str:
        return time.strftime("%Y-%m-%d %H:%M", time.localtime(self.saved_at))

    def describe(self) -> str:
        name = str(self.original) if self.original else "an unsaved design"
        return f"{name} (autosaved {self.when()})"


class RecoveryStore:
    """The recovery folder."""

    def __init__(self, directory: Path | None = None) -> None:
        self.directory = Path(directory) if directory is not None else default_directory()

    def new_key(self) -> str:
        return f"{os.getpid()}-{int(time.time())}-{next(_keys)}"

    def write(self, key: str, data: bytes, original: Path | None) -> Path:
        self.directory.mkdir(parents=True, exist_ok=True)
        design = self.directory / f"{key}.fsc"
        atomic_write(design, data)
        meta = {"original": str(original) if original else None, "pid": os.getpid(),
                "saved_at": time.time()}
        atomic_write(self.directory / f"{key}.json", json.dumps(meta).encode())
        return design

    def discard(self, key: str) -> None:
        for suffix in (".fsc", ".json"):
            try:
                (self.directory / f"{key}{suffix}").unlink()
            except FileNotFoundError:
                pass

    def pending(self) -> list[Recovery]:
        """Copies whose process is gone, newest first."""
        found: list[Recovery] = []
        if not self.directory.is_dir():
            return found
        for meta_path in self.directory.glob("*.json"):
            key = meta_path.stem
            design = self.directory / f"{key}.fsc"
            try:
                meta = json.loads(meta_path.read_text(encoding="utf-8"))
                pid = int(meta["pid"])
            except (OSError, ValueError, KeyError, TypeError):
                continue  # a half-written or foreign file: not ours to offer
            if not design.is_file() or _process_alive(pid):
                continue
            original = Path(meta["original"]) if meta.get("original") else None
            found.append(Recovery(key, design, original, float(meta.get("saved_at", 0))))
        found.sort(key=lambda r: r.saved_at, reverse=True)
        return found


class Autosaver(QObject):
    """Writes the document to the recovery store while it has unsaved changes."""

    def __init__(self, store: RecoveryStore, interval_ms: int = 30_000,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.store = store
        self.key = store.new_key()
        self.document = None
        self._dirty = False
        self.timer = QTimer(self)
        self.timer.setInterval(interval_ms)
        self.timer.timeout.connect(self.autosave)
        self.timer.start()

    def set_document(self, document) -> None:
        if self.document is not None:
            self.document.changed.disconnect(self._changed)
            self.document.modifiedChanged.disconnect(self._modified_changed)
        self.discard()
        self.key = self.store.new_key()
        self.document = document
        document.changed.connect(self._changed)
        document.modifiedChanged.connect(self._modified_changed)
        self._dirty = document.is_modified()

    def _changed(self) -> None:
        self._dirty = True

    def _modified_changed(self, modified: bool) -> None:
        if not modified:
            self.discard()  # saved (or undone back to the file): nothing to recover

    def autosave(self) -> Path | None:
        """Write the recovery copy now if there is anything unsaved; returns its path."""
        doc = self.document
        if doc is None or not self._dirty or not doc.is_modified():
            return None
        from fsc.io.fsc_format import write_fsc

        try:
            path = self.store.write(self.key, write_fsc(doc.machine), doc.path)
        except OSError:
            return None  # a full disk must not interrupt editing; the next tick retries
        self._dirty = False
        return path

    def discard(self) -> None:
        self.store.discard(self.key)
        self._dirty = self.document.is_modified() if self.document is not None else False
