"""The Qt-free layers stay clean under mypy ([tool.mypy] in pyproject.toml).

The model, the condition language, the engine, file formats, platforms, the simulation, the
command line and the code generators are type-checked; the designer (Qt widgets) is not yet.
"""

import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).parents[1]

CHECKED = [
    "src/fsc/model.py",
    "src/fsc/diagnostics.py",
    "src/fsc/errors.py",
    "src/fsc/reserved.py",
    "src/fsc/checker.py",
    "src/fsc/trace.py",
    "src/fsc/layout.py",
    "src/fsc/conditions",
    "src/fsc/engine",
    "src/fsc/io",
    "src/fsc/platform",
    "src/fsc/cli",
    # With templates/python/static/fsc_runtime.py, the stand-alone runtime copied into user
    # projects, unannotated (it runs with Python alone): mypy checks its module and class level.
    "src/fsc/codegen",
    # The simulation but its Qt viewer.
    *sorted(str(p.relative_to(REPO)) for p in (REPO / "src/fsc/sim").glob("*.py")
            if p.name != "sim_view.py"),
]


def test_mypy_finds_nothing(tmp_path):
    mypy = shutil.which("mypy", path=str(Path(sys.executable).parent)) or shutil.which("mypy")
    assert mypy, "mypy is a test dependency (pyproject.toml [test])"
    # A fresh cache: a stale one from another checkout cannot hide an error.
    result = subprocess.run([mypy, "--cache-dir", str(tmp_path / "mypy"), *CHECKED], cwd=REPO,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success: no issues found" in result.stdout
