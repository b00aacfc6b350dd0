"""Seeded team soccer: two BoxHeads a side in dm-control's MuJoCo soccer (``team_size=2``).

Every player that plays a design has a controller of its own: its own engine, its own robot
fields filled from its own observation (its own :class:`~fsc.sim.soccer.Perception`, in its own
pitch frame, so a design plays either side), its own action controllers and its own trace.
The design of ``fsc run FILE`` plays ``home1``; the options say who else plays:

* ``teammate`` (``home2``): ``same`` (FILE's design again, the default), ``still``,
  ``baseline`` (:func:`fsc.sim.soccer.baseline_policy`) or a design file;
* ``opponent`` (``away1``, ``away2``): ``still`` (the default), ``baseline``, or design files,
  comma-separated: one file plays both away players, two files one each.

A design file is opened by the front end (``fsc run`` opens it with ``fsc.app.open_design``)
and comes here as a :class:`~fsc.run.simulator.PlayerDesign`.

One control step (25 ms) is one planner step of every controller: all players observe, then
each controller makes one ``step_record()`` (``home1``, ``home2``, ``away1``, ``away2``),
then the simulator moves the world with every player's actuators. ``home1``'s engine is the
episode's :attr:`~fsc.run.simulator.Episode.engine`, built by the run session like any
simulator's; the other controllers are Python engines in the same explain mode. Deterministic
for a seed, like the one-a-side episode.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from fsc.errors import FscError
from fsc.run.simulator import (
    BuildEngine,
    Episode,
    PlayerDesign,
    SimOption,
    Simulator,
    SimulatorError,
)
from fsc.sim.episode import (
    DEFAULT_TIME_LIMIT,
    PATH_EVERY,
    SOCCER,
    _load_dm_soccer,
    make_engine,
)
from fsc.sim.frame import Frame, PathPoint, PlayerTrack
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

TEAM_SIZE = 2
POLICIES = ("still", "baseline")
"""What a player without a design does."""


@dataclass
class Player:
    """One player: what plays it, and its controller's robot, actions and trace."""

    key: str
    team: str
    policy: str
    """``design``, ``still`` or ``baseline``."""
    label: str
    design: PlayerDesign | None = None
    robot: RobotNode = field(default_factory=RobotNode)
    controls: BoxHeadControls = field(default_factory=BoxHeadControls)
    perception: Perception = field(default_factory=Perception)
    engine: Any = None
    records: list[Any] = field(default_factory=list)
    state_steps: Counter[str] = field(default_factory=Counter)
    goals: int = 0
    """Goals this player scored (it touched the ball last), own goals not counted."""
    walker: Any = None


@dataclass
class PlayerResult:
    key: str
    team: str
    label: str
    records: list[Any]
    """Its controller's StepRecord of every step (empty for a player without a design)."""
    state_steps: dict[str, int]
    goals: int


@dataclass
class TeamResult:
    """A team episode's result; ``records`` and ``state_steps`` are ``home1``'s (FILE's)."""

    seed: int
    steps: int
    goals_for: int
    goals_against: int
    first_touch: float | None
    """Seconds until a home player first touched the ball; None: never."""
    state_steps: dict[str, int]
    records: list[Any]
    players: dict[str, PlayerResult]
    frame: Frame | None = None


def _states(machine) -> list[str]:
    return [s.id for top in machine.states for s in top.walk()]


def _default_profile(design: PlayerDesign) -> PlayerDesign:
    """The soccer profile for a platform-less design (as ``fsc run --sim`` gives FILE)."""
    if design.profile is not None or design.machine.platform not in (None, "soccer"):
        return design
    from fsc.platform import load_profile

    return PlayerDesign(design.machine, load_profile("soccer"), design.file)


def _line_up(value: Any, count: int, what: str) -> list[str | PlayerDesign]:
    """An option's value as one entry per player: a policy name, or designs (one for all, or
    one each)."""
    if isinstance(value, str):
        if value in POLICIES or value == "same":
            return [value] * count
        raise SimulatorError(f"{what}={value}: a design file is opened by the front end "
                             f"(fsc run); here choose one of {', '.join(POLICIES)}")
    designs = list(value) if isinstance(value, Sequence) else [value]
    if not designs or not all(isinstance(d, PlayerDesign) for d in designs):
        raise SimulatorError(f"{what}: expected {', '.join(POLICIES)} or design files")
    if len(designs) == 1:
        return designs * count
    if len(designs) != count:
        raise SimulatorError(f"{what}: {len(designs)} designs for {count} players "
                             "(give one for all, or one each)")
    return designs


def line_up(machine, profile, file: str | None, teammate: Any, opponent: Any
            ) -> list[tuple[str, str, str | PlayerDesign]]:
    """Every player as ``(key, team, who)``: ``who`` a policy name or a design (FILE's design
    is ``home1``'s); SimulatorError for options that do not line up."""
    first = _default_profile(PlayerDesign(machine, profile, file))
    home = [first] + [first if t == "same" else t
                      for t in _line_up(teammate, TEAM_SIZE - 1, "teammate")]
    away = _line_up(opponent, TEAM_SIZE, "opponent")
    if "same" in away:
        raise SimulatorError("opponent=same: choose still, baseline or design files")
    return [(f"{team}{number}", team, who) for team, entries in (("home", home), ("away", away))
            for number, who in enumerate(entries, 1)]


class TeamEpisode(Episode):
    """One team episode, stepped by the caller (a :class:`fsc.run.session.RunSession`)."""

    def __init__(self, machine, *, profile=None, seed: int = 0, teammate: Any = "same",
                 opponent: Any = "still", time_limit: float = DEFAULT_TIME_LIMIT,
                 build_engine: BuildEngine | None = None, file: str | None = None,
                 explain: bool = False):
        players = line_up(machine, profile, file, teammate, opponent)
        soccer = _load_dm_soccer()
        self.seed = seed
        self.max_steps = int(round(time_limit / CONTROL_TIMESTEP))
        self.env = soccer.load(team_size=TEAM_SIZE, time_limit=float("inf"), random_state=seed,
                               walker_type=soccer.WalkerType.BOXHEAD, terminate_on_goal=False)
        self.task = self.env.task
        self.players = [self._player(key, team, who) for key, team, who in players]
        for player, walker in zip(self.players, self.task.players, strict=True):
            player.walker = walker.walker
        # home1 (FILE's design) gets the session's planner; the others a Python engine that
        # records like it (explain mode copied, so every trace says the same kind of thing)
        main = self.players[0]
        main.engine = (build_engine(main.robot, main.controls.actions())
                       if build_engine is not None else self._engine(main, file, explain))
        self.explain = bool(getattr(main.engine, "explain", explain))
        for player in self.players[1:]:
            if player.design is not None:
                player.engine = self._engine(player, player.design.file, self.explain)
        self.engine = main.engine
        self.timestep = self.env.reset()
        self.step_count = 0
        self.goals_for = 0
        self.goals_against = 0
        self.first_touch: float | None = None
        self.frame = self._new_frame()
        self._percepts = self._percept()  # fields filled before the first step, for viewers

    @staticmethod
    def _player(key: str, team: str, entry: str | PlayerDesign) -> Player:
        if isinstance(entry, PlayerDesign):
            design = _default_profile(entry)
            named = design.profile.name if design.profile is not None else None
            if named not in (None, "soccer"):
                raise SimulatorError(f"{design.file or design.machine.name}: {key} plays "
                                     f"soccer designs, and this one is for {named!r}")
            return Player(key, team, "design", design.machine.name, design)
        return Player(key, team, entry, entry)

    @staticmethod
    def _engine(player: Player, file: str | None, explain: bool):
        assert player.design is not None
        return make_engine(player.design.machine, profile=player.design.profile,
                           actions=player.controls.actions(), robot=player.robot, file=file,
                           explain=explain)

    def _new_frame(self) -> Frame:
        arena = self.task.arena
        upper, lower = arena.away_goal.upper, arena.away_goal.lower
        states: list[str] = []
        tracks = []
        for p in self.players:
            own = _states(p.design.machine) if p.design is not None else []
            states += [s for s in own if s not in states]
            tracks.append(PlayerTrack(p.key, p.team, p.label, own))
        home = " + ".join(p.label for p in self.players if p.team == "home")
        away = " + ".join(p.label for p in self.players if p.team == "away")
        return Frame(
            half_length=float(arena.size[0]), half_width=float(arena.size[1]),
            field_x=float(arena.field.upper[0]), field_y=float(arena.field.upper[1]),
            goal_half_width=float(upper[1]), goal_depth=float(upper[0] - lower[0]),
            states=states, title=f"{home} vs {away} · seed {self.seed}", players=tracks)

    # --- stepping -----------------------------------------------------------------------------

    @property
    def time(self) -> float:
        return self.step_count * CONTROL_TIMESTEP

    @property
    def done(self) -> bool:
        return self.step_count >= self.max_steps or self.timestep.last()

    def _pose(self, player: Player, *, flip: bool):
        body = self.env.physics.bind(player.walker.root_body)
        return pose_of(body.xpos, body.xmat, flip=flip)

    def _percept(self) -> list[Any]:
        percepts = []
        for player, obs in zip(self.players, self.timestep.observation, strict=True):
            pose = self._pose(player, flip=player.team == "away")
            percept = player.perception.update(obs, pose, self.time)
            fields_to_robot(percept.fields, player.robot)
            percepts.append(percept)
        return percepts

    def step(self):
        """One planner step of every controller; returns ``home1``'s StepRecord."""
        if self.done:
            raise FscError("the episode is over")
        self.players[0].engine = self.engine  # rebuilt by the session after an edit
        percepts = self._percept()
        actions = []
        for player, percept in zip(self.players, percepts, strict=True):
            player.controls.begin_step(percept, self.time)
            if player.policy == "design":
                record = player.engine.step_record()
                player.records.append(record)
                player.state_steps[record.state] += 1
            elif player.policy == "baseline":
                baseline_policy(player.controls)
            else:
                player.controls.command = Command()
            actions.append(player.controls.command.as_action())
        self.timestep = self.env.step(actions)
        self.step_count += 1
        self._after_step()
        return self.players[0].records[-1]

    def _after_step(self) -> None:
        reward = self.timestep.reward
        ball = self.task.ball
        if reward is not None and float(reward[0]) != 0.0:
            home_scored = float(reward[0]) > 0
            if home_scored:
                self.goals_for += 1
            else:
                self.goals_against += 1
            scorer = self._player_of(ball.last_hit)
            if scorer is not None and (scorer.team == "home") == home_scored:
                scorer.goals += 1
        if self.first_touch is None and ball.hit:
            toucher = self._player_of(ball.last_hit)
            if toucher is not None and toucher.team == "home":
                self.first_touch = self.time
        if self.step_count % PATH_EVERY == 1 or self.done:
            self._sample()
        # the score, time and states the legend shows are the step's own (cheap); positions
        # are sampled
        f = self.frame
        for player, track in zip(self.players, f.players, strict=True):
            if player.records:
                track.state = player.records[-1].state
        f.state = f.players[0].state
        f.time = self.time
        f.goals_for, f.goals_against = self.goals_for, self.goals_against

    def _player_of(self, task_player) -> Player | None:
        for player, candidate in zip(self.players, self.task.players, strict=True):
            if candidate is task_player:
                return player
        return None

    def _sample(self) -> None:
        f = self.frame
        for player, track in zip(self.players, f.players, strict=True):
            body = self.env.physics.bind(player.walker.root_body)
            state = player.records[-1].state if player.records else None
            track.path.append(PathPoint(float(body.xpos[0]), float(body.xpos[1]), state))
            track.theta = pose_of(body.xpos, body.xmat, flip=False).theta
        pos = self.env.physics.bind(self.task.ball.root_body).xpos
        f.ball_path.append(PathPoint(float(pos[0]), float(pos[1])))

    def controllers(self) -> dict[str, Any]:
        """Each player's controller that plays a design, by key (``home1`` first)."""
        return {p.key: p.engine for p in self.players if p.engine is not None}

    def describe(self) -> str:
        # one short line beside the run controls: each player's state is in the legend
        return (f"seed {self.seed}: t = {self.time:.1f} s, goals {self.goals_for}:"
                f"{self.goals_against}")

    def close(self) -> None:
        close = getattr(self.env, "close", None)
        if close is not None:
            close()

    def result(self) -> TeamResult:
        players = {p.key: PlayerResult(p.key, p.team, p.label, list(p.records),
                                       dict(p.state_steps), p.goals) for p in self.players}
        main = self.players[0]
        return TeamResult(seed=self.seed, steps=self.step_count, goals_for=self.goals_for,
                          goals_against=self.goals_against, first_touch=self.first_touch,
                          state_steps=dict(main.state_steps), records=list(main.records),
                          players=players, frame=self.frame)


def summary_lines(results: Sequence[TeamResult]) -> list[str]:
    """Per episode: the score, who scored, and each controller's steps per state."""
    lines = []
    for r in results:
        touch = f"{r.first_touch:.2f} s" if r.first_touch is not None else "never"
        scorers = ", ".join(f"{p.key} {p.goals}" for p in r.players.values() if p.goals)
        lines.append(f"episode seed {r.seed}: goals {r.goals_for}:{r.goals_against}"
                     + (f" ({scorers})" if scorers else "")
                     + f", first home touch {touch}")
        for p in r.players.values():
            if p.records:
                states = ", ".join(f"{name} {n}" for name, n in p.state_steps.items())
                lines.append(f"  {p.key} {p.label}: {states}")
    total_for = sum(r.goals_for for r in results)
    total_against = sum(r.goals_against for r in results)
    lines.append(f"total over {len(results)} episode(s): goals {total_for}:{total_against}")
    return lines


class SoccerTeamSimulator(Simulator):
    """dm-control's MuJoCo soccer, two BoxHeads a side; see the module docstring."""

    name = "soccer2"
    title = "Soccer simulator, 2 a side"
    options = (
        SimOption("teammate", "same", "home2: same (FILE's design), still, baseline, or a "
                  "design file", choices=("same", *POLICIES), designs=True),
        SimOption("opponent", "still", "away1 and away2: still, baseline, or design files "
                  "(one for both, or one each, comma-separated)", choices=POLICIES,
                  designs=True),
    )
    platforms = SOCCER.platforms
    draws = SOCCER.draws
    steps_per_second = SOCCER.steps_per_second
    default_steps = SOCCER.default_steps
    players = tuple(f"{team}{n}" for team in ("home", "away") for n in range(1, TEAM_SIZE + 1))

    def make_episode(self, machine, profile, *, seed: int, steps: int | None,
                     build_engine: BuildEngine, options: Mapping[str, Any]) -> TeamEpisode:
        return TeamEpisode(machine, profile=profile, seed=seed,
                           teammate=options.get("teammate", "same"),
                           opponent=options.get("opponent", "still"),
                           time_limit=(steps or self.default_steps) * CONTROL_TIMESTEP,
                           build_engine=build_engine)

    def summary(self, results) -> list[str]:
        return summary_lines(list(results))

    def player_designs(self, machine, profile, file, options) -> dict[str, PlayerDesign]:
        values = self.option_values(options)
        return {key: _default_profile(who) for key, _, who in
                line_up(machine, profile, file, values["teammate"], values["opponent"])
                if isinstance(who, PlayerDesign)}

    def player_traces(self, result: TeamResult) -> dict[str, list[Any]]:
        return {key: p.records for key, p in result.players.items() if p.records}

    def save_picture(self, result, path):
        return SOCCER.save_picture(result, path)  # the same pitch, drawn the same way


SOCCER_TEAM = SoccerTeamSimulator()
"""The two-a-side soccer simulator, as :data:`fsc.run.simulator.BUILTIN` names it."""
