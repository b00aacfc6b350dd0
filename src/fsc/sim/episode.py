"""Seeded soccer episodes: a design plays the home BoxHead in dm-control's MuJoCo soccer.

One control step (25 ms of simulated time) is one planner step: observe → fill the robot
fields → ``engine.step_record()`` (the active state's actions set the actuators, then the
transitions are checked) → send the actuators to the simulator. The opponent either stands
still or runs :func:`fsc.sim.soccer.baseline_policy`. The game goes on after a goal (the ball
and the players are placed anew), so an episode can end 3:1.

Deterministic for a seed: the same design, seed and options give the same trace, goals and
paths (MuJoCo is deterministic on one machine and dm-control draws everything from the seed).

dm-control is imported when an episode is built, with a clear error when the ``soccer`` extra
is missing.
"""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from fsc.errors import FscError
from fsc.run.simulator import BuildEngine, Episode, SimOption, Simulator, SimulatorError
from fsc.sim.frame import Frame, PathPoint
from fsc.sim.soccer import (
    CONTROL_TIMESTEP,
    BoxHeadControls,
    Command,
    Perception,
    RobotNode,
    baseline_policy,
    fields_to_robot,
    pose_of,
)

OPPONENTS = ("still", "baseline")
DEFAULT_TIME_LIMIT = 45.0
"""Seconds of simulated time per episode (dm-control's own default): 1800 planner steps."""
PATH_EVERY = 4
"""Keep one path point every this many control steps (10 a second) for the pictures."""


class SimulatorUnavailable(SimulatorError):
    """The ``soccer`` extra (dm-control, MuJoCo) is not installed."""


def _load_dm_soccer():
    os.environ.setdefault("MUJOCO_GL", "disable")  # no rendering: works without a display
    try:
        from dm_control.locomotion import soccer
    except ImportError as exc:
        raise SimulatorUnavailable(
            f"the soccer simulator needs dm-control and MuJoCo ({exc}); "
            "install them with: pip install 'fsc-designer[soccer]'"
        ) from exc
    return soccer


@dataclass
class EpisodeResult:
    seed: int
    steps: int
    goals_for: int
    goals_against: int
    first_touch: float | None
    """Seconds of simulated time until the home robot first touched the ball; None: never."""
    state_steps: dict[str, int]
    """Planner steps spent in each (leaf) state, in the order the states were first entered."""
    records: list[Any] = field(default_factory=list)
    """The engine's ``StepRecord`` of every step (SPEC section 7 trace lines)."""
    frame: Frame | None = None


def make_engine(machine, *, profile, actions, robot, file=None, explain=False):
    """The default planner: the Python engine."""
    from fsc.engine import Engine

    return Engine(machine, profile=profile, actions=actions, robot=robot, file=file,
                  explain=explain)


def default_profile():
    from fsc.platform import load_profile

    return load_profile("soccer")


class SoccerEpisode(Episode):
    """One episode, stepped by the caller (a :class:`fsc.run.session.RunSession`).

    ``machine`` is a :class:`fsc.model.Machine` or ``None`` for a robot that does nothing
    (the do-nothing baseline). ``engine_factory(machine, profile=, actions=, robot=, file=,
    explain=)`` builds the planner; the default is :class:`fsc.engine.Engine`.
    """

    def __init__(
        self,
        machine,
        *,
        profile=None,
        seed: int = 0,
        opponent: str = "still",
        time_limit: float = DEFAULT_TIME_LIMIT,
        engine_factory: Callable[..., Any] | None = None,
        file: str | None = None,
        explain: bool = False,
    ):
        if opponent not in OPPONENTS:
            raise FscError(f"unknown opponent {opponent!r}: choose one of {', '.join(OPPONENTS)}")
        soccer = _load_dm_soccer()
        self.seed = seed
        self.opponent = opponent
        self.max_steps = int(round(time_limit / CONTROL_TIMESTEP))
        # The episode's length is counted here in steps: dm-control's own limit adds up float
        # seconds and can give one step more.
        self.env = soccer.load(
            team_size=1,
            time_limit=float("inf"),
            random_state=seed,
            walker_type=soccer.WalkerType.BOXHEAD,
            terminate_on_goal=False,
        )
        self.task = self.env.task
        self._home, self._away = (p.walker for p in self.task.players)
        self.robot = RobotNode()
        self.controls = BoxHeadControls()
        self.perception = Perception()
        self.opp_controls = BoxHeadControls()
        self.opp_perception = Perception()
        self.engine = None
        if machine is not None:
            if profile is None and machine.platform == "soccer":
                profile = default_profile()
            factory = engine_factory or make_engine
            self.engine = factory(
                machine,
                profile=profile,
                actions=self.controls.actions(),
                robot=self.robot,
                file=file,
                explain=explain,
            )
        self.timestep = self.env.reset()
        self.step_count = 0
        self.goals_for = 0
        self.goals_against = 0
        self.first_touch: float | None = None
        self.records: list[Any] = []
        self.state_steps: Counter[str] = Counter()
        self.frame = self._new_frame(machine)
        self._percept()  # the robot's fields are filled before the first step, for viewers

    # --- geometry -----------------------------------------------------------------------------

    def _new_frame(self, machine) -> Frame:
        arena = self.task.arena
        size = arena.size
        upper = arena.away_goal.upper
        lower = arena.away_goal.lower
        states = [s.id for top in machine.states for s in top.walk()] if machine else []
        return Frame(
            half_length=float(size[0]),
            half_width=float(size[1]),
            field_x=float(arena.field.upper[0]),
            field_y=float(arena.field.upper[1]),
            goal_half_width=float(upper[1]),
            goal_depth=float(upper[0] - lower[0]),
            states=states,
            title=f"{machine.name if machine else 'do nothing'} · seed {self.seed}",
        )

    def _world(self, walker):
        body = self.env.physics.bind(walker.root_body)
        return body.xpos, body.xmat

    def ball_position(self) -> tuple[float, float]:
        pos = self.env.physics.bind(self.task.ball.root_body).xpos
        return float(pos[0]), float(pos[1])

    # --- stepping -----------------------------------------------------------------------------

    @property
    def time(self) -> float:
        return self.step_count * CONTROL_TIMESTEP

    @property
    def done(self) -> bool:
        return self.step_count >= self.max_steps or self.timestep.last()

    def _percept(self):
        obs_home, obs_away = self.timestep.observation
        xpos, xmat = self._world(self._home)
        home = self.perception.update(obs_home, pose_of(xpos, xmat, flip=False), self.time)
        fields_to_robot(home.fields, self.robot)
        xpos, xmat = self._world(self._away)
        away = self.opp_perception.update(obs_away, pose_of(xpos, xmat, flip=True), self.time)
        return home, away

    def step(self):
        """One planner step; returns the engine's StepRecord (None without a design)."""
        if self.done:
            raise FscError("the episode is over")
        home, away = self._percept()
        self.controls.begin_step(home, self.time)
        record = None
        if self.engine is not None:
            record = self.engine.step_record()
            self.records.append(record)
            self.state_steps[record.state] += 1
        else:
            self.controls.command = Command()
        home_action = self.controls.command.as_action()
        if self.opponent == "baseline":
            self.opp_controls.begin_step(away, self.time)
            baseline_policy(self.opp_controls)
            away_action = self.opp_controls.command.as_action()
        else:
            away_action = Command().as_action()
        self.timestep = self.env.step([home_action, away_action])
        self.step_count += 1
        self._after_step(record)
        return record

    def _after_step(self, record) -> None:
        reward = self.timestep.reward
        if reward is not None:
            home_reward = float(reward[0])
            if home_reward > 0:
                self.goals_for += 1
            elif home_reward < 0:
                self.goals_against += 1
        ball = self.task.ball
        if self.first_touch is None and ball.hit and ball.last_hit is self.task.players[0]:
            self.first_touch = self.time
        if self.step_count % PATH_EVERY == 1 or self.done:
            self._sample(record.state if record is not None else None)

    def _sample(self, state: str | None) -> None:
        f = self.frame
        hx, hm = self._world(self._home)
        ax, am = self._world(self._away)
        f.robot_path.append(PathPoint(float(hx[0]), float(hx[1]), state))
        f.ball_path.append(PathPoint(*self.ball_position()))
        f.opponent_path.append(PathPoint(float(ax[0]), float(ax[1])))
        f.robot_theta = pose_of(hx, hm, flip=False).theta
        f.opponent_theta = pose_of(ax, am, flip=False).theta
        f.state = state
        f.time = self.time
        f.goals_for, f.goals_against = self.goals_for, self.goals_against

    def describe(self) -> str:
        return (f"seed {self.seed}: t = {self.time:.1f} s, "
                f"goals {self.goals_for}:{self.goals_against}")

    def close(self) -> None:
        close = getattr(self.env, "close", None)
        if close is not None:
            close()

    def run(self, on_step: Callable[[SoccerEpisode], None] | None = None) -> EpisodeResult:
        """Play the do-nothing baseline to the end. An episode with a design is stepped by a
        :class:`fsc.run.session.RunSession` (:func:`fsc.run.simulate.play`), the one loop
        that steps a design."""
        if self.engine is not None:
            raise FscError("an episode with a design is played by fsc.run.simulate.play")
        while not self.done:
            self.step()
            if on_step is not None:
                on_step(self)
        return self.result()

    def result(self) -> EpisodeResult:
        return EpisodeResult(
            seed=self.seed,
            steps=self.step_count,
            goals_for=self.goals_for,
            goals_against=self.goals_against,
            first_touch=self.first_touch,
            state_steps=dict(self.state_steps),
            records=list(self.records),
            frame=self.frame,
        )


def run_episodes(
    machine,
    *,
    episodes: int = 1,
    seed: int = 0,
    profile=None,
    opponent: str = "still",
    time_limit: float = DEFAULT_TIME_LIMIT,
    on_step: Callable[[SoccerEpisode], None] | None = None,
    file: str | None = None,
    on_episode: Callable[[EpisodeResult], None] | None = None,
    explain: bool = False,
) -> list[EpisodeResult]:
    """Episodes with seeds ``seed``, ``seed + 1``, ... (:func:`fsc.run.simulate.play` on the
    soccer simulator); ``on_step(episode)`` is called after each step, ``on_episode(result)``
    after each episode."""
    from fsc.run.simulate import play

    if machine is None:  # the do-nothing baseline: no design, no session
        results = []
        for i in range(episodes):
            episode = SoccerEpisode(None, seed=seed + i, opponent=opponent,
                                    time_limit=time_limit)
            results.append(episode.run(on_step))
            if on_episode is not None:
                on_episode(results[-1])
        return results
    if profile is None and machine.platform in (None, "soccer"):
        profile = default_profile()
    return play(SOCCER, machine, profile, episodes=episodes, seed=seed,
                steps=int(round(time_limit / CONTROL_TIMESTEP)),
                options={"opponent": opponent}, explain=explain, file=file,
                on_step=on_step,  # type: ignore[arg-type]
                on_episode=on_episode)


def summary_lines(results: list[EpisodeResult]) -> list[str]:
    """Per-episode summary: goals for and against, first touch, steps in each state."""
    lines = []
    for r in results:
        touch = f"{r.first_touch:.2f} s" if r.first_touch is not None else "never"
        states = ", ".join(f"{name} {n}" for name, n in r.state_steps.items()) or "none"
        lines.append(
            f"episode seed {r.seed}: goals {r.goals_for}:{r.goals_against}, "
            f"first ball touch {touch}, steps per state: {states}"
        )
    total_for = sum(r.goals_for for r in results)
    total_against = sum(r.goals_against for r in results)
    lines.append(f"total over {len(results)} episode(s): goals {total_for}:{total_against}")
    return lines


class SoccerSimulator(Simulator):
    """dm-control's MuJoCo soccer: the design plays the home BoxHead (one a side)."""

    name = "soccer"
    title = "Soccer simulator"
    options = (SimOption("opponent", "still", "the opponent stands still or plays a baseline",
                         choices=OPPONENTS),)
    platforms = ("soccer",)
    draws = "pitch"
    steps_per_second = 1 / CONTROL_TIMESTEP
    default_steps = int(round(DEFAULT_TIME_LIMIT / CONTROL_TIMESTEP))

    def make_episode(self, machine, profile, *, seed: int, steps: int | None,
                     build_engine: BuildEngine, options) -> SoccerEpisode:
        def factory(machine, *, robot, actions, **_):
            return build_engine(robot, actions)

        return SoccerEpisode(machine, profile=profile, seed=seed,
                             opponent=options.get("opponent", "still"),
                             time_limit=(steps or self.default_steps) * CONTROL_TIMESTEP,
                             engine_factory=factory)

    def summary(self, results) -> list[str]:
        return summary_lines(list(results))

    def save_picture(self, result, path):
        from fsc.sim.picture import save_png

        assert result.frame is not None, "an episode's result always carries its frame"
        return save_png(result.frame, path)


SOCCER = SoccerSimulator()
"""The soccer simulator, as :data:`fsc.run.simulator.BUILTIN` names it."""
