"""Autosave and crash recovery.

While a design has unsaved changes, :class:`Autosaver` writes a copy of it every so often to a
recovery folder (``<key>.fsc`` plus ``<key>.json`` naming the original file and the process).
Saving the design or closing it normally removes the copy. A copy left by a process that is no
longer running means the designer did not close properly: the next start lists it
(:meth:`RecoveryStore.pending`) and offers to restore it.

A recovery copy holds unsaved work, so it is the user's alone: the folder is 0700 and every file
in it 0600. A recovery file that cannot be understood (cut short, edited, written by something
else) never stops the designer from starting: it is renamed ``*.bad``, so it is reported once
(:attr:`RecoveryStore.problems`) and then left alone.
"""

from __future__ import annotations

import itertools
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import QObject, QStandardPaths, QTimer

from fsc.errors import FscError
from fsc.io.atomic import PRIVATE, atomic_write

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


class MalformedRecovery(ValueError):
    """A recovery file whose content is not what the designer writes."""


def _read_meta(meta_path: Path) -> tuple[int, Path | None, float]:
    """(pid, original, saved_at) of a recovery copy; MalformedRecovery when any is wrong."""
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise MalformedRecovery(f"not JSON ({type(exc).__name__})") from None
    if not isinstance(meta, dict):
        raise MalformedRecovery("not a JSON object")
    pid, original, saved_at = meta.get("pid"), meta.get("original"), meta.get("saved_at", 0)
    if not isinstance(pid, int) or isinstance(pid, bool) or not 0 < pid < 2**31:
        raise MalformedRecovery("'pid' is not a process id")
    if original is not None and (not isinstance(original, str) or not original
                                 or "\0" in original):
        raise MalformedRecovery("'original' is not a file name")
    if not isinstance(saved_at, int | float) or isinstance(saved_at, bool) or \
            not 0 <= saved_at < 1e11:
        raise MalformedRecovery("'saved_at' is not a time")
    return pid, Path(original) if original else None, float(saved_at)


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
        self.problems: list[str] = []
        """What :meth:`pending` found wrong and set aside, for the window to report once."""

    def new_key(self) -> str:
        return f"{os.getpid()}-{int(time.time())}-{next(_keys)}"

    def write(self, key: str, data: bytes, original: Path | None) -> Path:
        self._private_folder()
        design = self.directory / f"{key}.fsc"
        atomic_write(design, data, mode=PRIVATE)
        meta = {"original": str(original) if original else None, "pid": os.getpid(),
                "saved_at": time.time()}
        atomic_write(self.directory / f"{key}.json", json.dumps(meta).encode(), mode=PRIVATE)
        return design

    def _private_folder(self) -> None:
        """The recovery folder, readable by its owner only (it may exist from before)."""
        self.directory.mkdir(mode=0o700, parents=True, exist_ok=True)
        status = self.directory.stat()
        if status.st_mode & 0o077 and status.st_uid == os.getuid():
            os.chmod(self.directory, 0o700)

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
                pid, original, saved_at = _read_meta(meta_path)
            except OSError:
                continue  # unreadable (vanished, not ours): nothing to offer
            except MalformedRecovery as exc:
                self._set_aside(meta_path, design, str(exc))
                continue
            if not design.is_file() or _process_alive(pid):
                continue
            found.append(Recovery(key, design, original, saved_at))
        found.sort(key=lambda r: r.saved_at, reverse=True)
        return found


    def _set_aside(self, meta_path: Path, design: Path, why: str) -> None:
        """Rename a malformed copy ``*.bad`` (never read again) and note it once."""
        for path in (meta_path, design):
            try:
                path.replace(path.with_name(path.name + ".bad"))
            except OSError:
                pass
        self.problems.append(f"{meta_path.name}: {why}; set aside as {meta_path.name}.bad")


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
        except (OSError, FscError):  # a full disk, a design the writer refuses: editing goes
            return None  # on, the next tick retries (saving says what is wrong)
        self._dirty = False
        return path

    def discard(self) -> None:
        self.store.discard(self.key)
        self._dirty = self.document.is_modified() if self.document is not None else False
