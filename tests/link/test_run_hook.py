"""A RunSession publishing through :func:`fsc.link.run.publishing`: each step's record with
its ``"@time"`` (the host's from the inputs, else step x period), and the session's own
``on_record`` still called."""

from __future__ import annotations

import json
import socket

from fsc.io.fsc_format import read_fsc_bytes
from fsc.link.run import publisher_for, publishing
from fsc.run import RecordedSource, RunSession

TIMEOUT = 10.0

DESIGN = b"""<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="Idle" name="Flat">
  <state id="Idle"><transition id="Start" event="" cond="robot.go" target="Busy"/></state>
  <state id="Busy"><transition id="Stop" event="" cond="!robot.go" target="Idle"/></state>
</scxml>
"""


def read_lines(sock: socket.socket) -> list[dict]:
    sock.settimeout(TIMEOUT)
    data = b""
    while chunk := sock.recv(1 << 16):
        data += chunk
    return [json.loads(line) for line in data.splitlines()]


def test_a_session_publishes_each_record_with_its_time():
    machine = read_fsc_bytes(DESIGN).machine
    lines = [{"go": False, "@time": 0.5}, {"go": True}, {"go": True, "@time": 2.0}]
    publisher = publisher_for(machine, None, 0, file=None)
    viewer = socket.create_connection(("127.0.0.1", publisher.port), timeout=TIMEOUT)
    assert publisher.wait_for_viewers(1, TIMEOUT)
    seen = []
    source = RecordedSource("in.jsonl", lines, steps=4)
    session = RunSession(machine, None, source, on_record=publishing(
        publisher, None, seen.append, inputs=lines))
    records = session.run()
    publisher.close()
    got = read_lines(viewer)
    assert got[0]["hello"]["states"] == ["Idle", "Busy"]
    assert got[0]["hello"]["sha256"] is None  # no file: the viewer cannot compare
    published = [line for line in got[1:] if "step" in line]
    assert seen == records and len(records) == 4
    assert [line.pop("@time") for line in published] == [0.5, 0.01, 2.0, 0.03]
    assert published == [r.to_json_dict() for r in records]
    assert published[1]["transition"] == "Start" and "checked" in published[1]
