# generated from striker.fsc by fsc — do not edit
"""Controller Striker (3 states, 3 transitions).

Classes extend the stand-alone runtime ``fsc_runtime``; actions are the functions of the
``actions`` module given to the controller (``actions.py`` next to this file by default).
``Striker.build_step`` is the step itself: plain code over the active leaf, what one
would write by hand; the state and transition classes describe the machine for trace records
and explain mode.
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

    @staticmethod
    def build_step(robot, act, fail):
        """The step of one controller over ``robot`` calling the actions of ``act``.

        Returns ``(step, get, put)``: ``step(controller)`` makes one planner step (SPEC
        section 2) and returns the id of the transition taken (None: none); ``get()`` is
        ``(steps made, active leaf, (leaf that ran, transition) of the last transition,
        the step count when it was taken)``; ``put(...)`` sets them. A failing action or
        condition calls ``fail(exception, leaf, steps)``, which finds the culprit from the
        line (``sites``).
        """
        do_SearchObject = act.SearchObject
        do_GoToPose = act.GoToPose
        do_Kick = act.Kick
        steps = 0
        leaf = 0
        last = None
        taken_at = -1

        def step(controller):
            nonlocal steps, leaf, last, taken_at
            steps += 1
            try:
                if leaf == 0:  # SearchBallState
                    do_SearchObject(robot)  # action SearchObject of state SearchBallState
                    if robot.ballknown:  # transition BallKnownT of state SearchBallState
                        leaf = 2
                        last = (0, "BallKnownT")
                        taken_at = steps
                        return "BallKnownT"
                    return None
                if leaf == 1:  # KickState
                    do_Kick(robot)  # action Kick of state KickState
                    if not robot.ballknown:  # transition BallUnknownT of state KickState
                        leaf = 0
                        last = (1, "BallUnknownT")
                        taken_at = steps
                        return "BallUnknownT"
                    return None
                # GoToBallState
                do_GoToPose(robot)  # action GoToPose of state GoToBallState
                if robot.ball.distance < 0.3:  # transition CloseEnoughT of state GoToBallState
                    leaf = 1
                    last = (2, "CloseEnoughT")
                    taken_at = steps
                    return "CloseEnoughT"
                return None
            except Exception as exc:
                fail(exc, leaf, steps)

        def get():
            return steps, leaf, last, taken_at

        def put(steps_, leaf_, last_, taken_at_):
            nonlocal steps, leaf, last, taken_at
            steps, leaf, last, taken_at = steps_, leaf_, last_, taken_at_

        return step, get, put

    # line of the step above -> (kind, id, state that holds it), for failures
    sites = {
        165: ("action", "SearchObject", "SearchBallState"),
        166: ("transition", "BallKnownT", "SearchBallState"),
        173: ("action", "Kick", "KickState"),
        174: ("transition", "BallUnknownT", "KickState"),
        181: ("action", "GoToPose", "GoToBallState"),
        182: ("transition", "CloseEnoughT", "GoToBallState"),
    }
