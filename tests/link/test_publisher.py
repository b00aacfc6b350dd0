"""The live link's publisher and viewer over loopback (SPEC section 9): hello, one record per
publish, late, leaving, stalled and several viewers, heartbeats, a restart on the same port."""

from __future__ import annotations

import json
import socket
import threading
import time

import pytest

from fsc.link import PROTOCOL_VERSION, Publisher, follow, hello_for, parse_address
from fsc.link.viewer import CONNECTED, LOST, RECORD, LinkError
from fsc.trace import StepRecord

HELLO = {"protocol": PROTOCOL_VERSION, "machine": "M", "sha256": None, "states": ["A"],
         "transitions": ["T"], "period": 0.01}
TIMEOUT = 10.0


def record(n: int, checked: int = 1) -> StepRecord:
    return StepRecord(n, "A", ("A",), ("Act",), "T" if n % 2 else None,
                      tuple((f"T{i}", bool(i % 2)) for i in range(checked)))


class Follower:
    """follow() on a thread, collecting its events."""

    def __init__(self, port: int, **options) -> None:
        self.events: list = []
        self.stop = threading.Event()
        self.port = port
        self.thread = threading.Thread(target=self._run, kwargs=options, daemon=True)
        self.thread.start()

    def _run(self, **options) -> None:
        for event in follow("127.0.0.1", self.port, stop=self.stop, retry=0.05, **options):
            self.events.append(event)

    def kinds(self, kind: str) -> list:
        return [e.data for e in self.events if e.kind == kind]

    def wait(self, predicate, timeout: float = TIMEOUT) -> None:
        deadline = time.monotonic() + timeout
        while not predicate():
            assert time.monotonic() < deadline, self.events[-5:]
            time.sleep(0.005)

    def close(self) -> None:
        self.stop.set()
        self.thread.join(TIMEOUT)


def steps_of(follower: Follower) -> list[int]:
    return [r["step"] for r in follower.kinds(RECORD)]


@pytest.fixture
def publisher():
    with Publisher(0, HELLO, heartbeat=0.2) as pub:
        yield pub


def read_lines(sock: socket.socket) -> list[dict]:
    """Everything a raw viewer gets until the publisher closes."""
    sock.settimeout(TIMEOUT)
    data = b""
    while chunk := sock.recv(1 << 16):
        data += chunk
    return [json.loads(line) for line in data.splitlines()]


def test_the_first_line_is_the_hello_then_one_record_per_publish(publisher):
    viewer = socket.create_connection(("127.0.0.1", publisher.port), timeout=TIMEOUT)
    assert publisher.wait_for_viewers(1, TIMEOUT)
    for n in range(20):
        publisher.publish(record(n), n * 0.01)
    publisher.close()
    lines = read_lines(viewer)
    assert lines[0] == {"hello": HELLO}
    records = [line for line in lines[1:] if "heartbeat" not in line]
    assert [r["step"] for r in records] == list(range(20))
    assert records[3] == {**record(3).to_json_dict(), "@time": 0.03}
    assert records[3]["checked"] == [["T0", False]]


def test_hello_for_a_design_names_its_full_ids_and_file_hash(tmp_path):
    from fsc.io.fsc_format import read_fsc

    path = tmp_path / "d.fsc"
    path.write_text("""<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="Idle" name="Flat">
  <state id="Idle"><transition id="Go" event="" cond="robot.go" target="Outer"/></state>
  <state id="Outer" initial="In"><state id="In"/>
    <transition id="Back" event="" cond="!robot.go" target="Idle"/></state>
</scxml>
""")
    import hashlib

    hello = hello_for(read_fsc(path).machine, file=path, period=0.025)
    assert hello == {"protocol": PROTOCOL_VERSION, "machine": "Flat",
                     "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
                     "states": ["Idle", "Outer", "In"], "transitions": ["Go", "Back"],
                     "period": 0.025}


def test_a_viewer_that_connects_late_gets_the_steps_from_then_on(publisher):
    for n in range(5):  # nobody listening: nothing is kept
        publisher.publish(record(n))
    late = Follower(publisher.port)
    late.wait(lambda: late.kinds(CONNECTED))
    assert publisher.wait_for_viewers(1, TIMEOUT)
    for n in range(5, 10):
        publisher.publish(record(n))
    late.wait(lambda: len(steps_of(late)) == 5)
    assert steps_of(late) == [5, 6, 7, 8, 9]
    assert late.kinds(CONNECTED) == [HELLO]
    late.close()


def test_a_viewer_that_leaves_is_forgotten_and_the_others_go_on(publisher):
    stays, leaves = Follower(publisher.port), Follower(publisher.port)
    assert publisher.wait_for_viewers(2, TIMEOUT)
    stays.wait(lambda: stays.kinds(CONNECTED))
    leaves.wait(lambda: leaves.kinds(CONNECTED))
    for n in range(3):
        publisher.publish(record(n))
    leaves.wait(lambda: len(steps_of(leaves)) == 3)
    leaves.close()
    deadline = time.monotonic() + TIMEOUT
    while publisher.viewers != 1:
        assert time.monotonic() < deadline
        time.sleep(0.005)
    for n in range(3, 6):
        publisher.publish(record(n))
    stays.wait(lambda: len(steps_of(stays)) == 6)
    assert steps_of(stays) == list(range(6))
    assert steps_of(leaves) == [0, 1, 2]
    stays.close()


def test_two_viewers_get_the_same_records(publisher):
    one, two = Follower(publisher.port), Follower(publisher.port)
    assert publisher.wait_for_viewers(2, TIMEOUT)
    for n in range(50):
        publisher.publish(record(n, checked=3), n * 0.01)
    one.wait(lambda: len(steps_of(one)) == 50)
    two.wait(lambda: len(steps_of(two)) == 50)
    assert one.kinds(RECORD) == two.kinds(RECORD)
    one.close()
    two.close()


def test_a_viewer_that_reads_nothing_loses_the_oldest_records_and_is_told_how_many():
    published = 20_000
    with Publisher(0, HELLO, queue_size=64, heartbeat=5.0) as pub:
        stalled = socket.create_connection(("127.0.0.1", pub.port), timeout=TIMEOUT)
        assert pub.wait_for_viewers(1, TIMEOUT)
        slowest = 0.0
        for n in range(published):
            start = time.perf_counter()
            pub.publish(record(n, checked=20), n * 0.01)
            slowest = max(slowest, time.perf_counter() - start)
        # never blocked on the stalled socket: a blocking send would have hung here; this
        # bound is far above a step's budget of 10 ms only to stay robust on a loaded machine
        assert slowest < 0.5
        # the viewer reads at last, while closing sends what its queue still holds
        lines: list[dict] = []
        reader = threading.Thread(target=lambda: lines.extend(read_lines(stalled)))
        reader.start()
    reader.join(TIMEOUT)
    assert lines[0] == {"hello": HELLO}
    records = [line for line in lines[1:] if "step" in line]
    dropped = [line["dropped"] for line in lines[1:] if "dropped" in line]
    assert dropped and sum(dropped) > 0
    assert len(records) + sum(dropped) == published  # every record sent or counted
    steps = [r["step"] for r in records]
    assert steps == sorted(steps) and steps[-1] == published - 1  # the newest survive


def test_an_idle_controller_sends_heartbeats(publisher):
    viewer = Follower(publisher.port)
    publisher.wait_for_viewers(1, TIMEOUT)
    publisher.publish(record(0))
    viewer.wait(lambda: len(viewer.kinds("heartbeat")) >= 2)
    assert viewer.kinds("heartbeat")[0] == {"steps": 1}
    viewer.close()


def test_the_viewer_reconnects_when_the_controller_restarts_on_its_port():
    first = Publisher(0, HELLO, heartbeat=0.2)
    port = first.port
    viewer = Follower(port)
    first.wait_for_viewers(1, TIMEOUT)
    first.publish(record(0))
    viewer.wait(lambda: steps_of(viewer) == [0])
    first.close()
    viewer.wait(lambda: viewer.kinds(LOST))
    restarted = {**HELLO, "sha256": "0" * 64}
    with Publisher(port, restarted, heartbeat=0.2) as second:
        second.wait_for_viewers(1, TIMEOUT)
        viewer.wait(lambda: len(viewer.kinds(CONNECTED)) == 2)
        second.publish(record(0))
        second.publish(record(1))
        viewer.wait(lambda: steps_of(viewer) == [0, 0, 1])
    assert viewer.kinds(CONNECTED) == [HELLO, restarted]
    viewer.close()


def test_a_silent_peer_is_taken_for_lost():
    with socket.create_server(("127.0.0.1", 0)) as server:  # accepts, never says hello
        viewer = Follower(server.getsockname()[1], silence=0.2, reconnect=False)
        viewer.wait(lambda: viewer.kinds(LOST))
        assert viewer.kinds(LOST) == ["silent for 0.2 s"]
        viewer.close()


@pytest.mark.parametrize(("text", "expected"), [("robot:5555", ("robot", 5555)),
                                                ("5555", ("127.0.0.1", 5555)),
                                                ("[::1]:80", ("::1", 80))])
def test_addresses(text, expected):
    assert parse_address(text) == expected


@pytest.mark.parametrize("text", ["robot", "robot:0", "robot:70000", ":x"])
def test_bad_addresses_say_so(text):
    with pytest.raises(LinkError):
        parse_address(text)
