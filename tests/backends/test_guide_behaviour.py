"""docs/guide.md section 11 (behaviour language 2) stays true: its commands, run where it runs
them, print the lines it shows, and its checker example reports what it shows."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).parents[2]
BEHAVIOUR = REPO / "tests" / "data" / "behaviour"
GUIDE = (REPO / "docs" / "guide.md").read_text(encoding="utf-8")
SECTION = GUIDE[GUIDE.index("## 11. Behaviour language 2"):GUIDE.index("## Where next")]


def console_commands() -> list[tuple[str, list[str]]]:
    out: list[tuple[str, list[str]]] = []
    for block in re.findall(r"^```console\n(.*?)^```", SECTION, flags=re.S | re.M):
        for line in block.splitlines():
            if line.startswith("$ "):
                out.append((line[2:], []))
            elif out:
                out[-1][1].append(line)
    return out


def run(command: str, cwd: Path) -> list[str]:
    done = subprocess.run([sys.executable, "-c", "from fsc.cli.main import main; main()",
                           *command.split()[1:]], cwd=cwd, capture_output=True, text=True,
                          timeout=120)
    return done.stdout.splitlines() + done.stderr.splitlines()


def test_the_sections_commands_print_what_it_shows(tmp_path):
    mistakes = re.search(r"saved next to `at_time.fsc` and the clock profile:\n\n```xml\n(.*?)^```",
                         SECTION, flags=re.S | re.M)
    assert mistakes
    for name in ("at_time.fsc", "clock.platform.toml"):
        shutil.copy(BEHAVIOUR / name, tmp_path)
    (tmp_path / "v2mistakes.fsc").write_text(mistakes.group(1), encoding="utf-8")
    commands = console_commands()
    assert len(commands) >= 7
    for command, shown in commands:
        if command.startswith("cd "):
            continue
        cwd = tmp_path if "v2mistakes" in command else BEHAVIOUR
        got = run(command, cwd)
        position = 0
        for line in (s for s in shown if s != "…"):
            assert line in got[position:], f"{command}: {line!r} not in {got}"
            position = got.index(line, position) + 1
