"""The viewer's side of the live link: :func:`follow` one controller, reconnecting by itself.

It yields :class:`LinkEvent` s: ``connected`` (with the hello object), ``record`` (a SPEC
section 7 record as a dict, ``"@time"`` included), ``dropped`` (how many records the
controller dropped for this viewer), ``heartbeat`` and ``lost`` (the connection closed or went
silent for longer than ``silence`` seconds; it is tried again every ``retry`` seconds).
"""

from __future__ import annotations

import json
import socket
import threading
import time
from collections.abc import Generator, Iterator
from typing import Any, NamedTuple

from fsc.link.protocol import DROPPED, HEARTBEAT, HELLO, PROTOCOL_VERSION

CONNECTED = "connected"
RECORD = "record"
LOST = "lost"


class LinkEvent(NamedTuple):
    kind: str
    """``connected``, ``record``, ``dropped``, ``heartbeat`` or ``lost``."""
    address: str
    """``HOST:PORT`` of the controller."""
    data: Any = None
    """``connected``: the hello object; ``record``: the record dict; ``dropped``: the count;
    ``heartbeat``: its object; ``lost``: why, as text."""


class LinkError(ValueError):
    """``HOST:PORT`` that is not one, or a controller speaking another protocol."""


def parse_address(text: str) -> tuple[str, int]:
    """``HOST:PORT`` (or ``PORT``, meaning 127.0.0.1) -> (host, port)."""
    host, sep, port = text.rpartition(":")
    if not sep:
        host, port = "127.0.0.1", text
    host = host.strip("[]") or "127.0.0.1"
    try:
        number = int(port)
    except ValueError:
        raise LinkError(f"{text!r}: expected HOST:PORT") from None
    if not 0 < number < 65536:
        raise LinkError(f"{text!r}: the port is a number from 1 to 65535")
    return host, number


def follow(host: str, port: int, *, stop: threading.Event | None = None,
           retry: float = 0.2, silence: float = 3.0,
           reconnect: bool = True) -> Iterator[LinkEvent]:
    """Follow the controller at ``host:port`` until ``stop`` is set (checked at least every
    ``retry`` seconds) or, with ``reconnect`` False, until the first connection ends."""
    address = f"{host}:{port}"
    stop = stop or threading.Event()
    while not stop.is_set():
        try:
            sock = socket.create_connection((host, port), timeout=retry)
        except OSError:
            if not reconnect:
                yield LinkEvent(LOST, address, "cannot connect")
                return
            stop.wait(retry)
            continue
        why = yield from _read(sock, address, stop, retry, silence)
        yield LinkEvent(LOST, address, why)
        if not reconnect:
            return
        stop.wait(retry)


def _read(sock: socket.socket, address: str, stop: threading.Event, retry: float,
          silence: float) -> Generator[LinkEvent, None, str]:
    """The events of one connection; returns why it ended."""
    sock.settimeout(min(retry, silence))
    buffer = b""
    heard = time.monotonic()
    greeted = False
    with sock:
        while not stop.is_set():
            try:
                chunk = sock.recv(1 << 16)
            except TimeoutError:
                if time.monotonic() - heard > silence:
                    return f"silent for {silence:g} s"
                continue
            except OSError as exc:
                return exc.strerror or type(exc).__name__
            if not chunk:
                return "closed by the controller"
            heard = time.monotonic()
            buffer += chunk
            *lines, buffer = buffer.split(b"\n")
            for line in lines:
                if not line.strip():
                    continue
                try:
                    obj = json.loads(line)
                except ValueError:
                    return "not a live link (a line that is not JSON)"
                if not isinstance(obj, dict):
                    return "not a live link (a line that is not an object)"
                if not greeted:
                    hello = obj.get(HELLO)
                    if not isinstance(hello, dict):
                        return "not a live link (no hello line)"
                    if hello.get("protocol") != PROTOCOL_VERSION:
                        return (f"protocol {hello.get('protocol')!r}, this viewer speaks "
                                f"{PROTOCOL_VERSION}")
                    greeted = True
                    yield LinkEvent(CONNECTED, address, hello)
                elif DROPPED in obj:
                    yield LinkEvent(DROPPED, address, obj[DROPPED])
                elif HEARTBEAT in obj:
                    yield LinkEvent(HEARTBEAT, address, obj[HEARTBEAT])
                else:
                    yield LinkEvent(RECORD, address, obj)
    return "stopped"
