"""Import real XABSL behaviour code and measure what maps (nothing is committed from it).

NaoTH's public XABSL behaviour is read from a bare git mirror (``--naoth``, default the
fetched mirror), extracted into a temporary folder, imported as one behaviour (agents.xabsl
with every option and symbol file), written out and each design checked against the
generated profile. Prints: options imported, designs passing ``fsc check`` (no error), the
share of transitions whose conditions are portable, the share of action arguments mapped,
and the constructs most often kept as raw code.

    .venv/bin/python bench/import_behaviours.py [--naoth GIT_DIR]
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
from collections import Counter
from pathlib import Path

from fsc.app.design import open_design
from fsc.io.xabsl import import_xabsl, write_import

NAOTH = Path("/work/.mirror/BerlinUnited+NaoTH/repo")
NAOTH_BEHAVIOUR = "NaoTHSoccer/Source/Cognition/Modules/Behavior/XABSLBehaviorControl"


def extract(git_dir: Path, prefix: str, into: Path) -> Path:
    archive = subprocess.run(["git", f"--git-dir={git_dir}", "archive", "HEAD", prefix],
                             check=True, capture_output=True).stdout
    into.mkdir(parents=True)
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into / prefix


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--naoth", type=Path, default=NAOTH)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = extract(args.naoth, NAOTH_BEHAVIOUR, Path(tmp) / "src")
        start = time.perf_counter()
        result = import_xabsl(root, name="naoth")
        imported = time.perf_counter() - start
        out = Path(tmp) / "out"
        written = write_import(result, out)
        passing, failing = 0, Counter()
        for path in written[1:]:
            opened = open_design(path)
            errors = [d for d in opened.diagnostics if d.is_error]
            if errors:
                failing[errors[0].code or errors[0].message[:60]] += 1
            else:
                passing += 1
        options = len(result.designs)
        files = sum(1 for _ in root.rglob("*.xabsl"))
        errors = [d for d in result.diagnostics if d.is_error]
        print(f"NaoTH XABSL: {files} .xabsl files, {options} options imported in "
              f"{imported:.2f} s, {len(errors)} import errors")
        print(f"  pass fsc check (no error): {passing} of {options}"
              + (f"; failing: {dict(failing.most_common(5))}" if failing else ""))
        share = 100 * result.portable_transitions / max(result.transitions, 1)
        print(f"  transitions with portable conditions: {result.portable_transitions} of "
              f"{result.transitions} ({share:.1f}%)")
        print(f"  action arguments mapped: {result.mapped_arguments} of {result.arguments} "
              f"({100 * result.mapped_arguments / max(result.arguments, 1):.1f}%)")
        print("  kept as raw code: " + ", ".join(f"{k} {v}" for k, v in
                                                  Counter(result.raw).most_common(8)))


if __name__ == "__main__":
    main()
