"""Threads of the designer that run Python beside the window's (GUI) thread, and who collects
the garbage while they run.

Python's cyclic garbage collector runs in whichever thread's allocation crosses its threshold.
A collection started by a worker thread (a Generate job importing Jinja, a follower thread
reading a robot's records) destroys every Qt object of the cyclic garbage in that thread, and
Qt objects must die in the thread they live in: a :class:`~fsc.designer.document.Document`'s
file watcher, for one, holds a socket notifier that only the GUI thread may unregister;
deleted from another thread it stays registered, freed, and the window's next event loop pass
crashes on it (a segfault or an abort, seen in the middle of a build). So while any thread
started here runs, automatic collection is off and a timer of the GUI thread collects
instead, by the collector's own thresholds; once the last of them has ended, automatic
collection is on again.

A thread started here should hold no Qt object either (its last reference would be dropped,
and the object deleted, in that thread): give it plain Python objects, and queues.
"""

from __future__ import annotations

import gc
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import shiboken6
from PySide6.QtCore import QCoreApplication, QObject, QTimer

COLLECT_MS = 20
"""How often the GUI thread looks whether a collection is due while worker threads run."""
FULL_EVERY_S = 2.0
"""The GUI thread's full collections (all generations) are at least this far apart: the
collector's own rule that skips most of them (when few objects got old since the last one)
cannot be seen from Python, and one over a big design costs a tenth of a second."""


class _GuiCollector(QObject):
    """Collects garbage in the GUI thread while threads of :func:`start_thread` run (or a
    :func:`gui_thread_collects` block lasts)."""

    def __init__(self, parent: QObject | None) -> None:
        super().__init__(parent)
        self.threads: list[threading.Thread] = []
        self.others: set[threading.Thread] = set()
        """Threads started by other means while those run."""
        self.before: set[threading.Thread] = set()
        """The threads there were when the holding began (a test runner's, say)."""
        self.blocks = 0
        self.was_enabled = False
        self.last_full = 0.0
        self.timer = QTimer(self)
        self.timer.setInterval(COLLECT_MS)
        self.timer.timeout.connect(self.tick)

    @property
    def holding(self) -> bool:
        return bool(self.threads) or bool(self.others) or self.blocks > 0

    def hold(self, thread: threading.Thread | None = None) -> None:
        if not self.holding:
            self.was_enabled = gc.isenabled()
            self.before = set(threading.enumerate())
            gc.disable()
            self.timer.start()
        if thread is None:
            self.blocks += 1
        else:
            self.threads.append(thread)

    def release(self) -> None:  # the end of a gui_thread_collects block
        self.blocks -= 1
        self.tick()

    def tick(self) -> None:
        now = time.monotonic()
        if collect_due(full=now - self.last_full >= FULL_EVERY_S) == 2:
            self.last_full = now
        # a thread that is not alive runs no Python any more (is_alive: to its very end)
        self.threads = [t for t in self.threads if t.is_alive()]
        if self.threads:  # those started while they run (a build's output reader) count too
            self.others.update(t for t in threading.enumerate() if t not in self.before)
            self.others.difference_update(self.threads)
        self.others = {t for t in self.others if t.is_alive()}
        if not self.holding:
            self.timer.stop()
            if self.was_enabled:
                gc.enable()


_collector: _GuiCollector | None = None


def _gui_collector() -> _GuiCollector:
    global _collector
    app = QCoreApplication.instance()
    if _collector is None or not shiboken6.isValid(_collector):
        # parented to the application: it lives, and its timer fires, in the GUI thread
        _collector = _GuiCollector(app)
    return _collector


def collect_due(*, full: bool = True) -> int | None:
    """Collect the oldest generation whose count passed its threshold, as the collector
    would on an allocation (the GUI thread's collection while automatic ones are off); with
    ``full`` false, generation 2 waits. Returns the generation collected (None: none due)."""
    counts, thresholds = gc.get_count(), gc.get_threshold()
    for generation in (2, 1, 0) if full else (1, 0):
        if thresholds[generation] and counts[generation] > thresholds[generation]:
            gc.collect(generation)
            return generation
    return None


def start_thread(target: Callable[..., object], *args: object, name: str) -> threading.Thread:
    """Start ``target(*args)`` in a daemon thread (called in the GUI thread). Until it, and
    every thread started meanwhile, has ended, no garbage collection runs in any thread but
    the GUI thread."""
    thread = threading.Thread(target=target, args=args, name=name, daemon=True)
    _gui_collector().hold(thread)
    thread.start()
    return thread


def workers_running() -> bool:
    """Whether a thread of :func:`start_thread` (or one started while it ran) may still run
    Python code."""
    return _collector is not None and any(
        t.is_alive() for t in (*_collector.threads, *_collector.others))


def collecting_in_gui_thread_only() -> bool:
    """Whether automatic collection is off, the GUI thread collecting instead."""
    return _collector is not None and shiboken6.isValid(_collector) and _collector.holding


@contextmanager
def gui_thread_collects() -> Iterator[None]:
    """No garbage collection starts in another thread during the block (in the GUI thread):
    for a host whose own threads run Python beside the designer's window, as a test
    runner's do."""
    collector = _gui_collector()
    collector.hold()
    try:
        yield
    finally:
        collector.release()
