"""Generated controllers publish on the live link themselves (SPEC section 9), over loopback:
``fsc run --backend python|cpp --link PORT`` gives viewers the ``--trace`` file's records,
a viewer that connects late gets the steps from then on, and one that reads nothing costs
the controller no stall: its oldest records are dropped and counted."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from fsc.app.design import open_design
from fsc.codegen.backends import program_command
from fsc.codegen.build import Build
from fsc.codegen.generator import generate
from fsc.codegen.targets import load_target
from fsc.link.viewer import CONNECTED, RECORD
from helpers.link import follow_one_run

REPO = Path(__file__).resolve().parents[2]
DESIGN = REPO / "examples" / "striker.fsc"
PERIOD = 0.025  # the soccer platform's
TIMEOUT = 60
INPUTS = [
    {"ballknown": False, "ball": {"distance": 3.0}},
    {"ballknown": True, "ball": {"distance": 1.0}},
    {"ball": {"distance": 0.2}},
    {"ball": {"distance": 0.1}, "goal": {"distance": 2.5}},
    {"ballknown": False},
    {},
]
HAS_CPP = shutil.which("g++") is not None and shutil.which("make") is not None
BACKENDS = ["python", pytest.param("cpp", marks=pytest.mark.skipif(
    not HAS_CPP, reason="needs g++ and make"))]


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def without_time(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "@time"} for r in records]


@pytest.fixture(scope="module", params=BACKENDS)
def program(request, tmp_path_factory) -> tuple[str, list[str], Path]:
    """(back end, the command of the generated program, its folder), generated and built
    once per back end."""
    name = request.param
    outdir = tmp_path_factory.mktemp(f"link-{name}")
    opened = open_design(DESIGN)
    result = generate(opened.machine, load_target(name), outdir, design_path=DESIGN,
                      profile=opened.profile)
    if name == "cpp":
        outcome = Build("make", outdir, timeout=300, design_path=DESIGN,
                        machine=opened.machine).wait()
        assert outcome.ok, outcome.output
    command = [sys.executable if arg == "python" else arg for arg in program_command(result)]
    return name, command, outdir


def start(program, *args) -> subprocess.Popen:
    _, command, outdir = program
    return subprocess.Popen([*command, *map(str, args)], cwd=outdir, stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})


def listening_port(process: subprocess.Popen) -> int:
    """The port the program says it publishes on (its first stderr line)."""
    assert process.stderr is not None
    line = process.stderr.readline()
    assert "publishing on 127.0.0.1:" in line, line
    return int(line.rsplit(":", 1)[1])


def test_fsc_run_on_generated_code_publishes_the_trace_files_records(program, tmp_path):
    backend = program[0]
    inputs = tmp_path / "inputs.jsonl"
    inputs.write_text("".join(json.dumps(line) + "\n" for line in INPUTS))
    trace = tmp_path / "trace.jsonl"
    port = free_port()
    run = subprocess.Popen(
        [sys.executable, "-m", "fsc.cli.main", "run", str(DESIGN), "--inputs", str(inputs),
         "--backend", backend, "--link", str(port), "--link-wait", "1", "--record-inputs",
         "--trace", str(trace)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    events = follow_one_run(port, TIMEOUT)
    _, err = run.communicate(timeout=TIMEOUT)
    assert run.returncode == 0, err
    hello = events[0]
    assert hello.kind == CONNECTED
    assert hello.data["protocol"] == 1 and hello.data["machine"] == "Striker"
    assert hello.data["sha256"] == hashlib.sha256(DESIGN.read_bytes()).hexdigest()
    assert hello.data["states"] == ["SearchBallState", "KickState", "GoToBallState"]
    assert hello.data["period"] == PERIOD
    records = [e.data for e in events if e.kind == RECORD]
    written = [json.loads(line) for line in trace.read_text().splitlines()]
    assert len(records) == len(written) == len(INPUTS)
    assert without_time(records) == written
    assert [r["@time"] for r in records] == [r["step"] * PERIOD for r in records]
    assert all(list(r)[-1] == "inputs" for r in records)  # the last key, after "@time"
    assert records[1]["inputs"]["ballknown"] is True
    assert [r["inputs"]["ball.distance"] for r in records] == [3.0, 1.0, 0.2, 0.1, 0.1, 0.1]
    assert records[1]["transition"] == "BallKnownT" and "checked" in records[1]
    # the same run on the engine makes the same steps and records the same input values
    engine = subprocess.run(
        [sys.executable, "-m", "fsc.cli.main", "run", str(DESIGN), "--inputs", str(inputs),
         "--explain", "--record-inputs"], capture_output=True, text=True, timeout=TIMEOUT)
    assert written == [json.loads(line) for line in engine.stdout.splitlines()]


def test_a_viewer_that_connects_late_gets_the_steps_from_then_on(program):
    run = start(program, "--link", 0, "--flush")
    assert run.stdin is not None and run.stdout is not None
    port = listening_port(run)
    for line in INPUTS[:3]:  # three steps before anyone watches
        run.stdin.write(json.dumps(line) + "\n")
        run.stdin.flush()
        assert json.loads(run.stdout.readline())["step"] == INPUTS.index(line)
    viewer = socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT)
    stream = viewer.makefile("r", encoding="utf-8")
    assert "hello" in json.loads(stream.readline())
    for line in INPUTS[3:]:
        run.stdin.write(json.dumps(line) + "\n")
    run.stdin.close()
    assert run.wait(TIMEOUT) == 0
    seen = [json.loads(text) for text in stream]
    viewer.close()
    records = [r for r in seen if "step" in r]
    assert [r["step"] for r in records] == [3, 4, 5]
    assert not any("dropped" in r for r in seen)


def test_a_viewer_that_reads_nothing_never_stalls_the_controller(program, tmp_path):
    steps = 20_000
    inputs = tmp_path / "inputs.jsonl"
    inputs.write_text("".join(json.dumps(line) + "\n" for line in INPUTS))
    # with the robot's values each line is ~600 bytes: the kernel's buffers fill long before
    run = start(program, "--inputs", inputs, "--steps", steps, "--record-inputs", "--flush",
                "--link", 0, "--link-wait", 1)
    assert run.stdout is not None
    port = listening_port(run)
    stalled = socket.socket()
    stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    stalled.connect(("127.0.0.1", port))
    began = time.monotonic()
    made = sum(1 for _ in zip(range(steps), run.stdout, strict=False))  # read nothing meanwhile
    took = time.monotonic() - began
    assert made == steps  # every step was made although the viewer read nothing
    # the viewer reads at last: what its queue still holds, after the count of those dropped
    stalled.settimeout(TIMEOUT)
    data = b""
    while chunk := stalled.recv(1 << 16):
        data += chunk
    stalled.close()
    assert run.wait(TIMEOUT) == 0
    # the controller closes the connection at its end, maybe in the middle of a line
    lines = [json.loads(line) for line in data.split(b"\n")[:-1]]
    assert "hello" in lines[0]
    expected, dropped = 0, 0
    for line in lines[1:]:  # every gap between two records is announced, exactly
        if "dropped" in line:
            expected += line["dropped"]
            dropped += line["dropped"]
        elif "step" in line:
            assert line["step"] == expected
            expected += 1
    assert dropped > steps // 2  # the viewer's queue overflowed: the oldest records went
    assert expected == steps  # ... and the newest arrived once it read
    assert took < TIMEOUT / 2


def test_two_viewers_get_the_same_records_and_one_leaving_stops_nothing(program):
    run = start(program, "--link", 0, "--flush")
    assert run.stdin is not None and run.stdout is not None
    port = listening_port(run)
    viewers = [socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT)
               for _ in range(2)]
    streams = [viewer.makefile("r", encoding="utf-8") for viewer in viewers]
    assert all("hello" in json.loads(stream.readline()) for stream in streams)

    def step(line: dict) -> None:
        run.stdin.write(json.dumps(line) + "\n")
        run.stdin.flush()
        run.stdout.readline()  # the step is made (and published before it is written)

    for line in INPUTS[:2]:
        step(line)
    assert [json.loads(streams[1].readline())["step"] for _ in range(2)] == [0, 1]
    viewers[1].close()  # one viewer goes away; the controller and the other go on
    for line in INPUTS[2:]:
        step(line)
    run.stdin.close()
    assert run.wait(TIMEOUT) == 0
    records = [json.loads(text) for text in streams[0]]
    viewers[0].close()
    assert [r["step"] for r in records] == list(range(len(INPUTS)))


def test_a_viewer_follows_the_controller_across_a_restart_on_its_port(program, tmp_path):
    inputs = tmp_path / "inputs.jsonl"
    inputs.write_text("".join(json.dumps(line) + "\n" for line in INPUTS))
    port = free_port()
    events: list = []
    follower = threading.Thread(target=lambda: events.extend(
        follow_one_run(port, TIMEOUT) + follow_one_run(port, TIMEOUT)))
    follower.start()
    for _ in range(2):  # the robot runs, ends, and is started again on the same port
        run = start(program, "--inputs", inputs, "--link", port, "--link-wait", 1)
        _, err = run.communicate(timeout=TIMEOUT)
        assert run.returncode == 0, err
    follower.join(TIMEOUT)
    assert [e.kind for e in events].count(CONNECTED) == 2
    steps = [e.data["step"] for e in events if e.kind == RECORD]
    assert steps == list(range(len(INPUTS))) * 2


@pytest.mark.skipif(not HAS_CPP, reason="needs g++ and make")
def test_make_fsc_link_0_compiles_the_link_out_of_the_cpp_driver(tmp_path):
    opened = open_design(DESIGN)
    result = generate(opened.machine, load_target("cpp"), tmp_path, design_path=DESIGN,
                      profile=opened.profile)
    done = subprocess.run(["make", "-s", "FSC_LINK=0"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    binary = tmp_path / result.program
    assert b"LinkPublisher" not in binary.read_bytes()  # none of the link's code is in it
    refused = subprocess.run([str(binary), "--link", "0"], input="", capture_output=True,
                             text=True, timeout=TIMEOUT)
    assert refused.returncode == 2
    assert "built without the live link: compile it with -DFSC_LINK=1" in refused.stderr
    ran = subprocess.run([str(binary)], input=json.dumps(INPUTS[0]) + "\n",
                         capture_output=True, text=True, timeout=TIMEOUT)
    assert json.loads(ran.stdout)["state"] == "SearchBallState"  # the rest works as before
