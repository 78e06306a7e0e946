"""The expert's lane changes along the route: when to move across, and where to wait.

It keeps to the entry lane until the target lane has a gap (:meth:`_target_lane_clear`),
then moves across over a few seconds; without a gap it waits before the end of the edge,
or behind the tail of a queue standing in the target lane.
"""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.control.expert.gaps import _travel_time
from arcrl_sumo.sim.giveway import FOLLOWER_MARGIN_M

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


class LaneChanges:
    """The route's lane changes for :class:`~arcrl_sumo.control.expert.ExpertController`.

    Reads the controller's ``params``, ``min_gap_m``, ``max_accel_mps2``, the path and the
    odometer; keeps the change under way (``_change``) and those done (``_changes_done``).
    """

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
            if not active and not self._start_change(world, change, v, agents, front_s, room):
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

    def _start_change(
        self, world, change, v: float, agents: np.ndarray, front_s: float, room: float
    ) -> bool:
        """Whether the move across starts now (if so, it is the change under way)."""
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
            return True
        return False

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
        (:meth:`GiveWay._lane_change_courtesy
        <arcrl_sumo.sim.giveway.GiveWay._lane_change_courtesy>`), and the move across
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
        lane (the co-simulation has them do so, see :meth:`GiveWay.step
        <arcrl_sumo.sim.giveway.GiveWay.step>`). No such vehicle may be alongside;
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


def _lane_change_distance(v: float, lanes: int, room: float) -> float:
    """Distance over which the expert moves across ``lanes`` lanes from speed ``v`` [m].

    Slow, with ``room`` [m] left to the end of the edge, it finishes 1 m before that end.
    """
    per_lane = min(max(LANE_CHANGE_TIME_S * max(v, 2.0), LANE_CHANGE_MIN_M), LANE_CHANGE_MAX_M)
    across = per_lane * lanes
    if v < LANE_CHANGE_SLOW_MPS and room - 1.0 < across:
        across = max(room - 1.0, LANE_CHANGE_SHORTEST_M * lanes)
    return across
