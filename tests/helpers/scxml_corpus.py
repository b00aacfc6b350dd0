"""Import every file of the SCXML corpus and summarise per group (docs/corpus-import.md).

Run as a script to print the Markdown table: ``.venv/bin/python tests/helpers/scxml_corpus.py``.
"""

from __future__ import annotations

import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from fsc.errors import DesignLoadError
from fsc.io.scxml import import_scxml

CORPUS = Path(__file__).parents[3] / "shared" / "corpus" / "scxml"


@dataclass
class Outcome:
    path: Path
    refused: str | None = None
    states: int = 0
    transitions: int = 0
    diagnostics: list = field(default_factory=list)


def import_all(corpus: Path = CORPUS) -> list[Outcome]:
    outcomes = []
    for path in sorted(p for p in corpus.rglob("*") if p.is_file() and p.suffix != ".md"):
        try:
            result = import_scxml(path)
        except DesignLoadError as exc:
            outcomes.append(Outcome(path, refused=exc.message))
            continue
        m = result.machine
        outcomes.append(Outcome(path, None, sum(1 for _ in m.all_states()),
                                sum(1 for _ in m.all_transitions()), result.diagnostics))
    return outcomes


def table(outcomes: list[Outcome], corpus: Path = CORPUS) -> str:
    groups: dict[str, list[Outcome]] = {}
    for o in outcomes:
        groups.setdefault(o.path.relative_to(corpus).parts[0], []).append(o)
    lines = ["| group | files | imported | refused | states | transitions | "
             "diagnostics (most frequent codes) |", "|---|---|---|---|---|---|---|"]
    for name, items in groups.items():
        imported = [o for o in items if o.refused is None]
        codes = Counter(d.code for o in imported for d in o.diagnostics)
        top = ", ".join(f"{c} {n}" for c, n in codes.most_common(5))
        lines.append(f"| {name} | {len(items)} | {len(imported)} | {len(items) - len(imported)} "
                     f"| {sum(o.states for o in imported)} "
                     f"| {sum(o.transitions for o in imported)} "
                     f"| {sum(codes.values())} ({top}) |")
    return "\n".join(lines)


if __name__ == "__main__":
    results = import_all()
    print(table(results))
    print()
    for o in results:
        if o.refused is not None:
            print(f"- `{o.path.relative_to(CORPUS)}`: refused: {o.refused}")
    sys.exit(0)
