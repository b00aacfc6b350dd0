"""Following a controller that publishes on the live link, from a test."""

from __future__ import annotations

import threading

from fsc.link import LinkEvent, follow
from fsc.link.viewer import LOST, RECORD


def follow_one_run(port: int, timeout: float) -> list[LinkEvent]:
    """The events of one run of the controller on ``127.0.0.1:port``: from connecting (the
    viewer retries until the controller listens) to losing it after its records; at most
    ``timeout`` seconds."""
    stop = threading.Event()
    timer = threading.Timer(timeout, stop.set)
    timer.start()
    events = []
    try:
        for event in follow("127.0.0.1", port, stop=stop, retry=0.05):
            events.append(event)
            if event.kind == LOST and any(e.kind == RECORD for e in events):
                break
    finally:
        timer.cancel()
    return events
