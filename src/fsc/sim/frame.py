"""What a top-down view of a soccer episode shows, as plain data (no Qt, no MuJoCo).

The episode runner fills a :class:`Frame` as it goes; :mod:`fsc.sim.picture` paints one into a
PNG and ``fsc.designer.sim_view`` onto a widget. Coordinates are the world's, in metres: the
home player (the design) attacks the goal at +x.

A team episode (several players a side) lists every player in :attr:`Frame.players`, each
with its own path coloured by its own controller's state; the single-player fields
(``robot_path``, ``opponent_path``) are then left empty.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class PathPoint:
    x: float
    y: float
    state: str | None = None
    """The design's active state at this point (home robot only)."""


@dataclass
class PlayerTrack:
    """One player of a team episode as the picture shows it."""

    key: str
    """Short and unique: ``home1``, ``away2``."""
    team: str
    """``home`` (attacks +x) or ``away``."""
    label: str
    """Who plays it: the design's name, or ``still`` / ``baseline``."""
    states: list[str] = field(default_factory=list)
    """Its design's states (empty for a player without a design)."""
    path: list[PathPoint] = field(default_factory=list)
    theta: float = 0.0
    state: str | None = None
    """Its controller's active state at the last point."""

    @property
    def number(self) -> str:
        """The shirt number: the key's digits (``home2`` -> ``2``)."""
        return "".join(c for c in self.key if c.isdigit())

    def copy(self) -> PlayerTrack:
        return PlayerTrack(**{**vars(self), "states": list(self.states),
                              "path": list(self.path)})


@dataclass
class Frame:
    half_length: float
    """Half the pitch's length (x), to the outer walls."""
    half_width: float
    field_x: float
    """Half-length of the field lines (goal mouths stand on them)."""
    field_y: float
    goal_half_width: float
    goal_depth: float
    states: list[str] = field(default_factory=list)
    """The design's states in a stable order: the colour of a state is its index here."""
    robot_path: list[PathPoint] = field(default_factory=list)
    ball_path: list[PathPoint] = field(default_factory=list)
    opponent_path: list[PathPoint] = field(default_factory=list)
    robot_theta: float = 0.0
    opponent_theta: float = 0.0
    state: str | None = None
    time: float = 0.0
    goals_for: int = 0
    goals_against: int = 0
    title: str = ""
    players: list[PlayerTrack] = field(default_factory=list)
    """Every player of a team episode, home first (empty: one player a side)."""

    def copy(self) -> Frame:
        """A snapshot another thread may draw while the episode goes on."""
        return Frame(
            **{
                **vars(self),
                "states": list(self.states),
                "robot_path": list(self.robot_path),
                "ball_path": list(self.ball_path),
                "opponent_path": list(self.opponent_path),
                "players": [p.copy() for p in self.players],
            }
        )


# Distinct, colour-blind friendly colours (Okabe-Ito, then Tol's muted), cycled by state index.
STATE_COLOURS = [
    "#0072B2",
    "#E69F00",
    "#009E73",
    "#CC79A7",
    "#D55E00",
    "#56B4E9",
    "#F0E442",
    "#332288",
    "#117733",
    "#882255",
    "#88CCEE",
    "#DDCC77",
    "#44AA99",
    "#999933",
    "#AA4499",
    "#CC6677",
]


def state_colour(frame: Frame, state: str | None) -> str:
    """The colour of ``state`` in ``frame`` (grey for a state the frame does not list)."""
    if state in frame.states:
        return STATE_COLOURS[frame.states.index(state) % len(STATE_COLOURS)]
    return "#777777"
