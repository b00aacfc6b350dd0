"""Load, check and save a 10,000-state design; prints the times (no assertions on speed).

    .venv/bin/python bench/load.py [--states N] [--repeat R]

The design comes from the test suite's deterministic generator (tests/helpers/machines.py):
nested states up to three levels deep, 0-3 transitions and 0-2 actions per state. Each figure
is the best of R runs, so other load on the machine inflates it least. Baselines, in the same
process on the same bytes: lxml parsing the file with the same hardened parser and nothing else
(the floor any XML reader pays), and lxml serialising an already-built tree.

The check is timed three ways, side by side, with the same diagnostics (the bench checks it):
*uncached*, every transition's condition parsed and typed again (the checker before the
analysis cache: ``ANALYSIS_CACHE.maxsize = 0``); *cold*, the first check in a process, as
``fsc check`` runs it (each distinct condition analysed once); *warm*, a check again, as the
designer's Problems panel runs after every edit (every analysis found in the cache); and a
re-check after one condition was edited.
"""

from __future__ import annotations

import argparse
import random
import sys
import tempfile
from pathlib import Path

from lxml import etree

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from timing import best  # noqa: E402

from fsc.checker import RULES, Context, check  # noqa: E402
from fsc.conditions.analysis import ANALYSIS_CACHE  # noqa: E402
from fsc.io.fsc_format import read_fsc, save_fsc, write_fsc  # noqa: E402
from fsc.io.xmlsafe import parse_xml  # noqa: E402
from helpers.machines import random_machine  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=10_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    machine = random_machine(random.Random(2026), n_states=args.states, nested=True)
    n_transitions = sum(1 for _ in machine.all_transitions())
    hardened = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                               huge_tree=False)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "big.fsc"
        save_time, _ = best(args.repeat, lambda: save_fsc(machine, path))
        data = path.read_bytes()
        write_time, _ = best(args.repeat, lambda: write_fsc(machine))
        load_time, loaded = best(args.repeat, lambda: read_fsc(path))
        xml_time, _ = best(args.repeat, lambda: parse_xml(data))
        design = loaded.machine

        def cold(work):
            def run():
                ANALYSIS_CACHE.clear()
                return work()
            return run

        size = ANALYSIS_CACHE.maxsize
        ANALYSIS_CACHE.maxsize = 0
        uncached_time, uncached = best(args.repeat, lambda: check(design, file=str(path)))
        uncached_both, _ = best(args.repeat, lambda: check(read_fsc(path).machine))
        ctx = Context(design, None, str(path))
        uncached_rules = {rule: best(args.repeat, lambda rule=rule: list(rule(ctx)))[0]
                          for rule in RULES}
        ANALYSIS_CACHE.maxsize = size
        cold_time, found = best(args.repeat, cold(lambda: check(design, file=str(path))))
        cold_both, _ = best(args.repeat, cold(lambda: check(read_fsc(path).machine)))
        distinct = len(ANALYSIS_CACHE)
        warm_time, warm = best(args.repeat, lambda: check(design, file=str(path)))
        edited = _edit_one_condition(design)
        edit_time, _ = best(1, lambda: check(design, file=str(path)))
        _edit_one_condition(design, edited)
        ctx = Context(design, None, str(path))
        warm_rules = {rule: best(args.repeat, lambda rule=rule: list(rule(ctx)))[0]
                      for rule in RULES}
        lxml_time, tree = best(args.repeat, lambda: etree.fromstring(data, hardened))
        dump_time, _ = best(args.repeat, lambda: etree.tostring(tree, encoding="utf-8"))
    assert loaded.machine == machine  # the benchmark measures a faithful round trip
    assert found == uncached == warm, "the analysis cache changed the diagnostics"
    errors = sum(d.is_error for d in found)
    print(f"design: {args.states} states, {n_transitions} transitions ({distinct} distinct "
          f"conditions), {len(data) / 1e6:.2f} MB; check: {len(found)} diagnostics, {errors} "
          f"errors (the same in every mode); best of {args.repeat}")
    print("                       uncached (before)   cold (fsc check)   warm (designer)")
    print(f"load+check            {uncached_both * 1000:10.1f} ms {cold_both * 1000:14.1f} ms")
    print(f"  load                {load_time * 1000:10.1f} ms  (of which safe XML parse + "
          f"positions {xml_time * 1000:.1f} ms; baseline lxml parse alone "
          f"{lxml_time * 1000:.1f} ms)")
    print(f"  check               {uncached_time * 1000:10.1f} ms {cold_time * 1000:14.1f} ms "
          f"{warm_time * 1000:13.1f} ms  (every rule, conditions included)")
    for rule in RULES:
        print(f"    {rule.__name__:<26}{uncached_rules[rule] * 1000:6.1f} ms "
              f"{'':17}{warm_rules[rule] * 1000:13.1f} ms")
    print(f"  re-check after editing one condition {edit_time * 1000:.1f} ms")
    print(f"save                  {save_time * 1000:10.1f} ms  (atomic: temp file, fsync, "
          "rename)")
    print(f"  write               {write_time * 1000:10.1f} ms  (bytes only; baseline lxml "
          f"tostring {dump_time * 1000:.1f} ms)")


def _edit_one_condition(machine, restore: tuple | None = None) -> tuple:
    """Give the first conditional transition a condition seen nowhere else (or put back the
    one it had): what the designer's Code Editor does before the Problems panel re-checks."""
    if restore is not None:
        transition, text = restore
        transition.cond = text
        return restore
    transition = next(t for _, t in machine.all_transitions() if t.cond)
    old = transition.cond
    transition.cond = f"({old}) && robot.edited_just_now"
    return transition, old

if __name__ == "__main__":
    main()
