"""What running through fsc.run costs: ``fsc run --inputs`` steps a RunSession over recorded
inputs; the baseline is the loop it replaced (apply the line, ``engine.step_record()``).

    .venv/bin/python bench/run_session.py [--steps 50000] [--repeat 3]

Prints the best time of each and their ratio, for the striker example without explain mode
(as ``fsc run`` runs by default) and with it (as the Run panel runs).
"""

from __future__ import annotations

import argparse
import random
import sys
from pathlib import Path

from timing import best

from fsc.app import open_design
from fsc.engine import Engine
from fsc.run import RecordedSource, RunSession

STRIKER = Path(__file__).resolve().parents[1] / "examples" / "striker.fsc"


def inputs(n: int) -> list[dict]:
    rng = random.Random(0)
    return [{"ballknown": rng.random() < 0.7, "ball.distance": rng.uniform(0.0, 2.0)}
            for _ in range(n)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    design = open_design(STRIKER)
    lines = inputs(args.steps)

    for explain in (False, True):
        def baseline(explain=explain):
            engine = Engine(design.machine, profile=design.profile, explain=explain)
            robot, records = engine.robot, []
            for line in lines:
                robot.apply(line)
                records.append(engine.step_record())
            return records

        def session(explain=explain):
            source = RecordedSource("inputs.jsonl", lines)
            return RunSession(design.machine, design.profile, source, explain=explain).run()

        t_base, a = best(args.repeat, baseline)
        t_run, b = best(args.repeat, session)
        assert [r.to_json_dict() for r in a[:1000]] == [r.to_json_dict() for r in b[:1000]]
        assert len(a) == len(b) == args.steps
        print(f"explain={explain!s:5}  engine loop {t_base * 1e9 / args.steps:7.0f} ns/step   "
              f"RunSession {t_run * 1e9 / args.steps:7.0f} ns/step   ratio {t_run / t_base:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
