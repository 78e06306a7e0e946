"""Action interfaces: what a learnt policy's action means (the profile's ``action:``).

- ``raw``: the policy's action is the ego's command (steering rate [rad/s], acceleration
  [m/s^2]) within :func:`arcrl_sumo.contract.action_bounds`.
- ``residual``: the policy's action is a bounded correction, low-pass filtered, added to the
  observation-only base driver's command (:class:`~arcrl_sumo.control.base_driver.
  BaseDriver`); the sum is clipped to the ego's bounds. The policy's box is
  [-steer_rate_radps, steer_rate_radps] x [-accel_mps2, accel_mps2], so its unit 0 is "no
  correction" under either action map: an untrained residual policy drives like the base.

The learner sees the policy's own action (the residual); the environment executes the
composed one. :class:`ComposedController` does the composing for one policy over whole
episodes: training rollouts keep one per worker (the policy it wraps is replaced every
collection round, its filter and base state run on), evaluation and ``arcrl simulate`` one
per loaded checkpoint.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from arcrl_sumo.contract import CONTROL_PERIOD_S, OBSERVATION_LAYOUT, StepContext, action_bounds
from arcrl_sumo.control.base import Controller

INTERFACES = ("raw", "residual")

_VX = OBSERVATION_LAYOUT["ego"].start
"""Index of the ego's longitudinal speed in the observation."""


@dataclass(frozen=True)
class ActionInterface:
    """The action interface of a training run (recorded in its config and checkpoint).

    Attributes:
        kind: ``raw`` or ``residual``.
        steer_rate_radps: Residual: largest steering-rate correction [rad/s].
        accel_mps2: Residual: largest acceleration correction [m/s^2].
        time_constant_s: Residual: time constant of the first-order low-pass filter on
            the correction [s] (0: unfiltered).
        steer_jerk_mps3: Residual: None, or the lateral jerk a full steering correction
            may cause: above the speed where ``steer_rate_radps`` would (j = v^2 rate / L),
            the steering correction is scaled by (v_ref / v)^2, so its authority is the
            same lateral jerk at every speed (at 25 m/s, 0.15 rad/s is ~35 m/s^3) [m/s^3].
    """

    kind: Literal["raw", "residual"] = "raw"
    steer_rate_radps: float = field(default=0.15, metadata={"range": (1e-4, 10.0)})
    accel_mps2: float = field(default=2.0, metadata={"range": (1e-3, 20.0)})
    time_constant_s: float = field(default=0.15, metadata={"range": (0.0, 10.0)})
    steer_jerk_mps3: float | None = field(default=None, metadata={"range": (1e-3, 100.0)})

    def __post_init__(self) -> None:
        if self.kind not in INTERFACES:
            raise ValueError(f"action.kind: one of {INTERFACES}, not {self.kind!r}")
        for spec in dataclasses.fields(self):
            low_high = spec.metadata.get("range")
            value = getattr(self, spec.name)
            if low_high and value is not None and not low_high[0] <= value <= low_high[1]:
                raise ValueError(
                    f"action.{spec.name}: {value:g} is outside [{low_high[0]:g}, {low_high[1]:g}]"
                )

    def policy_bounds(self, params=None) -> tuple[np.ndarray, np.ndarray]:
        """The policy's action box (float32 low, high) under this interface."""
        if self.kind == "residual":
            high = np.array([self.steer_rate_radps, self.accel_mps2], dtype=np.float32)
            return -high, high
        from arcrl_sumo.vehicle import VehicleParams

        low, high = np.asarray(action_bounds(params or VehicleParams()), dtype=np.float32)
        return low, high

    def as_dict(self) -> dict[str, Any]:
        """Plain data (for ``config.json`` and checkpoints)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | None) -> ActionInterface:
        """Rebuild from :meth:`as_dict` (None: ``raw``, what checkpoints before it used)."""
        return cls(**dict(data)) if data else cls()


class ComposedController(Controller):
    """A policy acting through an action interface: executes base + filtered residual.

    ``policy`` is any controller whose action is in the interface's policy box; after each
    :meth:`act`, :attr:`policy_action` is that action (what the learner stores).
    """

    def __init__(self, policy: Controller | None, interface: ActionInterface, params=None):
        """Compose ``policy`` (replaceable: :attr:`policy`) through ``interface``."""
        from arcrl_sumo.control.base_driver import BaseDriver
        from arcrl_sumo.vehicle import VehicleParams

        self.policy = policy
        self.interface = interface
        self.params = params or VehicleParams()
        self.base = BaseDriver(params=self.params) if interface.kind == "residual" else None
        low, high = action_bounds(self.params)
        self._low = np.asarray(low, dtype=np.float64)
        self._high = np.asarray(high, dtype=np.float64)
        tau = interface.time_constant_s
        self._gain = 1.0 if tau <= 0.0 else 1.0 - math.exp(-CONTROL_PERIOD_S / tau)
        self._filtered = np.zeros(2)
        self.policy_action = np.zeros(2, dtype=np.float32)
        self.base_action = np.zeros(2, dtype=np.float32)
        self.correction = np.zeros(2)

    @property
    def residual(self) -> np.ndarray:
        """The filtered correction this cycle, before any speed scaling (zeros: ``raw``)."""
        return self._filtered.copy()

    def bind(self, worker: int) -> None:
        """Seed the wrapped policy's draws for worker ``worker``."""
        bind = getattr(self.policy, "bind", None)
        if bind is not None:
            bind(worker)

    def reset(self, episode) -> None:
        """Start an episode: the filter at zero, the base and the policy reset."""
        self._filtered = np.zeros(2)
        self.correction = np.zeros(2)
        if self.base is not None:
            self.base.reset(episode)
        self.policy.reset(episode)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """The executed action for the policy's action this cycle."""
        proposed = np.asarray(self.policy.act(observation, context), dtype=np.float32)
        self.policy_action = proposed
        if self.base is None:
            return proposed
        self.base_action = self.base.act(observation, None)
        self._filtered += self._gain * (proposed.astype(np.float64) - self._filtered)
        correction = self._filtered.copy()
        jerk = self.interface.steer_jerk_mps3
        if jerk is not None:
            speed = abs(float(observation[_VX]))
            rate = jerk * self.params.wheelbase_m / max(speed * speed, 1e-6)
            correction[0] *= min(1.0, rate / self.interface.steer_rate_radps)
        self.correction = correction
        executed = np.clip(self.base_action + correction, self._low, self._high)
        return executed.astype(np.float32)

    def diagnostics(self) -> dict[str, float]:
        """The policy's and the base's share of the action (residual), and the policy's."""
        out = dict(self.policy.diagnostics())
        if self.base is not None:
            out.update(
                base_steer_rate=float(self.base_action[0]),
                base_accel=float(self.base_action[1]),
                residual_steer_rate=float(self.correction[0]),
                residual_accel=float(self.correction[1]),
            )
        return out
