"""Import real XABSL and CABSL behaviour code and measure what maps (nothing is committed
from it).

NaoTH's public XABSL behaviour and B-Human's CABSL skill behaviour (the 2025 code release:
its Options and Skills folders) are read from bare git mirrors (``--naoth``, ``--bhuman``,
default the fetched mirrors), extracted into a temporary folder, each imported as one
behaviour, written out and every design checked against the generated profile. Prints per
behaviour: options imported, designs passing ``fsc check`` (no error), the share of
transitions whose conditions are portable, the shares of action arguments and of actions
with every argument mapped, and the constructs most often kept as raw code.

    .venv/bin/python bench/import_behaviours.py [--naoth GIT_DIR] [--bhuman GIT_DIR]
                                                [--only xabsl|cabsl] [--solver]
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
from collections import Counter
from pathlib import Path

from fsc.app.design import open_design
from fsc.io import cabsl, xabsl

NAOTH = Path("/work/.mirror/BerlinUnited+NaoTH/repo")
NAOTH_BEHAVIOUR = "NaoTHSoccer/Source/Cognition/Modules/Behavior/XABSLBehaviorControl"
BHUMAN = Path("/work/.mirror/bhuman+BHumanCodeRelease/repo")
BHUMAN_BEHAVIOUR = "Src/Modules/BehaviorControl/SkillBehaviorControl"


def extract(git_dir: Path, prefix: str, into: Path) -> Path:
    archive = subprocess.run(["git", f"--git-dir={git_dir}", "archive", "HEAD", prefix],
                             check=True, capture_output=True).stdout
    into.mkdir(parents=True)
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into / prefix


def check(written: list[Path], solver: bool = False) -> tuple[int, Counter]:
    passing, failing = 0, Counter()
    for path in written[1:]:
        opened = open_design(path, solver=solver)
        errors = [d for d in opened.diagnostics if d.is_error]
        if errors:
            failing[errors[0].code or errors[0].message[:60]] += 1
        else:
            passing += 1
    return passing, failing


def report(title: str, files: int, result, imported: float, written: list[Path],
           solver: bool = False) -> None:
    passing, failing = check(written, solver)
    options = len(result.designs)
    errors = [d for d in result.diagnostics if d.is_error]
    stateless = sum("has no states" in d.message for d in result.diagnostics)
    print(f"{title}: {files} files, {options} options imported in {imported:.2f} s, "
          f"{len(errors)} import errors"
          + (f" ({stateless} options without states became actions)" if stateless else ""))
    print(f"  pass fsc check{'' if solver else ' --no-solver'} (no error): {passing} of "
          f"{options}"
          + (f"; failing: {dict(failing.most_common(5))}" if failing else ""))
    share = 100 * result.portable_transitions / max(result.transitions, 1)
    print(f"  transitions with portable conditions: {result.portable_transitions} of "
          f"{result.transitions} ({share:.1f}%)")
    print(f"  action arguments mapped: {result.mapped_arguments} of {result.arguments} "
          f"({100 * result.mapped_arguments / max(result.arguments, 1):.1f}%)")
    if hasattr(result, "actions_with_arguments"):
        whole = result.actions_fully_mapped
        given = result.actions_with_arguments
        print(f"  action statements that became actions or includes: {result.actions} of "
              f"{result.statements} ({100 * result.actions / max(result.statements, 1):.1f}%)"
              f"; with arguments, every one mapped: {whole} of {given} "
              f"({100 * whole / max(given, 1):.1f}%)")
    print("  kept as raw code: " + ", ".join(f"{k} {v}" for k, v in
                                              Counter(result.raw).most_common(8)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--naoth", type=Path, default=NAOTH)
    parser.add_argument("--bhuman", type=Path, default=BHUMAN)
    parser.add_argument("--only", choices=["xabsl", "cabsl"])
    parser.add_argument("--solver", action="store_true",
                        help="check with the guard analysis too, as fsc check does by default")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if args.only in (None, "xabsl"):
            root = extract(args.naoth, NAOTH_BEHAVIOUR, Path(tmp) / "naoth")
            start = time.perf_counter()
            result = xabsl.import_xabsl(root, name="naoth")
            imported = time.perf_counter() - start
            written = xabsl.write_import(result, Path(tmp) / "naoth-out")
            report("NaoTH XABSL", sum(1 for _ in root.rglob("*.xabsl")), result, imported,
                   written, args.solver)
        if args.only in (None, "cabsl"):
            root = extract(args.bhuman, BHUMAN_BEHAVIOUR, Path(tmp) / "bhuman")
            start = time.perf_counter()
            result = cabsl.import_cabsl(root, name="bhuman")
            imported = time.perf_counter() - start
            written = cabsl.write_import(result, Path(tmp) / "bhuman-out")
            report("B-Human CABSL (option files)", len(cabsl.collect_files(root)), result,
                   imported, written, args.solver)


if __name__ == "__main__":
    main()
