"""SUMO's traffic gives way to the ego where SUMO alone does not see it.

SUMO places the remote-controlled ego on one lane and never registers it as passing a
junction or as signalling a lane change. :class:`GiveWay` holds, once per step, the vehicles
that would drive into it: followers in a lane the ego's box reaches into, vehicles heading
into a conflict zone the ego occupies, and the vehicle that lets the slow ego into the lane
its route moves into; it owns the episode's held vehicles and their target speeds.
"""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.sim import conflicts
from arcrl_sumo.sim.events import Box, ego_box
from arcrl_sumo.sim.kernels import follower_gap, follower_gaps
from arcrl_sumo.sim.roadmap import PathProjection, ReferencePath
from arcrl_sumo.sim.traffic import EGO_TYPE, TrafficManager
from arcrl_sumo.sim.world import EGO_ID, Agent
from arcrl_sumo.vehicle import VehicleParams, VehicleState

FOLLOWER_MARGIN_M = 0.3
"""A vehicle's lane band for :meth:`GiveWay.step`: half its width and this [m]."""

FOLLOWER_HEADING_RAD = 0.7
"""Vehicles heading within this of the ego can be its followers (as one coming straight on
behind the ego that has turned 25 to 40 degrees into a junction, or is turning out of one
behind it) [rad]."""

FOLLOWER_GAP_MAX_M = 30.0
"""Followers farther behind are left alone: a vehicle's lane band is taken straight along its
heading, which holds over a short gap only (and farther away the ego does not constrain
it) [m]."""

SAME_LANE_M = 1.0
"""A vehicle whose centre line passes this near the ego's centre is right behind it: SUMO
shows it the ego as its leader, unless their lanes part (then it is held as the others) [m]."""

JUNCTION_GAP_MAX_M = 40.0
"""A vehicle at most this far from a conflict zone the ego occupies brakes for it [m]."""

INSIDE_GAP_MAX_M = 10.0
"""A vehicle already inside a conflict zone the ego occupies brakes for the ego's body when
that is at most this far ahead of it in its lane band [m]."""

INSIDE_MARGIN_M = 1.0
"""The gap such a vehicle keeps to the ego's body [m] (less than its minGap: it is inside
the junction already, as SUMO's vehicles close up behind one in their way)."""

HOLD_MARGIN_MPS = 0.3
"""A vehicle is held at the speed it may have behind the ego while that is below its own
speed plus this (more than it gains in a step: one standing still is held too) [m/s]."""

COURTESY_SPEED_MPS = 3.0
"""Below this speed, with its route's lane change still to make, the ego is let in [m/s]."""

COURTESY_DECEL_MPS2 = 3.0
"""The vehicle that lets the ego in must be able to stop behind it at this deceleration
(a faster one passes and the next one does) [m/s^2]."""

COURTESY_REACH_M = 50.0
"""Vehicles this far behind the ego's rear at most are asked to let it in [m]."""


class GiveWay:
    """The give-way of one episode: the vehicles held for the ego, their vTypes' minGaps."""

    def __init__(
        self,
        api,
        params: VehicleParams,
        path: ReferencePath,
        traffic: TrafficManager,
        network_path: str,
    ) -> None:
        """Give-way for the episode SUMO (``api``) runs now; reads the ego's deceleration."""
        self.api = api
        self.params = params
        self.path = path
        self.traffic = traffic
        self.network_path = network_path
        self._min_gaps: dict[str, float] = {}
        self.yielding: set[str] = set()  # held at a speed now (SUMO takes the others back)
        self._ego_decel = api.vehicletype.getDecel(EGO_TYPE)

    def step(
        self,
        state: VehicleState,
        front_s: float,
        projection: PathProjection,
        agents: tuple[Agent, ...],
        table: np.ndarray,
    ) -> None:
        """Vehicles that would drive into the ego where SUMO does not see it brake for it.

        SUMO places the ego on one lane (the one nearest its front bumper), so the vehicles
        of a lane the ego's box reaches into, or still reaches back into, do not see it and
        drive into its side. A vehicle that has part of the ego's box ahead in its lane band
        (:func:`~arcrl_sumo.sim.kernels.follower_gaps`), and does not have the ego as its
        SUMO leader (right behind the ego, on a lane whose way through a junction parts
        from the ego's internal lane, it has not), gets the speed its own car-following
        model gives behind the ego at that gap (``getFollowSpeed``) while that is below
        its speed plus
        :data:`HOLD_MARGIN_MPS` (so a vehicle standing behind the ego, as at a light that
        turns green, stays standing); then SUMO takes it back.

        Inside a junction, SUMO's vehicles brake for one in their way through it only when
        that one is registered as passing; the remote-controlled ego standing in the
        junction is not, and vehicles with right of way drive into it. So a vehicle on a
        movement whose conflict zone the ego's body occupies
        (:mod:`arcrl_sumo.sim.conflicts`) follows the zone's entry as a standing leader
        the same way, as SUMO's own vehicles do behind one in their way.

        Called once a step, between the ego's push and SUMO's step.

        Args:
            state: The ego's state just pushed into SUMO.
            front_s: Arc length of the ego's front bumper at the last observation [m].
            projection: The front bumper's projection in ``state``.
            agents: The agents read back at the last observation.
            table: Their (x, y, yaw, speed, length, width) rows.
        """
        api = self.api
        targets: dict[str, tuple[float, float]] = {}
        if agents:
            yaw = state.yaw_rad
            box = ego_box(self.params, state)
            index, gaps = np.empty(len(agents), dtype=np.int64), np.empty(len(agents))
            count = follower_gaps(
                table, *box, FOLLOWER_MARGIN_M, FOLLOWER_HEADING_RAD, -1.0, index, gaps
            )
            for k in range(count):
                if gaps[k] > FOLLOWER_GAP_MAX_M:
                    continue
                agent = agents[index[k]]
                ux, uy = math.cos(agent.yaw), math.sin(agent.yaw)
                if abs((box.y - agent.y) * ux - (box.x - agent.x) * uy) < SAME_LANE_M:
                    # Right behind: SUMO shows it the ego as its leader, unless their ways
                    # part (the ego on another internal lane of the junction ahead).
                    leader = api.vehicle.getLeader(agent.vehicle_id, FOLLOWER_GAP_MAX_M)
                    if leader and leader[0] == EGO_ID:
                        continue
                gap = float(gaps[k]) - self._min_gap(agent.vehicle_type)
                ahead_speed = max(state.speed_mps * math.cos(agent.yaw - yaw), 0.0)
                self._follow(targets, agent, gap, ahead_speed)
            self._junction_give_way(agents, targets, box, front_s)
            self._lane_change_courtesy(state, agents, targets, front_s, projection)
        yielding = set()
        for vid, (speed, current) in targets.items():
            if speed < current + HOLD_MARGIN_MPS:
                api.vehicle.setSpeed(vid, max(speed, 0.0))
                yielding.add(vid)
        released = self.yielding - yielding
        if released:
            present = set(api.vehicle.getIDList())  # some may have left the network
            for vid in sorted(released & present):
                api.vehicle.setSpeed(vid, -1.0)  # back to its own car-following
        self.yielding = yielding

    def _follow(self, targets: dict, agent: Agent, gap: float, ahead: float) -> None:
        """Note the speed ``agent``'s model gives behind a leader ``gap`` ahead at ``ahead``.

        ``targets`` maps a vehicle id to (the lowest such speed, its speed now).
        """
        speed = self.api.vehicle.getFollowSpeed(
            agent.vehicle_id, agent.speed, max(gap, 0.0), ahead, self._ego_decel
        )
        previous = targets.get(agent.vehicle_id)
        if previous is not None:
            speed = min(speed, previous[0])
        targets[agent.vehicle_id] = (speed, agent.speed)

    def _junction_give_way(self, agents, targets: dict, box: Box, front: float) -> None:
        """Vehicles heading into a conflict zone the ego occupies treat it as a leader.

        One short of the zone follows the zone's entry; one already inside it (it crept in
        while the ego was elsewhere, and the ego's body is now ahead of it in its lane
        band) follows the ego's body.
        """
        stop = self.path.junction_at(front) or self.path.junction_at(front - self.params.length_m)
        if stop is None:
            return
        junction = conflicts.for_path(self.network_path, self.path, stop)
        rear = front - self.params.length_m
        occupied = {id(z) for z in junction.zones if z.ego_in_m <= front and rear <= z.ego_out_m}
        if not occupied:
            return
        routes = self.traffic.routes
        for agent in agents:
            if not agent.lane_id or not junction.knows(agent.lane_id):
                continue
            onward = conflicts.next_edge(routes.get(agent.vehicle_id), agent.lane_id)
            body_gap = None  # to the ego's body along its lane band: the same for every zone
            for zone, f in junction.of(agent.lane_id, agent.lane_position_m, onward):
                if id(zone) not in occupied:
                    continue
                if f < zone.foe_in_m:
                    gap = zone.foe_in_m - f - self._min_gap(agent.vehicle_type)
                    if gap < JUNCTION_GAP_MAX_M:
                        self._follow(targets, agent, gap, 0.0)
                elif body_gap is None and f < zone.foe_out_m + agent.length:
                    band = 0.5 * agent.width + FOLLOWER_MARGIN_M
                    body_gap = follower_gap(*box, agent.x, agent.y, agent.yaw, agent.length, band)
                    if body_gap < INSIDE_GAP_MAX_M:
                        self._follow(targets, agent, body_gap - INSIDE_MARGIN_M, 0.0)

    def _lane_change_courtesy(
        self,
        state: VehicleState,
        agents,
        targets: dict,
        front: float,
        projection: PathProjection,
    ) -> None:
        """A vehicle of the lane the route moves into lets the slow ego in.

        SUMO's vehicles let one in that signals a lane change it has to make (cooperative
        lane changing); the remote-controlled ego signals nothing, and in a queue or beside
        a flowing lane it would never find a gap. While the ego is slower than
        :data:`COURTESY_SPEED_MPS` with the route's lane change not yet made (its front
        still nearer the entry lane, before the edge ends), the nearest vehicle behind its
        rear in each lane it moves into that can stop there at
        :data:`COURTESY_DECEL_MPS2` follows the ego's rear as a standing leader.
        """
        if state.speed_mps >= COURTESY_SPEED_MPS:
            return
        path = self.path
        for change in path.lane_changes:
            if change.s_start_m > front:
                return
            stop = path.next_stop(change.s_start_m)
            if front > (stop.s_m if stop is not None else path.length_m):
                continue  # that edge is behind
            blended = change.blend_at(front)[0]
            across = blended + change.side * projection.lateral_m
            if across > change.offset_m - 1.6:
                return  # in the target lane already
            edge, first = change.from_lane.rsplit("_", 1)
            last = int(change.to_lane.rsplit("_", 1)[1])
            step = 1 if last > int(first) else -1
            lanes = {f"{edge}_{k}" for k in range(int(first) + step, last + step, step)}
            c, s = math.cos(state.yaw_rad), math.sin(state.yaw_rad)
            rear = self.params.cg_to_front_bumper_m - self.params.length_m
            nearest: dict[str, tuple[float, float, Agent]] = {}  # lane: (behind, gap, it)
            for agent in agents:
                if agent.lane_id not in lanes:
                    continue
                behind = rear - ((agent.x - state.x_m) * c + (agent.y - state.y_m) * s)
                behind -= 0.5 * agent.length  # from its front bumper
                if not 0.0 < behind < COURTESY_REACH_M:
                    continue
                gap = behind - self._min_gap(agent.vehicle_type)
                if agent.speed * agent.speed > 2.0 * COURTESY_DECEL_MPS2 * max(gap, 0.0):
                    continue  # too close to stop: it passes
                if agent.lane_id not in nearest or behind < nearest[agent.lane_id][0]:
                    nearest[agent.lane_id] = (behind, gap, agent)
            for _, gap, agent in nearest.values():
                self._follow(targets, agent, gap, 0.0)
            return

    def _min_gap(self, type_id: str) -> float:
        gap = self._min_gaps.get(type_id)
        if gap is None:
            gap = self._min_gaps[type_id] = self.api.vehicletype.getMinGap(type_id)
        return gap
