"""The ``soccer`` profile on dm-control's MuJoCo soccer: robot fields and actions of a BoxHead.

Two halves, both plain Python (no dm-control import, so they are tested on hand-made
observations):

* :class:`Perception` turns one player's observation dict (dm-control's egocentric
  ``ball_ego_position``, ``opponent_goal_mid``, ``world_zaxis``, ...) plus its pose into the
  profile's robot fields (``ballknown``, ``ball.distance``, ``ball.angle``, ``ball.lastseen``,
  ``goal.distance``, ``goal.angle``, ``fallen``, ``pose.x/y/theta``). The ball is *known* only
  while it is inside the egocentric camera's field of view and range; when it is not,
  ``ball.distance`` and ``ball.angle`` keep pointing at where it was last seen (a robot's world
  model), and ``ball.lastseen`` says how many seconds ago that was. ``ball.distance`` is the
  gap between the BoxHead's wheel and the ball (see :data:`CONTACT_DISTANCE`); goal distance
  is to the centre of the goal mouth.
* :class:`BoxHeadControls` implements each profile action as a small controller that writes the
  walker's three actuators (roll, steer, kick) for the current control step. Several actions in
  one step combine: each writes the actuators it cares about, later ones win.

Frames: the egocentric frame of the BoxHead has x forward (where its camera looks) and y to the
left; angles are radians, counter-clockwise positive, 0 straight ahead, in (-pi, pi]. The pose
is in the player's *own* pitch frame: x points at the goal it attacks (the away player's frame
is the world's turned by pi), so one design plays either side.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

# The BoxHead's egocentric camera has fovy=80 on a square image: 40 degrees either side.
FOV_HALF_ANGLE = math.radians(40.0)
VIEW_RANGE = 30.0
"""Metres within which the camera still resolves the ball (it is 0.7 m across)."""
FALLEN_COS = math.cos(math.radians(60.0))
"""Tilted by more than 60 degrees from upright counts as fallen."""

CONTACT_DISTANCE = 0.7
"""Centre to centre when the BoxHead's wheel (radius 0.35) touches the ball (radius 0.35):
``ball.distance`` is the gap between the two, 0 when touching, so the paper's ``threshold``
(0.3 m, "close enough to kick") means the same here as on a legged robot."""

CONTROL_TIMESTEP = 0.025
"""dm-control soccer's control step (seconds): one planner step per control step."""


def wrap_angle(angle: float) -> float:
    """``angle`` in (-pi, pi]."""
    a = math.fmod(angle + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def _xy(value) -> tuple[float, float]:
    """First two numbers of an observation, flattening dm-control's leading (1, n) shape."""
    flat = _flat(value)
    return float(flat[0]), float(flat[1])


def _flat(value) -> list[float]:
    if hasattr(value, "ravel"):
        return [float(v) for v in value.ravel()]
    out: list[float] = []
    for item in value:
        if isinstance(item, int | float):
            out.append(float(item))
        else:
            out.extend(_flat(item))
    return out


@dataclass(frozen=True)
class Pose:
    """A player's pose in its own pitch frame (x towards the goal it attacks)."""

    x: float
    y: float
    theta: float

    def to_ego(self, wx: float, wy: float) -> tuple[float, float]:
        """A point of the pitch frame in this pose's egocentric frame."""
        dx, dy = wx - self.x, wy - self.y
        c, s = math.cos(self.theta), math.sin(self.theta)
        return c * dx + s * dy, -s * dx + c * dy

    def to_world(self, ex: float, ey: float) -> tuple[float, float]:
        """An egocentric point in the pitch frame."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        return self.x + c * ex - s * ey, self.y + s * ex + c * ey


class RobotNode:
    """Attribute access to nested robot fields: ``robot.ball.distance``."""

    def __repr__(self) -> str:
        return f"RobotNode({vars(self)!r})"


def set_field(root: RobotNode, dotted: str, value) -> None:
    """Set ``root.a.b = value`` for ``dotted == "a.b"``, creating the inner nodes."""
    *inner, last = dotted.split(".")
    node = root
    for name in inner:
        child = getattr(node, name, None)
        if not isinstance(child, RobotNode):
            child = RobotNode()
            setattr(node, name, child)
        node = child
    setattr(node, last, value)


@dataclass
class Percept:
    """What one control step's observation tells the robot; ``fields`` are the profile's."""

    fields: dict[str, bool | float]
    ball_ego: tuple[float, float]
    """Best estimate of the ball in the egocentric frame (seen, or remembered)."""
    goal_ego: tuple[float, float]
    """Centre of the goal the player attacks, egocentric."""
    own_goal_ego: tuple[float, float]
    yaw_rate: float
    """rad/s, counter-clockwise positive (the gyro's z)."""
    speed: float = 0.0
    """Forward speed, m/s (the velocimeter's x)."""
    pose: Pose = Pose(0.0, 0.0, 0.0)


class Perception:
    """Fills the robot fields from observations, remembering where the ball was last seen."""

    def __init__(self, *, fov_half_angle: float = FOV_HALF_ANGLE, view_range: float = VIEW_RANGE):
        self.fov_half_angle = fov_half_angle
        self.view_range = view_range
        self.reset()

    def reset(self) -> None:
        self._last_ball: tuple[float, float] | None = None  # pitch frame
        self._last_seen: float | None = None

    def _visible(self, distance: float, angle: float) -> bool:
        # Rounded, so a ball right on the edge of the view is judged alike on every machine.
        return round(distance, 6) <= self.view_range and round(abs(angle), 6) <= self.fov_half_angle

    def update(self, obs: Mapping[str, object], pose: Pose, time: float) -> Percept:
        """The percept of observation ``obs`` taken at ``time`` seconds, at ``pose``."""
        bx, by = _xy(obs["ball_ego_position"])
        distance = math.hypot(bx, by)
        angle = math.atan2(by, bx)
        known = self._visible(distance, angle)
        if known:
            self._last_ball = pose.to_world(bx, by)
            self._last_seen = time
        elif self._last_ball is not None:
            bx, by = pose.to_ego(*self._last_ball)
            distance, angle = math.hypot(bx, by), math.atan2(by, bx)
            if self._visible(distance, angle):
                # Looking right at where it was and not seeing it: it has moved; forget it.
                self._last_ball = None
        if not known and self._last_ball is None:
            # No estimate (never seen, or forgotten): far behind, so "close enough" is false.
            bx, by, distance, angle = -self.view_range, 0.0, self.view_range, math.pi
        gap = max(0.0, distance - CONTACT_DISTANCE)
        gx, gy = _xy(obs["opponent_goal_mid"])
        ox, oy = _xy(obs["team_goal_mid"])
        upright = _flat(obs["world_zaxis"])[2]
        lastseen = time - self._last_seen if self._last_seen is not None else time + 1e6
        ball_x, ball_y = pose.to_world(bx, by)
        own_x, own_y = pose.to_world(ox, oy)
        fields: dict[str, bool | float] = {
            "ballknown": known,
            "ball.distance": gap,
            "ball.angle": angle,
            "ball.lastseen": lastseen,
            "goal.distance": math.hypot(gx, gy),
            "goal.angle": math.atan2(gy, gx),
            "fallen": upright < FALLEN_COS,
            "pose.x": pose.x,
            "pose.y": pose.y,
            "pose.theta": pose.theta,
            "ball.x": ball_x,
            "ball.y": ball_y,
            "own_goal.x": own_x,
            "own_goal.y": own_y,
        }
        return Percept(
            fields=fields,
            ball_ego=(bx, by),
            goal_ego=(gx, gy),
            own_goal_ego=(ox, oy),
            yaw_rate=_flat(obs["sensors_gyro"])[2],
            speed=_flat(obs["sensors_velocimeter"])[0],
            pose=pose,
        )


@dataclass
class Command:
    """The BoxHead's actuators for one control step, each in [-1, 1].

    ``forward`` > 0 rolls forward; ``turn`` > 0 turns counter-clockwise (the walker's own
    ``roll`` and ``steer`` actuators have the opposite signs); ``kick`` > 0 fires the kick.
    """

    forward: float = 0.0
    turn: float = 0.0
    kick: float = -1.0

    def as_action(self) -> list[float]:
        """dm-control's action vector (roll, steer, kick)."""
        clip = _clip
        return [-clip(self.forward), -clip(self.turn), clip(self.kick)]


def _segment_distance(a: tuple[float, float], b: tuple[float, float],
                      p: tuple[float, float]) -> float:
    """Distance from point ``p`` to the segment ``a``-``b``."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / length2))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def _clip(v: float, lo: float = -1.0, hi: float = 1.0) -> float:
    return lo if v < lo else hi if v > hi else v


@dataclass
class Gains:
    """Controller tuning, measured on the BoxHead: ~4.3 m/s after 1.5 s of full roll, ~4 rad/s
    turning, braking at ~4.5 m/s²."""

    turn_p: float = 2.0
    turn_d: float = 0.4
    turn_static: float = 0.08
    """Turn command that just overcomes the steer joint's friction."""
    top_speed: float = 5.0
    """m/s at forward = 1 after a long run (roll damping balances the motor there)."""
    cruise: float = 3.5
    """m/s the controllers ask for at most: faster, the BoxHead cannot stop in time."""
    speed_p: float = 2.0
    brake: float = 1.5
    """Wanted speed per metre still to go (m/s per m): it brakes at ~4.5 m/s², so arriving
    at this rate does not overshoot."""
    search_rate: float = 2.0
    """rad/s while turning to search."""
    sweep_time: float = 0.8
    """Seconds per half sweep of TurnHead (about 90 degrees at the search rate)."""
    search_turn_time: float = 3.5
    """Seconds of turning on the spot (a bit more than one turn) before moving on."""
    behind: float = 1.8
    """How far behind the ball (m, centre to centre) AlignToGoal places the robot."""
    clearance: float = 2.4
    """Distance kept from the ball while circling round it."""


@dataclass
class BoxHeadControls:
    """The profile's actions as controllers on the latest percept; see the module docstring."""

    gains: Gains = field(default_factory=Gains)
    percept: Percept | None = None
    command: Command = field(default_factory=Command)
    _search_started: float | None = None
    _search_leg: int = 0
    _search_side: float = 1.0
    _time: float = 0.0

    def begin_step(self, percept: Percept, time: float = 0.0) -> None:
        """Start a control step: a new percept, actuators at rest until an action sets them."""
        self.percept = percept
        self._time = time
        self.command = Command(forward=0.0, turn=self._hold(), kick=-1.0)
        if percept.fields["ballknown"]:
            self._search_started = None

    # --- building blocks --------------------------------------------------------------------

    def _p(self) -> Percept:
        if self.percept is None:
            raise RuntimeError("BoxHeadControls: an action ran before the first percept")
        return self.percept

    def _hold(self) -> float:
        """Turn command that damps any spin (no heading wanted)."""
        return -self.gains.turn_d * self.percept.yaw_rate if self.percept else 0.0

    def _turn_to(self, angle: float) -> float:
        """PD turn command towards an egocentric bearing, plus a push past static friction."""
        error = wrap_angle(angle)
        stiction = math.copysign(self.gains.turn_static, error) if abs(error) > 0.02 else 0.0
        return _clip(self.gains.turn_p * error + stiction - self.gains.turn_d * self._p().yaw_rate)

    def _speed(self, wanted: float) -> float:
        """Roll command for a forward speed: feed-forward plus a proportional correction."""
        g = self.gains
        return _clip(wanted / g.top_speed + g.speed_p * (wanted - self._p().speed))

    def _drive_to(self, ex: float, ey: float, *, arrive: bool = True, top: float = 1.0):
        """Roll towards an egocentric point: steer at it, slow when facing away, and (``arrive``)
        brake so as to stop on it."""
        bearing = math.atan2(ey, ex)
        dist = math.hypot(ex, ey)
        facing = max(0.0, math.cos(bearing)) ** 2
        wanted = self.gains.cruise * top * facing
        if arrive:
            wanted = min(wanted, self.gains.brake * dist)
        self.command.turn = self._turn_to(bearing)
        self.command.forward = self._speed(wanted)

    def _spin(self, side: float) -> None:
        """Turn on the spot at the search rate, counter-clockwise for ``side`` 1, else -1."""
        rate_error = side * self.gains.search_rate - self._p().yaw_rate
        self.command.forward = self._speed(0.0)
        self.command.turn = _clip(0.8 * rate_error + 0.3 * side)

    def _behind_ball(self) -> tuple[tuple[float, float], tuple[float, float], float]:
        """The spot behind the ball on the goal-ball line, the unit vector ball→goal, and how
        well the robot is lined up (cosine of robot→ball against ball→goal, 1 = behind)."""
        p = self._p()
        bx, by = p.ball_ego
        gx, gy = p.goal_ego
        ux, uy = gx - bx, gy - by
        norm = math.hypot(ux, uy) or 1.0
        ux, uy = ux / norm, uy / norm
        spot = (bx - ux * self.gains.behind, by - uy * self.gains.behind)
        bn = math.hypot(bx, by) or 1.0
        behind_cos = (bx * ux + by * uy) / bn
        return spot, (ux, uy), behind_cos

    # --- the profile's actions --------------------------------------------------------------

    def stand(self, robot=None) -> None:
        self.command.forward = self._speed(0.0)
        self.command.turn = self._hold()
        self.command.kick = -1.0

    def search_object(self, robot=None) -> None:
        """Turn on the spot, towards where the ball was last seen; after a full turn without
        seeing it, roll to the next look-out point (centre, attacking half, centre, own half)
        and turn there again. The camera sees 30 m: from the look-outs that covers the pitch."""
        p = self._p()
        if self._search_started is None:
            self._search_started = self._time
            self._search_side = 1.0 if p.ball_ego[1] >= 0.0 else -1.0
        if self._time - self._search_started < self.gains.search_turn_time:
            self._spin(self._search_side)
            return
        goal_x = p.pose.to_world(*p.goal_ego)[0]
        own_x = p.pose.to_world(*p.own_goal_ego)[0]
        lookouts = [(0.0, 0.0), (goal_x / 2.0, 0.0), (0.0, 0.0), (own_x / 2.0, 0.0)]
        wx, wy = lookouts[self._search_leg % len(lookouts)]
        ex, ey = p.pose.to_ego(wx, wy)
        if math.hypot(ex, ey) < 1.0:
            self._search_leg += 1
            self._search_started = self._time  # turn again here
            return
        self._drive_to(ex, ey)

    def turn_head(self, robot=None) -> None:
        """The camera is fixed to the head: sweep the whole BoxHead left and right."""
        self._spin(1.0 if int(self._time / self.gains.sweep_time) % 2 == 0 else -1.0)

    def turn_to_ball(self, robot=None) -> None:
        bx, by = self._p().ball_ego
        self.command.forward = self._speed(0.0)
        self.command.turn = self._turn_to(math.atan2(by, bx))

    def look_at_ball(self, robot=None) -> None:
        """The BoxHead's camera is fixed to its head: turn the head, leave rolling as it is."""
        bx, by = self._p().ball_ego
        self.command.turn = self._turn_to(math.atan2(by, bx))

    def go_to_pose(self, robot=None) -> None:
        """Go to the ball and stop at it (the paper's striker walks to it with GoToPose)."""
        bx, by = self._p().ball_ego
        reach = 0.75  # centre to centre when the BoxHead's wheel touches the ball
        dist = math.hypot(bx, by)
        scale = max(0.0, dist - reach) / dist if dist > 0 else 0.0
        self._drive_to(bx * scale, by * scale)
        self.command.turn = self._turn_to(math.atan2(by, bx))

    def align_to_goal(self, robot=None) -> None:
        """Get to the spot behind the ball, then face the goal through the ball.

        When the straight way to the spot passes too close to the ball, go round it: from afar
        towards the point beside the ball on the robot's side, close by along a circle round
        the ball (the BoxHead cannot step sideways), the short way round."""
        (sx, sy), (ux, uy), lined_up = self._behind_ball()
        bx, by = self._p().ball_ego
        clearance = self.gains.clearance
        d = math.hypot(bx, by) or 1e-6
        if math.hypot(sx, sy) < 0.4 or (lined_up > 0.98 and d < self.gains.behind + 1.0):
            # Behind the ball: face it, keeping the distance.
            bearing = math.atan2(by, bx)
            gap = (d - self.gains.behind) * max(0.0, math.cos(bearing))
            self.command.forward = self._speed(self.gains.brake * gap)
            self.command.turn = self._turn_to(bearing)
            return
        if _segment_distance((0.0, 0.0), (sx, sy), (bx, by)) >= 0.8 * self.gains.behind:
            self._drive_to(sx, sy)
            return
        rx, ry = -bx / d, -by / d  # unit vector ball -> robot
        # Signed angle from where the robot is (seen from the ball) to where it should be (-u).
        side = 1.0 if rx * -uy - ry * -ux >= 0.0 else -1.0
        if d > 1.5 * clearance:
            nx, ny = -ry * side, rx * side
            self._drive_to(bx + (rx + nx) * clearance * 0.7, by + (ry + ny) * clearance * 0.7,
                           arrive=False, top=0.8)
            return
        tx, ty = -ry * side, rx * side  # along the circle, towards the spot
        push = 1.5 * (clearance - d)  # out when too close, in when too far
        self._drive_to(tx + rx * push, ty + ry * push, arrive=False, top=0.5)

    def kick(self, robot=None) -> None:
        """Kick the ball straight ahead: charge at it keeping it dead ahead, so the wheel
        strikes it at speed. Where the ball goes is where the robot faces: AlignToGoal first
        to score. The kick actuator is left alone: it makes the BoxHead hop, and the ball then
        slips under the wheel (measured: 0 goals in 4 seeded episodes with the hop, 7 without)."""
        bx, by = self._p().ball_ego
        bearing = math.atan2(by, bx)
        self.command.turn = self._turn_to(bearing)
        self.command.forward = self._speed(self.gains.cruise * max(0.3, math.cos(bearing)))

    def dive(self, robot=None) -> None:
        """A goalkeeper's lunge: turn to the ball, roll flat out at it and jump."""
        bx, by = self._p().ball_ego
        self.command.turn = self._turn_to(math.atan2(by, bx))
        self.command.forward = 1.0
        self.command.kick = 1.0

    def stand_up(self, robot=None) -> None:
        """A BoxHead rights itself (its wheel is its foot); keep still and let it."""
        self.stand()

    # --- actions with parameters (SPEC section 8.2; defaults as the profile declares) --------

    def walk_to(self, robot=None, *, x: float = 0.0, y: float = 0.0, speed: float = 1.0
                ) -> None:
        """Walk to the point (x, y) of the player's own pitch frame and stop there, facing
        the ball; ``speed`` is a fraction of the cruising speed."""
        p = self._p()
        ex, ey = p.pose.to_ego(x, y)
        if math.hypot(ex, ey) < 0.3:
            bx, by = p.ball_ego
            self.command.forward = self._speed(0.0)
            self.command.turn = self._turn_to(math.atan2(by, bx))
            return
        self._drive_to(ex, ey, top=_clip(speed, 0.0, 1.0))

    def turn_to(self, robot=None, *, angle: float = 0.0) -> None:
        """Turn the head (the BoxHead's whole body) to the egocentric bearing ``angle`` (rad),
        leaving rolling as it is."""
        self.command.turn = self._turn_to(angle)

    def shoot(self, robot=None, *, strength: float = 1.0) -> None:
        """Kick with a strength in [0, 1]: charge at the ball, dead ahead, at that fraction of
        the cruising speed (the BoxHead kicks with its wheel; see :meth:`kick`)."""
        bx, by = self._p().ball_ego
        bearing = math.atan2(by, bx)
        self.command.turn = self._turn_to(bearing)
        power = _clip(strength, 0.0, 1.0)
        self.command.forward = self._speed(self.gains.cruise * power *
                                           max(0.3, math.cos(bearing)))

    def line_up(self, robot=None, *, behind: float = 1.8) -> None:
        """:meth:`align_to_goal` with the spot ``behind`` metres behind the ball."""
        kept = self.gains.behind
        self.gains.behind = max(0.8, behind)
        try:
            self.align_to_goal()
        finally:
            self.gains.behind = kept

    def actions(self) -> dict[str, Callable[[object], None]]:
        """The action mapping for ``fsc.engine.Engine(actions=...)``: profile id → callable."""
        return {
            "SearchObject": self.search_object,
            "GoToPose": self.go_to_pose,
            "Kick": self.kick,
            "Stand": self.stand,
            "TurnToBall": self.turn_to_ball,
            "AlignToGoal": self.align_to_goal,
            "LookAtBall": self.look_at_ball,
            "TurnHead": self.turn_head,
            "Dive": self.dive,
            "StandUp": self.stand_up,
            "WalkTo": self.walk_to,
            "TurnTo": self.turn_to,
            "Shoot": self.shoot,
            "LineUp": self.line_up,
        }


def baseline_policy(controls: BoxHeadControls) -> None:
    """The opponent's baseline behaviour: search, walk to the ball, line up, kick."""
    p = controls._p()
    dist = p.fields["ball.distance"]
    if p.fields["ball.lastseen"] > 1.0:
        controls.search_object()
        return
    _, _, behind_cos = controls._behind_ball()
    if dist > 3.0:
        controls.go_to_pose()
    elif behind_cos > 0.8 and abs(p.fields["ball.angle"]) < 0.4:
        controls.kick()
    else:
        controls.align_to_goal()


def fields_to_robot(fields: Mapping[str, object], robot: RobotNode | None = None) -> RobotNode:
    """The robot object conditions read (``robot.ball.distance``), updated in place."""
    robot = robot if robot is not None else RobotNode()
    for name, value in fields.items():
        set_field(robot, name, value)
    return robot


def pose_of(xpos: Sequence[float], xmat: Sequence[float], *, flip: bool) -> Pose:
    """Pose in the player's own pitch frame from its root body's world position and rotation
    matrix (row-major 3x3); ``flip`` for the away team, whose frame is the world's turned by pi."""
    m = _flat(xmat)
    x, y = float(xpos[0]), float(xpos[1])
    theta = math.atan2(m[3], m[0])  # the body's x axis (forward) in the world
    if flip:
        return Pose(-x, -y, wrap_angle(theta + math.pi))
    return Pose(x, y, wrap_angle(theta))
