"""Shared pieces of the CLI tests: designs, an invoker through the ``fsc`` group, and the
one check every error case shares (exit code, one clear line, never a traceback)."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner, Result

from fsc.cli.main import cli

REPO = Path(__file__).resolve().parents[2]
STRIKER = REPO / "examples" / "striker.fsc"

FLAT = """<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="Idle" name="Flat">
  <state id="Idle" x="0" y="0">
    <transition id="Start" event="" cond="robot.go" target="Busy"/>
    <action id="Beep"/>
  </state>
  <state id="Busy" x="0" y="200">
    <transition id="Stop" event="" cond="!robot.go" target="Idle"/>
    <action id="Work"/>
  </state>
</scxml>
"""

BROKEN_CONDITION = FLAT.replace('cond="robot.go"', 'cond="robot.go &amp;&amp;"')
"""Line 4 holds a condition that does not parse: an error in the design (exit 1)."""


def flat_on(platform: str) -> str:
    """FLAT naming ``platform`` (a built-in name or a profile path) in its root."""
    return FLAT.replace('name="Flat"', f'name="Flat" platform="{platform}"')


def fsc(*args: str, **kw) -> Result:
    """``fsc ARGS`` through the group, as a user's shell would run it."""
    return CliRunner().invoke(cli, [str(a) for a in args], **kw)


def jsonl(*objects) -> str:
    return "".join(json.dumps(o) + "\n" for o in objects)


def assert_clean_failure(result: Result, code: int, *words: str, stream: str = "stderr") -> str:
    """Exit ``code``; ``stream`` is ONE line holding ``words``; no traceback. Returns it.

    (``fsc check`` prints its diagnostics, unusable input included, on standard output.)
    """
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), \
        repr(result.exception)
    assert result.exit_code == code, (result.exit_code, result.output)
    text = getattr(result, stream)
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    for word in words:
        assert word in lines[0], (word, lines[0])
    assert "Errno" not in lines[0] and ".tmp" not in lines[0]
    return lines[0]


def assert_usage_error(result: Result, *words: str) -> None:
    """click's own usage error: exit 2, ``Error: ...`` naming the problem, no traceback."""
    assert "Traceback" not in result.output
    assert result.exit_code == 2, result.output
    error = [line for line in result.stderr.splitlines() if line.startswith("Error:")]
    assert len(error) == 1, result.stderr
    for word in words:
        assert word in error[0], (word, error[0])
