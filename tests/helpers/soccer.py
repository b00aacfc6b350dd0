"""Hand-made dm-control soccer observations for the simulator tests (tests/sim)."""

from __future__ import annotations


def observation(ball=(3.0, 0.0), goal=(20.0, 0.0), own_goal=(-20.0, 0.0), up=(0.0, 0.0, 1.0),
                gyro_z=0.0, speed=0.0):
    """The keys the soccer adapter reads, shaped like dm-control's: (1, n) arrays as nested
    lists; ``ball`` and the goals egocentric (x ahead, y left)."""
    return {
        "ball_ego_position": [[ball[0], ball[1], -0.15]],
        "opponent_goal_mid": [[goal[0], goal[1], 1.6]],
        "team_goal_mid": [[own_goal[0], own_goal[1], 1.6]],
        "world_zaxis": [list(up)],
        "sensors_gyro": [[0.0, 0.0, gyro_z]],
        "sensors_velocimeter": [[speed, 0.0, 0.0]],
    }
