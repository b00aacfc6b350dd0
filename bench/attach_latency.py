"""How long a controller's step takes to show in the designer attached to it: from the step on
the controller to its highlight on the diagram (the attached robot's frame and its trace row
in place), against a plain viewer (``fsc.link.follow``, no GUI) of the same controller.

Run: ``.venv/bin/python bench/attach_latency.py [--steps N] [--period MS ...]``

The controller is a process of its own: the striker example on the soccer profile on the
engine, explain mode, publishing on the live link, one step every ``--period`` ms (as on a
robot), each step's time taken right after it. The designer is a real window (offscreen) in
this process, attached with Attach to robot…; the time is taken when the Run panel has put a
batch of steps on the diagram and in the trace table (the repaint follows in the same turn of
the event loop). perf_counter is the system's monotonic clock, the same in every process.
Prints median and 99th percentile per period, with the controller's trace tab behind this
run's and in front (then the diagram's run marks and condition values follow it too), and how
many redraws the steps came in.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

STRIKER = Path(__file__).resolve().parents[1] / "examples" / "striker.fsc"

CONTROLLER = """
import json, random, sys, time
from fsc.app.design import open_design
from fsc.link.run import publisher_for
from fsc.run import ManualSource, RunSession
port, steps, viewers = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[4])
period = float(sys.argv[3])
opened = open_design(sys.argv[5])
source = ManualSource()
session = RunSession(opened.machine, opened.profile, source, file=sys.argv[5])
rng = random.Random(0)
stepped = []
with publisher_for(opened.machine, opened.profile, port, file=sys.argv[5]) as publisher:
    publisher.wait_for_viewers(viewers, timeout=60)
    time.sleep(0.5)
    due = time.perf_counter()
    for _ in range(steps):
        source.set("ballknown", rng.random() < 0.7)
        source.set("ball.distance", rng.uniform(0.0, 2.0))
        record = session.step().record
        at = time.perf_counter()
        publisher.publish(record, at)
        stepped.append((record.step, at))
        due += period
        pause = due - time.perf_counter()
        if pause > 0:
            time.sleep(pause)
    time.sleep(0.5)
print(json.dumps(stepped))
"""

VIEWER = """
import sys, time
from fsc.link import follow
arrived, connected = [], False
for event in follow("127.0.0.1", int(sys.argv[1]), retry=0.01):
    if event.kind == "record":
        arrived.append((event.data["step"], time.perf_counter()))
    elif event.kind == "connected":
        connected = True
    elif event.kind == "lost" and connected:  # the controller finished
        break
print("\\n".join(f"{n} {t!r}" for n, t in arrived))
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def controller(port: int, steps: int, period_s: float, viewers: int, design: Path):
    return subprocess.Popen([sys.executable, "-c", CONTROLLER, str(port), str(steps),
                             str(period_s), str(viewers), str(design)],
                            stdout=subprocess.PIPE, text=True)


def percentiles(latencies: list[float]) -> tuple[float, float]:
    ordered = sorted(latencies)
    return statistics.median(ordered), ordered[min(len(ordered) - 1, int(len(ordered) * 0.99))]


def plain_viewer(steps: int, period_s: float, design: Path) -> tuple[float, float]:
    port = free_port()
    robot = controller(port, steps, period_s, 1, design)
    viewer = subprocess.Popen([sys.executable, "-c", VIEWER, str(port)],
                              stdout=subprocess.PIPE, text=True)
    out, _ = robot.communicate(timeout=600)
    stepped = dict(json.loads(out))
    arrived, _ = viewer.communicate(timeout=60)
    pairs = [line.split() for line in arrived.splitlines() if line.strip()]
    lat = [float(t) - stepped[int(n)] for n, t in pairs if int(n) in stepped]
    return percentiles(lat)


def designer(app, window, steps: int, period_s: float, design: Path, *, front: bool = False
             ) -> tuple[float, float, int, int]:
    """``front``: the controller's trace tab in front (the diagram's run marks and condition
    values follow it too), else this run's."""
    panel = window.panels["run"]
    shown: dict[int, float] = {}
    redraws = [0]
    received = panel._received

    def timed(address, records, inputs):
        received(address, records, inputs)
        at = time.perf_counter()
        redraws[0] += 1
        for record in records:
            shown[record.step] = at

    panel._received = timed  # the slot the batches reach, wrapped to take the time
    port = free_port()
    robot = controller(port, steps, period_s, 1, design)
    panel.ask_addresses = lambda: f"127.0.0.1:{port}"
    panel.attach_dialog()
    if front:
        panel.traces.setCurrentIndex(1)
    # the window's own way of waiting: asleep until an event comes (the batches' queued
    # signals); a timer wakes it now and then to see whether the controller has finished
    from PySide6.QtCore import QEventLoop, QTimer

    tick = QTimer()
    tick.start(50)
    while robot.poll() is None:
        app.processEvents(QEventLoop.ProcessEventsFlag.WaitForMoreEvents)
    out, _ = robot.communicate(timeout=60)
    end = time.monotonic() + 2.0
    while time.monotonic() < end and len(shown) < steps:
        app.processEvents(QEventLoop.ProcessEventsFlag.WaitForMoreEvents)
    tick.stop()
    stepped = dict(json.loads(out))
    panel.detach_all()
    panel._received = received
    lat = [shown[n] - at for n, at in stepped.items() if n in shown]
    median, p99 = percentiles(lat)
    return median, p99, len(lat), redraws[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--period", type=float, nargs="+", default=[10.0, 2.0],
                        help="milliseconds between two controller steps")
    args = parser.parse_args()

    from PySide6.QtCore import QSettings
    from PySide6.QtWidgets import QApplication

    from fsc.designer.mainwindow import MainWindow

    app = QApplication.instance() or QApplication([])
    folder = Path(tempfile.mkdtemp())
    design = folder / "striker.fsc"
    shutil.copy(STRIKER, design)
    window = MainWindow(settings=QSettings(str(folder / "s.ini"), QSettings.Format.IniFormat),
                        recovery_dir=folder / "recovery", autosave_ms=3_600_000)
    window.resize(1400, 880)
    window.show()
    window.open_file(design)
    window.docks["run"].raise_()
    app.processEvents()
    print(f"step -> shown, {args.steps} steps per row (ms: median / p99)")
    for period in args.period:
        plain = plain_viewer(args.steps, period / 1000, design)
        print(f"period {period:5.1f} ms: plain viewer {plain[0] * 1e3:6.2f} / "
              f"{plain[1] * 1e3:6.2f}")
        for front in (False, True):
            median, p99, count, redraws = designer(app, window, args.steps, period / 1000,
                                                   design, front=front)
            print(f"    designer, {'its tab in front' if front else 'its tab behind  '}: "
                  f"{median * 1e3:6.2f} / {p99 * 1e3:6.2f} (x{median / plain[0]:.1f} the "
                  f"plain median); {count} of {args.steps} steps shown in {redraws} redraws")
    window.close()
    shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
