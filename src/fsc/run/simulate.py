"""Playing seeded episodes of a simulator: the loop ``fsc run --sim`` and evaluation scripts
share. Each episode is a :class:`~fsc.run.session.RunSession` over a
:class:`~fsc.run.sources.SimulatorSource`, so it steps exactly as the designer's Run panel does.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from fsc.errors import FscError
from fsc.run.session import RunBlocked, RunSession
from fsc.run.simulator import Episode, Simulator, get_simulator
from fsc.run.sources import SimulatorSource

__all__ = ["play"]


def play(simulator: Simulator | str, machine, profile=None, *, episodes: int = 1,
         seed: int = 0, steps: int | None = None, options: Mapping[str, Any] | None = None,
         explain: bool = False, file: str | None = None,
         on_step: Callable[[Episode], None] | None = None,
         on_episode: Callable[[Any], None] | None = None,
         planner: Callable[..., Any] | None = None) -> list[Any]:
    """Episodes with seeds ``seed``, ``seed + 1``, ...: each one's ``result()``.

    ``on_step(episode)`` is called after each step, ``on_episode(result)`` after each episode.
    The error that stops an episode is raised as it is (an EngineLoadError for a design that
    cannot run, a StepError for a failing step, a SimulatorError for a missing simulator)."""
    sim = get_simulator(simulator) if isinstance(simulator, str) else simulator
    if episodes < 1:
        raise FscError(f"episodes must be at least 1, not {episodes}")
    values = sim.option_values(options)
    results = []
    for index in range(episodes):
        source = SimulatorSource(sim, seed=seed + index, steps=steps, **values)
        try:
            session = RunSession(machine, profile, source, file=file, explain=explain,
                                 planner=planner)
            episode = source.episode
            assert episode is not None, "an opened simulator source holds its episode"
            while session.step().record is not None:
                if on_step is not None:
                    on_step(episode)
            results.append(episode.result())
        except RunBlocked as blocked:
            cause = blocked.__cause__
            raise cause if isinstance(cause, Exception) else blocked from None
        finally:
            source.close()
        if on_episode is not None:
            on_episode(results[-1])
    return results
