"""The expert driver: IDM with signal and yield handling, Stanley path tracking.

Longitudinal: the intelligent driver model behind the leader or a virtual leader at the
stop line (red, amber it can stop for, a stop sign not yet served, a yield with conflicting
traffic, no room beyond the junction). Lateral: a Stanley controller at the front with a
curvature feed-forward.

It tracks the path, follows leaders and obeys signals from the observation (through
:func:`arcrl_sumo.env.decode`); its gap acceptance at yield points reads the tracked agents'
positions from ``info["world"]`` (a privileged demonstrator, as is usual for behavioural
cloning). It is the sanity check that scenarios are solvable.
"""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.control.base import Controller, register
from arcrl_sumo.env import PREVIEW_M, decode
from arcrl_sumo.vehicle import VehicleParams

PREVIEW = np.array(PREVIEW_M)


@register("expert")
class ExpertController(Controller):
    """IDM + stop lines + gap acceptance + pure pursuit.

    Attributes:
        time_headway_s: IDM desired time headway [s].
        min_gap_m: IDM standstill gap [m].
        max_accel_mps2: IDM maximum acceleration [m/s^2].
        comfort_decel_mps2: IDM comfortable deceleration [m/s^2].
        lateral_accel_mps2: Speed in curves keeps lateral acceleration below this [m/s^2].
        accepted_gap_s: Margin between the ego clearing a junction and a conflicting vehicle
            reaching it [s].
        lead_s: Steering feed-forward looks this far ahead in time [s].
        window_m: Path length over which the feed-forward curvature is measured [m].
        lateral_gain: Stanley gain on the lateral error [-].
    """

    def __init__(
        self,
        time_headway_s: float = 1.5,
        min_gap_m: float = 3.0,
        max_accel_mps2: float = 1.5,
        comfort_decel_mps2: float = 2.5,
        lateral_accel_mps2: float = 1.6,
        accepted_gap_s: float = 1.5,
        lead_s: float = 0.0,
        window_m: float = 1.5,
        lateral_gain: float = 1.5,
        params: VehicleParams | None = None,
    ) -> None:
        """Set the driver's parameters."""
        self.lead_s = lead_s
        self.window_m = window_m
        self.lateral_gain = lateral_gain
        self.params = params or VehicleParams()
        self.time_headway_s = time_headway_s
        self.min_gap_m = min_gap_m
        self.max_accel_mps2 = max_accel_mps2
        self.comfort_decel_mps2 = comfort_decel_mps2
        self.lateral_accel_mps2 = lateral_accel_mps2
        self.accepted_gap_s = accepted_gap_s
        self._diag: dict[str, float] = {}
        self._amber_s = 0.0
        self._waited_s = 0.0
        self._stopped_at_sign = False
        self._last_stop = math.inf

    def reset(self, episode) -> None:
        """Forget the previous episode's waiting state."""
        self._centres: dict[str, tuple[float, float]] = {}
        self._path = None
        self._waited_s = 0.0
        self._amber_s = 0.0
        self._stopped_at_sign = False
        self._last_stop = math.inf

    def act(self, observation: np.ndarray, info: dict) -> np.ndarray:
        """IDM acceleration and pure-pursuit steering rate."""
        obs = decode(observation)
        if info and "path" in info:
            self._path = info["path"]
        ego, path, stop, agents = obs["ego"], obs["path"], obs["stop"], obs["agents"]
        v = float(ego[0])
        steer = float(ego[5])
        limit = float(ego[6])
        points = path[2:].reshape(-1, 2)

        # Lateral: Stanley at the front with a curvature feed-forward taken far enough ahead
        # to cover the actuation delay and the steering-rate limit.
        lateral, heading_error = float(path[0]), float(path[1])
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

        # Leader: the nearest agent ahead in the ego's lane.
        gap, leader_v = math.inf, v
        for s, d, v_s, _, heading, length, width, mask in agents:
            if mask < 0.5 or s <= 0.0 or abs(d) > 0.5 * (1.85 + width) + 0.3:
                continue
            candidate = s - 0.5 * (4.8 + length)
            if abs(heading) > 1.0 and candidate > 3.0:
                continue  # crossing traffic is a conflict at the junction, not a leader
            if candidate < gap:
                gap, leader_v = candidate, float(v_s)

        # Stop line: red, amber we can stop for, a stop sign not yet served, or a yield
        # with conflicting traffic; a virtual stationary leader 1 m before the line.
        stop_distance = float(stop[0])
        p_red, p_amber, _p_green = float(stop[2]), float(stop[3]), float(stop[4])
        must_yield, stop_sign = stop[5] > 0.5, stop[6] > 0.5
        if stop_distance > self._last_stop + 5.0:  # a new junction
            self._stopped_at_sign = False
            self._waited_s = 0.0
        self._last_stop = stop_distance
        hold = False
        # Waiting at the line for a permissive turn, the first second of amber means the
        # oncoming traffic stops: clear the junction then, as drivers do (later, stay).
        self._amber_s = self._amber_s + 0.05 if p_amber > 0.5 else 0.0
        world = info.get("world") if info else None
        clearing = (
            self._waited_s > 5.0
            and 0.0 < self._amber_s <= 1.0
            and stop_distance < 2.0
            and world is not None
            and not self._occupied(world, float(stop[7]))
        )
        if stop[1] > 0.5 and not clearing:
            stopping_decel = v * v / max(2.0 * (stop_distance - 1.0), 0.1)
            hold = p_red > 0.5 or (p_amber > 0.5 and stopping_decel < 4.0)
        if stop_sign and not self._stopped_at_sign:
            if stop_distance < 3.0 and v < 0.3:
                self._stopped_at_sign = True
            else:
                hold = True
        yielding = (must_yield or stop_sign) and not hold and not clearing
        if yielding and stop_distance < 40.0 and world is not None:
            hold = self._conflict(world, stop_distance, float(stop[7]), v)
        # Do not block the box: enter a junction only with room for the ego beyond it.
        junction_length = float(stop[7])
        if not hold and stop_distance < 30.0 and math.isfinite(gap):
            room = gap - (stop_distance + junction_length) - 4.8
            if room < 2.0 and leader_v < 3.0:
                hold = True
        if hold and stop_distance > -1.0:
            line_gap = max(stop_distance - 1.5, 0.0) + self.min_gap_m
            if line_gap < gap:
                gap, leader_v = line_gap, 0.0
        if v < 0.3 and hold:
            self._waited_s += 0.05
        accel = self._idm(v, desired, gap, leader_v)
        self._diag = {
            "desired_speed": desired,
            "gap": gap if math.isfinite(gap) else -1.0,
            "hold": float(hold),
            "steer_target": target,
        }
        return np.array([rate, accel], dtype=np.float32)

    def _conflict(self, world, stop_distance: float, junction_length: float, v: float) -> bool:
        """Whether a vehicle reaches the junction ahead before the ego could clear it.

        Uses the tracked agents' positions and velocities relative to the junction centre
        (from ``info["world"]``): gap acceptance against every vehicle approaching it.
        """
        stop = world.signal.stop
        if stop is None:
            return False
        cx, cy = self._junction_centre(world, stop)
        ego = world.ego
        # Time to clear the junction from here, accelerating at the IDM maximum.
        crossing = stop_distance + junction_length + 5.0
        a = self.max_accel_mps2
        clear_s = (-v + math.sqrt(v * v + 2.0 * a * crossing)) / a
        for agent in world.agents:
            dx, dy = cx - agent.x, cy - agent.y
            distance = math.hypot(dx, dy)
            if distance > 80.0:
                continue
            along = math.remainder(agent.yaw - ego.yaw_rad, 2.0 * math.pi)
            ahead = (agent.x - ego.x_m) * math.cos(ego.yaw_rad) + (agent.y - ego.y_m) * math.sin(
                ego.yaw_rad
            )
            if abs(along) < 0.5 and ahead < stop_distance + 2.0:
                continue  # queued with the ego on its own approach
            closing = (
                agent.speed
                * (math.cos(agent.yaw) * dx + math.sin(agent.yaw) * dy)
                / max(distance, 1e-3)
            )
            inside = distance < 0.5 * junction_length + 2.0
            if inside and agent.speed > 0.5 and closing > -1.0:
                return True  # in the junction, not yet leaving it
            if closing < 1.0:
                continue  # moving away or standing
            arrival = max(distance - 0.5 * junction_length, 0.0) / closing
            if arrival < clear_s + self.accepted_gap_s:
                return True
        return False

    def _occupied(self, world, junction_length: float) -> bool:
        """Whether any vehicle stands or moves inside the junction ahead."""
        stop = world.signal.stop
        if stop is None:
            return False
        cx, cy = self._junction_centre(world, stop)
        reach = 0.5 * junction_length + 2.0
        return any(math.hypot(a.x - cx, a.y - cy) < reach for a in world.agents)

    def _junction_centre(self, world, stop) -> tuple[float, float]:
        cached = self._centres.get(stop.junction_id)
        if cached is None:
            x0, y0, _ = self._path.point_at(stop.s_m)
            x1, y1, _ = self._path.point_at(stop.junction_s_m)
            cached = self._centres[stop.junction_id] = (0.5 * (x0 + x1), 0.5 * (y0 + y1))
        return cached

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
        return float(np.clip(accel, self.params.min_accel_mps2, self.params.max_accel_mps2))

    def diagnostics(self) -> dict[str, float]:
        """Desired speed, gap to the (virtual) leader, hold flag, steering target."""
        return dict(self._diag)
