"""Guard analysis (z3): time to prove the bundled examples and random 100- and 1,000-state
designs, one edited state, and how many findings each has; no assertions on speed.

    .venv/bin/python bench/guards.py [--repeat R] [--sizes 100,1000]

Baseline, side by side on the same design: the structural checker alone (``fsc check
--no-solver``); the ratio says what the solver adds. Figures per design:

- *cold*: ``fsc check`` in a fresh process (every state's chain solved; the caches empty); also
  as processor time (z3 solves in this thread), which other load on the machine hardly moves;
- *warm*: the check again, as the designer's Problems panel runs it after an edit elsewhere
  (every chain found in the cache by its guards' texts);
- *edited state*: what the Code Editor runs while typing (``transition_findings``: the chains
  through one edited state solved again, the rest not looked at), target < 50 ms; for an
  atomic state that is one chain, for a composite state one per atomic state inside it (the
  composite with the most inside is shown);
- *after an edit*: the whole check once one condition changed (one state solved again).

Random designs come from the suite's generator (tests/helpers/machines.py, nested up to three
levels, 0-3 transitions a state) with guards from tests/helpers/guards.py (comparisons near
one another's boundaries, abs/min/max, %, constants), on that module's typed robot.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from timing import best  # noqa: E402

from fsc.analysis import analyse_design, clear_caches, transition_findings  # noqa: E402
from fsc.analysis import check as check_with_solver  # noqa: E402
from fsc.checker import check as check_structure  # noqa: E402
from fsc.io.fsc_format import read_fsc  # noqa: E402
from fsc.platform import load_profile  # noqa: E402
from helpers.guards import guard, guard_profile  # noqa: E402
from helpers.machines import random_machine  # noqa: E402

CODES = ("dead-transition", "shadowed-transition", "overlapping-transitions", "stuck-state",
         "unreachable-state", "opaque-condition", "guard-unknown")
SHORT = {"dead-transition": "dead", "shadowed-transition": "shadowed",
         "overlapping-transitions": "overlap", "stuck-state": "stuck",
         "unreachable-state": "unreach", "opaque-condition": "opaque",
         "guard-unknown": "unknown"}


def measure(name: str, machine, profile, repeat: int) -> None:
    states = sum(1 for _ in machine.all_states())
    transitions = sum(1 for _ in machine.all_transitions())

    def cold():
        clear_caches()
        return check_with_solver(machine, profile=profile)

    structure_time, _ = best(repeat, lambda: check_structure(machine, profile=profile))
    cold_time, found = best(repeat, cold)
    cold_cpu = cpu_time(cold)
    warm_time, _ = best(repeat, lambda: check_with_solver(machine, profile=profile))
    counts = Counter(d.code for d in found if d.code in CODES)

    # an edited atomic state: its one chain is solved again; an edited composite state: the
    # chain of every atomic state inside it
    leaf_edit = next(((s, t) for s, t in machine.all_transitions()
                      if t.cond and not s.children), None)
    composites = [(sum(1 for _ in s.walk() if not _.children), s, t)
                  for s, t in machine.all_transitions() if t.cond and s.children]
    composite_edit = max(composites, key=lambda c: c[0]) if composites else None
    edit_time = typing(machine, profile, leaf_edit, repeat)
    composite_time = typing(machine, profile, composite_edit and composite_edit[1:], repeat)
    after_edit_time = float("nan")
    if leaf_edit is not None:
        transition = leaf_edit[1]
        original = transition.cond
        variants = iter(f"({original}) && robot.n != {k}" for k in range(10**6))

        def after_edit():
            machine.set_condition(transition.id, next(variants))
            return check_with_solver(machine, profile=profile)

        after_edit_time, _ = best(repeat, after_edit)
        machine.set_condition(transition.id, original)
    inside = f" ({composite_edit[0]} inside)" if composite_edit else ""
    shown = " ".join(f"{SHORT[c]} {counts[c]}" for c in CODES if counts[c])
    print(f"{name:<28} {states:>5} st {transitions:>5} tr | --no-solver "
          f"{structure_time * 1e3:8.1f} ms | cold {cold_time * 1e3:8.1f} ms "
          f"(cpu {cold_cpu * 1e3:7.1f} ms, {cold_time / structure_time:6.1f}x) | "
          f"warm {warm_time * 1e3:7.1f} ms | "
          f"edited state {edit_time * 1e3:6.1f} ms, composite{inside} "
          f"{composite_time * 1e3:6.1f} ms | after an edit "
          f"{after_edit_time * 1e3:7.1f} ms | {shown or 'no findings'}")


def cpu_time(work) -> float:
    """The processor time of one run of ``work``: z3 solves in this thread, so this figure
    hardly moves with other load on the machine, where the wall-clock ones do."""
    start = time.process_time()
    work()
    return time.process_time() - start


def typing(machine, profile, edited, repeat: int) -> float:
    """The Code Editor's solver pass for a condition typed into ``edited`` (state,
    transition): each run a new text, so nothing comes from the cache. The lesser of the best
    wall-clock time and one run's processor time."""
    if edited is None:
        return float("nan")
    _, transition = edited
    variants = iter(f"({transition.cond}) && robot.m != {k}" for k in range(10**6))

    def one():
        return transition_findings(machine, profile, transition.id, next(variants))

    elapsed, _ = best(repeat, one)
    return min(elapsed, cpu_time(one))  # the processor time, when others load the machine


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--sizes", default="100,1000")
    args = parser.parse_args()

    analyse_design(random_machine(random.Random(0), n_states=3), guard_profile())  # z3 loads
    examples = sorted((ROOT / "examples").rglob("*.fsc"))
    for path in examples:
        machine = read_fsc(path).machine
        profile = load_profile(machine.platform, design_path=path) if machine.platform else None
        measure(str(path.relative_to(ROOT)), machine, profile, args.repeat)
    profile = guard_profile()
    for size in (int(s) for s in args.sizes.split(",")):
        machine = random_machine(random.Random(2026), n_states=size, nested=True,
                                 condition=guard)
        measure(f"random, {size} states", machine, profile, args.repeat)


if __name__ == "__main__":
    main()
