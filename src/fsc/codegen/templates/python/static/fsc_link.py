"""fsc_link: the live link of FSC Designer's Python target (part of fsc, not generated).

A generated controller run with ``main.py --link PORT`` publishes every step's trace line to
the viewers connecting to that port (``fsc monitor``, the designer), the lines of SPEC
section 9: ``{"hello": {...}}`` first (the hello was computed when the code was generated,
with the SHA-256 of the design file), then one record per step with ``"@time"``,
``{"dropped": N}`` when a viewer's queue overflowed, ``{"heartbeat": {"steps": N}}`` when idle.

Generated code runs with Python alone, so this cannot import fsc's own publisher
(``fsc.link.Publisher``): it is its small twin, with the same rules. :meth:`Publisher.publish`
only appends the line the step encoded (once, for stdout too) to a bounded queue per viewer
(a ``deque`` with a ``maxlen``: full, it drops the oldest) and wakes the sender thread when it
sleeps on a queue it had emptied; the sender thread accepts viewers, sends on non-blocking
sockets and writes heartbeats. A viewer
that reads nothing loses its oldest lines; the step never waits for it. Nothing of this is
imported unless ``--link`` is given.
"""

import json
import selectors
import socket
import threading
import time
from collections import deque

_CHUNK = 1 << 16
"""Bytes encoded ahead for a viewer before waiting for its socket."""
_SEND_BUFFER = 1 << 16
"""The kernel's send buffer per viewer (its default grows to megabytes on loopback)."""


def _encode(obj):
    return (json.dumps(obj, separators=(",", ":")) + "\n").encode("utf-8")


class _Viewer:
    __slots__ = ("last", "last_sent", "out", "queue", "sock")

    def __init__(self, sock, queue_size, seq):
        self.sock = sock
        self.queue = deque(maxlen=queue_size)
        self.out = bytearray()
        self.last = seq  # the publish number of the last line taken (a gap: dropped lines)
        self.last_sent = time.monotonic()


class Publisher:
    """Publishes trace lines (dicts) to the viewers of ``host:port`` (``port`` 0: any free
    port, see :attr:`port`); ``hello`` is the object of each viewer's first line."""

    def __init__(self, port, hello, host="127.0.0.1", queue_size=1024, heartbeat=1.0):
        self.queue_size = queue_size
        self.heartbeat = heartbeat
        self._hello = _encode({"hello": hello})
        self._listener = socket.create_server((host, port))
        self._listener.setblocking(False)
        self.port = self._listener.getsockname()[1]
        self._viewers = ()  # replaced, never changed in place: publish() iterates it
        self._seq = 0
        self._sleeping = False
        self._closing = False
        self._deadline = 0.0
        self._wake_read, self._wake_write = socket.socketpair()
        self._wake_read.setblocking(False)
        self._wake_write.setblocking(False)
        self._selector = selectors.DefaultSelector()
        self._connected = threading.Condition()
        self._thread = threading.Thread(target=self._run, name=f"fsc-link:{self.port}",
                                        daemon=True)
        self._thread.start()

    # ---- the control loop's side ------------------------------------------------------------

    @property
    def watched(self):
        """Whether anyone watches: the step encodes a line for the link only then."""
        return bool(self._viewers)

    def publish(self, line):
        """Count a step and queue its line (bytes, one JSON object and its newline) for every
        viewer connected now. Never blocks."""
        self._seq += 1
        viewers = self._viewers
        if not viewers:
            return
        item = (self._seq, line)
        woken = False
        for viewer in viewers:
            viewer.queue.append(item)
            woken = woken or len(viewer.queue) == 1
        if woken and self._sleeping:
            self._sleeping = False
            try:
                self._wake_write.send(b"\0")
            except OSError:  # the wake-up pipe is full: the sender is awake anyway
                pass

    def skip(self):
        """Count a step no one watches (no line was encoded for it)."""
        self._seq += 1

    def wait_for_viewers(self, count=1, timeout=None):
        with self._connected:
            return self._connected.wait_for(lambda: len(self._viewers) >= count, timeout)

    def close(self, timeout=2.0):
        """Send what is queued (for up to ``timeout`` seconds), then close."""
        if self._closing:
            return
        self._closing = True
        self._deadline = time.monotonic() + timeout
        try:
            self._wake_write.send(b"\0")
        except OSError:
            pass
        self._thread.join(timeout + 1.0)
        self._wake_read.close()
        self._wake_write.close()

    # ---- the sender thread ------------------------------------------------------------------

    def _run(self):
        selector = self._selector
        selector.register(self._listener, selectors.EVENT_READ)
        selector.register(self._wake_read, selectors.EVENT_READ)
        try:
            while True:
                for viewer in self._viewers:
                    self._fill(viewer)
                    self._send(viewer)
                if self._closing and (not any(v.out or v.queue for v in self._viewers)
                                      or time.monotonic() >= self._deadline):
                    break
                for viewer in self._viewers:
                    events = selectors.EVENT_READ | (selectors.EVENT_WRITE if viewer.out else 0)
                    try:
                        if selector.get_key(viewer.sock).events != events:
                            selector.modify(viewer.sock, events, viewer)
                    except KeyError:
                        selector.register(viewer.sock, events, viewer)
                if self._closing:
                    timeout = 0.05
                else:
                    self._sleeping = True
                    if any(v.queue and len(v.out) < _CHUNK for v in self._viewers):
                        self._sleeping = False  # queued before the step saw the flag
                    timeout = self.heartbeat if self._sleeping else 0.0
                for key, events in selector.select(timeout):
                    if key.fileobj is self._listener:
                        self._accept()
                    elif key.fileobj is self._wake_read:
                        try:
                            while self._wake_read.recv(4096):
                                pass
                        except OSError:
                            pass
                    elif key.data in self._viewers:
                        if events & selectors.EVENT_READ and not self._still_there(key.data):
                            self._drop(key.data)
                        elif events & selectors.EVENT_WRITE:
                            self._send(key.data)
                self._sleeping = False
                now = time.monotonic()
                for viewer in self._viewers:
                    if not viewer.out and not viewer.queue and \
                            now - viewer.last_sent >= self.heartbeat:
                        viewer.out += _encode({"heartbeat": {"steps": self._seq}})
                        viewer.last_sent = now
                        self._send(viewer)
        finally:
            for viewer in self._viewers:
                viewer.sock.close()
            self._viewers = ()
            selector.close()
            self._listener.close()

    def _accept(self):
        while True:
            try:
                sock, _ = self._listener.accept()
            except OSError:  # BlockingIOError: no one else waiting
                return
            sock.setblocking(False)
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            # a stalled viewer holds this much in the kernel, not megabytes: beyond it,
            # its queue drops the oldest lines (and says so)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, _SEND_BUFFER)
            viewer = _Viewer(sock, self.queue_size, self._seq)
            viewer.out += self._hello
            with self._connected:
                self._viewers = (*self._viewers, viewer)
                self._connected.notify_all()
            viewer.last = self._seq  # lines published from now on are this viewer's
            self._send(viewer)

    def _fill(self, viewer):
        queue, out = viewer.queue, viewer.out
        while queue and len(out) < _CHUNK:
            try:
                seq, line = queue.popleft()
            except IndexError:
                break
            if seq > viewer.last + 1:
                out += _encode({"dropped": seq - viewer.last - 1})
            viewer.last = seq
            out += line

    def _send(self, viewer):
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
            if viewer.queue and len(viewer.out) < _CHUNK // 2:
                self._fill(viewer)

    @staticmethod
    def _still_there(viewer):
        try:
            return bool(viewer.sock.recv(4096))  # a viewer sends nothing: readable = gone
        except (BlockingIOError, InterruptedError):
            return True
        except OSError:
            return False

    def _drop(self, viewer):
        with self._connected:
            self._viewers = tuple(v for v in self._viewers if v is not viewer)
        try:
            self._selector.unregister(viewer.sock)
        except (KeyError, ValueError):
            pass
        try:
            viewer.sock.close()
        except OSError:
            pass
