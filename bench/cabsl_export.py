"""The cabsl target on real behaviour code, and against the real CABSL header (nothing from
either is committed).

1. Round trip on B-Human's CABSL skill behaviour (2025 code release, fetched mirror): CABSL ->
   .fsc (fsc import) -> CABSL (the cabsl target) -> .fsc; prints how many options export
   without an error, how many come back equal (tests/helpers/design_key.py: the model modulo
   layout) and why the others differ (the first difference of each, by kind).
2. NaoTH's XABSL behaviour exported to CABSL: how many options the cabsl target writes.
3. The options written back from the CABSL test files (tests/data/import/cabsl, those without
   raw code) and a behaviour written in the designer (tests/data/codegen/cabsl) compiled with
   g++ -std=c++20 -fsyntax-only against the real ``Cabsl.h`` of the public CABSL repository
   (its include/ folder, from the mirror), each behaviour one class
   derived from ``cabsl::Cabsl<Behavior>`` with stand-ins for what it reads
   (tests/codegen/cabsl_check.py).

    .venv/bin/python bench/cabsl_export.py [--bhuman GIT_DIR] [--naoth GIT_DIR]
                                           [--cabsl GIT_DIR] [--cabsl-only]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

from fsc.app.codegen import Stop, generate, prepare
from fsc.app.design import open_design
from fsc.codegen import CodegenError
from fsc.io import cabsl, xabsl
from fsc.io.fsc_format import read_fsc

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))
sys.path.insert(0, str(REPO / "tests" / "codegen"))
from cabsl_check import STRIKER_FIELDS, STRIKER_STUBS, prelude  # noqa: E402
from import_behaviours import (  # noqa: E402  (the behaviour sources both benches read)
    BHUMAN,
    BHUMAN_BEHAVIOUR,
    NAOTH,
    NAOTH_BEHAVIOUR,
    extract,
)

from helpers.design_key import design_key  # noqa: E402

CABSL = Path("/work/.mirror/bhuman+CABSL/repo")
CABSL_TESTS = REPO / "tests" / "data" / "import" / "cabsl"
CODEGEN = REPO / "tests" / "data" / "codegen" / "cabsl"


def export(written: list[Path], out: Path) -> tuple[dict[str, str], Counter]:
    """Each design written back as an option: name -> text, and the errors by message start."""
    options: dict[str, str] = {}
    refused: Counter = Counter()
    for design in written[1:]:
        try:
            result = generate(prepare(design, "cabsl", out / design.stem))
        except (Stop, CodegenError) as exc:
            lines = getattr(exc, "lines", None) or [str(exc)]
            message = lines[0].split("error: ", 1)[-1]
            refused[message.split(":")[-1].strip()[:60]] += 1
            continue
        [path] = result.files
        options[path.stem] = path.read_text(encoding="utf-8")
    return options, refused


def first_difference(a: tuple, b: tuple) -> str:
    """Where two design keys first differ (tests/helpers/design_key.py's order)."""
    fields = ("name", "initial", "platform", "order", "constants")
    for i, name in enumerate(fields):
        if a[i] != b[i]:
            return name
    if len(a[5]) != len(b[5]):
        return "states added or removed"
    parts = ("id", "initial", "src", "end", "overrides", "actions", "transitions", "children")
    for sa, sb in zip(a[5], b[5], strict=True):
        for i, part in enumerate(parts):
            if sa[i] != sb[i]:
                if part == "transitions":
                    return "transitions (" + _transition_difference(sa[i], sb[i]) + ")"
                return f"state {part}"
    return "unknown"


def _transition_difference(ta: tuple, tb: tuple) -> str:
    if len(ta) != len(tb):
        return "number"
    for x, y in zip(ta, tb, strict=True):
        if x != y:
            if x[2] == "cabsl" and y[2] is None:
                return "raw code read as portable: it reads what the import did not keep"
            return "condition, target or id"
    return "?"


def round_trip(root: Path, tmp: Path, name: str) -> None:
    first = cabsl.import_cabsl(root, name=name)
    written = cabsl.write_import(first, tmp / "first")
    options, refused = export(written, tmp / "generated")
    again = tmp / name
    again.mkdir()
    for option, text in options.items():
        (again / f"{option}.h").write_text(text, encoding="utf-8")
    second = cabsl.import_cabsl(again, name=name)
    equal, why = 0, Counter()
    for design, machine in first.designs.items():
        if design not in second.designs:
            continue
        a = design_key(_without_platform(machine))
        b = design_key(_without_platform(second.designs[design]))
        if a == b:
            equal += 1
        else:
            why[first_difference(a, b)] += 1
    print(f"B-Human CABSL: {len(first.designs)} options imported, {len(options)} exported "
          f"as CABSL, {equal} of {len(first.designs)} equal after the round trip")
    for message, n in refused.most_common(6):
        print(f"  not exported: {n} x {message}")
    for reason, n in why.most_common(6):
        print(f"  different after the round trip (first difference): {n} x {reason}")


def _without_platform(machine):
    import dataclasses

    return dataclasses.replace(machine, platform=None)


def xabsl_export(root: Path, tmp: Path) -> None:
    result = xabsl.import_xabsl(root, name="naoth")
    written = xabsl.write_import(result, tmp / "naoth")
    options, refused = export(written, tmp / "naoth-cabsl")
    print(f"NaoTH XABSL: {len(written) - 1} options, {len(options)} written as CABSL options")
    for message, n in refused.most_common(6):
        print(f"  not exported: {n} x {message}")


def real_header(cabsl_git: Path, tmp: Path) -> None:
    include = tmp / "cabsl-include"
    include.mkdir()
    for header in ("Cabsl.h", "ActivationGraph.h", "InFileStream.h"):
        text = subprocess.run(["git", f"--git-dir={cabsl_git}", "show", f"HEAD:include/{header}"],
                              check=True, capture_output=True, text=True).stdout
        (include / header).write_text(text, encoding="utf-8")
    sources = [*sorted((CABSL_TESTS / "constructs").glob("*.cpp")), CABSL_TESTS / "keeper",
               CABSL_TESTS / "striker"]
    passed = 0
    tried = 0
    for source in sources:
        work = tmp / "real" / source.stem
        written = cabsl.write_import(cabsl.import_cabsl(source), work / "fsc")
        if any(t.lang for p in written[1:] for _, t in read_fsc(p).machine.all_transitions()):
            continue  # raw C++ reads the file's own declarations
        options, _ = export(written, work / "generated")
        for option, text in options.items():
            (work / f"{option}.h").write_text(text, encoding="utf-8")
        profile = open_design(written[1]).profile
        body = "\n".join(f'#include "{option}.h"' for option in options)
        (work / "behavior.cpp").write_text(
            f'#include "Cabsl.h"\n\nclass Behavior : public cabsl::Cabsl<Behavior>\n{{\n'
            f"public:\n{prelude(profile, set(options), set())}\n\n{body}\n}};\n",
            encoding="utf-8")
        done = subprocess.run(["g++", "-std=c++20", "-fsyntax-only", f"-I{include}",
                               f"-I{work}", "behavior.cpp"], cwd=work, capture_output=True,
                              text=True)
        tried += 1
        passed += done.returncode == 0
        state = "compiles" if done.returncode == 0 else "FAILS: " + done.stderr[:400]
        print(f"  {source.name}: {len(options)} options {state}")
    # a behaviour written in the designer (no import): the striker and the kick it includes
    work = tmp / "real" / "designed"
    work.mkdir(parents=True)
    options, _ = export([Path(), CODEGEN / "striker.fsc", CODEGEN / "kick.fsc"], work / "gen")
    for option, text in options.items():
        (work / f"{option}.h").write_text(text, encoding="utf-8")
    body = "\n".join(f'#include "{option}.h"' for option in options)
    (work / "behavior.cpp").write_text(
        f'#include "Cabsl.h"\n\nclass Behavior : public cabsl::Cabsl<Behavior>\n{{\n'
        f"public:\n{prelude(None, set(options), STRIKER_FIELDS)}\n{STRIKER_STUBS}\n{body}\n"
        "};\n", encoding="utf-8")
    done = subprocess.run(["g++", "-std=c++20", "-fsyntax-only", f"-I{include}", f"-I{work}",
                           "behavior.cpp"], cwd=work, capture_output=True, text=True)
    tried += 1
    passed += done.returncode == 0
    state = "compiles" if done.returncode == 0 else "FAILS: " + done.stderr[:400]
    print(f"  designed striker + kick: {len(options)} options {state}")
    print(f"real Cabsl.h: {passed} of {tried} behaviours written back compile")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bhuman", type=Path, default=BHUMAN)
    parser.add_argument("--naoth", type=Path, default=NAOTH)
    parser.add_argument("--cabsl", type=Path, default=CABSL)
    parser.add_argument("--cabsl-only", action="store_true",
                        help="only the compile check against the real Cabsl.h")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        if args.bhuman.is_dir() and not args.cabsl_only:
            round_trip(extract(args.bhuman, BHUMAN_BEHAVIOUR, tmp / "bhuman"), tmp / "rt",
                       "bhuman")
        if args.naoth.is_dir() and not args.cabsl_only:
            xabsl_export(extract(args.naoth, NAOTH_BEHAVIOUR, tmp / "naoth-src"), tmp)
        if args.cabsl.is_dir():
            real_header(args.cabsl, tmp)

if __name__ == "__main__":
    main()
