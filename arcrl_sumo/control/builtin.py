"""Built-in simple controllers: ``constant`` and seeded, smoothed ``random``."""

from __future__ import annotations

import numpy as np

from arcrl_sumo.contract import CONTROL_PERIOD_S, StepContext, action_bounds
from arcrl_sumo.control.base import Controller, register
from arcrl_sumo.vehicle import VehicleParams


@register("constant")
class ConstantController(Controller):
    """Always the same action (default: straight wheel, no acceleration)."""

    def __init__(self, steer_rate_rps: float = 0.0, accel_mps2: float = 0.0) -> None:
        """Fix the action."""
        self.action = np.array([steer_rate_rps, accel_mps2], dtype=np.float32)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """The fixed action."""
        return self.action.copy()


@register("random")
class RandomController(Controller):
    """Temporally smoothed noise over the action range (Ornstein-Uhlenbeck, seeded).

    It exercises the shield and the cost channels: actions wander over the whole range
    with a correlation time of ``correlation_s`` instead of jumping every step.
    """

    def __init__(
        self, seed: int = 0, correlation_s: float = 1.0, params: VehicleParams | None = None
    ) -> None:
        """Create the noise process."""
        low, high = action_bounds(params or VehicleParams())
        self.low, self.high = np.array(low), np.array(high)
        self.seed = seed
        self.theta = CONTROL_PERIOD_S / correlation_s
        self.rng = np.random.default_rng(seed)
        self.state = np.zeros(2)

    def reset(self, episode) -> None:
        """Reseed from the controller seed and the episode seed (paired across runs)."""
        self.rng = np.random.default_rng([self.seed, int(getattr(episode, "seed", 0))])
        self.state = np.zeros(2)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """Next smoothed noise sample, mapped onto the action range."""
        noise = self.rng.standard_normal(2)
        self.state += -self.theta * self.state + np.sqrt(2.0 * self.theta) * noise
        unit = np.tanh(self.state)
        centre, span = 0.5 * (self.high + self.low), 0.5 * (self.high - self.low)
        return (centre + span * unit).astype(np.float32)
