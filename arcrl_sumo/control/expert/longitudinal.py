"""The expert's speed: IDM behind the leader or a virtual leader where it must hold.

The desired speed (the limit, slowed for the curvature ahead, out of a turn and beside a
moving neighbour), the leader in the ego's lane, the stop line (red, amber it can stop for,
a stop sign not yet served, a yield), not blocking the box, the virtual stationary leader
at the nearest hold point, and the intelligent driver model's acceleration.
"""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.contract import CONTROL_PERIOD_S
from arcrl_sumo.control.expert.lateral import PREVIEW

ALIGNED_RAD = 0.15
"""Heading error below which the expert accelerates out of a turn [rad]."""

HURRY_ACCEL_MPS2 = 2.5
"""Acceleration with which the expert clears the way of a crossing vehicle it is already in
front of inside a junction (rather than creeping on at the IDM's) [m/s^2]."""


class LongitudinalControl:
    """Longitudinal control of :class:`~arcrl_sumo.control.expert.ExpertController`.

    Reads the controller's IDM parameters and ``params``; keeps the stop-line state
    (``_last_stop``, ``_stopped_at_sign``, ``_amber_s``, ``_waited_s``).
    """

    def _desired_speed(
        self,
        points: np.ndarray,
        v: float,
        limit: float,
        heading_error: float,
        alongside_v: float,
    ) -> float:
        """The speed the expert would drive at without a leader [m/s]."""
        # Desired speed: the limit, slowed for the curvature ahead.
        desired = limit
        headings = np.arctan2(np.diff(points[:, 1]), np.diff(points[:, 0]))
        spans = np.hypot(np.diff(points[:, 0]), np.diff(points[:, 1]))
        turns = np.abs(np.diff(np.unwrap(headings)))
        for k, turn in enumerate(turns):
            if PREVIEW[k + 1] > 15.0 + 5.0 * v:
                break
            curvature = turn / max(0.5 * (spans[k] + spans[k + 1]), 1.0)
            if curvature > 1e-4:
                desired = min(desired, math.sqrt(self.lateral_accel_mps2 / curvature))

        # Out of a turn, speed up only once aligned with the path again (Stanley's heading
        # error decays slower than the speed would grow, and the car runs wide).
        if abs(heading_error) > ALIGNED_RAD:
            desired = min(desired, max(v, 3.0))

        if math.isfinite(alongside_v) and alongside_v > 3.0:
            desired = min(desired, alongside_v - 1.5)  # let a moving neighbour pass
        return desired

    def _leader(self, agents: np.ndarray, v: float) -> tuple[float, float]:
        """(gap to the leader [m] or inf, its speed [m/s]; the ego's speed without one)."""
        # Leader: the nearest agent ahead in the ego's lane.
        gap, leader_v = math.inf, v
        for s, d, v_s, _, heading, length, width, _, existence, mask in agents:
            if (
                mask < 0.5
                or existence < 0.3
                or s <= 0.0
                or abs(d) > 0.5 * (self.params.width_m + width) + 0.3
            ):
                continue
            candidate = s - 0.5 * (self.params.length_m + length)
            if abs(heading) > 1.0 and candidate > 3.0:
                continue  # crossing traffic is a conflict at the junction, not a leader
            if candidate < gap:
                gap, leader_v = candidate, float(v_s)
        return gap, leader_v

    def _line_hold(self, stop: np.ndarray, v: float) -> tuple[float, float, bool, float, bool]:
        """The stop line ahead, and whether to hold before it.

        Returns (distance to the stop line [m], length of the junction beyond it [m],
        signalised, distance ahead to stop at [m] or inf, yielding: gap acceptance decides
        at the line). Updates the stop-sign and amber state.
        """
        # Stop line: red, amber we can stop for, a stop sign not yet served, or a yield
        # with conflicting traffic; a virtual stationary leader before the line.
        stop_distance = float(stop[0])
        p_red, p_amber = float(stop[2]), float(stop[3])
        signalised, must_yield, stop_sign = stop[1] > 0.5, stop[5] > 0.5, stop[6] > 0.5
        junction_length = float(stop[7])
        if stop_distance > self._last_stop + 5.0:  # a new junction
            self._stopped_at_sign = False
        self._last_stop = stop_distance
        # Waiting at the line for a permissive turn, the first second of amber means the
        # oncoming traffic stops: clear the junction then, as drivers do (later, stay).
        self._amber_s = self._amber_s + CONTROL_PERIOD_S if p_amber > 0.5 else 0.0
        clearing = self._waited_s > 5.0 and 0.0 < self._amber_s <= 1.0 and stop_distance < 2.0
        hold_at = math.inf  # distance ahead of the front bumper to stop at [m]
        if signalised and not clearing:
            stopping_decel = v * v / max(2.0 * (stop_distance - 1.0), 0.1)
            if p_red > 0.5 or (p_amber > 0.5 and stopping_decel < 4.0):
                hold_at = stop_distance - 1.5
        if stop_sign and not self._stopped_at_sign:
            if stop_distance < 3.0 and v < 0.3:
                self._stopped_at_sign = True
            else:
                hold_at = min(hold_at, stop_distance - 1.5)
        yielding = (must_yield or stop_sign or clearing) and not math.isfinite(hold_at)
        return stop_distance, junction_length, signalised, hold_at, yielding

    def _box_hold(
        self,
        hold_at: float,
        stop_distance: float,
        junction_length: float,
        gap: float,
        leader_v: float,
    ) -> float:
        """The hold point, at the line where there is no room beyond the junction [m]."""
        # Do not block the box: enter a junction only with room for the ego beyond it.
        if not math.isfinite(hold_at) and stop_distance < 30.0 and math.isfinite(gap):
            room = gap - (stop_distance + junction_length) - self.params.length_m
            if room < 2.0 and leader_v < 3.0:
                hold_at = stop_distance - 1.5
        return hold_at

    def _virtual_leader(
        self,
        gap: float,
        leader_v: float,
        hold_at: float,
        stop_distance: float,
        change_hold: float,
        in_junction_hold: float,
    ) -> tuple[float, float, float]:
        """(gap [m], leader speed [m/s], hold point [m]) with a standing leader where it holds.

        The nearest of the leader and the hold points (at the line, before the lane change,
        inside the junction) is the one followed.
        """
        if math.isfinite(hold_at) and stop_distance > 0.0:  # not yet across the line
            line_gap = max(hold_at, 0.0) + self.min_gap_m
            if line_gap < gap:
                gap, leader_v = line_gap, 0.0
        if change_hold + self.min_gap_m < gap:  # no gap yet for the route's lane change
            gap, leader_v = change_hold + self.min_gap_m, 0.0
        if math.isfinite(in_junction_hold) and in_junction_hold + self.min_gap_m < gap:
            gap, leader_v = in_junction_hold + self.min_gap_m, 0.0
            hold_at = min(hold_at, in_junction_hold)
        return gap, leader_v, hold_at

    def _count_wait(self, v: float, hold_at: float) -> None:
        """Add this cycle to the time waited at a hold point (reset once moving on)."""
        if v < 0.3 and math.isfinite(hold_at):
            self._waited_s += CONTROL_PERIOD_S
        elif v > 2.0:
            self._waited_s = 0.0

    def _acceleration(
        self,
        v: float,
        desired: float,
        gap: float,
        leader_v: float,
        hurry: bool,
        in_junction_hold: float,
        leader_gap: float,
    ) -> float:
        """The IDM's acceleration, brisker clearing a crossing's way, firmer inside [m/s^2]."""
        accel = self._idm(v, desired, gap, leader_v)
        if hurry and not math.isfinite(in_junction_hold) and leader_gap > 8.0:
            # Briskly, but not beyond the speed the turn allows.
            accel = max(accel, min(HURRY_ACCEL_MPS2, 2.0 * (desired - v)))
        if math.isfinite(in_junction_hold):
            # IDM closes in on a standing obstacle gently at low speed; inside the junction
            # brake at least as hard as stopping at the hold point takes.
            accel = min(accel, -v * v / (2.0 * max(in_junction_hold, 0.1)))
        return accel

    def _idm(self, v: float, desired: float, gap: float, leader_v: float) -> float:
        a, b = self.max_accel_mps2, self.comfort_decel_mps2
        free = 1.0 - (v / max(desired, 0.1)) ** 4
        interaction = 0.0
        if math.isfinite(gap):
            s_star = self.min_gap_m + max(
                0.0, v * self.time_headway_s + v * (v - leader_v) / (2.0 * math.sqrt(a * b))
            )
            interaction = (s_star / max(gap, 0.1)) ** 2
        accel = a * (free - interaction)
        if math.isfinite(gap) and accel < 0.0:
            # ACC model (Treiber and Kesting, Traffic Flow Dynamics, 2013, sec. 11.3.7):
            # the constant-acceleration heuristic keeps a vehicle cutting in close but
            # faster than the ego from causing an emergency stop (followers would hit us).
            closing = max(v - leader_v, 0.0)
            cah = -closing * closing / (2.0 * max(gap, 0.1))
            if accel < cah:
                accel = 0.01 * accel + 0.99 * (cah + b * math.tanh((accel - cah) / b))
        return float(np.clip(accel, self.params.min_accel_mps2, self.params.max_accel_mps2))
