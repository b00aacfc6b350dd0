"""``fsc eval A.fsc [B.fsc ...] --sim soccer``: play designs on the same seeds, compare them.

Every design plays every seed against every opponent: in parallel processes here (``--jobs``,
default all cores) or on a Dask cluster (``--cluster tcp://HOST:PORT``). Each episode's
outcome is kept in a SQLite file (``--db``, keyed by design hash, seed, opponent and length),
so a rerun skips what is done and an interrupted run resumes. The report (the first design is
the baseline): goals for and against, win/draw/loss, first ball touch, time per state, and the
paired difference of each other design with a bootstrap 95 % interval and a signed-rank test,
in words. ``--format json|csv`` for scripts, ``--html OUT.html`` with plots for people.
"""

from __future__ import annotations

import os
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
from fsc.errors import DesignLoadError, FscError

EPILOG = """\b
Examples:
  fsc eval striker.fsc striker_better.fsc --sim soccer --episodes 100
  fsc eval striker.fsc --sim soccer --seeds 0-19 --opponent still --opponent baseline
  fsc eval a.fsc b.fsc --sim soccer --seeds 0-199 --jobs 2 --html report.html
  fsc eval a.fsc b.fsc --sim soccer --episodes 500 --cluster tcp://10.0.0.5:8786

\b
A cluster: `dask scheduler` on one machine, `dask worker tcp://HOST:8786` on
each of the others (fsc installed with its [eval] and [soccer] extras).
Exit status: 0 done, 1 a design has errors or an episode failed (what finished
is stored: run again to resume), 2 unusable input, 130 interrupted."""


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@click.command("eval", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("designs", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--sim", default="soccer", show_default=True, help="The simulator to play on.")
@click.option("--episodes", type=click.IntRange(min=1), metavar="N",
              help="Episodes per design and opponent: the first N seeds of --seeds "
                   "(default: all of them).")
@click.option("--seeds", "seeds_text", default=None, metavar="RANGE",
              help="Seeds: 0-99, 7 or 1,4,9-12 (default: 0 to N-1, N from --episodes or 10).")
@click.option("--opponent", "opponents", multiple=True, metavar="NAME",
              help="An opponent (repeatable; the simulator's choices, default its first).")
@click.option("--steps", type=click.IntRange(min=1), metavar="N",
              help="Planner steps per episode (default: the simulator's, 1800 = 45 s).")
@click.option("--jobs", type=click.IntRange(min=1), metavar="J",
              help="Worker processes on this machine (default: all cores).")
@click.option("--cluster", metavar="ADDRESS",
              help="Play on the Dask cluster whose scheduler is at ADDRESS instead.")
@click.option("--db", "db_path", default="fsc-eval.sqlite", show_default=True,
              type=click.Path(dir_okay=False), help="The results file (created if missing).")
@click.option("--format", "fmt", type=click.Choice(["text", "json", "csv"]), default="text",
              show_default=True, help="Tables and sentences, one JSON object, or CSV rows.")
@click.option("--html", "html_path", type=click.Path(dir_okay=False), metavar="OUT.html",
              help="Also write an HTML report with plots.")
def command(designs: tuple[str, ...], sim: str, episodes: int | None, seeds_text: str | None,
            opponents: tuple[str, ...], steps: int | None, jobs: int | None,
            cluster: str | None, db_path: str, fmt: str, html_path: str | None) -> None:
    """Play designs on the same seeds and compare them, with confidence intervals."""
    from fsc.evaluate import EvaluationError, ResultStore, evaluate, parse_seeds
    from fsc.run.simulator import SimulatorError, get_simulator

    check_output_file(html_path, "--html", "eval")
    check_output_file(db_path, "--db", "eval")
    try:
        simulator = get_simulator(sim)
        option = next((o for o in simulator.options if o.name == "opponent"), None)
        if option is None:
            fail("eval", f"the {sim} simulator has no opponents to play against")
        chosen = list(opponents) or [option.default]
        for name in chosen:
            option.parse(name)
        seeds = parse_seeds(seeds_text) if seeds_text else list(range(episodes or 10))
    except (SimulatorError, EvaluationError) as exc:
        fail("eval", str(exc))
    if episodes is not None:
        if episodes > len(seeds):
            fail("eval", f"--episodes {episodes}: --seeds {seeds_text} has only {len(seeds)}")
        seeds = seeds[:episodes]
    length = steps or simulator.default_steps
    contenders = [_contender(path, simulator) for path in designs]
    _name_apart(contenders)

    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    console = Console(stderr=True)
    bar = Progress(TextColumn("[bold]fsc eval[/]"), BarColumn(), MofNCompleteColumn(),
                   TextColumn("episodes"), TimeElapsedColumn(), TextColumn("left"),
                   TimeRemainingColumn(), console=console, disable=not console.is_terminal)
    task = bar.add_task("episodes", total=None)

    def on_start(stored: int, to_play: int) -> None:
        if stored:
            click.echo(f"fsc eval: {stored} episode(s) already in {db_path}; playing "
                       f"{to_play}", err=True)
        bar.update(task, total=to_play)

    try:
        with ResultStore(db_path) as store, bar:
            report = evaluate(contenders, seeds, chosen, steps=length, sim=sim, store=store,
                              jobs=jobs or _cores(), cluster=cluster, on_start=on_start,
                              on_outcome=lambda _: bar.advance(task))
    except EvaluationError as exc:
        fail("eval", str(exc), EXIT_ERRORS)
    except FscError as exc:  # an episode that failed (a step error, a simulator error)
        fail("eval", f"{exc} (the episodes that finished are stored in {db_path})",
             EXIT_ERRORS)
    if fmt == "json":
        import json

        click.echo(json.dumps(report.to_json_dict(), indent=2))
    elif fmt == "csv":
        click.echo(report.csv_text(), nl=False)
    else:
        click.echo(report.text(), nl=False)
    if html_path is not None:
        from fsc.evaluate.html import html_report

        write_file(html_path, html_report(report), "eval")
        click.echo(f"fsc eval: report written to {html_path}", err=True)


def _contender(path: str, simulator):
    from fsc.app.design import open_design
    from fsc.evaluate import Contender

    try:
        opened = open_design(path)
    except DesignLoadError as exc:
        where = ":".join(str(p) for p in (exc.file or path, exc.line, exc.column) if p)
        click.echo(f"{where}: error: {exc.message}", err=True)
        sys.exit(EXIT_UNUSABLE)
    for d in opened.refusal():
        click.echo(d.format(), err=True)
    if not opened.ok:
        sys.exit(EXIT_ERRORS)
    profile = opened.profile if opened.profile is not None else simulator.default_profile()
    try:
        simulator.check_design(opened.machine, profile)
    except FscError as exc:
        fail("eval", f"{path}: {exc}")
    return Contender(opened.machine.name or Path(path).stem, path, opened.machine, profile)


def _name_apart(contenders) -> None:
    """Two designs with one name are told apart by their file names."""
    names = [c.name for c in contenders]
    for c in contenders:
        if names.count(c.name) > 1:
            c.name = f"{c.name} ({c.path})"
