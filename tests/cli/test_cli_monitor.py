"""``fsc run --link PORT`` and ``fsc monitor`` over loopback (SPEC section 9): the records a
viewer gets are the ``--trace`` file's, a monitor follows a controller across a restart."""

from __future__ import annotations

import hashlib
import json
import os
import socket
import subprocess
import sys
import threading
from pathlib import Path

from cli_cases import REPO, assert_clean_failure, fsc

from fsc.link import follow
from fsc.link.viewer import CONNECTED, LOST, RECORD
from helpers.link import follow_one_run

DESIGN = REPO / "tests" / "data" / "arithmetic.fsc"
INPUTS = REPO / "tests" / "data" / "arithmetic.inputs.jsonl"
TIMEOUT = 60


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def fsc_process(*args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "fsc.cli.main", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"}, **kw)


def run_linked(port: int, trace: Path) -> subprocess.Popen:
    return fsc_process("run", DESIGN, "--inputs", INPUTS, "--link", port, "--link-wait", 1,
                       "--trace", trace)


def trace_lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def without_time(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "@time"} for r in records]


def test_a_viewer_gets_the_hello_and_one_record_per_step_equal_to_the_trace(tmp_path):
    port = free_port()
    trace = tmp_path / "t.jsonl"
    run = run_linked(port, trace)
    events = follow_one_run(port, TIMEOUT)
    _, err = run.communicate(timeout=TIMEOUT)
    assert run.returncode == 0, err
    hello = events[0]
    assert hello.kind == CONNECTED
    assert hello.data["protocol"] == 1 and hello.data["machine"] == "Odometer"
    assert hello.data["sha256"] == hashlib.sha256(DESIGN.read_bytes()).hexdigest()
    assert hello.data["period"] == 0.01
    records = [e.data for e in events if e.kind == RECORD]
    written = trace_lines(trace)
    assert len(records) == len(written) == len(INPUTS.read_text().splitlines())
    assert without_time(records) == written  # checked included: --link explains
    assert all("checked" in r for r in records)
    assert [r["@time"] for r in records] == [r["step"] * 0.01 for r in records]
    states = set(hello.data["states"])
    assert {r["state"] for r in records} <= states
    assert f"publishing on 127.0.0.1:{port}" in err


def test_the_monitor_follows_a_controller_across_a_restart(tmp_path):
    port = free_port()
    traces = tmp_path / "traces"
    steps = len(INPUTS.read_text().splitlines())
    monitor = fsc_process("monitor", f"127.0.0.1:{port}", "--trace-dir", traces,
                          "--records", 2 * steps, "--retry", 0.05, "--for", TIMEOUT)
    for n in (1, 2):  # the controller runs, ends, and is started again on its port
        run = run_linked(port, tmp_path / f"run{n}.jsonl")
        _, err = run.communicate(timeout=TIMEOUT)
        assert run.returncode == 0, err
    _, err = monitor.communicate(timeout=TIMEOUT)
    assert monitor.returncode == 0, err
    first = traces / f"127.0.0.1_{port}.jsonl"
    second = traces / f"127.0.0.1_{port}-2.jsonl"
    assert without_time(trace_lines(first)) == trace_lines(tmp_path / "run1.jsonl")
    assert without_time(trace_lines(second)) == trace_lines(tmp_path / "run2.jsonl")
    assert err.count("connected to Odometer") == 2
    assert "lost: closed by the controller; reconnecting" in err


def test_the_monitor_prints_records_and_warns_about_another_design(tmp_path):
    port = free_port()
    other = tmp_path / "other.fsc"
    other.write_bytes(DESIGN.read_bytes() + b"\n")
    steps = len(INPUTS.read_text().splitlines())
    monitor = fsc_process("monitor", port, "--design", other, "--records", steps,
                          "--retry", 0.05, "--for", TIMEOUT)
    run = run_linked(port, tmp_path / "run.jsonl")
    run.communicate(timeout=TIMEOUT)
    out, err = monitor.communicate(timeout=TIMEOUT)
    assert monitor.returncode == 0, err
    printed = [json.loads(line) for line in out.splitlines()]
    assert without_time(printed) == trace_lines(tmp_path / "run.jsonl")
    assert f"built from another design than {other} (SHA-256 differs)" in err


def test_publishing_is_off_by_default_and_costs_no_import(tmp_path):
    code = ("import sys; from click.testing import CliRunner; from fsc.cli.main import cli; "
            f"r = CliRunner().invoke(cli, ['run', {str(DESIGN)!r}, '--inputs', "
            f"{str(INPUTS)!r}]); print(r.exit_code, 'fsc.link' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=TIMEOUT).stdout
    assert out.split() == ["0", "False"]


def test_a_port_in_use_is_refused_clearly():
    with socket.create_server(("127.0.0.1", 0)) as busy:
        port = busy.getsockname()[1]
        result = fsc("run", DESIGN, "--inputs", INPUTS, "--link", port)
    assert_clean_failure(result, 2, f"--link {port}: cannot listen on 127.0.0.1:{port}")


def test_a_bad_address_is_refused_clearly():
    assert_clean_failure(fsc("monitor", "robot:70000"), 2, "the port is a number")


def test_a_simulated_episode_publishes_its_steps_too(tmp_path):
    port = free_port()
    trace = tmp_path / "sim.jsonl"
    run = fsc_process("run", REPO / "examples" / "striker.fsc", "--sim", "soccer", "--steps", 10,
                      "--link", port, "--link-wait", 1, "--trace", trace)
    stop = threading.Event()
    timer = threading.Timer(TIMEOUT, stop.set)
    timer.start()
    records = []
    for event in follow("127.0.0.1", port, stop=stop, retry=0.05):
        if event.kind == RECORD:
            records.append(event.data)
        elif event.kind == LOST and records:
            break
    timer.cancel()
    _, err = run.communicate(timeout=TIMEOUT)
    assert run.returncode == 0, err
    assert without_time(records) == trace_lines(trace)
    assert [r["@time"] for r in records] == [n * 0.025 for n in range(10)]  # soccer's period
