"""What the live link (SPEC section 9) costs the generated Python and C++ controllers' steps,
and how long a step takes to reach a viewer.

Run: ``.venv/bin/python bench/link_generated.py [--steps N] [--repeat R] [--backend B]``

The striker example generated for each back end (C++ built twice: with the link, the
Makefile's default, and with ``make FSC_LINK=0``), driven as a robot drives it: inputs lines
on stdin, one record a step on stdout (to /dev/null), explain mode as with ``--link``. Each
contestant makes the same steps on the same random inputs:

* ``off``: the program without ``--link`` (the baseline);
* ``compiled out`` (C++): the program built with FSC_LINK=0;
* ``no viewer``: ``--link 0`` with nobody connected;
* ``1 viewer``: one viewer reading everything (``fsc.link.follow`` in a process of its own);
* ``stalled``: one viewer that connects and never reads (its ring drops the oldest lines).

*Tight*: every inputs line written at once, the time from the first byte written to the
program's last line read, per step (the driver's reading and writing included: what a step
of the program costs). *Paced*: a line every ``--period`` ms; the latency from writing a
step's inputs line to a viewer holding its record parsed (median, 99th percentile): the step,
the pipe and the link together. *publish() alone*: ns per call of the runtime's publisher
with a record-sized line (no viewer, one reading everything, one stalled): what the link adds
to a step, without the driver's own reading and writing. A program's start (and the C++
build) is not timed.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from fsc.app.design import open_design
from fsc.codegen.backends import program_command
from fsc.codegen.build import Build
from fsc.codegen.generator import generate
from fsc.codegen.targets import load_target

STRIKER = Path(__file__).resolve().parents[1] / "examples" / "striker.fsc"
VIEWER = """
import sys, time
from fsc.link import follow
arrived = []
for event in follow("127.0.0.1", int(sys.argv[1]), retry=0.01, reconnect=False):
    if event.kind == "connected":
        print("connected", flush=True)
    elif event.kind == "record":
        arrived.append((event.data["step"], time.perf_counter()))
print("\\n".join(f"{n} {t!r}" for n, t in arrived))
"""
"""A viewer as a process of its own; it prints when each record arrived (perf_counter is
the system's monotonic clock, the same in every process)."""


def inputs(n: int) -> list[bytes]:
    rng = random.Random(0)
    return [(json.dumps({"ballknown": rng.random() < 0.7,
                         "ball.distance": rng.uniform(0.0, 2.0)}) + "\n").encode()
            for _ in range(n)]


def build(backend: str, folder: Path, *, link: bool = True) -> list[str]:
    """The command of the striker generated (and built) for ``backend`` in ``folder``."""
    opened = open_design(STRIKER)
    result = generate(opened.machine, load_target(backend), folder, design_path=STRIKER,
                      profile=opened.profile)
    if backend == "cpp":
        command = "make" if link else "make FSC_LINK=0"
        outcome = Build(command, folder, timeout=600, design_path=STRIKER,
                        machine=opened.machine).wait()
        assert outcome.ok, outcome.output
    return [sys.executable if arg == "python" else arg for arg in program_command(result)]


class Run:
    """One program run with the contestant's viewers connected before the first step."""

    def __init__(self, command: list[str], cwd: Path, kind: str) -> None:
        link = [] if kind in ("off", "compiled out") else ["--link", "0"]
        self.process = subprocess.Popen([*command, "--inputs", "-", "--explain", *link],
                                        cwd=cwd, stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.viewers: list[subprocess.Popen] = []
        self.stalled: socket.socket | None = None
        self.arrived: dict[int, float] = {}
        if not link:
            return
        assert self.process.stderr is not None
        port = int(self.process.stderr.readline().decode().rsplit(":", 1)[1])
        if kind == "stalled":
            self.stalled = socket.create_connection(("127.0.0.1", port))
            time.sleep(0.2)  # accepted by the sender thread
        elif kind == "1 viewer":
            viewer = subprocess.Popen([sys.executable, "-c", VIEWER, str(port)],
                                      stdout=subprocess.PIPE, text=True)
            assert viewer.stdout is not None
            assert viewer.stdout.readline().strip() == "connected"
            self.viewers.append(viewer)

    def finish(self) -> None:
        for viewer in self.viewers:
            out, _ = viewer.communicate(timeout=120)
            for line in out.splitlines():
                n, at = line.split()
                self.arrived.setdefault(int(n), float(at))
        if self.stalled is not None:
            self.stalled.close()


def tight(command: list[str], cwd: Path, kind: str, lines: list[bytes]) -> float:
    """Seconds for the steps of ``lines``, written at once."""
    run = Run(command, cwd, kind)
    process = run.process
    assert process.stdin is not None and process.stdout is not None
    data = b"".join(lines)

    def feed() -> None:
        process.stdin.write(data)
        process.stdin.close()

    writer = threading.Thread(target=feed)
    out = process.stdout.fileno()
    count = 0
    start = time.perf_counter()
    writer.start()
    while count < len(lines):  # the last step's line (not the program's end: at its end
        chunk = os.read(out, 1 << 16)  # it gives the link up to 2 s to send what is queued)
        assert chunk, "every step gave its line"
        count += chunk.count(b"\n")
    seconds = time.perf_counter() - start
    writer.join()
    process.wait()
    run.finish()
    return seconds


def paced(command: list[str], cwd: Path, kind: str, lines: list[bytes],
          period: float) -> dict[int, float]:
    """Latency of each step from its inputs line to the viewer (seconds)."""
    run = Run(command, cwd, kind)
    process = run.process
    assert process.stdin is not None and process.stdout is not None
    drain = threading.Thread(target=process.stdout.read)
    drain.start()
    sent: dict[int, float] = {}
    next_at = time.perf_counter()
    for n, line in enumerate(lines):
        sent[n] = time.perf_counter()
        process.stdin.write(line)
        process.stdin.flush()
        next_at += period
        pause = next_at - time.perf_counter()
        if pause > 0:
            time.sleep(pause)
    process.stdin.close()
    drain.join()
    process.wait()
    run.finish()
    return {n: run.arrived[n] - sent[n] for n in run.arrived}


PUBLISH_CPP = r"""
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include "fsc/link.hpp"

// ./publish N MODE: ns per publish() of a record-sized line; MODE none|viewer|stalled
int main(int argc, char** argv) {
  const long n = std::strtol(argv[1], nullptr, 10);
  const std::string mode = argv[2];
  fsc::LinkPublisher link(0, "{\"protocol\": 1}");
  std::printf("%d\n", link.port());
  std::fflush(stdout);
  if (mode != "none") link.wait_for_viewers(1);
  const std::string line(170, 'x');
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k) {
    if (link.watched()) {
      link.publish(line);
    } else {
      link.skip();
    }
  }
  const auto ns = std::chrono::duration<double, std::nano>(
      std::chrono::steady_clock::now() - start).count();
  std::printf("%.1f\n", ns / n);
  link.close(0.5);
}
"""
"""publish() alone, as the generated driver calls it after each step (the line already
built: the driver writes the same text to stdout)."""

PUBLISH_PY = """
import json, sys, time
sys.path.insert(0, sys.argv[2])
import fsc_link
n, mode = int(sys.argv[1]), sys.argv[3]
link = fsc_link.Publisher(0, {"protocol": 1})
print(link.port, flush=True)
if mode != "none":
    link.wait_for_viewers(1)
line = (json.dumps({"step": 0, "state": "SearchBallState", "active": ["SearchBallState"],
                    "actions": ["SearchObject"], "transition": None,
                    "checked": [["BallKnownT", False]], "@time": 0.0}) + "\\n").encode()
start = time.perf_counter()
for k in range(n):
    link.publish(line)
print(f"{(time.perf_counter() - start) * 1e9 / n:.1f}", flush=True)
link.close(0.5)
"""


def publish_cost(command: list[str], mode: str) -> float:
    """ns per publish() with no viewer, one reading everything, or one reading nothing."""
    process = subprocess.Popen(command + [mode], stdout=subprocess.PIPE, text=True)
    assert process.stdout is not None
    port = int(process.stdout.readline())
    viewer = None
    stalled = None
    if mode == "viewer":
        viewer = subprocess.Popen([sys.executable, "-c", VIEWER, str(port)],
                                  stdout=subprocess.DEVNULL)
    elif mode == "stalled":
        stalled = socket.create_connection(("127.0.0.1", port))
    ns = float(process.stdout.readline())
    process.wait()
    if viewer is not None:
        viewer.wait()
    if stalled is not None:
        stalled.close()
    return ns


def publish_costs(backend: str, folder: Path, count: int, repeat: int) -> None:
    """ns per publish() of each contestant (the driver's own reading and writing left out)."""
    if backend == "cpp":
        (folder / "publish.cpp").write_text(PUBLISH_CPP)
        subprocess.run(["g++", "-std=c++17", "-O2", "-pthread", "-I.", "-o", "publish",
                        "publish.cpp"], cwd=folder, check=True)
        command = [str(folder / "publish"), str(count)]
    else:
        command = [sys.executable, "-c", PUBLISH_PY, str(count), str(folder)]
    print(f"{backend}: publish() alone, {count} calls, best of {repeat}")
    for mode in ("none", "viewer", "stalled"):
        best = min(publish_cost(command, mode) for _ in range(repeat))
        print(f"  {mode:12} {best:8.1f} ns/publish", flush=True)


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50_000, help="steps of the tight loop")
    parser.add_argument("--paced", type=int, default=1_000, help="steps of the paced loop")
    parser.add_argument("--period", type=float, default=2.0, help="paced loop: ms per step")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--publish", type=int, default=200_000,
                        help="calls of publish() alone")
    parser.add_argument("--backend", choices=("python", "cpp"), action="append")
    args = parser.parse_args(argv)
    lines = inputs(args.steps)
    with tempfile.TemporaryDirectory(prefix="fsc-bench-link-") as tmp:
        for backend in args.backend or ["python", "cpp"]:
            folder = Path(tmp) / backend
            command = build(backend, folder)
            programs = {kind: (command, folder)
                        for kind in ("off", "no viewer", "1 viewer", "stalled")}
            if backend == "cpp":
                out = Path(tmp) / "cpp-nolink"
                programs = {"compiled out": (build("cpp", out, link=False), out), **programs}
            print(f"{backend}: tight loop, {args.steps} steps, best of {args.repeat}")
            base = None
            for kind, (cmd, cwd) in programs.items():
                seconds = min(tight(cmd, cwd, kind, lines) for _ in range(args.repeat))
                base = base or seconds
                print(f"  {kind:12} {seconds * 1e9 / args.steps:8.0f} ns/step   "
                      f"ratio {seconds / base:.2f}", flush=True)
            print(f"{backend}: paced loop, {args.paced} steps, a step every {args.period:g} ms")
            latency = paced(command, folder, "1 viewer", lines[:args.paced], args.period / 1e3)
            values = list(latency.values())
            print(f"  1 viewer     latency median {statistics.median(values) * 1e6:6.0f} us  "
                  f"p99 {percentile(values, 0.99) * 1e6:6.0f} us  "
                  f"({len(values)}/{args.paced} arrived)", flush=True)
            publish_costs(backend, folder, args.publish, args.repeat)
    return 0


if __name__ == "__main__":
    os.environ.setdefault("PYTHONUNBUFFERED", "1")
    sys.exit(main())
