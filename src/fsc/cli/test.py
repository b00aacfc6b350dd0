"""``fsc test DESIGN [TEST.jsonl ...]``: replay saved runs as regression tests.

Without TEST files, the design's tests are found by convention in ``NAME.tests/`` beside it
(``striker.fsc`` -> ``striker.tests/*.jsonl``). Each test's inputs are replayed on the
design; the first step whose state, active chain, actions, arguments or transition differ is
reported, with ``--explain`` the steps around it (conditions checked, inputs, what was
recorded). ``--junit OUT.xml`` writes the outcomes for CI.

Exit status: 0 every test passed; 1 a test failed or was refused (recorded on another design
or version, or without inputs), or the design has errors; 2 unusable input (an unreadable
design or test file, no tests found).
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fsc.cli.common import (
    CONTEXT_SETTINGS,
    EXIT_ERRORS,
    EXIT_UNUSABLE,
    check_output_file,
    fail,
    write_file,
)
from fsc.errors import DesignLoadError

EPILOG = """\b
Examples:
  fsc test striker.fsc
  fsc test striker.fsc striker.tests/kick.jsonl --explain
  fsc test striker.fsc --junit test-results.xml

\b
Save a test with: fsc run striker.fsc --inputs in.jsonl --save-test striker.tests/NAME.jsonl
(or --sim soccer --save-test ..., or Save as test in the designer's Run panel).
Exit status: 0 all passed, 1 a test failed or was refused (or the design has
errors), 2 unusable input or no tests."""


@click.command("test", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("design", type=click.Path(dir_okay=False))
@click.argument("tests", nargs=-1, type=click.Path(dir_okay=False))
@click.option("--explain", is_flag=True,
              help="Show the steps around the first difference: conditions, inputs, recorded.")
@click.option("--context", type=click.IntRange(min=0), default=3, show_default=True,
              metavar="N", help="--explain: steps shown before and after the difference.")
@click.option("--junit", "junit_path", type=click.Path(dir_okay=False), metavar="OUT.xml",
              help="Write JUnit XML for CI.")
def command(design: str, tests: tuple[str, ...], explain: bool, context: int,
            junit_path: str | None) -> None:
    """Replay saved runs (tests) on DESIGN and report the first step that differs."""
    from fsc.app.design import open_design
    from fsc.regression import (
        FAILED,
        PASSED,
        REFUSED,
        TestFileError,
        find_tests,
        folder_of_tests,
        junit_xml,
        read_test,
        replay,
    )

    check_output_file(junit_path, "--junit", "test")
    try:
        opened = open_design(design)
    except DesignLoadError as exc:
        where = ":".join(str(p) for p in (exc.file or design, exc.line, exc.column) if p)
        click.echo(f"{where}: error: {exc.message}", err=True)
        sys.exit(EXIT_UNUSABLE)
    for d in opened.diagnostics:
        click.echo(d.format(), err=True)
    if not opened.ok:
        sys.exit(EXIT_ERRORS)
    paths = [Path(t) for t in tests] or find_tests(design)
    if not paths:
        fail("test", f"no tests for {design}: none given and no {folder_of_tests(design)}/"
             "*.jsonl (save one with fsc run --save-test)")
    try:
        recorded = [read_test(p) for p in paths]
    except TestFileError as exc:
        fail("test", str(exc))
    outcomes = []
    for test in recorded:
        outcome = replay(test, opened.machine, opened.profile, file=design, after=context)
        outcomes.append(outcome)
        word = {PASSED: "PASS", FAILED: "FAIL", REFUSED: "REFUSED"}[outcome.status]
        click.echo(f"{word} {test.path}: {outcome.message()}")
        if explain and outcome.status == FAILED:
            for line in outcome.explain_lines(context):
                click.echo(f"    {line}")
    counts = {s: sum(o.status == s for o in outcomes) for s in (PASSED, FAILED, REFUSED)}
    summary = f"{counts[PASSED]} passed, {counts[FAILED]} failed"
    if counts[REFUSED]:
        summary += f", {counts[REFUSED]} refused"
    click.echo(summary)
    if junit_path is not None:
        write_file(junit_path, junit_xml([(design, outcomes)]), "test")
    sys.exit(0 if counts[PASSED] == len(outcomes) else EXIT_ERRORS)
