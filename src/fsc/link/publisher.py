"""The controller's side of the live link: :class:`Publisher`.

The control loop calls :meth:`Publisher.publish` once per step. That call only appends the
record to each viewer's queue (a ``deque`` with a ``maxlen``: full, it drops the oldest) and,
when the sender thread sleeps on a queue it had emptied, writes one byte to wake it.
Everything else (accepting viewers, encoding, sending, heartbeats, noticing a viewer that went
away) happens on the sender thread,
with non-blocking sockets: a viewer that reads nothing fills its own queue and loses its oldest
records, it never holds up the step.

Dropped records are counted exactly without a lock: each queued item carries the publish
sequence number, and the sender reports a gap between two it sends as ``{"dropped": N}``.
"""

from __future__ import annotations

import selectors
import socket
import threading
import time
from collections import deque
from typing import Any

from fsc.link.protocol import DROPPED, HEARTBEAT, HELLO, encode, record_line
from fsc.trace import StepRecord

_SEND_CHUNK = 1 << 16
"""Bytes encoded ahead for a viewer before waiting for its socket: beyond that, records wait
(and are dropped) in the queue, where they cost nothing to encode."""
_SEND_BUFFER = 1 << 16
"""The kernel's send buffer per viewer (its default grows to megabytes on loopback)."""


class _Viewer:
    __slots__ = ("address", "last", "last_sent", "out", "queue", "sock")

    def __init__(self, sock: socket.socket, address: Any, queue_size: int) -> None:
        self.sock = sock
        self.address = address
        self.queue: deque[tuple[int, StepRecord, float | None]] = deque(maxlen=queue_size)
        self.out = bytearray()
        self.last = 0
        """Sequence number of the last record taken from the queue (or published before
        the viewer was added)."""
        self.last_sent = time.monotonic()


class Publisher:
    """Publishes step records to the viewers connecting to ``host:port`` (``port=0``: any
    free port, see :attr:`port`). ``hello`` is the object of the first line to each viewer
    (:func:`fsc.link.protocol.hello_for`). ``queue_size`` records are kept per viewer;
    ``heartbeat`` seconds without a line bring a heartbeat line.

    Use as a context manager, or call :meth:`close`.
    """

    def __init__(self, port: int, hello: dict[str, Any], *, host: str = "127.0.0.1",
                 queue_size: int = 1024, heartbeat: float = 1.0) -> None:
        self.hello = hello
        self.queue_size = queue_size
        self.heartbeat = heartbeat
        self._hello_line = encode({HELLO: hello})
        self._listener = socket.create_server((host, port), reuse_port=False)
        self._listener.setblocking(False)
        self.port: int = self._listener.getsockname()[1]
        self.host = host
        self._viewers: tuple[_Viewer, ...] = ()
        """Replaced (never changed in place) by the sender thread: the step iterates it."""
        self._seq = 0
        self._sleeping = False
        self._wake_read, self._wake_write = socket.socketpair()
        self._wake_read.setblocking(False)
        self._wake_write.setblocking(False)
        self._closing = False
        self._deadline = 0.0
        self._encoded: dict[int, bytes] = {}
        """Sequence number -> its line, with several viewers (each record encoded once)."""
        self._selector = selectors.DefaultSelector()
        self._connected = threading.Condition()
        self._thread = threading.Thread(target=self._run, name=f"fsc-link:{self.port}",
                                        daemon=True)
        self._thread.start()

    # ---- the control loop's side ------------------------------------------------------------

    def publish(self, record: StepRecord, time: float | None = None) -> None:
        """Queue one step's record (``time``: its ``@time``) for every viewer connected now.
        Never blocks: a full queue drops its oldest record."""
        self._seq += 1
        viewers = self._viewers
        if not viewers:
            return
        item = (self._seq, record, time)
        woken = False
        for viewer in viewers:
            queue = viewer.queue
            queue.append(item)
            woken = woken or len(queue) == 1
        # wake the sender only for a queue it had emptied: a stalled viewer's full queue
        # waits for its socket, and waking the thread at every step would cost the step
        if woken and self._sleeping:
            self._sleeping = False
            try:
                self._wake_write.send(b"\0")
            except OSError:  # the wake-up pipe is full: the sender is awake anyway
                pass

    @property
    def viewers(self) -> int:
        """How many viewers are connected now."""
        return len(self._viewers)

    def wait_for_viewers(self, count: int = 1, timeout: float | None = None) -> bool:
        """Wait until ``count`` viewers are connected (False when ``timeout`` ran out)."""
        with self._connected:
            return self._connected.wait_for(lambda: len(self._viewers) >= count, timeout)

    def close(self, timeout: float = 1.0) -> None:
        """Send what is queued (for up to ``timeout`` seconds), then close every connection."""
        if self._closing:
            return
        self._closing = True
        self._deadline = time.monotonic() + timeout
        try:
            self._wake_write.send(b"\0")
        except OSError:
            pass
        self._thread.join(timeout + 1.0)
        for sock in (self._wake_read, self._wake_write):
            sock.close()

    def __enter__(self) -> Publisher:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ---- the sender thread ------------------------------------------------------------------

    def _run(self) -> None:
        selector = self._selector
        selector.register(self._listener, selectors.EVENT_READ)
        selector.register(self._wake_read, selectors.EVENT_READ)
        try:
            while True:
                self._fill_all()
                if self._closing and (not self._pending()
                                      or time.monotonic() >= self._deadline):
                    break
                self._watch(selector)
                if self._closing:
                    timeout = 0.05
                else:
                    self._sleeping = True
                    if self._fillable():  # appended before the step saw the flag
                        self._sleeping = False
                    timeout = self.heartbeat if self._sleeping else 0.0
                for key, events in selector.select(timeout):
                    sock = key.fileobj
                    if sock is self._listener:
                        self._accept()
                    elif sock is self._wake_read:
                        self._drain_wake()
                    else:
                        viewer = key.data
                        if viewer not in self._viewers:
                            continue  # dropped earlier in this round
                        if events & selectors.EVENT_READ and not self._still_there(viewer):
                            self._drop(viewer)
                        elif events & selectors.EVENT_WRITE:
                            self._send(viewer)
                self._sleeping = False
                self._beat()
        finally:
            for viewer in self._viewers:
                viewer.sock.close()
            self._viewers = ()
            selector.close()
            self._listener.close()

    def _watch(self, selector: selectors.BaseSelector) -> None:
        """Each viewer's socket watched for reading (it went away) and, with bytes waiting,
        for writing."""
        for viewer in self._viewers:
            events = selectors.EVENT_READ | (selectors.EVENT_WRITE if viewer.out else 0)
            try:
                key = selector.get_key(viewer.sock)
            except KeyError:
                selector.register(viewer.sock, events, viewer)
                continue
            if key.events != events:
                selector.modify(viewer.sock, events, viewer)

    def _pending(self) -> bool:
        return any(viewer.out for viewer in self._viewers)

    def _fillable(self) -> bool:
        """Whether a viewer has records queued and room to encode them (a stalled viewer's
        full output does not count: waiting for it must not spin)."""
        return any(viewer.queue and len(viewer.out) < _SEND_CHUNK for viewer in self._viewers)

    def _accept(self) -> None:
        while True:
            try:
                sock, address = self._listener.accept()
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                return
            sock.setblocking(False)
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            # a stalled viewer holds this much in the kernel, not megabytes: beyond it, its
            # queue drops the oldest records (and says so)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, _SEND_BUFFER)
            viewer = _Viewer(sock, address, self.queue_size)
            viewer.out += self._hello_line
            with self._connected:
                self._viewers = (*self._viewers, viewer)
                self._connected.notify_all()
            # after the viewers are replaced: a record queued for it from now on has a
            # greater number, a gap before its first one is a drop (see publish)
            viewer.last = self._seq
            self._send(viewer)

    def _drain_wake(self) -> None:
        try:
            while self._wake_read.recv(4096):
                pass
        except (BlockingIOError, InterruptedError):
            pass

    def _fill_all(self) -> None:
        viewers = self._viewers
        for viewer in viewers:
            if viewer.queue:
                self._fill(viewer)
                self._send(viewer)
        if self._encoded:  # forget the lines no viewer can still need
            oldest = min((v.queue[0][0] if v.queue else v.last + 1 for v in viewers),
                         default=self._seq + 1)
            stale = []
            for seq in self._encoded:  # in the order encoded: increasing
                if seq >= oldest:
                    break
                stale.append(seq)
            for seq in stale:
                del self._encoded[seq]

    def _fill(self, viewer: _Viewer) -> None:
        """Encode queued records into the viewer's output, up to a chunk ahead."""
        queue, out = viewer.queue, viewer.out
        while queue and len(out) < _SEND_CHUNK:
            try:
                seq, record, at = queue.popleft()
            except IndexError:
                break
            if seq > viewer.last + 1:
                out += encode({DROPPED: seq - viewer.last - 1})
            viewer.last = seq
            if len(self._viewers) == 1:
                out += record_line(record, at)
                continue
            line = self._encoded.get(seq)
            if line is None:  # encoded once for every viewer
                line = self._encoded[seq] = record_line(record, at)
            out += line

    def _send(self, viewer: _Viewer) -> None:
        while viewer.out:
            try:
                sent = viewer.sock.send(viewer.out)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                self._drop(viewer)
                return
            del viewer.out[:sent]
            viewer.last_sent = time.monotonic()
            if viewer.queue and len(viewer.out) < _SEND_CHUNK // 2:
                self._fill(viewer)

    def _still_there(self, viewer: _Viewer) -> bool:
        """A viewer sends nothing: readable means it closed (or sent junk, ignored)."""
        try:
            return bool(viewer.sock.recv(4096))
        except (BlockingIOError, InterruptedError):
            return True
        except OSError:
            return False

    def _drop(self, viewer: _Viewer) -> None:
        with self._connected:
            self._viewers = tuple(v for v in self._viewers if v is not viewer)
        try:
            self._selector.unregister(viewer.sock)
        except (KeyError, ValueError):
            pass  # never watched yet
        try:
            viewer.sock.close()
        except OSError:
            pass

    def _beat(self) -> None:
        now = time.monotonic()
        for viewer in self._viewers:
            if not viewer.out and not viewer.queue and now - viewer.last_sent >= self.heartbeat:
                viewer.out += encode({HEARTBEAT: {"steps": self._seq}})
                self._send(viewer)
                viewer.last_sent = now
