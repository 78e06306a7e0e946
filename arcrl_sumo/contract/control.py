"""The control cycle and the action space shared by the plant, controllers and agents."""

from __future__ import annotations

from typing import Protocol

CONTROL_PERIOD_S = 0.05
"""One control cycle: the 20 Hz environment step and SUMO's step length [s]."""

ACTION_FIELDS = ("steer_rate_rps", "accel_mps2")
"""The action vector: road-wheel steering rate [rad/s], longitudinal acceleration [m/s^2]."""


class _ActuatorLimits(Protocol):
    max_steer_rate_rad_s: float
    min_accel_mps2: float
    max_accel_mps2: float


def action_bounds(params: _ActuatorLimits) -> tuple[tuple[float, float], tuple[float, float]]:
    """``(low, high)`` of the action for a vehicle's actuator limits.

    Args:
        params: The ego's parameters (a :class:`~arcrl_sumo.vehicle.VehicleParams`).

    Returns:
        ``((-max steer rate, min accel), (max steer rate, max accel))``.
    """
    rate = float(params.max_steer_rate_rad_s)
    return (-rate, float(params.min_accel_mps2)), (rate, float(params.max_accel_mps2))
