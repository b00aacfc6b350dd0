# generated from striker.fsc by fsc — do not edit
"""Controller Striker (3 states, 3 transitions).

Classes extend the stand-alone runtime ``fsc_runtime``; actions are the functions of the
``actions`` module given to the controller (``actions.py`` next to this file by default).
``step`` below is the step itself, plain code over the active leaf as one would write it by
hand; each controller runs it over a namespace of its own (a copy of this module's globals
holding its robot, its actions and its state). ``step_traced`` is the same step noting the
conditions checked and the arguments given, for trace records; the state and transition
classes describe the machine.
"""

import math  # noqa: F401  (the condition helpers below use it)

from fsc_runtime import Controller, State, Transition


def _fsc_imod(a, b):
    """C's ``%`` on integers: the remainder has the sign of the dividend."""
    if b == 0:
        raise ZeroDivisionError("integer modulo by zero")
    r = abs(a) % abs(b)
    return -r if a < 0 else r


def _fsc_fmod(a, b):
    """``%`` on floats: C's ``fmod`` (Python's math.fmod raises ValueError for 0)."""
    if b == 0:
        raise ZeroDivisionError("float modulo by zero")
    return math.fmod(a, b)


def _fsc_mod(a, b):
    """``%`` when the operand types are only known at run time."""
    if isinstance(a, int) and isinstance(b, int):
        return _fsc_imod(a, b)
    return _fsc_fmod(a, b)


# ---- transitions -----------------------------------------------------------------------------


class Transition_BallKnownT(Transition):
    """Transition BallKnownT: SearchBallState -> GoToBallState (striker.fsc line 4)."""

    id = "BallKnownT"
    index = 0
    target_leaf = 2

    @staticmethod
    def condition(robot):
        return bool(robot.ballknown)


class Transition_BallUnknownT(Transition):
    """Transition BallUnknownT: KickState -> SearchBallState (striker.fsc line 8)."""

    id = "BallUnknownT"
    index = 1
    target_leaf = 0

    @staticmethod
    def condition(robot):
        return bool(not robot.ballknown)


class Transition_CloseEnoughT(Transition):
    """Transition CloseEnoughT: GoToBallState -> KickState (striker.fsc line 12)."""

    id = "CloseEnoughT"
    index = 2
    target_leaf = 1

    @staticmethod
    def condition(robot):
        return bool(robot.ball.distance < 0.3)


# ---- states ----------------------------------------------------------------------------------


class State_SearchBallState(State):
    """State SearchBallState."""

    id = "SearchBallState"
    actions = (("SearchObject", "SearchObject"), )
    transitions = (Transition_BallKnownT, )


class State_KickState(State):
    """State KickState."""

    id = "KickState"
    actions = (("Kick", "Kick"), )
    transitions = (Transition_BallUnknownT, )


class State_GoToBallState(State):
    """State GoToBallState."""

    id = "GoToBallState"
    actions = (("GoToPose", "GoToPose"), )
    transitions = (Transition_CloseEnoughT, )


# ---- the step ---------------------------------------------------------------------------------
# Each controller runs the functions below over a copy of this module's globals in which these
# names are its own (the values here are those before the first step):
robot = None  # the robot
leaf = 0  # the active leaf, an index of Striker.leaves
do_SearchObject = None  # action SearchObject
do_GoToPose = None  # action GoToPose
do_Kick = None  # action Kick
checked = None  # step_traced: the conditions checked, in order, with their values
args = None  # step_traced: the arguments of each action of the step (None: it has none)
fail = None  # fail(exception): says which action or condition failed


def step(controller):
    """One planner step; returns the transition taken or None."""
    global leaf
    try:
        if leaf == 0:  # SearchBallState
            do_SearchObject(robot)  # action SearchObject of state SearchBallState
            if robot.ballknown:  # transition BallKnownT of state SearchBallState
                leaf = 2
                return "BallKnownT"
            return None
        if leaf == 1:  # KickState
            do_Kick(robot)  # action Kick of state KickState
            if not robot.ballknown:  # transition BallUnknownT of state KickState
                leaf = 0
                return "BallUnknownT"
            return None
        # GoToBallState
        do_GoToPose(robot)  # action GoToPose of state GoToBallState
        if robot.ball.distance < 0.3:  # transition CloseEnoughT of state GoToBallState
            leaf = 1
            return "CloseEnoughT"
        return None
    except Exception as exc:
        fail(exc)


def step_traced(controller):
    """One planner step noting what a trace record shows; returns the transition taken or None."""
    global leaf, checked, args
    checked = []
    try:
        if leaf == 0:  # SearchBallState
            do_SearchObject(robot)  # action SearchObject of state SearchBallState
            value = bool(robot.ballknown)  # transition BallKnownT of state SearchBallState
            checked.append(("BallKnownT", value))
            if value:
                leaf = 2
                return "BallKnownT"
            return None
        if leaf == 1:  # KickState
            do_Kick(robot)  # action Kick of state KickState
            value = bool(not robot.ballknown)  # transition BallUnknownT of state KickState
            checked.append(("BallUnknownT", value))
            if value:
                leaf = 0
                return "BallUnknownT"
            return None
        # GoToBallState
        do_GoToPose(robot)  # action GoToPose of state GoToBallState
        value = bool(robot.ball.distance < 0.3)  # transition CloseEnoughT of state GoToBallState
        checked.append(("CloseEnoughT", value))
        if value:
            leaf = 1
            return "CloseEnoughT"
        return None
    except Exception as exc:
        fail(exc)


class Striker(Controller):
    name = "Striker"
    initial_leaf = 0
    # platform functions the conditions call, as (name in the conditions, name in actions)
    functions = ()
    # per leaf (document order): the active chain, outermost first
    leaves = (
        (State_SearchBallState, ),
        (State_KickState, ),
        (State_GoToBallState, ),
    )
    fields = {
        "ballknown": "bool",
        "fallen": "bool",
        "ball.distance": "float",
        "ball.angle": "float",
        "ball.lastseen": "float",
        "goal.distance": "float",
        "goal.angle": "float",
        "pose.x": "float",
        "pose.y": "float",
        "pose.theta": "float",
    }
    # the value of each field before any input sets it (the profile's default)
    initial = {
        "ballknown": False,
        "fallen": False,
        "ball.distance": 10.0,
        "ball.angle": 0.0,
        "ball.lastseen": 1000000.0,
        "goal.distance": 10.0,
        "goal.angle": 0.0,
        "pose.x": 0.0,
        "pose.y": 0.0,
        "pose.theta": 0.0,
    }

    # SPEC section 8: the step order, whether the step keeps time, the period (s), the longest
    # chain, whether records carry args
    order = "act-decide"
    clock = False
    period = 0.01
    depth = 1
    has_args = False
    # the live link's hello line (SPEC section 9), with the design file's SHA-256
    link_hello = (
        '{"protocol":1,"machine":"Striker",'
        '"sha256":"12d8645c192608b115b98bda732bc60434054e5d0f0f4034c96e9557f05caf33",'
        '"states":["SearchBallState","KickState","GoToBallState"],'
        '"transitions":["BallKnownT","BallUnknownT","CloseEnoughT"],"period":0.01}'
    )

    # line of the steps above -> (kind, id, state that holds it), for failures
    sites = {
        124: ("action", "SearchObject", "SearchBallState"),
        125: ("transition", "BallKnownT", "SearchBallState"),
        130: ("action", "Kick", "KickState"),
        131: ("transition", "BallUnknownT", "KickState"),
        136: ("action", "GoToPose", "GoToBallState"),
        137: ("transition", "CloseEnoughT", "GoToBallState"),
        151: ("action", "SearchObject", "SearchBallState"),
        152: ("transition", "BallKnownT", "SearchBallState"),
        159: ("action", "Kick", "KickState"),
        160: ("transition", "BallUnknownT", "KickState"),
        167: ("action", "GoToPose", "GoToBallState"),
        168: ("transition", "CloseEnoughT", "GoToBallState"),
    }
