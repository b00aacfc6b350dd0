"""Software in the loop: steps per second of a soccer episode played by the engine and by the
generated Python and C++ controllers in lockstep (``fsc run --sim soccer --backend ...``).

Run: ``.venv/bin/python bench/sil.py [--steps N] [--seed S] [--repeat R]``

The striker with time in state and action arguments (examples/behaviour/striker.fsc), one
seeded episode per contestant, explain off (as ``fsc run --sim`` without ``--link``). For each:
the episode's steps per second (the physics included), and the planner's own time per step:
the engine's ``step_record()``, or for a generated controller the round trip of one inputs line to
the program and one record back, plus running the actions it names. Every contestant's trace
is checked against the engine's (the same seed gives the same steps). Then the lockstep
round trip alone, without the simulator: what the pipe and the process switch cost a step.
The build is not timed.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from fsc.app.design import open_design
from fsc.engine import Engine
from fsc.run.sil import generated_planner
from fsc.run.simulate import play

STRIKER = Path(__file__).resolve().parents[1] / "examples" / "behaviour" / "striker.fsc"


class Timed:
    """A planner factory whose planners time their own step (the episode calls
    ``step_record()``)."""

    def __init__(self, make) -> None:
        self.make = make
        self.seconds: list[float] = []

    def __call__(self, machine, **kw):
        planner = self.make(machine, **kw)
        step = planner.step_record
        seconds = self.seconds
        clock = time.perf_counter

        def timed_step(*now):
            start = clock()
            try:
                return step(*now)
            finally:
                seconds.append(clock() - start)

        planner.step_record = timed_step
        return planner


def episode(design, planner, steps: int, seed: int):
    timed = Timed(planner)
    start = time.perf_counter()
    result = play("soccer", design.machine, design.profile, steps=steps, seed=seed,
                  file=STRIKER, planner=timed)[0]
    return time.perf_counter() - start, statistics.median(timed.seconds), result


def round_trips(design, backend: str, steps: int) -> tuple[float, float]:
    """Median and 99th percentile of one lockstep step with no simulator around it: the
    robot's values out, the program's step, its record back (no physics, no actions)."""
    from fsc.trace import InputRobot

    with generated_planner(backend, design.machine, design.profile, file=STRIKER) as made:
        controller = made(design.machine, profile=design.profile,
                          robot=InputRobot.for_profile(design.profile), actions={})
        times = []
        for _ in range(steps):
            start = time.perf_counter()
            controller.step_record()
            times.append(time.perf_counter() - start)
    times.sort()
    return statistics.median(times), times[int(0.99 * (len(times) - 1))]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=600)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--round-trips", type=int, default=5000,
                        help="steps of the round trip alone")
    args = parser.parse_args(argv)
    design = open_design(STRIKER)

    def engine(machine, **kw):
        return Engine(machine, **kw)

    print(f"soccer, seed {args.seed}, {args.steps} steps, best of {args.repeat}")
    reference = None
    base = None
    for name in ("engine", "python", "cpp"):
        if name == "engine":
            runs = [episode(design, engine, args.steps, args.seed) for _ in range(args.repeat)]
        else:
            with generated_planner(name, design.machine, design.profile, file=STRIKER) as made:
                runs = [episode(design, made, args.steps, args.seed)
                        for _ in range(args.repeat)]
        seconds = min(r[0] for r in runs)
        planner = min(r[1] for r in runs)
        result = runs[0][2]
        if reference is None:
            reference = result
        same = result.records == reference.records and \
            (result.goals_for, result.goals_against) == (reference.goals_for,
                                                         reference.goals_against)
        base = base or seconds
        print(f"  {name:7} {args.steps / seconds:7.1f} steps/s  (ratio to the engine "
              f"{base / seconds:.2f})   planner step median {planner * 1e6:7.1f} us   "
              f"goals {result.goals_for}:{result.goals_against}   "
              f"{'same trace as the engine' if same else 'TRACE DIFFERS'}", flush=True)
    print(f"lockstep round trip alone (no physics), {args.round_trips} steps")
    for name in ("python", "cpp"):
        median, p99 = round_trips(design, name, args.round_trips)
        print(f"  {name:7} median {median * 1e6:7.1f} us   p99 {p99 * 1e6:8.1f} us", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
