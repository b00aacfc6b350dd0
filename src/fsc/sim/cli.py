"""``fsc run FILE --sim soccer``: the design plays seeded episodes of MuJoCo soccer.

``fsc.cli.run`` parses the options and calls :func:`run_simulation`; everything the simulator
mode does (progress bar, per-episode summary, traces, pictures) lives here.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fsc.errors import FscError
from fsc.sim.episode import (
    CONTROL_TIMESTEP,
    DEFAULT_TIME_LIMIT,
    OPPONENTS,
    EpisodeResult,
    SoccerEpisode,
    run_episodes,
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
    explain: bool = False,
) -> list[EpisodeResult]:
    """Run the episodes, print one summary line each, write traces and pictures."""
    if sim not in SIMULATORS:
        raise FscError(f"--sim {sim!r}: unknown simulator (available: {', '.join(SIMULATORS)})")
    if machine.platform not in (None, "soccer"):
        raise FscError(f"{file}: --sim soccer plays designs for the soccer platform, and this "
                       f"one is for {machine.platform!r}")
    if opponent not in OPPONENTS:
        raise FscError(f"--opponent {opponent!r}: choose one of {', '.join(OPPONENTS)}")
    if episodes < 1:
        raise FscError(f"--episodes must be at least 1, not {episodes}")
    time_limit = DEFAULT_TIME_LIMIT if steps is None else steps * CONTROL_TIMESTEP
    per_episode = int(round(time_limit / CONTROL_TIMESTEP))

    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    console = Console(stderr=True)
    # A bar only on a screen (stderr and stdout both terminals): never in logs and pipes.
    live = progress and console.is_terminal and sys.stdout.isatty()

    def say(line: str, err: bool = False) -> None:
        if live:  # above the bar, not through it (same screen either way)
            console.print(line, markup=False, highlight=False, soft_wrap=True)
        else:
            click.echo(line, err=err)

    bar = Progress(
        TextColumn("[bold]soccer[/] {task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("steps"),
        console=console,
        disable=not live,
        transient=True,
    )

    def on_step(episode: SoccerEpisode) -> None:
        if episode.step_count % 20 == 0 or episode.done:
            index = episode.seed - seed
            bar.update(task, completed=index * per_episode + episode.step_count,
                       description=f"episode {index + 1}/{episodes} (seed {episode.seed})")

    def on_episode(result: EpisodeResult) -> None:
        say(summary_lines([result])[0])
        _write_outputs(result, result.seed - seed, episodes, trace, picture, say)

    with bar:
        task = bar.add_task(f"episode 1/{episodes} (seed {seed})", total=episodes * per_episode)
        results = run_episodes(machine, episodes=episodes, seed=seed, profile=profile,
                               opponent=opponent, time_limit=time_limit, file=file,
                               on_step=on_step, on_episode=on_episode, explain=explain)
    if episodes > 1:
        click.echo(summary_lines(results)[-1])
    return results


def _write_outputs(result: EpisodeResult, index: int, count: int, trace, picture, say) -> None:
    if trace is not None:
        from fsc.trace import write_trace

        out = numbered(trace, index, count)
        write_trace(result.records, out)
        say(f"fsc run: {len(result.records)} steps written to {out}", err=True)
    if picture is not None:
        from fsc.sim.picture import save_png

        assert result.frame is not None, "an episode's result always carries its frame"
        out = save_png(result.frame, numbered(picture, index, count))
        say(f"fsc run: picture written to {out}", err=True)
