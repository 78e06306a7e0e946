"""The expert driver: IDM with signal and yield handling, Stanley path tracking.

Longitudinal: the intelligent driver model behind the leader or a virtual leader at the
stop line (red, amber it can stop for, a stop sign not yet served, a yield with conflicting
traffic, no room beyond the junction). Lateral: a Stanley controller at the front with a
curvature feed-forward, tracking a line shifted outwards in tight turns so that the rear
does not cut the corner.

Gap acceptance knows each vehicle's way through the junction: from its lane and route, the
movement it takes and where that meets the ego's path (:mod:`arcrl_sumo.sim.conflicts`),
and so when it gets there; a red light for that movement keeps it away. A vehicle whose
lane is not known is extrapolated along its heading (or its circle when turning). Gap
acceptance goes on inside a junction until the ego could no longer stop before the
conflict (vehicles too far away to see from the stop line arrive while it crosses); at a
permissive signal it drives in to SUMO's own waiting point for the turn (an internal
junction) where the conflict lies beyond it, as drivers turning left do, and clears the
junction when its signal ends. With right of way it still brakes for a vehicle that is not
giving way (one that cannot stop before the conflict point, or is not slowing down on its
way there). Already in the way of a vehicle crossing from the side inside a junction, it
clears it briskly; in the way of one coming head-on or crossing ahead of its front, it
stays where it is.

For the route's lane changes the expert keeps to the entry lane until the target lane has a
gap, then moves across within a few seconds; without a gap it waits before the end of the
edge, or behind the tail of a queue standing in the target lane (beside the queue no gap
opens while it moves a few metres a cycle; behind it, the room to the tail is the move's).
A gap is room behind for a vehicle of the target lane to brake to the ego's speed once the
ego reaches into its lane (from then on the co-simulation has it follow the ego; while the
ego is slow and not yet across, it has one stop behind the ego to let it in). Inside a
junction it stops short of a standing vehicle's footprint even while it clears the way of
one crossing from the side.

It tracks the path, follows leaders and obeys signals from the observation (through
:func:`arcrl_sumo.contract.decode`); its gap acceptance (yield points, lane changes) reads the
tracked agents' positions from ``context.world`` (a privileged demonstrator, as is usual
for behavioural cloning). It is the sanity check that scenarios are solvable.
"""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.contract import CONTROL_PERIOD_S, PREVIEW_M, StepContext, decode
from arcrl_sumo.control.base import Controller, register
from arcrl_sumo.sim import conflicts
from arcrl_sumo.sim.giveway import FOLLOWER_MARGIN_M
from arcrl_sumo.vehicle import VehicleParams

PREVIEW = np.array(PREVIEW_M)

ALIGNED_RAD = 0.15
"""Heading error below which the expert accelerates out of a turn [rad]."""

SIDE_CLEARANCE_M = 1.0
"""Lateral clearance kept to a vehicle alongside [m]."""

STANDING_MARGIN_M = 0.4
"""Clearance kept to a standing vehicle whose footprint covers the path ahead [m]."""

STANDING_HOLD_M = 0.3
"""Inside a junction, the expert stops this far short of where a standing vehicle's
footprint (with its clearance) covers the path [m]."""

PASSING_MARGIN_M = 0.15
"""Clearance kept when passing a standing vehicle side by side (parallel to the path, as
one waiting to turn in the junction's opposite lane) [m]."""

PARALLEL_RAD = 0.3
"""A vehicle heading within this of the path (either way) is side by side with it [rad]."""

OFFTRACK_MAX_M = 0.5
"""Largest outward shift of the tracked line in a tight turn [m]."""

CONFLICT_HOLD_M = 2.0
"""Inside a junction the expert waits this far before a conflict point [m]."""

WAIT_INSIDE_M = 8.0
"""At a permissive signal, a first conflict this far beyond the stop line leaves room to
wait inside the junction (as drivers turning left do) [m]."""

INSIDE_MIN_M = 3.0
"""Waiting inside a junction at SUMO's waiting point is worth it only this far beyond the
stop line [m] (nearer, the expert waits at the line)."""

TURNING_RAD_S = 0.1
"""A vehicle turning faster than this is extrapolated along its circle [rad/s]."""

HURRY_ACCEL_MPS2 = 2.5
"""Acceleration with which the expert clears the way of a crossing vehicle it is already in
front of inside a junction (rather than creeping on at the IDM's) [m/s^2]."""

HEAD_ON_RAD = 2.2
"""A vehicle heading more than this away from the ego's heading comes head-on [rad]."""

INSIDE_STOP_DECEL_MPS2 = 3.0
"""Inside a junction, already nearer a conflict than :data:`CONFLICT_HOLD_M`, the expert
stops at this deceleration [m/s^2]."""

HOLD_DECEL_MPS2 = 6.0
"""Inside a junction, a conflict point still counts only if the ego can stop before it at
this deceleration; nearer than that the ego is committed and drives on [m/s^2]."""

LANE_CHANGE_GAP_S = 1.0
"""Time gap kept to a vehicle behind in the target lane when changing in front of it [s]."""

LANE_CHANGE_BRAKE_MPS2 = 3.0
"""A vehicle behind in the target lane may have to brake this hard to the ego's speed when
it sees the ego reach into its lane [m/s^2]."""

LANE_CHANGE_TIME_S = 3.0
"""A lane change the expert starts takes this long at its speed then, within
:data:`LANE_CHANGE_MIN_M` and :data:`LANE_CHANGE_MAX_M` per lane [s]."""

LANE_CHANGE_MIN_M = 20.0
"""Shortest distance over which the expert moves across one lane [m]."""

LANE_CHANGE_MAX_M = 40.0
"""Longest distance over which the expert moves across one lane [m]."""

LANE_CHANGE_ABORT = 0.3
"""Before this fraction of its move across, the expert goes back if the gap closes [-]."""

LANE_CHANGE_WAIT_M = 12.0
"""Without a gap, the expert waits this far before the end of the edge (the junction is
entered from the route's lane only) [m]."""

LANE_CHANGE_SLOW_MPS = 4.0
"""Below this speed a lane change that would not end before the edge does is made over the
room left, down to :data:`LANE_CHANGE_SHORTEST_M` per lane [m/s]."""

LANE_CHANGE_SHORTEST_M = 11.0
"""Shortest move across one lane, from a standstill (the steering limit allows it) [m]."""

QUEUE_SPEED_MPS = 2.0
"""A vehicle of the target lane slower than this, ahead of the ego, is in a queue there [m/s]."""

QUEUE_JOIN_DECEL_MPS2 = 3.0
"""Without a gap, the expert stops behind the target lane's queue where it can at this
deceleration (else it goes on to wait before the end of the edge) [m/s^2]."""

AGENT_YIELD_DECEL_MPS2 = 3.0
"""A vehicle that cannot stop before a conflict point at this deceleration, or is not
slowing on its way there, is taken not to yield to the ego's right of way [m/s^2]."""


@register("expert")
class ExpertController(Controller):
    """IDM + stop lines + gap acceptance + pure pursuit.

    Attributes:
        time_headway_s: IDM desired time headway [s].
        min_gap_m: IDM standstill gap [m].
        max_accel_mps2: IDM maximum acceleration [m/s^2].
        comfort_decel_mps2: IDM comfortable deceleration [m/s^2].
        lateral_accel_mps2: Speed in curves keeps lateral acceleration below this [m/s^2].
        accepted_gap_s: Margin between the ego clearing a conflict point and a conflicting
            vehicle reaching it [s].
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
        self._points: dict[str, np.ndarray] = {}
        self._path = None
        self._stopped_at_sign = False
        self._last_stop = math.inf
        self._amber_s = 0.0
        self._waited_s = 0.0
        self._yield_junction = ""
        self._speeds: dict[str, float] = {}
        self._accels: dict[str, float] = {}
        self._yaws: dict[str, float] = {}
        self._turns: dict[str, float] = {}
        self._odometer = 0.0
        self._change: tuple[float, float, float] | None = None
        self._changes_done: set[float] = set()
        self._network: str | None = None

    def reset(self, episode) -> None:
        """Forget the previous episode's waiting state."""
        self._points = {}
        self._path = None
        self._stopped_at_sign = False
        self._last_stop = math.inf
        self._amber_s = 0.0
        self._waited_s = 0.0
        self._yield_junction = ""
        self._speeds = {}
        self._accels = {}
        self._yaws = {}
        self._turns = {}
        self._odometer = 0.0
        self._change = None
        self._changes_done = set()
        setup = getattr(episode, "setup", None)
        self._network = getattr(setup, "network_path", None)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """IDM acceleration and pure-pursuit steering rate."""
        obs = decode(observation)
        if context is not None:
            self._path = context.path
        ego, path, stop, agents = obs["ego"], obs["path"], obs["stop"], obs["agents"]
        v = float(ego[0])
        steer = float(ego[5])
        limit = float(ego[6])
        points = path[2:].reshape(-1, 2)
        world = context.world if context is not None else None
        self._odometer += v * CONTROL_PERIOD_S

        # The route's lane changes: the expert stays in the entry lane until the target lane
        # has a gap, then moves across over a few seconds (not over the path's blend).
        change_offset, change_slope, change_hold = 0.0, 0.0, math.inf
        if world is not None and self._path is not None:
            change_offset, change_slope, change_hold = self._lane_change(world, v, agents)

        # Side clearance: where the path runs close to a vehicle alongside, hold the lateral
        # clearance and drop back behind it instead of squeezing past (the expert's own lane
        # changes start only into a gap, see above).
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
        leader_gap = gap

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
        if world is not None:
            self._track_accelerations(world)
        ahead_stop = world.signal.stop if world is not None else None
        # Gap acceptance at the line: wait there, or, at a permissive signal whose first
        # conflict lies well inside the junction, drive in and wait before that point.
        if yielding and stop_distance < 40.0 and ahead_stop is not None and self._path:
            self._yield_junction = ahead_stop.junction_id
            conflict = self._first_conflict(world, ahead_stop, v, desired)
            if conflict is not None:
                known = self._junction(ahead_stop)
                if known is not None:
                    wait = known.wait_m
                    # Inside only where SUMO splits the ego's way to wait for oncoming
                    # traffic (an internal junction), with the conflict beyond it.
                    # (The oncoming lanes' conflict point lies just beyond that point:
                    # wait at it, or short of the conflict by the usual margin.)
                    wait_at = math.inf if wait is None else wait - world.front_s_m
                    inside_at = min(wait_at - 0.5, conflict - CONFLICT_HOLD_M)
                    inside = (
                        signalised
                        and conflict > wait_at - 1.0
                        and inside_at > stop_distance + INSIDE_MIN_M
                    )
                    hold_at = inside_at if inside else stop_distance - 1.5
                else:
                    inside = signalised and conflict - stop_distance > WAIT_INSIDE_M
                    hold_at = conflict - CONFLICT_HOLD_M if inside else stop_distance - 1.5
        elif not math.isfinite(hold_at) and stop_distance < 50.0 and ahead_stop and self._path:
            # Right of way is ours: still brake for a vehicle that is not giving it.
            conflict = self._first_conflict(world, ahead_stop, v, desired, committed=True)
            if conflict is not None:
                hold_at = conflict - CONFLICT_HOLD_M
        # Inside the junction: keep checking until too close to stop before the conflict
        # point (vehicles beyond the view at the line arrive while the ego crosses).
        current = self._current_junction(world)
        in_junction_hold, hurry = math.inf, False
        if current is not None:
            # Its own signal no longer green (waiting inside for a permissive turn): the
            # others stop, the ego clears the junction briskly.
            phase_over = False
            if current.tls_id:
                state = (getattr(world, "signal_states", None) or {}).get(current.tls_id, "")
                phase_over = bool(state) and state[current.link_index] in "yru"
            committed = current.junction_id != self._yield_junction or phase_over
            conflict, hurry, blocked, standing = self._conflicts(
                world, current, v, desired, committed=committed
            )
            hurry |= phase_over and not blocked
            if conflict is not None and v * v / (2.0 * HOLD_DECEL_MPS2) < conflict:
                # Wait before the point; already nearer, stop as soon as that is comfortable
                # (not creeping on up to it), short of it all the same.
                room = conflict - CONFLICT_HOLD_M
                stopping = v * v / (2.0 * INSIDE_STOP_DECEL_MPS2)
                in_junction_hold = room if room > 0.3 else min(max(conflict - 0.3, 0.0), stopping)
                known = self._junction(current)
                wait = known.wait_m if known is not None else None
                if wait is not None and 0.5 < wait - world.front_s_m < in_junction_hold + 0.5:
                    in_junction_hold = wait - world.front_s_m - 0.5  # SUMO's waiting point
            elif blocked:
                in_junction_hold, hurry = 0.0, False  # stay: driving on closes in on it
            elif standing < math.inf:
                # Committed to clear a crossing's way, it still stops short of a standing
                # vehicle ahead (the crossing one can brake, that one cannot move).
                in_junction_hold, hurry = max(standing - STANDING_HOLD_M, 0.0), False
        # Do not block the box: enter a junction only with room for the ego beyond it.
        if not math.isfinite(hold_at) and stop_distance < 30.0 and math.isfinite(gap):
            room = gap - (stop_distance + junction_length) - self.params.length_m
            if room < 2.0 and leader_v < 3.0:
                hold_at = stop_distance - 1.5
        if math.isfinite(hold_at) and stop_distance > 0.0:  # not yet across the line
            line_gap = max(hold_at, 0.0) + self.min_gap_m
            if line_gap < gap:
                gap, leader_v = line_gap, 0.0
        if change_hold + self.min_gap_m < gap:  # no gap yet for the route's lane change
            gap, leader_v = change_hold + self.min_gap_m, 0.0
        if math.isfinite(in_junction_hold) and in_junction_hold + self.min_gap_m < gap:
            gap, leader_v = in_junction_hold + self.min_gap_m, 0.0
            hold_at = min(hold_at, in_junction_hold)
        if v < 0.3 and math.isfinite(hold_at):
            self._waited_s += CONTROL_PERIOD_S
        elif v > 2.0:
            self._waited_s = 0.0
        accel = self._idm(v, desired, gap, leader_v)
        if hurry and not math.isfinite(in_junction_hold) and leader_gap > 8.0:
            # Briskly, but not beyond the speed the turn allows.
            accel = max(accel, min(HURRY_ACCEL_MPS2, 2.0 * (desired - v)))
        if math.isfinite(in_junction_hold):
            # IDM closes in on a standing obstacle gently at low speed; inside the junction
            # brake at least as hard as stopping at the hold point takes.
            accel = min(accel, -v * v / (2.0 * max(in_junction_hold, 0.1)))
        finite = _finite_or_minus_one
        self._diag = {
            "desired_speed": desired,
            "gap": finite(gap),
            "hold": float(math.isfinite(hold_at)),
            "steer_target": target,
            "leader_gap": finite(leader_gap),
            "line_hold": finite(hold_at),
            "junction_hold": finite(in_junction_hold),
            "change_hold": finite(change_hold),
            "change_offset": change_offset,
        }
        return np.array([rate, accel], dtype=np.float32)

    # -- gap acceptance ------------------------------------------------------------------

    def _junction_points(self, stop) -> np.ndarray:
        """(x, y, s, sweep, heading) every metre of the ego's path through a junction and on.

        The points run from 2 m before the stop line to 6 m beyond the junction; heading is
        the path's [rad].

        Sweep: how far the body's inner side runs inside the front bumper's path in the
        turn there, beyond what the outward shift of the tracked line makes up for (a
        quarter of D^2 kappa, D rear axle to front bumper, at most
        :data:`OFFTRACK_MAX_M`) [m].
        """
        cached = self._points.get(stop.junction_id)
        if cached is None:
            s_values = np.arange(stop.s_m - 2.0, stop.junction_s_m + 6.0, 1.0)
            poses = np.array([self._path.point_at(s) for s in s_values]).reshape(-1, 3)
            headings = np.pad(np.unwrap(poses[:, 2]), 2, mode="edge")
            kappa = np.abs(headings[4:] - headings[:-4]) / 4.0  # over 4 m: points 1 m apart
            reach = self.params.wheelbase_m + self.params.front_overhang_m
            sweep = np.minimum(0.25 * reach * reach * kappa, OFFTRACK_MAX_M)
            cached = np.column_stack([poses[:, :2], s_values, sweep, poses[:, 2]])
            self._points[stop.junction_id] = cached
        return cached

    def _junction(self, stop) -> conflicts.JunctionConflicts | None:
        """The conflict zones of a junction on the route (None without the network file)."""
        if self._network is None:
            return None
        return conflicts.for_path(self._network, self._path, stop)

    def _current_junction(self, world):
        """The stop point of the junction the front bumper is in, or None."""
        if world is None or self._path is None:
            return None
        return self._path.junction_at(world.front_s_m)

    def _lane_change(self, world, v: float, agents: np.ndarray) -> tuple[float, float, float]:
        """The line to track through the route's lane change, and where to wait for a gap.

        Returns (offset of the line from the path [m, + left], its slope along the path
        [-], distance ahead to wait at [m] or inf). The expert keeps to the entry lane
        (offset against the path's blend) until :meth:`_target_lane_clear`, then moves
        across over :data:`LANE_CHANGE_TIME_S` at its speed; without a gap it waits before
        the end of the edge. The offset is 0 once across.
        """
        front_s = world.front_s_m
        for change in self._path.lane_changes:
            if change.s_start_m in self._changes_done:
                continue
            if change.s_start_m - front_s > 60.0:
                break
            end = self._edge_end(change)
            if front_s > end:
                self._changes_done.add(change.s_start_m)
                continue
            path_shift, path_slope = change.blend_at(front_s)  # the path's blend
            active = self._change is not None and self._change[0] == change.s_start_m
            q = 0.0
            if active:
                q = min((self._odometer - self._change[1]) / self._change[2], 1.0)
            tail = self._queue_tail(world, change, end) if q < LANE_CHANGE_ABORT else math.inf
            # Room for the move: to the end of the edge, or to the target lane's queue.
            room = min(end - front_s, tail - self.min_gap_m)
            if (
                active
                and q < LANE_CHANGE_ABORT
                and not self._target_lane_clear(world, change, v, room)
            ):
                self._change, active = None, False  # the gap closed: back into the lane
            if not active:
                free = not any(
                    m > 0.5 and 0.0 < a_s < 20.0 and abs(a_d) < 1.5 for a_s, a_d, *_, m in agents
                )  # nothing close ahead: a start from rest moves on
                if (
                    front_s > change.s_start_m - 5.0
                    and (v > 2.0 or free)
                    and self._target_lane_clear(world, change, v, room)
                ):
                    across = _lane_change_distance(v, change.lanes, room)
                    self._change = (change.s_start_m, self._odometer, across)
                    active = True
                else:
                    hold = end - LANE_CHANGE_WAIT_M - front_s
                    hold = max(hold, 0.0) if hold < 60.0 else math.inf
                    return (
                        -change.side * path_shift,
                        -change.side * path_slope,
                        min(hold, self._queue_join(change, v, front_s, tail)),
                    )
            if q >= 1.0 and front_s >= change.s_end_m:
                self._changes_done.add(change.s_start_m)
                self._change = None
                return 0.0, 0.0, math.inf
            shift = change.offset_m * q * q * (3.0 - 2.0 * q)
            slope = change.offset_m * 6.0 * q * (1.0 - q) / self._change[2]
            return change.side * (shift - path_shift), change.side * (slope - path_slope), math.inf
        return 0.0, 0.0, math.inf

    def _queue_tail(self, world, change, end: float) -> float:
        """Distance from the front bumper to the rear of the target lane's queue, or inf [m].

        The queue's tail is the rearmost vehicle of the target lane ahead of the ego's front
        (and before the end of the edge) slower than :data:`QUEUE_SPEED_MPS`.
        """
        ego = world.ego
        c, s = math.cos(ego.yaw_rad), math.sin(ego.yaw_rad)
        front = self.params.cg_to_front_bumper_m
        tail = math.inf
        for agent in world.agents:
            if agent.speed >= QUEUE_SPEED_MPS:
                continue
            if abs(math.remainder(agent.yaw - ego.yaw_rad, 2.0 * math.pi)) > 0.5:
                continue
            dx, dy = agent.x - ego.x_m, agent.y - ego.y_m
            if abs((dy * c - dx * s) * change.side - change.offset_m) > 1.6:
                continue  # not in the target lane
            rear = dx * c + dy * s - 0.5 * agent.length - front
            if 0.0 < rear < min(tail, end - world.front_s_m):
                tail = rear
        return tail

    def _queue_join(self, change, v: float, front_s: float, tail: float) -> float:
        """Where to wait behind the target lane's queue, or inf [m ahead of the front].

        Waiting beside a queue, the ego would need a gap to open in a lane that may move a
        few metres a cycle (a left-turn lane behind a permissive turn). Behind its tail the
        lane's next vehicle stops to let the slow ego in
        (:meth:`CoSimulation._lane_change_courtesy
        <arcrl_sumo.sim.cosim.CoSimulation._lane_change_courtesy>`), and the move across
        needs only room ahead to the tail: :data:`LANE_CHANGE_SHORTEST_M` per lane and the
        minimum gap. Only where the ego can stop there at :data:`QUEUE_JOIN_DECEL_MPS2` (or
        stands there already), on the change's edge (the move starts from it).
        """
        join = tail - LANE_CHANGE_SHORTEST_M * change.lanes - self.min_gap_m
        if not math.isfinite(join) or front_s + join < change.s_start_m - 5.0:
            return math.inf
        if join < -2.0 or v * v > 2.0 * QUEUE_JOIN_DECEL_MPS2 * (max(join, 0.0) + 0.5):
            return math.inf  # too close to stop behind it: on to the end of the edge
        return max(join, 0.0)

    def _edge_end(self, change) -> float:
        """Arc length where the edge of a lane change ends (its junction's stop line) [m]."""
        for stop in self._path.stops:
            if stop.s_m > change.s_start_m:
                return stop.s_m
        return self._path.length_m

    def _target_lane_clear(self, world, change, v: float, room: float | None = None) -> bool:
        """Whether the ego can move across now.

        The vehicles of a lane moved into follow the ego once its side reaches into their
        lane (the co-simulation has them do so, see :meth:`CoSimulation._give_way
        <arcrl_sumo.sim.cosim.CoSimulation._give_way>`). No such vehicle may be alongside;
        one behind must still be that far back when the ego's side reaches it (the ego
        speeding up at the IDM maximum, the vehicle keeping its speed) that it can follow
        at :data:`LANE_CHANGE_GAP_S` after braking to the ego's speed at
        :data:`LANE_CHANGE_BRAKE_MPS2`, with 2 m to spare. (The entry lane's follower keeps
        seeing the ego's rear in its lane the same way.)
        """
        ego = world.ego
        c, s = math.cos(ego.yaw_rad), math.sin(ego.yaw_rad)
        if room is None:
            room = self._edge_end(change) - world.front_s_m
        across = _lane_change_distance(v, change.lanes, room)
        a, v_max = self.max_accel_mps2, max(v, 8.0)
        reach = change.offset_m + 1.6  # the target lane's far side, from the entry lane
        for agent in world.agents:
            if abs(math.remainder(agent.yaw - ego.yaw_rad, 2.0 * math.pi)) > 0.5:
                continue
            dx, dy = agent.x - ego.x_m, agent.y - ego.y_m
            ahead, left = dx * c + dy * s, (dy * c - dx * s) * change.side
            if ahead > 0.5 * (self.params.length_m + agent.length) + 2.0:
                continue  # ahead: a leader
            if not 1.8 < left < reach:
                continue  # not in a lane moved into
            # Where the ego's side reaches into its lane band: the fraction of the offset,
            # then of the distance along (the offset is a smoothstep of it).
            shift = left - 0.5 * agent.width - FOLLOWER_MARGIN_M - 0.5 * self.params.width_m
            fraction = min(max(shift / change.offset_m, 0.0), 1.0)
            u = 0.5 - math.sin(math.asin(1.0 - 2.0 * fraction) / 3.0)
            covered = u * across
            t = _travel_time(v, a, covered, v_max)
            v_ego = min(v + a * t, v_max)
            gap = -ahead - 0.5 * (self.params.length_m + agent.length) + covered - agent.speed * t
            closing = max(agent.speed * agent.speed - v_ego * v_ego, 0.0)
            need = 2.0 + LANE_CHANGE_GAP_S * agent.speed + closing / (2.0 * LANE_CHANGE_BRAKE_MPS2)
            if gap < need:
                return False
        return True

    def _track_accelerations(self, world) -> None:
        """Smoothed acceleration and yaw rate of each vehicle in view, from last step."""
        speeds, accels, yaws, turns = {}, {}, {}, {}
        for agent in world.agents:
            key = agent.vehicle_id
            previous = self._speeds.get(key)
            if previous is not None:
                rate = (agent.speed - previous) / CONTROL_PERIOD_S
                accels[key] = 0.8 * self._accels.get(key, rate) + 0.2 * rate
                turn = math.remainder(agent.yaw - self._yaws[key], 2.0 * math.pi) / CONTROL_PERIOD_S
                turns[key] = 0.8 * self._turns.get(key, turn) + 0.2 * turn
            speeds[key] = agent.speed
            yaws[key] = agent.yaw
        self._speeds, self._accels, self._yaws, self._turns = speeds, accels, yaws, turns

    def _first_conflict(
        self, world, stop, v: float, v_max: float, committed: bool = False
    ) -> float | None:
        """Distance ahead to the first conflict point on the ego's path through a junction.

        The first element of :meth:`_conflicts`.
        """
        return self._conflicts(world, stop, v, v_max, committed)[0]

    def _conflicts(
        self, world, stop, v: float, v_max: float, committed: bool = False
    ) -> tuple[float | None, bool, bool, float]:
        """Conflict points on the ego's path through a junction.

        Returns (distance ahead to the first conflict point [m] or None, hurry, blocked,
        distance ahead to the first point a standing vehicle's footprint covers [m] or inf).
        Hurry: the ego is already across the way of a vehicle crossing from the side (clear
        it briskly rather than creep on). Blocked: the ego's front is already within the way
        of a vehicle coming head-on or crossing ahead of the front bumper, or within the
        footprint of a standing one, where driving on only closes in on it (the ego stays
        instead of taking itself as committed).

        A conflict point is where a moving vehicle would arrive before the ego had cleared
        it (with the accepted gap), or where a standing vehicle's footprint covers the path;
        None when every vehicle leaves enough time. With ``committed`` (the ego has right of
        way) only vehicles that will not give it count: those that cannot stop before the
        point at :data:`AGENT_YIELD_DECEL_MPS2`, or that are not slowing down within 3 s of
        it.

        A vehicle on an approach or internal lane of the junction is placed on its movement
        (from its lane and route); its conflict points are where the movement's zones
        begin on the ego's path (:meth:`_zone_conflict`). Any other vehicle is extrapolated
        along its heading, or along its circle when it turns (from its yaw rate); its
        conflict point is the first point of the ego's junction path that its swept width
        covers. The ego's times come from accelerating at the IDM maximum from its speed up
        to ``v_max``.
        """
        points = self._junction_points(stop)
        front_s = world.front_s_m
        ahead = points[points[:, 2] > front_s - 1.0]
        if len(ahead) == 0:
            return None, False, False, math.inf
        ego = world.ego
        first, hurry, blocked, standing = math.inf, False, False, math.inf
        front_reach = self.params.cg_to_front_bumper_m  # CG to front bumper
        cos_ego, sin_ego = math.cos(ego.yaw_rad), math.sin(ego.yaw_rad)
        junction = self._junction(stop)
        routes = getattr(world, "routes", None) or {}
        for agent in world.agents:
            dx, dy = ahead[:, 0] - agent.x, ahead[:, 1] - agent.y
            ux, uy = math.cos(agent.yaw), math.sin(agent.yaw)
            if agent.speed < 0.5:
                # Standing (queued or yielding): a conflict only where its footprint covers
                # the path, e.g. a car waiting across the ego's lane inside the junction
                # (the IDM leader is only the one ahead in the ego's lane).
                # The ego's front at each point reaches half its width to every side, and
                # its inner side runs inside the point's path in a turn (the sweep).
                # Side by side (parallel to the path there) it is passed closer. Only a
                # footprint that covers the path ahead of the front counts: one the front
                # has already passed falls behind as the ego drives on.
                along = np.abs(dx * ux + dy * uy)
                across = np.abs(dx * uy - dy * ux)
                parallel = np.abs(np.sin(ahead[:, 4] - agent.yaw)) < math.sin(PARALLEL_RAD)
                clearance = np.where(parallel, PASSING_MARGIN_M, STANDING_MARGIN_M)
                margin = 0.5 * self.params.width_m + clearance + ahead[:, 3]
                covered = (along < 0.5 * agent.length + margin) & (
                    across < 0.5 * agent.width + margin
                )
                hits = np.nonzero(covered)[0]
                if len(hits) and ahead[hits[-1], 2] >= front_s:
                    distance = float(ahead[hits[0], 2]) - front_s
                    first = min(first, distance)
                    standing = min(standing, distance)
                    blocked |= distance <= 0.0
                if self._accels.get(agent.vehicle_id, 0.0) < 0.3:
                    continue  # and not starting off
            if junction is not None and agent.lane_id and junction.knows(agent.lane_id):
                # On a lane of the junction's movements: its own way through the junction
                # (from its lane and route) tells where and when it meets the ego's path.
                next_edge = conflicts.next_edge(routes.get(agent.vehicle_id), agent.lane_id)
                for zone, f in junction.of(agent.lane_id, agent.lane_position_m, next_edge):
                    found = self._zone_conflict(world, agent, zone, f, v, v_max, committed)
                    if found is None:
                        continue
                    distance, in_zone = found
                    first = min(first, distance)
                    if in_zone:
                        rel = math.remainder(agent.yaw - ego.yaw_rad, 2.0 * math.pi)
                        along_ego = (agent.x - ego.x_m) * cos_ego + (agent.y - ego.y_m) * sin_ego
                        stay, clear = _stay_or_clear(rel, along_ego > front_reach)
                        blocked, hurry = blocked or stay, hurry or clear
                continue
            if agent.speed < 0.5:
                continue
            turn = self._turns.get(agent.vehicle_id, 0.0)
            if abs(turn) > TURNING_RAD_S:
                # Turning (in a junction): extrapolated along its circle, not its heading.
                radius = agent.speed / turn  # signed, + to the left
                cx, cy = agent.x - radius * uy, agent.y + radius * ux
                qx, qy = ahead[:, 0] - cx, ahead[:, 1] - cy
                swept = (
                    np.remainder(
                        (np.arctan2(qy, qx) - math.atan2(agent.y - cy, agent.x - cx))
                        * math.copysign(1.0, radius)
                        + math.pi,
                        2.0 * math.pi,
                    )
                    - math.pi
                )  # angle travelled to each point, within half a turn
                along = abs(radius) * swept
                across = np.abs(np.hypot(qx, qy) - abs(radius))
            else:
                along = dx * ux + dy * uy
                across = np.abs(dx * uy - dy * ux)
            reach = 0.5 * (agent.width + self.params.width_m) + 0.5
            hits = np.nonzero((across < reach) & (along > -0.5 * agent.length))[0]
            if len(hits) == 0:
                continue
            k = int(hits[0])
            rel = math.remainder(agent.yaw - ego.yaw_rad, 2.0 * math.pi)
            # Its centre ahead of the ego's centre of gravity [m].
            along_ego = (agent.x - ego.x_m) * cos_ego + (agent.y - ego.y_m) * sin_ego
            behind = along_ego < 0.0
            if abs(rel) < 0.4 and behind and k == 0:
                continue  # a follower on the ego's own lane
            distance = float(ahead[k, 2]) - front_s
            to_point = max(float(along[k]) - 0.5 * agent.length, 0.0)
            arrive = to_point / agent.speed
            leave = (float(along[k]) + 0.5 * agent.length + reach) / agent.speed
            if committed and self._gives_way(agent, to_point - reach - 0.5, arrive):
                continue
            ego_out = max(distance, 0.0) + self.params.length_m + 1.0
            if self._meets(v, v_max, distance, ego_out, arrive, leave, committed):
                first = min(first, distance)
                if k == 0 and distance <= 0.0:
                    stay, clear = _stay_or_clear(rel, along_ego > front_reach)
                    blocked, hurry = blocked or stay, hurry or clear
        return (first if math.isfinite(first) else None), hurry, blocked, standing

    def _zone_conflict(
        self, world, agent, zone, f: float, v: float, v_max: float, committed: bool
    ) -> tuple[float, bool] | None:
        """Whether a vehicle on a movement through the junction conflicts in one zone.

        Args:
            world: This step's world.
            agent: The vehicle.
            zone: The zone of its movement.
            f: Its front's distance along the movement from the stop line [m].
            v: The ego's speed [m/s].
            v_max: The ego's speed limit for the crossing [m/s].
            committed: The ego has right of way.

        Returns:
            None, or (distance from the ego's front to the zone [m], the ego's front is in
            the zone already). Its times come from its speed and (if speeding up) tracked
            acceleration; with ``committed`` only a vehicle that will not give way counts
            (as in :meth:`_conflicts`), and one past its stop line never gives way.
        """
        to_in = zone.foe_in_m - f
        to_out = zone.foe_out_m - f + agent.length
        distance = zone.ego_in_m - world.front_s_m
        ego_out = zone.ego_out_m - world.front_s_m + self.params.length_m
        if to_out <= 0.0 or ego_out <= 0.0:
            return None  # it, or the ego, is through the zone
        movement = zone.movement
        if movement.tls_id and f < 0.0:
            states = getattr(world, "signal_states", None) or {}
            state = states.get(movement.tls_id, "")
            stopping = agent.speed * agent.speed / (2.0 * AGENT_YIELD_DECEL_MPS2)
            if state and state[movement.link_index] in "ru" and f + stopping < -0.5:
                return None  # red for it, and it can stop at its line
        speed = max(agent.speed, 0.5)
        accel = max(self._accels.get(agent.vehicle_id, 0.0), 0.0)
        arrive = _time_to(speed, accel, to_in)
        leave = _time_to(speed, 0.0, to_out)  # not sooner for speeding up: it may not
        # With right of way only one that will not give it counts; one already past its
        # line, inside the junction, does not stop for the ego.
        if committed and f < 0.0 and self._gives_way(agent, to_in - 0.5, arrive):
            return None
        if self._meets(v, v_max, distance, ego_out, arrive, leave, committed):
            return distance, distance <= 0.0
        return None

    def _gives_way(self, agent, room: float, arrive: float) -> bool:
        """Whether a vehicle gives the ego's right of way.

        It can still stop within ``room`` [m] at :data:`AGENT_YIELD_DECEL_MPS2`, and is
        slowing down or arrives in more than 3 s (``arrive`` [s]).
        """
        stopping = agent.speed * agent.speed / (2.0 * AGENT_YIELD_DECEL_MPS2)
        slowing = self._accels.get(agent.vehicle_id, 0.0) < -0.5
        return stopping < room and (slowing or arrive > 3.0)

    def _meets(
        self,
        v: float,
        v_max: float,
        distance: float,
        ego_out: float,
        arrive: float,
        leave: float,
        committed: bool,
    ) -> bool:
        """Whether a vehicle at a conflict from ``arrive`` to ``leave`` [s] meets the ego.

        The conflict is ``distance`` ahead of the ego's front, which has cleared it after
        ``ego_out`` [m] (accelerating at the IDM maximum up to ``v_max``); the accepted gap
        is 0.5 s with right of way.
        """
        a = self.max_accel_mps2
        ego_arrive = _travel_time(v, a, max(distance, 0.0), v_max)
        ego_clear = _travel_time(v, a, ego_out, v_max)
        margin = 0.5 if committed else self.accepted_gap_s
        return arrive < ego_clear + margin and leave > ego_arrive - 0.5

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
        if math.isfinite(gap) and accel < 0.0:
            # ACC model (Treiber and Kesting, Traffic Flow Dynamics, 2013, sec. 11.3.7):
            # the constant-acceleration heuristic keeps a vehicle cutting in close but
            # faster than the ego from causing an emergency stop (followers would hit us).
            closing = max(v - leader_v, 0.0)
            cah = -closing * closing / (2.0 * max(gap, 0.1))
            if accel < cah:
                accel = 0.01 * accel + 0.99 * (cah + b * math.tanh((accel - cah) / b))
        return float(np.clip(accel, self.params.min_accel_mps2, self.params.max_accel_mps2))

    def diagnostics(self) -> dict[str, float]:
        """Why the expert does what it does this step.

        Desired speed [m/s]; gap to the (virtual) leader [m]; hold flag; steering target
        [rad]; the gap to the vehicle ahead alone [m]; the distances ahead it holds at, for
        a stop line (or gap acceptance before it), for a conflict inside the junction, and
        for a gap before the route's lane change [m]; the lane-change offset of the tracked
        line [m]. Distances are -1 where there is none.
        """
        return dict(self._diag)


def _lane_change_distance(v: float, lanes: int, room: float) -> float:
    """Distance over which the expert moves across ``lanes`` lanes from speed ``v`` [m].

    Slow, with ``room`` [m] left to the end of the edge, it finishes 1 m before that end.
    """
    per_lane = min(max(LANE_CHANGE_TIME_S * max(v, 2.0), LANE_CHANGE_MIN_M), LANE_CHANGE_MAX_M)
    across = per_lane * lanes
    if v < LANE_CHANGE_SLOW_MPS and room - 1.0 < across:
        across = max(room - 1.0, LANE_CHANGE_SHORTEST_M * lanes)
    return across


def _stay_or_clear(rel: float, ahead_of_front: bool) -> tuple[bool, bool]:
    """(stay, clear briskly) for the ego already in the way of a vehicle inside a junction.

    Stay for one coming head-on (more than :data:`HEAD_ON_RAD` from the ego's heading) or
    crossing ahead of the ego's front; clear its way briskly for one crossing from the side.
    """
    if abs(rel) > HEAD_ON_RAD or ahead_of_front:
        return True, False
    return False, abs(math.sin(rel)) > 0.5


def _time_to(speed: float, accel: float, distance: float) -> float:
    """Time to cover ``distance`` at ``speed`` speeding up at ``accel`` (0 if behind) [s]."""
    if distance <= 0.0:
        return 0.0
    if accel < 0.05:
        return distance / speed
    return (-speed + math.sqrt(speed * speed + 2.0 * accel * distance)) / accel


def _finite_or_minus_one(value: float) -> float:
    return value if math.isfinite(value) else -1.0


def _travel_time(v: float, a: float, distance: float, v_max: float) -> float:
    """Time to cover ``distance`` from speed ``v`` accelerating at ``a`` up to ``v_max`` [s]."""
    v_max = max(v_max, v, 0.5)
    to_top = (v_max * v_max - v * v) / (2.0 * a)
    if distance <= to_top:
        return (-v + math.sqrt(v * v + 2.0 * a * distance)) / a
    return (v_max - v) / a + (distance - to_top) / v_max
