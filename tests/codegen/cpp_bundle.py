"""Many generated C++ controllers in one program: compiling 200 designs one by one would take
minutes, so each design is generated into its own namespace and one driver picks the design by
name (``bundle d17 --inputs F --steps N --explain``)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from fsc.codegen import generate

CXXFLAGS = ["-std=c++17", "-Wall", "-Wextra", "-Werror"]


def build_bundle(designs, workdir: Path, *, optimise: str = "-O0",
                 action_bodies: list[dict[str, str]] | None = None) -> tuple[Path, list[str]]:
    """designs: (machine, profile, design_path) tuples; returns (binary, namespaces).
    ``action_bodies``: per design, action id -> C++ statements its stub runs instead of
    nothing (the robot is ``robot``)."""
    includes, cases, namespaces = [], [], []
    for k, (machine, profile, design_path) in enumerate(designs):
        ns = f"d{k}"
        result = generate(machine, "cpp", workdir / ns, design_path=design_path,
                          profile=profile, namespace=ns)
        for action, body in (action_bodies[k] if action_bodies else {}).items():
            stubs = workdir / ns / "actions.cpp"
            text = stubs.read_text(encoding="utf-8")
            at = text.index("(void)robot;", text.index(f"void {action}("))
            stubs.write_text(text[:at] + body + text[at + len("(void)robot;"):],
                             encoding="utf-8")
        cls = result.view["machine"]["cls"]
        includes.append(f'#include "{ns}/controller.hpp"\n#include "{ns}/actions.cpp"\n')
        cases.append(f'  if (which == "{ns}") return ::fsc::jsonl_main<::{ns}::{cls}, '
                     f"::{ns}::Robot, ::{ns}::set_field>(argc - 1, argv + 1);\n")
        namespaces.append(ns)
    source = ("".join(includes) + "#include <string>\n\nint main(int argc, char** argv) {\n"
              "  if (argc < 2) return 2;\n  const std::string which = argv[1];\n"
              + "".join(cases) + "  return 2;\n}\n")
    (workdir / "bundle.cpp").write_text(source, encoding="utf-8")
    binary = workdir / "bundle"
    done = subprocess.run(["g++", *CXXFLAGS, optimise, "-o", str(binary), "bundle.cpp"],
                          cwd=workdir, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-5000:]
    return binary, namespaces


def run_bundle(binary: Path, ns: str, inputs: list[dict], steps: int, explain: bool = True
               ) -> list[dict]:
    path = binary.parent / f"{ns}.inputs.jsonl"
    path.write_text("".join(json.dumps(line) + "\n" for line in inputs), encoding="utf-8")
    args = [str(binary), ns, "--inputs", str(path), "--steps", str(steps)]
    if explain:
        args.append("--explain")
    done = subprocess.run(args, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]
