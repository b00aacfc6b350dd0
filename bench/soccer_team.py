"""Goals of two-a-side teams on MuJoCo soccer (the ``soccer2`` simulator) over the same seeds:
the bundled striker + keeper (examples/behaviour/) against a still team and against the
baseline team, with the striker and a teammate that stands still as the reference.

    .venv/bin/python bench/soccer_team.py [--seeds 10] [--steps 1800]
                                          [--teams keeper-still,keeper-baseline,alone-baseline]

Prints one row per team and opponent (goals for:against per seed, totals, episodes with a goal,
who scored, mean time to the first home touch) and the wall time. Needs the ``soccer`` extra;
without it, says so and exits 0 (``make bench`` runs every script here).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
STRIKER = REPO / "examples" / "behaviour" / "striker.fsc"
KEEPER = REPO / "examples" / "behaviour" / "keeper.fsc"

TEAMS = {
    # key: (row name, teammate: a design file or a policy, opponent)
    "keeper-still": ("striker + keeper vs still", KEEPER, "still"),
    "keeper-baseline": ("striker + keeper vs baseline", KEEPER, "baseline"),
    "alone-baseline": ("striker + still vs baseline", "still", "baseline"),
    "striker-baseline": ("striker + striker vs baseline", "same", "baseline"),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=1800, help="steps per episode (25 ms)")
    parser.add_argument("--teams", default="keeper-still,keeper-baseline,alone-baseline",
                        help=f"comma-separated, of {', '.join(TEAMS)}")
    args = parser.parse_args(argv)
    try:
        import dm_control  # noqa: F401
    except ImportError:
        print("bench/soccer_team.py: skipped, the soccer extra (dm-control) is not installed")
        return 0

    from fsc.app.design import open_design
    from fsc.run.simulate import play
    from fsc.run.simulator import PlayerDesign
    from fsc.sim.soccer import CONTROL_TIMESTEP

    striker = open_design(STRIKER, check=False)  # includes resolved
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    print(f"MuJoCo soccer, 2 BoxHeads a side, seeds {seeds[0]}..{seeds[-1]}, {args.steps} steps"
          f" ({args.steps * CONTROL_TIMESTEP:.0f} s) per episode")
    started = time.perf_counter()
    for key in args.teams.split(","):
        name, teammate, opponent = TEAMS[key]
        if isinstance(teammate, Path):
            mate = open_design(teammate, check=False)
            teammate = (PlayerDesign(mate.machine, mate.profile, str(teammate)),)
        t0 = time.perf_counter()
        results = play("soccer2", striker.machine, striker.profile, episodes=len(seeds),
                       seed=seeds[0], steps=args.steps, file=str(STRIKER),
                       options={"teammate": teammate, "opponent": opponent})
        wall = time.perf_counter() - t0
        per_seed = " ".join(f"{r.goals_for}:{r.goals_against}" for r in results)
        scored = sum(1 for r in results if r.goals_for)
        scorers: Counter[str] = Counter()
        for r in results:
            scorers.update({k: p.goals for k, p in r.players.items() if p.goals})
        touches = [r.first_touch for r in results if r.first_touch is not None]
        touch = f"{sum(touches) / len(touches):.1f} s" if touches else "-"
        who = ", ".join(f"{k} {n}" for k, n in sorted(scorers.items())) or "nobody"
        print(f"{name:30s} goals {sum(r.goals_for for r in results):3d}:"
              f"{sum(r.goals_against for r in results):<3d} scored in {scored:2d}/{len(seeds)}"
              f"  scorers: {who}  first touch {touch:>7s}  [{per_seed}]  {wall:.0f} s",
              flush=True)
    print(f"total wall time {time.perf_counter() - started:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
