"""The expert's path tracking: the line it tracks and the steering rate that tracks it.

The tracked line is the path shifted by the route's lane change, away from a vehicle
alongside (side clearance) and outwards in tight turns (off-tracking); a Stanley controller
at the front with a curvature feed-forward steers along it.
"""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.contract import PREVIEW_M

PREVIEW = np.array(PREVIEW_M)

SIDE_CLEARANCE_M = 1.0
"""Lateral clearance kept to a vehicle alongside [m]."""

OFFTRACK_MAX_M = 0.5
"""Largest outward shift of the tracked line in a tight turn [m]."""


class PathTracking:
    """Lateral control of :class:`~arcrl_sumo.control.expert.ExpertController`.

    Reads the controller's ``params``, ``lead_s``, ``window_m`` and ``lateral_gain``.
    """

    def _tracked_offset(
        self, agents: np.ndarray, points: np.ndarray, change_offset: float
    ) -> tuple[float, float]:
        """(offset of the tracked line from the path [m, + left], speed of a vehicle alongside).

        The speed alongside is inf where none is close alongside.
        """
        # Side clearance: where the path runs close to a vehicle alongside, hold the lateral
        # clearance and drop back behind it instead of squeezing past (the expert's own lane
        # changes start only into a gap, see ``_lane_change``).
        offset, alongside_v = 0.0, math.inf
        for s, d, v_s, _, heading, length, width, _, existence, mask in agents:
            if change_offset != 0.0:
                break  # a lane change of its own starts only into a gap
            if mask < 0.5 or existence < 0.3 or abs(heading) > 0.5 or abs(d) < 0.5:
                continue
            if abs(s) > 0.5 * (self.params.length_m + length) + 1.0:
                continue  # not alongside
            clearance = abs(d) - 0.5 * (self.params.width_m + width)
            if clearance < SIDE_CLEARANCE_M:
                offset -= math.copysign(min(SIDE_CLEARANCE_M - clearance, 1.0), d)
                alongside_v = min(alongside_v, float(v_s))
        offset = min(max(offset, -1.0), 1.0) + change_offset
        # Off-tracking: tracking with the front bumper on the lane centre, the rear axle
        # runs a smaller radius (by about D^2 kappa / 2, D rear axle to front bumper) and
        # the inner rear corner cuts tight corners. Tracking half of that outwards centres
        # the body on the lane.
        spans = np.hypot(np.diff(points[:3, 0]), np.diff(points[:3, 1]))
        if spans.min() > 0.5:
            first, second = np.arctan2(np.diff(points[:3, 1]), np.diff(points[:3, 0]))
            kappa = math.remainder(second - first, 2.0 * math.pi) / (0.5 * spans.sum())
            reach = self.params.wheelbase_m + self.params.front_overhang_m
            offset -= min(max(0.25 * reach * reach * kappa, -OFFTRACK_MAX_M), OFFTRACK_MAX_M)
        return offset, alongside_v

    def _steering(
        self,
        path: np.ndarray,
        points: np.ndarray,
        v: float,
        steer: float,
        offset: float,
        change_slope: float,
    ) -> tuple[float, float, float]:
        """(steering target [rad], steering rate [rad/s], heading error [rad])."""
        # Lateral: Stanley at the front with a curvature feed-forward taken far enough ahead
        # to cover the actuation delay and the steering-rate limit.
        # (The lane-change offset moves sideways: its slope is the heading to track.)
        lateral = float(path[0]) - offset
        heading_error = float(path[1]) - math.atan(change_slope)
        wheelbase = self.params.wheelbase_m
        lead = self.lead_s * v + 0.5
        curvature = self._curvature(points, lead, self.window_m)
        target = (
            math.atan(wheelbase * curvature)
            - heading_error
            - math.atan(self.lateral_gain * lateral / (v + 0.5))
        )
        target = float(np.clip(target, -self.params.max_steer_rad, self.params.max_steer_rad))
        rate = float(
            np.clip(
                8.0 * (target - steer),
                -self.params.max_steer_rate_rad_s,
                self.params.max_steer_rate_rad_s,
            )
        )
        return target, rate, heading_error

    @staticmethod
    def _curvature(points: np.ndarray, distance: float, window: float) -> float:
        """Path curvature [1/m] around ``distance`` ahead of the front bumper.

        From the headings of the preview polyline (ego frame), differenced over ``window``.
        """
        headings = np.unwrap(np.arctan2(np.diff(points[:, 1]), np.diff(points[:, 0])))
        middles = 0.5 * (PREVIEW[1:] + PREVIEW[:-1])
        before = float(np.interp(distance - 0.5 * window, middles, headings))
        after = float(np.interp(distance + 0.5 * window, middles, headings))
        return (after - before) / window
