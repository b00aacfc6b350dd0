"""``fsc run FILE --sim soccer``: the design plays seeded episodes of MuJoCo soccer.

``fsc.cli.run`` parses the options and calls :func:`run_simulation`; everything the simulator
mode does (progress bar, per-episode summary, traces, pictures) lives here.
"""

from __future__ import annotations

from pathlib import Path

import click

from fsc.errors import FscError
from fsc.sim.episode import (
    CONTROL_TIMESTEP,
    DEFAULT_TIME_LIMIT,
    OPPONENTS,
    EpisodeResult,
    SoccerEpisode,
    summary_lines,
)

SIMULATORS = ("soccer",)


def numbered(path: str, index: int, count: int) -> Path:
    """``path`` itself for a single episode; ``OUT-2.jsonl`` etc. for the others of many
    (the first episode keeps the name given, so a script that reads it finds it)."""
    p = Path(path)
    if count == 1 or index == 0:
        return p
    return p.with_name(f"{p.stem}-{index + 1}{p.suffix}")


def run_simulation(
    machine,
    profile,
    *,
    file: str,
    sim: str = "soccer",
    episodes: int = 1,
    seed: int = 0,
    opponent: str = "still",
    steps: int | None = None,
    trace: str | None = None,
    picture: str | None = None,
    progress: bool = True,
) -> list[EpisodeResult]:
    """Run the episodes, print one summary line each, write traces and pictures."""
    if sim not in SIMULATORS:
        raise FscError(f"--sim {sim!r}: unknown simulator (available: {', '.join(SIMULATORS)})")
    if opponent not in OPPONENTS:
        raise FscError(f"--opponent {opponent!r}: choose one of {', '.join(OPPONENTS)}")
    if episodes < 1:
        raise FscError(f"--episodes must be at least 1, not {episodes}")
    time_limit = DEFAULT_TIME_LIMIT if steps is None else steps * CONTROL_TIMESTEP
    per_episode = int(round(time_limit / CONTROL_TIMESTEP))
    results: list[EpisodeResult] = []

    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    console = Console(stderr=True)
    bar = Progress(
        TextColumn("[bold]soccer[/] {task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("steps"),
        console=console,
        disable=not progress,
        transient=True,
    )
    with bar:
        task = bar.add_task("", total=episodes * per_episode)
        for i in range(episodes):
            episode = SoccerEpisode(
                machine,
                profile=profile,
                seed=seed + i,
                opponent=opponent,
                time_limit=time_limit,
                file=file,
            )
            bar.update(task, description=f"episode {i + 1}/{episodes} (seed {seed + i})")
            while not episode.done:
                episode.step()
                if episode.step_count % 20 == 0:
                    bar.update(task, completed=i * per_episode + episode.step_count)
            result = episode.result()
            results.append(result)
            bar.update(task, completed=(i + 1) * per_episode)
            click.echo(summary_lines([result])[0])
            _write_outputs(result, i, episodes, trace, picture)
    if episodes > 1:
        click.echo(summary_lines(results)[-1])
    return results


def _write_outputs(result: EpisodeResult, index: int, count: int, trace, picture) -> None:
    if trace is not None:
        from fsc.trace import write_trace

        out = numbered(trace, index, count)
        write_trace(result.records, out)
        click.echo(f"fsc run: {len(result.records)} steps written to {out}", err=True)
    if picture is not None:
        from fsc.sim.picture import save_png

        out = save_png(result.frame, numbered(picture, index, count))
        click.echo(f"fsc run: picture written to {out}", err=True)
