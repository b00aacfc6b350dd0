"""The layers hold: found by reading every import statement of ``src/fsc`` (also those inside
functions, which run later), not by importing anything.

- Nothing below the designer imports Qt: the model, the condition language, the engine, file
  formats, code generation, the application layer and running designs work without it (PNG
  pictures are drawn by Qt offscreen in two modules of their own: ``fsc.raster`` and
  ``fsc.sim.picture``).
- Only the command line imports ``fsc.cli`` (its entry point is ``fsc.cli.main:main``).
- The designer imports no command-line module; both stand on ``fsc.app`` and ``fsc.run``.
- The lower layers import neither front end nor the application layer above them.
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
QT = ("PySide6", "PyQt5", "PyQt6", "shiboken6")
QT_USERS = ("fsc.designer", "fsc.cli.designer", "fsc.raster", "fsc.sim.picture")
"""The GUI, its launcher, and the two modules that draw pictures with Qt offscreen."""
FRONT_ENDS = ("fsc.cli", "fsc.designer")
BELOW_APP = ("fsc.model", "fsc.conditions", "fsc.platform", "fsc.engine", "fsc.io",
             "fsc.codegen", "fsc.checker", "fsc.trace", "fsc.values", "fsc.diagnostics",
             "fsc.errors", "fsc.run", "fsc.sim")


def module_name(path: Path, src: Path) -> str:
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports(path: Path, src: Path) -> set[str]:
    """Every module ``path`` imports, absolute, wherever the statement stands."""
    here = module_name(path, src)
    package = here if path.name == "__init__.py" else here.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                name = f"{base}.{node.module}" if node.module else base
            else:
                name = node.module or ""
            found.add(name)
            found.update(f"{name}.{alias.name}" for alias in node.names)
    return found


def within(name: str, packages: tuple[str, ...]) -> bool:
    return any(name == p or name.startswith(p + ".") for p in packages)


def violations(src: Path) -> list[str]:
    """One line per import that breaks a layer rule."""
    found = []
    for path in sorted((src / "fsc").rglob("*.py")):
        if "templates" in path.parts:  # generated code's runtime, not part of the package
            continue
        here = module_name(path, src)
        for name in sorted(imports(path, src)):
            if within(name, QT) and not within(here, QT_USERS):
                found.append(f"{here} imports Qt ({name}): only {', '.join(QT_USERS)} may")
            if within(name, ("fsc.cli",)) and not within(here, ("fsc.cli",)):
                found.append(f"{here} imports {name}: only the command line may")
            if within(here, BELOW_APP) and within(name, ("fsc.app", *FRONT_ENDS)):
                found.append(f"{here} imports {name}, a layer above it")
    return found


def test_the_layers_hold():
    assert violations(SRC) == []


def test_the_designer_stands_on_the_application_layer_not_the_command_line():
    designer = [imports(p, SRC) for p in (SRC / "fsc" / "designer").rglob("*.py")]
    used = set().union(*designer)
    assert any(within(n, ("fsc.app",)) for n in used)
    assert any(within(n, ("fsc.run",)) for n in used)


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    for relative, text in files.items():
        path = tmp_path / "fsc" / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


def test_a_forbidden_import_is_caught(tmp_path):
    src = _package(tmp_path, {
        "__init__.py": "",
        "model.py": "def draw():\n    from PySide6.QtGui import QPainter\n",
        "engine/__init__.py": "from ..app import open_design\n",
        "run/session.py": "from fsc.cli.run import command\n",
        "designer/build_panel.py": "from PySide6.QtWidgets import QWidget\n"
                                   "from fsc.cli.generate import prepare\n",
        "cli/run.py": "from fsc.app import open_design\n",
    })
    assert violations(src) == [
        "fsc.designer.build_panel imports fsc.cli.generate: only the command line may",
        "fsc.designer.build_panel imports fsc.cli.generate.prepare: only the command line may",
        "fsc.engine imports fsc.app, a layer above it",
        "fsc.engine imports fsc.app.open_design, a layer above it",
        f"fsc.model imports Qt (PySide6.QtGui): only {', '.join(QT_USERS)} may",
        f"fsc.model imports Qt (PySide6.QtGui.QPainter): only {', '.join(QT_USERS)} may",
        "fsc.run.session imports fsc.cli.run: only the command line may",
        "fsc.run.session imports fsc.cli.run, a layer above it",
        "fsc.run.session imports fsc.cli.run.command: only the command line may",
        "fsc.run.session imports fsc.cli.run.command, a layer above it",
    ]
