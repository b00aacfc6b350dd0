"""What SPEC section 8 costs in the exported SCXML on Qt SCXML: the bench design of
bench/behaviour.py with time in state and action parameters, and the same design without
them, exported and stepped under the host contract of docs/scxml.md.

Run: ``QT_QPA_PLATFORM=offscreen .venv/bin/python bench/scxml_behaviour.py [--quick]``

Both documents are checked first against the engine (same states, same arguments). A step is
the whole host round trip (assign ``robot`` and ``fsc_now``, raise ``fsc.step``, let Qt run the
macrostep and deliver the events), the way tests/helpers/qt_scxml.py, the test suite's host,
does it; figures are the best of several repeats.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from behaviour import PLAIN, TIMED, inputs
from timing import best

from fsc.engine import Engine
from fsc.io.fsc_format import read_fsc_bytes
from fsc.io.scxml import export_scxml

sys.path.insert(0, str(Path(__file__).parents[1] / "tests"))
from helpers.qt_scxml import QtScxmlRun  # noqa: E402  (the suite's host of the contract)


def lines(rows) -> list[dict]:
    return [{"ballknown": known, "ball.distance": distance, "ball.angle": 0.1, "ball.x": 1.0,
             "ball.y": 0.5, "goal.distance": 8.0, "t50": flag, "t2000": flag, "lost10": flag,
             "kicked4": flag} for known, distance, flag in rows]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    steps = 300 if args.quick else 2000
    repeat = 2 if args.quick else 5
    rows = lines(inputs(steps))
    figures = {}
    for label, text in (("with time + parameters", TIMED), ("without (plain)", PLAIN)):
        machine = read_fsc_bytes(text.encode()).machine
        document = export_scxml(machine)
        expected = [r.to_json_dict() for r in Engine(machine).run(inputs=rows[:200])]
        run = QtScxmlRun(document)
        got = [run.step(line) for line in rows[:200]]
        run.close()
        assert got == expected, f"{label}: Qt SCXML and the engine differ"

        def work(document=document):
            run = QtScxmlRun(document)
            for line in rows:
                run.step(line)
            run.close()

        figures[label] = (best(repeat, work)[0] / steps, len(document))
    base = figures["without (plain)"][0]
    print(f"Qt SCXML, {steps} steps, best of {repeat}")
    for label, (per_step, size) in figures.items():
        print(f"  {label:24s} {per_step * 1e6:9.1f} us/step  {per_step / base:5.2f}x   "
              f"document {size} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
