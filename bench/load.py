"""Load, check and save a 10,000-state design; prints the times (no assertions on speed).

    .venv/bin/python bench/load.py [--states N] [--repeat R]

The design comes from the test suite's deterministic generator (tests/helpers/machines.py):
nested states up to three levels deep, 0-3 transitions and 0-2 actions per state. Each figure
is the best of R runs, so other load on the machine inflates it least. Baselines, in the same
process on the same bytes: lxml parsing the file with the same hardened parser and nothing else
(the floor any XML reader pays), and lxml serialising an already-built tree.
"""

from __future__ import annotations

import argparse
import random
import sys
import tempfile
import time
from pathlib import Path

from lxml import etree

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from fsc.checker import RULES, Context, check  # noqa: E402
from fsc.io.fsc_format import read_fsc, save_fsc, write_fsc  # noqa: E402
from fsc.io.xmlsafe import parse_xml  # noqa: E402
from helpers.machines import random_machine  # noqa: E402


def best(repeat: int, work) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = work()
        times.append(time.perf_counter() - start)
    return min(times), result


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
        check_time, found = best(args.repeat, lambda: check(loaded.machine, file=str(path)))
        both_time, _ = best(args.repeat, lambda: check(read_fsc(path).machine))
        lxml_time, tree = best(args.repeat, lambda: etree.fromstring(data, hardened))
        dump_time, _ = best(args.repeat, lambda: etree.tostring(tree, encoding="utf-8"))
    assert loaded.machine == machine  # the benchmark measures a faithful round trip
    errors = sum(d.is_error for d in found)
    print(f"design: {args.states} states, {n_transitions} transitions, {len(data) / 1e6:.2f} MB;"
          f" check: {len(found)} diagnostics, {errors} errors; best of {args.repeat}")
    print(f"load+check  {both_time * 1000:8.1f} ms")
    print(f"  load      {load_time * 1000:8.1f} ms  (of which safe XML parse + positions "
          f"{xml_time * 1000:.1f} ms; baseline lxml parse alone {lxml_time * 1000:.1f} ms)")
    print(f"  check     {check_time * 1000:8.1f} ms  (every rule, conditions included)")
    ctx = Context(loaded.machine, None, str(path))
    for rule in RULES:
        rule_time, _ = best(args.repeat, lambda rule=rule: list(rule(ctx)))
        print(f"    {rule.__name__:<28}{rule_time * 1000:8.1f} ms")
    print(f"save        {save_time * 1000:8.1f} ms  (atomic: temp file, fsync, rename)")
    print(f"  write     {write_time * 1000:8.1f} ms  (bytes only; baseline lxml tostring "
          f"{dump_time * 1000:.1f} ms)")


if __name__ == "__main__":
    main()
