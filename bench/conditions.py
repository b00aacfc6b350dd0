"""Check 30,000 conditions, one at a time, as the editor does per keystroke; prints latencies.

    .venv/bin/python bench/conditions.py [--count N] [--seed S]

The conditions come from the test suite's random generator (tests/helpers/conditions.py) over
the ``soccer`` profile's fields and constants: well-typed bool expressions up to depth 5 with
every operator, about 75 characters on average (the paper's are 15-35). Each one
is checked with ``analyse_condition`` (parse + type check) in the design's context, timed on
its own; also timed: completion at the end of the text, and the Python and C++ translations.
Each text is timed with the analysis cache off (every call looks it up, misses and analyses
afresh, as for a keystroke's new text); then the same texts, from the cache (a re-check).
No assertions on speed: this prints figures. On a shared machine the wall-clock p99 and max
include time the process was not scheduled (a time slice is several milliseconds); the median
does not, nor does the CPU-time line.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from fsc.conditions import (  # noqa: E402
    ConditionContext,
    analyse_condition,
    completions,
    to_cpp,
    to_python,
)
from fsc.conditions.analysis import ANALYSIS_CACHE  # noqa: E402
from fsc.platform import load_profile  # noqa: E402
from helpers.conditions import random_condition  # noqa: E402


def percentiles(samples: list[float]) -> str:
    ordered = sorted(samples)
    p99 = ordered[min(len(ordered) - 1, int(len(ordered) * 0.99))]
    return (f"median {statistics.median(ordered) * 1e6:7.1f} us   p99 {p99 * 1e6:7.1f} us   "
            f"max {ordered[-1] * 1e6:8.1f} us")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=30_000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    profile = load_profile("soccer")
    context = ConditionContext.for_design(None, profile)
    fields = {name: f.type for name, f in profile.fields.items()}
    constants = {name: c.value for name, c in profile.constants.items()}
    rng = random.Random(args.seed)
    texts = [random_condition(rng, fields, constants, max_depth=5) for _ in range(args.count)]
    warm_up = random.Random(args.seed + 1)
    for _ in range(2000):  # warm up on other texts: the parser is built once
        analyse_condition(random_condition(warm_up, fields, constants, max_depth=5),
                          context=context)
    size = ANALYSIS_CACHE.maxsize
    ANALYSIS_CACHE.maxsize = 0

    check_times, cpu_times, complete_times, py_times, cpp_times = [], [], [], [], []
    errors = 0
    clock, cpu = time.perf_counter, time.thread_time
    start_all = clock()
    for text in texts:
        c0, t0 = cpu(), clock()
        analysis = analyse_condition(text, context=context)
        t1, c1 = clock(), cpu()
        check_times.append(t1 - t0)
        cpu_times.append(c1 - c0)
        errors += not analysis.ok
    total = clock() - start_all
    ANALYSIS_CACHE.maxsize = max(size, args.count)
    for text in texts:
        analyse_condition(text, context=context)
    again_times = []
    for text in texts:
        t0 = clock()
        analyse_condition(text, context=context)
        again_times.append(clock() - t0)
    for text in texts[:5000]:
        t0 = clock()
        completions(text + " && robot.ba", None, context)
        complete_times.append(clock() - t0)
        expr = analyse_condition(text, context=context).expr
        t0 = clock()
        to_python(expr, context)
        t1 = clock()
        to_cpp(expr, context)
        t2 = clock()
        py_times.append(t1 - t0)
        cpp_times.append(t2 - t1)

    length = statistics.mean(len(t) for t in texts)
    print(f"{args.count} conditions, mean length {length:.0f} characters, "
          f"{errors} with errors (expected 0)")
    print(f"check one condition    {percentiles(check_times)}   (wall clock)")
    print(f"                       {percentiles(cpu_times)}   (CPU time of this thread)")
    print(f"  total {total:.2f} s, {args.count / total:,.0f} conditions/s")
    print(f"the same text again    {percentiles(again_times)}   (from the analysis cache)")
    print(f"completions            {percentiles(complete_times)}   (5,000)")
    print(f"to_python              {percentiles(py_times)}   (5,000)")
    print(f"to_cpp                 {percentiles(cpp_times)}   (5,000)")
    paper = "if (robot.ball.distance < threshold)\n    return true;"
    samples = []
    ANALYSIS_CACHE.maxsize = 0  # analysed afresh every time
    for _ in range(2000):
        t0 = clock()
        analyse_condition(paper, context=context)
        samples.append(clock() - t0)
    ANALYSIS_CACHE.maxsize = size
    print(f"the paper's condition  {percentiles(samples)}   (2,000, not cached)")


if __name__ == "__main__":
    main()
