"""Suite-wide test setup: headless Qt and MuJoCo, and `tests/helpers` importable as `helpers`."""

import os
import sys
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("MUJOCO_GL", "disable")

TESTS = Path(__file__).parent
sys.path.insert(0, str(TESTS))

REPO = TESTS.parent
SHARED = REPO.parent / "shared"
