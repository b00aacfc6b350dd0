"""``fsc monitor HOST:PORT [HOST:PORT ...]``: follow running controllers over the live link
(SPEC section 9), printing their step records or writing one trace per controller.

Each controller is followed on its own thread (:func:`fsc.link.follow`), reconnecting by itself
after a restart; the main thread prints. With one controller the records are printed as they
come (SPEC section 7 lines with ``"@time"``); with several each line also says ``"@link":
"HOST:PORT"``. Connections, losses and dropped records are told on stderr.

``--trace-dir DIR`` writes ``DIR/HOST_PORT.jsonl`` instead (``HOST_PORT-2.jsonl`` ... after each
reconnection: a restarted controller starts a new trace). ``--design FILE`` warns when a
controller was built from another design file (its SHA-256 differs).

Exit status: 0 stopped by ``--records``/``--for``; 2 unusable input; 130 interrupted.
"""

from __future__ import annotations

import json
import os
import queue
import re
import sys
import threading
import time
from pathlib import Path
from typing import IO

import click

from fsc.cli.common import CONTEXT_SETTINGS, fail, os_reason
from fsc.link.protocol import DROPPED, file_sha256
from fsc.link.viewer import CONNECTED, LOST, RECORD, LinkError, LinkEvent, follow, parse_address

EPILOG = """\b
Examples:
  fsc monitor 127.0.0.1:5555
  fsc monitor 5555 --records 100
  fsc monitor robot1:5555 robot2:5555 --trace-dir traces --design striker.fsc
A controller publishes with: fsc run striker.fsc --inputs in.jsonl --link 5555
Exit status: 0 stopped by --records or --for, 2 unusable input or usage,
130 interrupted."""


@click.command("monitor", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("addresses", nargs=-1, required=True, metavar="HOST:PORT...")
@click.option("--trace-dir", type=click.Path(file_okay=False), metavar="DIR",
              help="Write one trace per controller (and connection) here instead of printing.")
@click.option("--design", "design_path", type=click.Path(dir_okay=False), metavar="FILE",
              help="Warn when a controller was built from another design than FILE.")
@click.option("--records", "max_records", type=click.IntRange(min=1), metavar="N",
              help="Stop after N records in all.")
@click.option("--for", "duration", type=click.FloatRange(min=0), metavar="SECONDS",
              help="Stop after SECONDS.")
@click.option("--retry", type=click.FloatRange(min=0.01), default=0.5, show_default=True,
              metavar="SECONDS", help="Wait between connection attempts.")
def command(addresses: tuple[str, ...], trace_dir: str | None, design_path: str | None,
            max_records: int | None, duration: float | None, retry: float) -> None:
    """Follow running controllers and print (or write) their step records."""
    try:
        targets = [parse_address(a) for a in addresses]
    except LinkError as exc:
        fail("monitor", str(exc))
    expected = None
    if design_path is not None:
        expected = file_sha256(design_path)
        if expected is None:
            fail("monitor", f"--design {design_path}: cannot read it")
    if trace_dir is not None:
        try:
            Path(trace_dir).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            fail("monitor", f"--trace-dir {trace_dir}: {os_reason(exc, trace_dir)}")
    stop = threading.Event()
    events: queue.Queue[LinkEvent] = queue.Queue()
    threads = [threading.Thread(target=_pump, args=(host, port, stop, retry, events),
                                daemon=True, name=f"monitor {host}:{port}")
               for host, port in targets]
    for thread in threads:
        thread.start()
    writer = _Writer(trace_dir, several=len(targets) > 1)
    deadline = None if duration is None else time.monotonic() + duration
    seen = 0
    try:
        while max_records is None or seen < max_records:
            wait = 0.2 if deadline is None else deadline - time.monotonic()
            if wait <= 0:
                break
            try:
                event = events.get(timeout=min(wait, 0.2))
            except queue.Empty:
                continue
            if event.kind == RECORD:
                writer.record(event)
                seen += 1
            elif event.kind == CONNECTED:
                writer.connected(event)
                _say(f"{event.address}: connected to {_describe(event.data)}")
                if expected is not None and event.data.get("sha256") != expected:
                    _say(f"{event.address}: warning: built from another design than "
                         f"{design_path} (SHA-256 differs)")
            elif event.kind == DROPPED:
                _say(f"{event.address}: {event.data} records dropped (this viewer was slower "
                     "than the controller)")
            elif event.kind == LOST:
                writer.lost(event)
                _say(f"{event.address}: lost: {event.data}; reconnecting")
    finally:
        stop.set()
        writer.close()
        for thread in threads:
            thread.join(1.0)


def _pump(host: str, port: int, stop: threading.Event, retry: float,
          events: queue.Queue[LinkEvent]) -> None:
    for event in follow(host, port, stop=stop, retry=retry):
        events.put(event)


def _describe(hello: dict) -> str:
    sha = hello.get("sha256")
    return f"{hello.get('machine')} (design {sha[:12] if isinstance(sha, str) else 'unknown'})"


def _say(line: str) -> None:
    click.echo(f"fsc monitor: {line}", err=True)


class _Writer:
    """Where records go: stdout, or one trace file per controller and connection."""

    def __init__(self, trace_dir: str | None, several: bool) -> None:
        self.trace_dir = Path(trace_dir) if trace_dir is not None else None
        self.several = several
        self.files: dict[str, IO[str]] = {}
        self.connections: dict[str, int] = {}

    def connected(self, event: LinkEvent) -> None:
        if self.trace_dir is None:
            return
        n = self.connections[event.address] = self.connections.get(event.address, 0) + 1
        name = re.sub(r"[^A-Za-z0-9.-]", "_", event.address.replace(":", "_", 1))
        path = self.trace_dir / (f"{name}.jsonl" if n == 1 else f"{name}-{n}.jsonl")
        try:  # never through a link planted at the name
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW, 0o644)
        except OSError as exc:
            _say(f"{event.address}: error: cannot write {path}: {os_reason(exc, path)}")
            return
        self.files[event.address] = os.fdopen(fd, "w", encoding="utf-8")
        _say(f"{event.address}: writing {path}")

    def record(self, event: LinkEvent) -> None:
        line = dict(event.data)
        if self.trace_dir is None:
            if self.several:
                line["@link"] = event.address
            sys.stdout.write(json.dumps(line) + "\n")
            sys.stdout.flush()
            return
        handle = self.files.get(event.address)
        if handle is not None:
            handle.write(json.dumps(line) + "\n")
            handle.flush()

    def lost(self, event: LinkEvent) -> None:
        handle = self.files.pop(event.address, None)
        if handle is not None:
            handle.close()

    def close(self) -> None:
        for handle in self.files.values():
            handle.close()
        self.files.clear()
