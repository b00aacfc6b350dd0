"""Controllers the designer is attached to: each one followed over the live link (SPEC
section 9) by :func:`fsc.link.follow` on a thread of its own, so the window never waits for a
robot.

An :class:`AttachedController` says where its connection stands (connecting, connected, lost
and reconnecting), whether the controller runs the design that is open (the SHA-256 in its
hello against the open file's), and hands the steps it receives to the Run panel in batches
(:attr:`AttachedController.received`): at a thousand steps a second the window redraws once
per batch, not once per step. Attaching reads robots; it never edits the model.

No Qt signal crosses from the follower thread to the window (PySide6 can crash on those,
PYSIDE-3124): the thread queues its events and writes one byte to a socket pair, which a
``QSocketNotifier`` of the window's thread watches (the self-pipe trick: woken at once, nothing
polled while idle).
"""

from __future__ import annotations

import socket
import threading
from collections import deque
from collections.abc import Callable
from typing import Any

from PySide6.QtCore import QObject, QSocketNotifier, Signal

from fsc.designer.threads import start_thread
from fsc.link import LinkEvent, follow
from fsc.link.protocol import DROPPED, HEARTBEAT
from fsc.link.viewer import CONNECTED, LOST, RECORD
from fsc.trace import StepRecord

COLOURS = ("#1565c0", "#8e24aa", "#ef6c00", "#00897b", "#c2185b", "#6d4c41", "#5e35b1",
           "#7cb342")
"""One highlight colour per attached controller, in attaching order (then round again)."""

CONNECTING, FOLLOWING, RECONNECTING = "connecting", "connected", "reconnecting"
INPUTS_KEY = "inputs"
"""The optional object of a record with the robot's input fields (dotted name -> value)."""


class AttachedController(QObject):
    """One controller at ``host:port``, followed until :meth:`detach`. ``expected_sha256()``
    gives the open design file's hash (None: no file, nothing to compare)."""

    received = Signal(object, object)
    """A batch of steps: (list of StepRecord, list of their input dicts or None)."""
    changed = Signal()
    """The connection state, the hello, the hash warning or the counts changed."""
    restarted = Signal()
    """The controller started again from its first step: its trace starts afresh."""

    def __init__(self, host: str, port: int, colour: str,
                 expected_sha256: Callable[[], str | None], *, retry: float = 0.2,
                 silence: float = 3.0, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.host, self.port = host, port
        self.address = f"{host}:{port}"
        self.colour = colour
        self.expected_sha256 = expected_sha256
        self.state = CONNECTING
        self.reason = ""
        """Why the last connection ended (shown while reconnecting)."""
        self.hello: dict[str, Any] | None = None
        self.steps = 0
        """Steps received since the controller last started."""
        self.dropped = 0
        """Steps the controller dropped for this viewer (it read slower than the robot ran)."""
        self.connections = 0
        self.last_record: StepRecord | None = None
        self.mismatch: str | None = None
        """Why the controller may not run the open design (None: it does, or no hello yet);
        checked on each hello and by :meth:`recheck`."""
        self._wake_read, self._wake_write = socket.socketpair()
        self._wake_read.setblocking(False)
        self._wake_write.setblocking(False)
        self._notifier = QSocketNotifier(self._wake_read.fileno(),
                                         QSocketNotifier.Type.Read, self)
        self._notifier.activated.connect(self._drain)
        self._follower = _Follower(host, port, self._wake_write, retry, silence)
        self._events = self._follower.events
        self._lock = self._follower.lock
        self._stop = self._follower.stop
        # the panel (and so this object) deleted without a detach: the thread stops too
        self.destroyed.connect(self._stop.set)
        self._restart_check = False
        # a daemon thread: a controller that never answers does not hold up quitting
        self._thread = start_thread(self._follower.run, name=f"fsc-attach:{self.address}")

    # ---- what the panel shows ---------------------------------------------------------------

    @property
    def machine(self) -> str:
        return str(self.hello.get("machine", "")) if self.hello else ""

    def recheck(self) -> None:
        """Compare the hello's design hash with the open design's again (another design was
        opened, or it was saved)."""
        self.mismatch = None if self.hello is None else \
            design_mismatch(self.hello.get("sha256"), self.expected_sha256())
        self.changed.emit()

    def describe(self) -> str:
        """``connected · Striker · step 41`` (or why it is reconnecting, and where it was)."""
        if self.state == CONNECTING:
            return "connecting…"
        parts = [self.state if self.state == FOLLOWING
                 else f"lost ({self.reason}), reconnecting…"]
        if self.machine:
            parts.append(self.machine)
        if self.last_record is not None:
            parts.append(("step " if self.state == FOLLOWING else "last step ")
                         + str(self.last_record.step))
        elif self.state == FOLLOWING:
            parts.append("no step yet")
        if self.dropped:
            parts.append(f"{self.dropped} dropped")
        return " · ".join(parts)

    def detach(self, timeout: float = 0.0) -> None:
        """Stop following: the thread ends within ``retry`` seconds, on its own (the window
        does not wait for it unless ``timeout`` says how long to)."""
        self._stop.set()
        self._notifier.setEnabled(False)
        if timeout > 0:
            self._thread.join(timeout)

    @property
    def following(self) -> bool:
        return self._thread.is_alive()

    # ---- the window's thread ----------------------------------------------------------------

    def _drain(self) -> None:
        try:
            while True:
                if not self._wake_read.recv(4096):  # the follower ended: nothing more comes
                    self._notifier.setEnabled(False)
                    break
        except (BlockingIOError, InterruptedError):
            pass
        except OSError:
            return
        with self._lock:
            self._follower.signalled = False  # from here on a new event brings a new drain
        records: list[StepRecord] = []
        inputs: list[dict[str, Any] | None] = []
        changed = False
        events = self._events
        while events:
            event = events.popleft()
            if event.kind == RECORD:
                record = _record(event.data)
                if record is None:
                    continue
                if self._restart_check:
                    self._restart_check = False
                    if self.last_record is not None and record.step <= self.last_record.step:
                        if records:  # the old run's last steps first, then the new run
                            self.received.emit(records, inputs)
                            records, inputs = [], []
                        self.steps = 0
                        self.restarted.emit()
                records.append(record)
                given = event.data.get(INPUTS_KEY)
                inputs.append(given if isinstance(given, dict) else None)
                self.last_record = record
                self.steps += 1
                continue
            changed = True
            if event.kind == CONNECTED:
                self.hello = event.data
                self.mismatch = design_mismatch(self.hello.get("sha256"),
                                                self.expected_sha256())
                self.state = FOLLOWING
                self.connections += 1
                self._restart_check = True
            elif event.kind == LOST:
                self.state = RECONNECTING
                self.reason = str(event.data)
            elif event.kind == DROPPED:
                self.dropped += int(event.data)
            elif event.kind == HEARTBEAT:
                changed = False
        if records:
            self.received.emit(records, inputs)
        if changed or records:
            self.changed.emit()


class _Follower:
    """What the follower thread runs and all it touches: plain Python, nothing of Qt (see
    :mod:`fsc.designer.threads`); the window's thread takes the events from :attr:`events`."""

    def __init__(self, host: str, port: int, wake: socket.socket, retry: float,
                 silence: float) -> None:
        self.host, self.port = host, port
        self.wake = wake
        self.retry, self.silence = retry, silence
        self.events: deque[LinkEvent] = deque()
        self.signalled = False
        """A byte is on its way to the window for the events queued (guarded by lock)."""
        self.lock = threading.Lock()
        self.stop = threading.Event()

    def run(self) -> None:  # the follower thread
        wake = self.wake
        try:
            for event in follow(self.host, self.port, stop=self.stop, retry=self.retry,
                                silence=self.silence):
                self.events.append(event)
                with self.lock:
                    if self.signalled:
                        continue  # the window has a drain coming that takes this one too
                    self.signalled = True
                try:
                    wake.send(b"\0")
                except BlockingIOError:  # bytes wait already: the window is woken anyway
                    pass
        except OSError:  # the window went away without detaching (the socket is closed)
            return
        finally:
            wake.close()


def design_mismatch(theirs: str | None, ours: str | None) -> str | None:
    """Why a controller built from the design file with SHA-256 ``theirs`` may not run the
    open design whose file has ``ours`` (None: the same file)."""
    if ours is None:
        return "the open design has no file to compare with (save it)"
    if not theirs:
        return "the controller does not say which design file it was built from"
    if theirs != ours:
        return (f"runs another design file (SHA-256 {theirs[:8]}…, the open one's "
                f"{ours[:8]}…)")
    return None


def _record(data: dict[str, Any]) -> StepRecord | None:
    """A record line as a StepRecord (None: a line that is not one, left out)."""
    try:
        return StepRecord.from_json_dict(data)
    except ValueError:
        return None
