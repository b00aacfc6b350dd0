"""The whole package stays clean under mypy ([tool.mypy] in pyproject.toml): the model, the
condition language, the engine, file formats, platforms, the simulation, the command line, the
code generators and the designer."""

import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).parents[1]

# The whole package, the designer's Qt widgets included. templates/python/static/fsc_runtime.py,
# the stand-alone runtime copied into user projects, is unannotated on purpose (it runs with
# Python alone): mypy checks its module and class level.
CHECKED = ["src/fsc"]


def test_mypy_finds_nothing(tmp_path):
    mypy = shutil.which("mypy", path=str(Path(sys.executable).parent)) or shutil.which("mypy")
    assert mypy, "mypy is a test dependency (pyproject.toml [test])"
    # A fresh cache: a stale one from another checkout cannot hide an error.
    result = subprocess.run([mypy, "--cache-dir", str(tmp_path / "mypy"), *CHECKED], cwd=REPO,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success: no issues found" in result.stdout
