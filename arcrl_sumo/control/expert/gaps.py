"""The expert's gap acceptance at junctions: where and how long to wait for traffic.

Conflict points on the ego's path through a junction (from each vehicle's movement through
it, or its extrapolated way), whether a vehicle gives the ego's right of way, whether it
meets the ego at a conflict, the hold points these give before the line and inside the
junction, and the travel-time helpers behind them.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from arcrl_sumo.control.expert.lateral import OFFTRACK_MAX_M
from arcrl_sumo.sim import conflicts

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

HEAD_ON_RAD = 2.2
"""A vehicle heading more than this away from the ego's heading comes head-on [rad]."""

INSIDE_STOP_DECEL_MPS2 = 3.0
"""Inside a junction, already nearer a conflict than :data:`CONFLICT_HOLD_M`, the expert
stops at this deceleration [m/s^2]."""

HOLD_DECEL_MPS2 = 6.0
"""Inside a junction, a conflict point still counts only if the ego can stop before it at
this deceleration; nearer than that the ego is committed and drives on [m/s^2]."""

AGENT_YIELD_DECEL_MPS2 = 3.0
"""A vehicle that cannot stop before a conflict point at this deceleration, or is not
slowing on its way there, is taken not to yield to the ego's right of way [m/s^2]."""


class _EgoFrame(NamedTuple):
    """The ego's place for :meth:`GapAcceptance._conflicts` and its per-vehicle steps."""

    ego: object
    front_s: float
    front_reach: float
    cos_ego: float
    sin_ego: float


class GapAcceptance:
    """Gap acceptance of :class:`~arcrl_sumo.control.expert.ExpertController`.

    Reads the controller's ``params``, ``max_accel_mps2``, ``accepted_gap_s``, the path,
    the network and the tracked vehicles' accelerations and yaw rates; keeps the junction
    points (``_points``) and the junction yielded at (``_yield_junction``).
    """

    def _approach_hold(
        self,
        world,
        stop_distance: float,
        signalised: bool,
        yielding: bool,
        hold_at: float,
        v: float,
        desired: float,
    ) -> float:
        """The hold point [m ahead] after gap acceptance at the junction ahead."""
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
        return hold_at

    def _inside_hold(self, world, v: float, desired: float) -> tuple[float, bool]:
        """(distance ahead to hold at inside the junction [m] or inf, hurry)."""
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
        return in_junction_hold, hurry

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
        frame = _EgoFrame(ego, front_s, front_reach, cos_ego, sin_ego)
        junction = self._junction(stop)
        routes = getattr(world, "routes", None) or {}
        for agent in world.agents:
            dx, dy = ahead[:, 0] - agent.x, ahead[:, 1] - agent.y
            ux, uy = math.cos(agent.yaw), math.sin(agent.yaw)
            if agent.speed < 0.5:
                distance = self._footprint_conflict(ahead, agent, dx, dy, ux, uy, front_s)
                if distance is not None:
                    first = min(first, distance)
                    standing = min(standing, distance)
                    blocked |= distance <= 0.0
                if self._accels.get(agent.vehicle_id, 0.0) < 0.3:
                    continue  # and not starting off
            if junction is not None and agent.lane_id and junction.knows(agent.lane_id):
                found = (first, hurry, blocked)
                first, hurry, blocked = self._movement_conflicts(
                    world, junction, routes, agent, frame, v, v_max, committed, found
                )
                continue
            if agent.speed < 0.5:
                continue
            first, hurry, blocked = self._heading_conflict(
                ahead, agent, dx, dy, ux, uy, frame, v, v_max, committed, (first, hurry, blocked)
            )
        return (first if math.isfinite(first) else None), hurry, blocked, standing

    def _footprint_conflict(
        self,
        ahead: np.ndarray,
        agent,
        dx: np.ndarray,
        dy: np.ndarray,
        ux: float,
        uy: float,
        front_s: float,
    ) -> float | None:
        """Distance ahead to where a standing vehicle's footprint covers the path, or None [m].

        ``ahead`` are the junction points from the front on, ``dx``, ``dy`` their offsets
        from the vehicle and ``ux``, ``uy`` its heading.
        """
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
        covered = (along < 0.5 * agent.length + margin) & (across < 0.5 * agent.width + margin)
        hits = np.nonzero(covered)[0]
        if len(hits) and ahead[hits[-1], 2] >= front_s:
            return float(ahead[hits[0], 2]) - front_s
        return None

    def _movement_conflicts(
        self,
        world,
        junction,
        routes: dict,
        agent,
        frame: _EgoFrame,
        v: float,
        v_max: float,
        committed: bool,
        found_so_far: tuple[float, bool, bool],
    ) -> tuple[float, bool, bool]:
        """(first, hurry, blocked) of :meth:`_conflicts` with a vehicle on a movement.

        ``frame`` is the ego's (state, front s, CG to front bumper, cos and sin of its
        yaw); ``found_so_far`` the (first, hurry, blocked) before this vehicle.
        """
        ego, _, front_reach, cos_ego, sin_ego = frame
        first, hurry, blocked = found_so_far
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
        return first, hurry, blocked

    def _heading_conflict(
        self,
        ahead: np.ndarray,
        agent,
        dx: np.ndarray,
        dy: np.ndarray,
        ux: float,
        uy: float,
        frame: _EgoFrame,
        v: float,
        v_max: float,
        committed: bool,
        found_so_far: tuple[float, bool, bool],
    ) -> tuple[float, bool, bool]:
        """(first, hurry, blocked) of :meth:`_conflicts` with a moving, extrapolated vehicle.

        Arguments as for :meth:`_footprint_conflict` and :meth:`_movement_conflicts`.
        """
        ego, front_s, front_reach, cos_ego, sin_ego = frame
        first, hurry, blocked = found_so_far
        along, across = self._extrapolated(ahead, agent, dx, dy, ux, uy)
        reach = 0.5 * (agent.width + self.params.width_m) + 0.5
        hits = np.nonzero((across < reach) & (along > -0.5 * agent.length))[0]
        if len(hits) == 0:
            return first, hurry, blocked
        k = int(hits[0])
        rel = math.remainder(agent.yaw - ego.yaw_rad, 2.0 * math.pi)
        # Its centre ahead of the ego's centre of gravity [m].
        along_ego = (agent.x - ego.x_m) * cos_ego + (agent.y - ego.y_m) * sin_ego
        behind = along_ego < 0.0
        if abs(rel) < 0.4 and behind and k == 0:
            return first, hurry, blocked  # a follower on the ego's own lane
        distance = float(ahead[k, 2]) - front_s
        to_point = max(float(along[k]) - 0.5 * agent.length, 0.0)
        arrive = to_point / agent.speed
        leave = (float(along[k]) + 0.5 * agent.length + reach) / agent.speed
        if committed and self._gives_way(agent, to_point - reach - 0.5, arrive):
            return first, hurry, blocked
        ego_out = max(distance, 0.0) + self.params.length_m + 1.0
        if self._meets(v, v_max, distance, ego_out, arrive, leave, committed):
            first = min(first, distance)
            if k == 0 and distance <= 0.0:
                stay, clear = _stay_or_clear(rel, along_ego > front_reach)
                blocked, hurry = blocked or stay, hurry or clear
        return first, hurry, blocked

    def _extrapolated(self, ahead, agent, dx, dy, ux, uy) -> tuple[np.ndarray, np.ndarray]:
        """(along, across) a moving vehicle's extrapolated way of each junction point [m]."""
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
        return along, across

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


def _travel_time(v: float, a: float, distance: float, v_max: float) -> float:
    """Time to cover ``distance`` from speed ``v`` accelerating at ``a`` up to ``v_max`` [s]."""
    v_max = max(v_max, v, 0.5)
    to_top = (v_max * v_max - v * v) / (2.0 * a)
    if distance <= to_top:
        return (-v + math.sqrt(v * v + 2.0 * a * distance)) / a
    return (v_max - v) / a + (distance - to_top) / v_max
