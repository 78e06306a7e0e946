"""Action interfaces: what a learnt policy's action means (the profile's ``action:``).

- ``raw``: the policy's action is the ego's command (steering rate [rad/s], acceleration
  [m/s^2]) within :func:`arcrl_sumo.contract.action_bounds`.
- ``residual``: the policy's action is a bounded correction, low-pass filtered, added to the
  observation-only base driver's command (:class:`~arcrl_sumo.control.base_driver.
  BaseDriver`); the sum is clipped to the ego's bounds. The policy's box is
  [-steer_rate_radps, steer_rate_radps] x [-accel_mps2, accel_mps2], so its unit 0 is "no
  correction" under either action map: an untrained residual policy drives like the base.

Under either interface the policy may act at a lower rate than the 20 Hz plant
(``policy_hz``): it is asked for an action every ``20 / policy_hz`` cycles and that action is
held in between (:attr:`ComposedController.decision` marks the cycles it was asked), and its
action passes a first-order low-pass filter each cycle (``time_constant_s``; under ``raw``
the filtered command, not the policy's, is what the plant and the jerk channel see).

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
from arcrl_sumo.control.base import Controller, check_action, describe

INTERFACES = ("raw", "residual")

PLANT_HZ = 1.0 / CONTROL_PERIOD_S
"""The plant's (and the fastest policy's) rate [Hz]."""

_VX = OBSERVATION_LAYOUT["ego"].start
"""Index of the ego's longitudinal speed in the observation."""


@dataclass(frozen=True)
class ActionInterface:
    """The action interface of a training run (recorded in its config and checkpoint).

    Attributes:
        kind: ``raw`` or ``residual``.
        steer_rate_radps: Residual: largest steering-rate correction [rad/s].
        accel_mps2: Residual: largest acceleration correction [m/s^2].
        time_constant_s: Time constant of the first-order low-pass filter on the policy's
            action, the correction (residual) or the command (raw) [s]; 0: unfiltered;
            None: the interface's default, 0.15 s under ``residual``, unfiltered under
            ``raw``.
        policy_hz: How often the policy acts [Hz]: 20 (every plant cycle) or a divisor of
            it (10: each action held for 2 cycles).
        steer_jerk_mps3: Residual: None, or the lateral jerk a full steering correction
            may cause: above the speed where ``steer_rate_radps`` would (j = v^2 rate / L),
            the steering correction is scaled by (v_ref / v)^2, so its authority is the
            same lateral jerk at every speed (at 25 m/s, 0.15 rad/s is ~35 m/s^3) [m/s^3].
    """

    kind: Literal["raw", "residual"] = "raw"
    steer_rate_radps: float = field(default=0.15, metadata={"range": (1e-4, 10.0)})
    accel_mps2: float = field(default=2.0, metadata={"range": (1e-3, 20.0)})
    time_constant_s: float | None = field(default=None, metadata={"range": (0.0, 10.0)})
    steer_jerk_mps3: float | None = field(default=None, metadata={"range": (1e-3, 100.0)})
    policy_hz: float = field(default=PLANT_HZ, metadata={"range": (0.1, PLANT_HZ)})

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
        hold = PLANT_HZ / self.policy_hz
        if abs(hold - round(hold)) > 1e-9:
            raise ValueError(
                f"action.policy_hz: {self.policy_hz:g} does not divide the plant's "
                f"{PLANT_HZ:g} Hz (e.g. 20, 10, 5)"
            )

    @property
    def hold_steps(self) -> int:
        """Plant cycles each policy action is held for (1 at 20 Hz, 2 at 10 Hz)."""
        return round(PLANT_HZ / self.policy_hz)

    @property
    def filter_s(self) -> float:
        """The filter's time constant in effect [s] (``time_constant_s`` or the default)."""
        if self.time_constant_s is not None:
            return self.time_constant_s
        return 0.15 if self.kind == "residual" else 0.0

    @property
    def composes(self) -> bool:
        """Whether the executed action differs from the policy's: residual, hold or filter."""
        return self.kind == "residual" or self.hold_steps > 1 or self.filter_s > 0.0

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
        """Rebuild from :meth:`as_dict` (None: ``raw``, what checkpoints before it used).

        Records from before ``policy_hz`` act at 20 Hz, and under ``raw`` unfiltered (their
        ``time_constant_s`` then applied to residuals only).
        """
        if not data:
            return cls()
        data = dict(data)
        if "policy_hz" not in data and data.get("kind", "raw") == "raw":
            data["time_constant_s"] = None
        return cls(**data)


class ComposedController(Controller):
    """A policy acting through an action interface: executes base + filtered residual.

    ``policy`` is any controller whose action is in the interface's policy box; after each
    :meth:`act`, :attr:`policy_action` is that action (what the learner stores) and
    :attr:`decision` says whether the policy was asked this cycle (False while an action
    is held, ``policy_hz`` below 20).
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
        tau = interface.filter_s
        self._gain = 1.0 if tau <= 0.0 else 1.0 - math.exp(-CONTROL_PERIOD_S / tau)
        self._filtered = np.zeros(2)
        self._cycle = 0
        self.decision = True
        self.policy_action = np.zeros(2, dtype=np.float32)
        self.base_action = np.zeros(2, dtype=np.float32)
        self.correction = np.zeros(2)

    @property
    def residual(self) -> np.ndarray:
        """The filtered policy action this cycle (the correction before any speed scaling)."""
        return self._filtered.copy()

    def bind(self, worker: int) -> None:
        """Seed the wrapped policy's draws for worker ``worker``."""
        bind = getattr(self.policy, "bind", None)
        if bind is not None:
            bind(worker)

    def reset(self, episode) -> None:
        """Start an episode: the filter at zero, the base and the policy reset."""
        self._filtered = np.zeros(2)
        self._cycle = 0
        self.correction = np.zeros(2)
        if self.base is not None:
            self.base.reset(episode)
        self.policy.reset(episode)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """The executed action for the policy's action this cycle."""
        self.decision = self._cycle % self.interface.hold_steps == 0
        self._cycle += 1
        if self.decision:  # two numbers (an ActionError naming the policy otherwise)
            proposed = check_action(
                self.policy.act(observation, context), describe(self.policy), finite=False
            )
            self.policy_action = proposed.astype(np.float32)
        proposed = self.policy_action
        if self._gain < 1.0:
            self._filtered += self._gain * (proposed.astype(np.float64) - self._filtered)
        else:
            self._filtered = proposed.astype(np.float64)
        if self.base is None:
            command = np.clip(self._filtered, self._low, self._high)
            return command.astype(np.float32)
        self.base_action = self.base.act(observation, None)
        correction = self._filtered.copy()
        jerk = self.interface.steer_jerk_mps3
        if jerk is not None:
            speed = abs(float(observation[_VX]))
            rate = jerk * self.params.wheelbase_m / max(speed * speed, 1e-6)
            correction[0] *= min(1.0, rate / self.interface.steer_rate_radps)
        self.correction = correction
        executed = np.clip(self.base_action + correction, self._low, self._high)
        return executed.astype(np.float32)

    def summary(self) -> dict[str, float]:
        """The policy's episode summary."""
        return self.policy.summary() if self.policy is not None else {}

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
