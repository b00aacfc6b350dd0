"""The suite's own layout: pytest (rootdir import mode) cannot collect two test modules with one
basename in folders that are not packages, so each must be unique."""

from collections import Counter
from pathlib import Path

TESTS = Path(__file__).parent


def test_no_two_test_modules_share_a_basename_outside_packages():
    names = Counter(
        path.name
        for path in TESTS.rglob("test_*.py")
        if not (path.parent / "__init__.py").exists()
    )
    assert [name for name, count in names.items() if count > 1] == []
