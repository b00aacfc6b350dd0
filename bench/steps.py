"""One planner step, every contestant in one run: the ratio table of generated code's cost.

Run: ``.venv/bin/python bench/steps.py [--runs R] [--quick] [--python-target DIR]
[--cpp-target DIR]``

Python (bench/engine.py, traces verified against the engine): a hand-written ``step()``
function (the faster of an if/elif chain and a table of per-state functions), the engine,
generated Python, ``transitions``, ``python-statemachine`` and ``sismic``. C++
(bench/codegen.py, one program, traces verified against the engine): a hand-written switch and
the generated controller. Machines: the paper's striker and synthetic machines of 100 and
1,000 states. Each run times every contestant (best of interleaved repeats); the table shows,
per ratio to the hand-written code, the median over ``R`` runs and the range (min-max).
``--python-target`` / ``--cpp-target`` time another target folder (e.g. an older version's)
in place of the built-in one.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

import codegen
import engine

PYTHON_ROWS = ("engine step()", "generated Python step()", "transitions",
               "python-statemachine", "sismic")
SIZES = ("striker", "100 states", "1,000 states")


def python_run(check_steps: int, timed_steps: int, lib_steps: int, repeats: int
               ) -> dict[tuple[str, str], float]:
    out = {}
    for size, spec in zip(SIZES, (engine.striker(), engine.synthetic(100),
                                  engine.synthetic(1000)), strict=True):
        results, _, _ = engine.bench(spec, check_steps, timed_steps, lib_steps, repeats)
        by = {label: ns for label, ns, _ in results}
        floor = min(by["hand if/elif step()"], by["hand table step()"])
        for row in PYTHON_ROWS:
            out[(row, size)] = by[row] / floor
    return out


def cell(values: list[float]) -> str:
    return f"{statistics.median(values):.2f}x ({min(values):.2f}-{max(values):.2f})"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="runs (medians over them)")
    parser.add_argument("--quick", action="store_true", help="short runs (a smoke test)")
    parser.add_argument("--python-target", help="Python target folder to time")
    parser.add_argument("--cpp-target", default="cpp", help="C++ target folder to time")
    args = parser.parse_args()
    engine.GENERATED_PYTHON_TARGET = args.python_target
    python_sizes = (2_000, 1_000, 200, 5) if args.quick else (20_000, 5_000, 1_000, 15)
    cpp_steps, cpp_repeats = (300_000, 5) if args.quick else (2_000_000, 15)
    ratios: dict[tuple[str, str], list[float]] = {}
    with tempfile.TemporaryDirectory(prefix="fsc-bench-") as tmp:
        binary = codegen.build(Path(tmp), cpp_steps, cpp_repeats, args.cpp_target,
                               section8=args.cpp_target == "cpp")
        for run in range(args.runs):
            print(f"run {run + 1} of {args.runs} ...", file=sys.stderr)
            for key, ratio in python_run(*python_sizes).items():
                ratios.setdefault(key, []).append(ratio)
            cpp = codegen.run(binary)
            for ns, size in zip(("striker", "s100", "s1000"), SIZES, strict=True):
                g, h, _ = cpp[ns]
                ratios.setdefault(("generated C++", size), []).append(g / h)
            if "s8" in cpp:  # the striker with time in state and parameters
                g, h, _ = cpp["s8"]
                ratios.setdefault(("section 8", "generated"), []).append(g / h)
                ratios.setdefault(("section 8", "vs plain"), []).append(
                    g / cpp["striker"][0])
    rows = [("hand-written Python step()", None), *[(r, r) for r in PYTHON_ROWS],
            ("hand-written C++ switch, same binary", None), ("generated C++", "generated C++")]
    print(f"\nratio to the hand-written step, median of {args.runs} runs (min-max); every "
          "trace verified against the engine\n")
    print(f"| | {' | '.join(SIZES)} |")
    print(f"|---|{'---|' * len(SIZES)}")
    for label, key in rows:
        cells = ["1.00" if key is None else cell(ratios[(key, size)]) for size in SIZES]
        print(f"| {label} | {' | '.join(cells)} |")
    if ("section 8", "generated") in ratios:
        print("\nstriker with time in state and parameters (SPEC section 8), generated C++: "
              f"{cell(ratios[('section 8', 'generated')])} the hand-written switch keeping "
              f"its entry step; {cell(ratios[('section 8', 'vs plain')])} the plain "
              "striker's generated step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
