"""fsc eval's engines side by side on the same episodes: one process, two local processes and
a local two-worker Dask cluster.

    .venv/bin/python bench/eval.py [--episodes 20] [--steps 1800]

Prints the wall time of each, the speed-up of two processes over one (target: close to 2x on
2 cores) and the cluster's overhead per episode over two local processes (its start-up time
apart). Every run plays the paper's striker on seeds 0..N-1 into a fresh results file, so
nothing is skipped. Needs the soccer and eval extras; without them, says so and exits 0.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--steps", type=int, default=1800, help="steps per episode (25 ms)")
    args = parser.parse_args(argv)
    try:
        import distributed
        import dm_control  # noqa: F401
    except ImportError as exc:
        print(f"bench/eval.py: skipped ({exc.name} is not installed)")
        return 0

    from fsc.app.design import open_design
    from fsc.evaluate import Contender, ResultStore, evaluate

    opened = open_design(REPO / "examples" / "striker.fsc")
    contender = Contender("Striker", "striker.fsc", opened.machine, opened.profile)
    seeds = list(range(args.episodes))

    def timed(**engine) -> tuple[float, str]:
        with tempfile.TemporaryDirectory() as folder, \
                ResultStore(Path(folder) / "bench.sqlite") as store:
            started = time.perf_counter()
            report = evaluate([contender], seeds, ["still"], steps=args.steps, sim="soccer",
                              store=store, **engine)
            return time.perf_counter() - started, report.text()

    print(f"{args.episodes} episodes of {args.steps} steps (the paper's striker, seeds "
          f"0..{args.episodes - 1}, still opponent)")
    one, table_one = timed(jobs=1)
    print(f"--jobs 1            {one:7.1f} s   {one / args.episodes:5.2f} s per episode")
    two, table_two = timed(jobs=2)
    print(f"--jobs 2            {two:7.1f} s   {two / args.episodes:5.2f} s per episode   "
          f"speed-up {one / two:.2f}x")
    started = time.perf_counter()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        start_up = time.perf_counter() - started
        on_cluster, table_cluster = timed(cluster=cluster.scheduler_address)
    print(f"--cluster (2 local) {on_cluster:7.1f} s   {on_cluster / args.episodes:5.2f} s per "
          f"episode   overhead over --jobs 2: {(on_cluster - two) / args.episodes * 1000:+.0f} "
          f"ms per episode (cluster start-up {start_up:.1f} s, not counted)")
    same = table_one == table_two == table_cluster
    print(f"same report from all three: {'yes' if same else 'NO'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
