"""Goals on MuJoCo soccer over the same seeds: the paper's striker, the better striker, the
striker and keeper written in behaviour language 2 (examples/behaviour/: time in state,
parameters, a reused get-up design, decide-act) and a do-nothing robot.

    .venv/bin/python bench/soccer.py [--seeds 10] [--opponent still|baseline] [--steps 1800]
                                     [--designs paper,better,striker2,keeper2,nothing]

Prints one row per design (goals for:against per seed, totals, episodes with a goal, mean
time to the first ball touch) and the wall time. Needs the ``soccer`` extra; without it, says
so and exits 0 (``make bench`` runs every script here).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

DESIGNS = {
    "paper": ("paper striker", REPO / "examples" / "striker.fsc"),
    "better": ("better striker", REPO / "examples" / "striker_better.fsc"),
    "striker2": ("striker, lang 2", REPO / "examples" / "behaviour" / "striker.fsc"),
    "keeper2": ("keeper, lang 2", REPO / "examples" / "behaviour" / "keeper.fsc"),
    "nothing": ("do nothing", None),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--opponent", choices=["still", "baseline"], default="still")
    parser.add_argument("--steps", type=int, default=1800, help="steps per episode (25 ms)")
    parser.add_argument("--designs", default=",".join(DESIGNS),
                        help=f"comma-separated, of {', '.join(DESIGNS)}")
    args = parser.parse_args(argv)
    try:
        import dm_control  # noqa: F401
    except ImportError:
        print("bench/soccer.py: skipped, the soccer extra (dm-control) is not installed")
        return 0

    from fsc.app.design import open_design
    from fsc.sim.episode import CONTROL_TIMESTEP, run_episodes

    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    print(f"MuJoCo soccer, BoxHead vs a {args.opponent} opponent, seeds {seeds[0]}..{seeds[-1]},"
          f" {args.steps} steps ({args.steps * CONTROL_TIMESTEP:.0f} s) per episode")
    started = time.perf_counter()
    for key in args.designs.split(","):
        name, path = DESIGNS[key]
        opened = open_design(path, check=False) if path else None  # includes resolved
        machine = opened.machine if opened else None
        t0 = time.perf_counter()
        results = run_episodes(machine, episodes=len(seeds), seed=seeds[0],
                               opponent=args.opponent, time_limit=args.steps * CONTROL_TIMESTEP)
        wall = time.perf_counter() - t0
        per_seed = " ".join(f"{r.goals_for}:{r.goals_against}" for r in results)
        scored = sum(1 for r in results if r.goals_for)
        touches = [r.first_touch for r in results if r.first_touch is not None]
        touch = f"{sum(touches) / len(touches):.1f} s" if touches else "-"
        print(f"{name:15s} goals {sum(r.goals_for for r in results):3d}:"
              f"{sum(r.goals_against for r in results):<3d} scored in {scored:2d}/{len(seeds)}"
              f"  first touch {touch:>7s} ({len(touches)}/{len(seeds)})  [{per_seed}]"
              f"  {wall:.0f} s")
    print(f"total wall time {time.perf_counter() - started:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
