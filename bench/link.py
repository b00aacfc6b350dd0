"""What the live link (SPEC section 9) costs an engine step, and how long a step takes to reach a
viewer.

Run: ``.venv/bin/python bench/link.py [--steps N] [--repeat R]``

The striker example on the soccer profile, explain mode (the link's records say ``checked``),
random inputs. Each contestant makes the same steps:

* ``off``: the engine loop alone (the baseline: what ``fsc run`` without ``--link`` does);
* ``no viewer``: a publisher nobody is connected to;
* ``1 viewer``: one viewer reading everything (``fsc.link.follow`` on a thread);
* ``2 viewers``: two of them;
* ``stalled``: one viewer that connects and never reads (its queue drops the oldest).

Viewers run as processes of their own (as on a laptop beside the robot). Two loops: *tight*
(steps back to back: the sender thread competes with the step for the interpreter, the worst
case) prints ns/step and the ratio to ``off``; *paced* (a step every ``--period`` ms, as on a
robot) prints each step's own time (median and 99th percentile: the step's budget is what
matters there) and, with viewers, the latency from a step's record to a viewer holding it
parsed (median, 99th percentile). Only the stepping loop is timed.
"""

from __future__ import annotations

import argparse
import random
import socket
import statistics
import subprocess
import sys
import time
from pathlib import Path

from fsc.app.design import open_design
from fsc.engine import Engine
from fsc.link import Publisher, hello_for

STRIKER = Path(__file__).resolve().parents[1] / "examples" / "striker.fsc"
CONTESTANTS = ("off", "no viewer", "1 viewer", "2 viewers", "stalled")


def inputs(n: int) -> list[dict]:
    rng = random.Random(0)
    return [{"ballknown": rng.random() < 0.7, "ball.distance": rng.uniform(0.0, 2.0)}
            for _ in range(n)]


VIEWER = """
import sys, time
from fsc.link import follow
arrived = []
for event in follow("127.0.0.1", int(sys.argv[1]), retry=0.01, reconnect=False):
    if event.kind == "record":
        arrived.append((event.data["step"], time.perf_counter()))
print("\\n".join(f"{n} {t!r}" for n, t in arrived))
"""
"""A viewer as a process of its own, as on a laptop beside the robot: it prints when each
record arrived (perf_counter is the system's monotonic clock, the same in every process)."""


class Viewers:
    """The viewers of one contestant, connected before the steps start."""

    def __init__(self, publisher: Publisher | None, kind: str) -> None:
        self.processes: list[subprocess.Popen] = []
        self.sockets: list[socket.socket] = []
        self.arrived: dict[int, float] = {}  # step -> when the first viewer had it
        if publisher is None or kind in ("off", "no viewer"):
            return
        if kind == "stalled":
            self.sockets.append(socket.create_connection(("127.0.0.1", publisher.port)))
            publisher.wait_for_viewers(1, 10)
            return
        for _ in range(2 if kind == "2 viewers" else 1):
            self.processes.append(subprocess.Popen(
                [sys.executable, "-c", VIEWER, str(publisher.port)], stdout=subprocess.PIPE,
                text=True))
        publisher.wait_for_viewers(len(self.processes), 30)

    def close(self) -> None:
        """After the publisher closed: each viewer's arrival times."""
        for process in self.processes:
            out, _ = process.communicate(timeout=60)
            for line in out.split("\n"):
                if line:
                    n, at = line.split()
                    self.arrived.setdefault(int(n), float(at))
        for sock in self.sockets:
            sock.close()


def contestant(kind: str, design, lines: list[dict], period: float | None):
    """Run the steps; (the loop's seconds, per-step times when paced, publish times,
    viewers)."""
    engine = Engine(design.machine, profile=design.profile, explain=True)
    publisher = None
    if kind != "off":
        publisher = Publisher(0, hello_for(design.machine, file=STRIKER, period=0.025),
                              queue_size=1024)
    viewers = Viewers(publisher, kind)
    robot = engine.robot
    step_record = engine.step_record
    publish = publisher.publish if publisher is not None else None
    times: list[float] = []
    sent: dict[int, float] = {}
    clock = time.perf_counter
    loop_start = clock()
    try:
        if period is None:
            if publish is None:
                for line in lines:
                    robot.apply(line)
                    step_record()
            else:
                for n, line in enumerate(lines):
                    robot.apply(line)
                    publish(step_record(), n * 0.025)
        else:
            next_at = clock()
            for n, line in enumerate(lines):
                start = clock()
                robot.apply(line)
                record = step_record()
                if publish is not None:
                    publish(record, n * 0.025)
                done = clock()
                times.append(done - start)
                sent[n] = done
                next_at += period
                pause = next_at - clock()
                if pause > 0:
                    time.sleep(pause)
    finally:
        loop = clock() - loop_start
        if publisher is not None:
            publisher.close()
        viewers.close()
    return loop, times, sent, viewers


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000, help="steps of the tight loop")
    parser.add_argument("--paced", type=int, default=1_000, help="steps of the paced loop")
    parser.add_argument("--period", type=float, default=2.0, help="paced loop: ms per step")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    design = open_design(STRIKER)
    lines = inputs(args.steps)

    print(f"tight loop, {args.steps} steps, best of {args.repeat}")
    base = None
    for kind in CONTESTANTS:
        seconds = min(contestant(kind, design, lines, None)[0] for _ in range(args.repeat))
        base = base or seconds
        print(f"  {kind:10} {seconds * 1e9 / args.steps:8.0f} ns/step   ratio {seconds / base:.2f}")

    print(f"paced loop, {args.paced} steps, a step every {args.period:g} ms")
    for kind in CONTESTANTS:
        _, times, sent, viewers = contestant(kind, design, lines[:args.paced], args.period / 1e3)
        line = (f"  {kind:10} step median {statistics.median(times) * 1e6:6.1f} us  "
                f"p99 {percentile(times, 0.99) * 1e6:6.1f} us")
        if viewers.arrived:
            latency = [viewers.arrived[n] - sent[n] for n in viewers.arrived]
            line += (f"   latency median {statistics.median(latency) * 1e6:6.0f} us  "
                     f"p99 {percentile(latency, 0.99) * 1e6:6.0f} us  "
                     f"({len(viewers.arrived)}/{args.paced} arrived)")
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
