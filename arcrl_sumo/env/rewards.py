"""Reward terms and cost channels of one step, never folded together.

The keys are :data:`~arcrl_sumo.contract.REWARD_TERMS` and
:data:`~arcrl_sumo.contract.COST_CHANNELS`, in that order; the reward is the sum of its
terms, each cost channel has its own budget.
"""

from __future__ import annotations

import math

from arcrl_sumo.contract import CONTROL_PERIOD_S

TTC_RISK_S = 2.0
"""A time to collision below this is collision risk (cost) [s]."""

JERK_LIMIT_MPS3 = 8.0
"""Jerk above this (longitudinal or lateral) is excessive (cost) [m/s^3]."""


class JerkMeter:
    """Longitudinal and lateral jerk of the ego from step to step [m/s^3]."""

    def __init__(self) -> None:
        """Start from rest (zero acceleration)."""
        self._previous = (0.0, 0.0)

    def __call__(self, ego) -> tuple[float, float]:
        """This step's jerk from the ego's body-frame accelerations."""
        ax, ay = ego.ax_mps2, ego.ay_mps2
        jerk = (
            (ax - self._previous[0]) / CONTROL_PERIOD_S,
            (ay - self._previous[1]) / CONTROL_PERIOD_S,
        )
        self._previous = (ax, ay)
        return jerk


def costs(events, ttc: float, jerk: tuple[float, float]) -> dict[str, float]:
    """The step's cost channels (collision incl. low TTC, road departure, red light, jerk)."""
    risk = max(0.0, (TTC_RISK_S - ttc) / TTC_RISK_S) if math.isfinite(ttc) else 0.0
    return {
        "collision": 1.0 if events.collision_with else 0.5 * risk,
        "road_departure": 1.0 if events.road_departure else 0.0,
        "red_light": 1.0 if events.red_light else 0.0,
        "jerk": 1.0 if max(abs(jerk[0]), abs(jerk[1])) > JERK_LIMIT_MPS3 else 0.0,
    }


def rewards(world, progress_m: float, jerk: tuple[float, float]) -> dict[str, float]:
    """The step's reward terms (progress, speed, lawful, comfort, completion)."""
    limit = max(world.speed_limit_mps, 1.0)
    speed = world.ego.vx_mps
    return {
        "progress": progress_m / 10.0,
        "speed": -0.02 * abs(speed - limit) / limit if speed > limit else 0.0,
        "lawful": -0.05 if speed > 1.1 * limit else 0.0,
        "comfort": -0.001 * (jerk[0] ** 2 + jerk[1] ** 2) / 100.0,
        "completion": 10.0 if world.events.completed else 0.0,
    }
