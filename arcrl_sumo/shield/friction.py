"""The shield's friction bound: an estimate from what the ego itself measures.

The shield plans braking (its backup manoeuvre, the emergency stop, the signal barrier) and
other vehicles' braking with a tyre-road friction coefficient. It may not read the true
friction: a mid-episode weather shift is unannounced. It starts from the friction
announced with the episode (its start conditions; dry road, 1.0, unless the episode starts
wet) and tightens from the ego's own measurements:

- While the anti-lock brakes hold a wheel at the friction peak (``abs_active``, or
  ``wheels_locked`` with ABS off) the tyres deliver what the road allows: the friction used
  then, u = sqrt((a_x + R / m)^2 + a_y^2) / (g cos(grade)), with R the car's own drag,
  rolling and grade resistance, measures mu. Once such an event has lasted
  :data:`EVENT_STEPS` cycles the bound falls to its peak u, when that is below
  :data:`TIGHTEN_BELOW` of the current bound; events below :data:`MIN_SPEED_MPS` do not
  count (at full and partial ABS braking on 0.38 to
  1.0 the measurement reads mu to within 7 %, never above it,
  ``tests/test_shield_friction.py``).
- Outside such events the road has delivered u without reaching its limit, so the bound
  never stays below the largest u measured since (it rises back, at most to the start
  value).

Nothing else lowers it: before the first braking at the limit after an unannounced shift
the shield still plans with the start value, so the first hard braking on a newly slippery
road is where it learns; ``tests/test_shield_friction.py`` measures how many cycles that
takes (:data:`EVENT_STEPS` after the first cycle with ABS).
"""

from __future__ import annotations

import math

from arcrl_sumo.vehicle import GRAVITY, VehicleParams, VehicleState
from arcrl_sumo.vehicle.model import resistance_force

EVENT_STEPS = 2
"""Cycles an ABS (or locked-wheel) event must last before it counts as a measurement [-]."""

TIGHTEN_BELOW = 0.9
"""A measurement lowers the bound only when below this fraction of it (the measurement's
own error is about 7 %; dry-road ABS stops leave the bound where it was) [-]."""

MIN_SPEED_MPS = 5.0
"""Measurements need the car rolling: below this an ABS event is not counted (anti-lock
control fades out near standstill, and the slip signal with it) [m/s]."""

MIN_FRICTION = 0.1
"""The bound never falls below this (ice) [-]."""


class FrictionEstimator:
    """The friction bound of one episode, updated once per control cycle.

    Example:
        >>> estimator = FrictionEstimator(VehicleParams())
        >>> estimator.reset(1.0)
        >>> bound = estimator.update(world.ego, world.grade_rad)
    """

    def __init__(self, params: VehicleParams | None = None) -> None:
        """An estimator for the ego ``params`` at the dry-road value (then :meth:`reset`)."""
        self.params = params or VehicleParams()
        self.start = 1.0
        self.bound = 1.0
        self._event_steps = 0
        self._event_peak = 0.0

    def reset(self, start_friction: float) -> None:
        """Start an episode with its announced friction (the upper end of the bound)."""
        if not start_friction > 0.0:
            raise ValueError(f"start friction must be > 0, got {start_friction}")
        self.start = self.bound = float(start_friction)
        self._event_steps = 0
        self._event_peak = 0.0

    def update(self, ego: VehicleState, grade_rad: float = 0.0) -> float:
        """Take this cycle's measurement of the ego; returns the bound."""
        p = self.params
        tyres = ego.ax_mps2 + resistance_force(p, ego.vx_mps, grade_rad) / p.mass_kg
        used = math.hypot(tyres, ego.ay_mps2) / (GRAVITY * math.cos(grade_rad))
        if (ego.abs_active or ego.wheels_locked) and ego.vx_mps >= MIN_SPEED_MPS:
            self._event_steps += 1
            self._event_peak = max(self._event_peak, used)
            if self._event_steps >= EVENT_STEPS and self._event_peak < TIGHTEN_BELOW * self.bound:
                self.bound = max(self._event_peak, MIN_FRICTION)
        else:
            self._event_steps = 0
            self._event_peak = 0.0
            if used > self.bound:
                self.bound = min(used, self.start)
        return self.bound
