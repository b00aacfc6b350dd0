# created by fsc from striker.fsc once; this file is yours: fsc never overwrites it
"""Stub implementations of the actions of platform soccer: replace them with
calls into your robot software. Each receives the robot and runs for one planner step."""


def SearchObject(robot):
    """Turn the head and body until the ball is seen"""


def GoToPose(robot):
    """Walk towards the ball, ready to kick"""


def Kick(robot):
    """Kick the ball straight ahead"""


def Stand(robot):
    """Stand still in a stable posture"""


def TurnToBall(robot):
    """Turn on the spot to face the ball"""


def AlignToGoal(robot):
    """Walk around the ball until the opponent goal is straight ahead"""


def LookAtBall(robot):
    """Track the ball with the head"""


def TurnHead(robot):
    """Sweep the head from side to side to scan the field"""


def Dive(robot):
    """Dive sideways to block the ball (goalkeeper)"""


def StandUp(robot):
    """Get up after a fall"""
