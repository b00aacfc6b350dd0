"""Garbage holding Qt objects is destroyed in the GUI thread, never in a worker thread of the
designer: while a Generate/Build job or a follower of an attached controller runs, no
garbage collection runs in any other thread; the GUI thread collects meanwhile, and automatic
collection is back once the last worker has ended. (Collected by a worker, a Document's file
watcher was deleted off the GUI thread and the window's event loop crashed on it.)

The other designer tests run in a :func:`gui_thread_collects` block (conftest); these watch
the collector as the designer leaves it."""

from __future__ import annotations

import gc
import os
import subprocess
import sys
import threading

from PySide6.QtCore import QObject

from fsc.designer import build_panel, threads
from fsc.designer.document import Document
from helpers.panels import striker as striker_machine

AUTOMATIC_COLLECTION = True
"""No gui_thread_collects block around these tests (see conftest)."""


class Finalised:
    """Put in a reference cycle: records the thread its collection ran in."""

    threads: list[str] = []

    def __init__(self, holder) -> None:
        self.holder = holder  # the cycle: holder -> self -> holder

    def __del__(self) -> None:
        Finalised.threads.append(threading.current_thread().name)


def garbage_cycle_with_qt_objects() -> None:
    for _ in range(3):
        qobject = QObject()
        qobject.finalised = Finalised(qobject)


def no_workers(qtbot) -> None:
    """Wait for threads of earlier tests (followers end on their own, a moment after a
    detach)."""
    qtbot.waitUntil(lambda: not threads.workers_running(), timeout=5_000)


def allocate(n: int, kept: list) -> None:  # what a worker does: each list a tracked object
    kept.extend([] for _ in range(n))


def test_a_collection_due_in_a_worker_thread_runs_in_the_gui_thread(qtbot):
    no_workers(qtbot)
    gc.collect()
    Finalised.threads = []
    garbage_cycle_with_qt_objects()  # young garbage: the next collection of any kind frees it
    kept: list = []
    worker = threads.start_thread(allocate, 100 * gc.get_threshold()[0], kept, name="allocator")
    worker.join()  # the GUI thread allocates nothing meanwhile: any collection was the worker's
    assert Finalised.threads == []  # it allocated a hundred thresholds' worth: none ran there
    assert not gc.isenabled() and threads.collecting_in_gui_thread_only()
    qtbot.waitUntil(lambda: len(Finalised.threads) == 3, timeout=5_000)
    assert Finalised.threads == ["MainThread"] * 3  # the GUI thread's timer collected them


def test_a_document_in_garbage_outlives_a_generate_job_in_the_gui_thread(qtbot, striker,
                                                                         monkeypatch):
    """A real Generate of the striker, with a Document (its file watcher's socket notifier
    must go in the GUI thread) left in a reference cycle as it starts. The job allocates
    as a first Generate in a process does (importing Jinja, reading the templates)."""
    started_in: list[str] = []
    generate = build_panel.run_job
    kept: list = []

    def first_generate(*args):
        allocate(100 * gc.get_threshold()[0], kept)  # (kept: no deallocation evens it out)
        return generate(*args)

    monkeypatch.setattr(build_panel, "run_job", first_generate)

    def record(phase, _info):
        if phase == "start":
            started_in.append(threading.current_thread().name)

    no_workers(qtbot)
    gc.collect()
    Finalised.threads = []
    document = Document(striker_machine())
    document.finalised = Finalised(document)
    del document
    gc.callbacks.append(record)
    try:
        panel = striker.panels["build"]
        job = panel.start("generate", striker.document.path)
        qtbot.waitUntil(lambda: panel.result is not None and not threads.workers_running(),
                        timeout=60_000)
        assert not job.isRunning() and panel.result.ok, panel.output.toPlainText()
        qtbot.waitUntil(lambda: Finalised.threads != [], timeout=5_000)
    finally:
        gc.callbacks.remove(record)
    assert started_in and set(started_in) == {"MainThread"}
    assert Finalised.threads == ["MainThread"]


def test_a_follower_thread_keeps_collection_in_the_gui_thread_until_it_ends(qtbot, striker):
    no_workers(qtbot)
    panel = striker.panels["run"]
    # nobody listens there: the follower keeps reconnecting until detached
    (controller,) = panel.attach(["127.0.0.1:9"], retry=0.05, silence=0.5)
    assert controller.following and threads.workers_running() and not gc.isenabled()
    panel.detach("127.0.0.1:9")
    no_workers(qtbot)


def test_a_thread_a_worker_starts_is_waited_for_too(qtbot):
    """As a Build's output reader: started by the job's thread, it may end after it."""
    no_workers(qtbot)
    go, children = threading.Event(), []

    def worker() -> None:
        child = threading.Thread(target=go.wait, args=(10,), name="reader", daemon=True)
        child.start()
        children.append(child)
        go.wait(0.3)  # it reads the reader's lines a while, then ends first

    parent = threads.start_thread(worker, name="job")
    qtbot.waitUntil(lambda: not parent.is_alive(), timeout=5_000)
    qtbot.wait(3 * threads.COLLECT_MS)
    assert children[0].is_alive() and threads.workers_running() and not gc.isenabled()
    go.set()
    no_workers(qtbot)
    qtbot.waitUntil(gc.isenabled, timeout=1_000)


AUTOMATIC_AGAIN = r"""
import gc, time
from PySide6.QtCore import QCoreApplication
from fsc.designer import threads

app = QCoreApplication([])
assert gc.isenabled()
worker = threads.start_thread(time.sleep, 0.2, name="sleeper")
print("while it runs:", gc.isenabled(), flush=True)
deadline = time.monotonic() + 10
while (threads.workers_running() or threads.collecting_in_gui_thread_only()) \
        and time.monotonic() < deadline:
    app.processEvents()
    time.sleep(0.005)
print("after it ended:", gc.isenabled(), not worker.is_alive(), flush=True)
"""


def test_automatic_collection_is_back_once_the_last_worker_has_ended():
    proc = subprocess.run([sys.executable, "-c", AUTOMATIC_AGAIN], capture_output=True,
                          text=True, timeout=60, env={**os.environ, "QT_QPA_PLATFORM": "offscreen"})
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["while it runs: False", "after it ended: True True"]
