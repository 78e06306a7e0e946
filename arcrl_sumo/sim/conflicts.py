"""Where the other movements through a junction meet the ego's path.

A movement is one connection through a junction: from an approach lane, along its internal
lanes (SUMO splits a turn that waits inside the junction into two), onto an outgoing lane.
Its conflict zone with the ego's path is where the two bands meet: the stretch of the ego's
path that a vehicle on the movement would touch, and the stretch of the movement that would
touch the ego. With it a privileged driver knows which way a vehicle will go (from its lane
and route) and when it reaches the ego's path, instead of extrapolating its heading.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from arcrl_sumo.sim.roadmap import ReferencePath, StopPoint, load_net

SAMPLE_M = 0.5
"""Spacing of the points along the paths compared [m]."""

EXIT_M = 8.0
"""A movement is followed this far onto its outgoing lane (merges end there) [m]."""

EGO_HALF_WIDTH_M = 0.925
"""Half the ego's width [m]."""

FOE_HALF_WIDTH_M = 1.3
"""Half the width of the widest vehicle (a bus or truck, 2.55 m) and a little over [m]."""

ZONE_MARGIN_M = 0.2
"""Clearance added to the two half widths [m]."""

ZONE_REACH_M = EGO_HALF_WIDTH_M + FOE_HALF_WIDTH_M + ZONE_MARGIN_M
"""Centre lines nearer than this put the two vehicles in contact [m]."""

PARALLEL_RAD = 0.35
"""Centre lines that come no nearer than :data:`NEIGHBOUR_M` at this angle or less belong to
neighbouring lanes, not to a conflict [rad]."""

NEIGHBOUR_M = 1.5
"""See :data:`PARALLEL_RAD` [m]."""


@dataclass(frozen=True)
class Movement:
    """One connection through a junction.

    Attributes:
        approach: The incoming lane.
        approach_length_m: Its length [m].
        lanes: Its internal lanes, in order.
        offsets_m: Where each internal lane starts along the movement (0 at the stop line) [m].
        to_lane: The outgoing lane.
        to_edge: The outgoing edge.
        length_m: Length of the internal lanes [m].
        tls_id: The traffic light controlling it, or "".
        link_index: Its link index at that light (-1 if none).
        points: (x, y, f) every :data:`SAMPLE_M` along the internal lanes and
            :data:`EXIT_M` onto the outgoing lane, f the distance from the stop line [m].
    """

    approach: str
    approach_length_m: float
    lanes: tuple[str, ...]
    offsets_m: tuple[float, ...]
    to_lane: str
    to_edge: str
    length_m: float
    tls_id: str
    link_index: int
    points: np.ndarray


@dataclass(frozen=True)
class Zone:
    """Where a movement meets the ego's path.

    Attributes:
        movement: The other movement.
        ego_in_m: Arc length along the ego's path where the ego's front first touches the
            movement's band [m].
        ego_out_m: Arc length where the ego's path leaves the band (its rear clears it there)
            [m].
        foe_in_m: Distance along the movement from its stop line where a vehicle's front
            first touches the ego's band [m].
        foe_out_m: Where the movement leaves the ego's band [m].
        heading_rad: The movement's heading where it comes nearest the ego's path [rad].
    """

    movement: Movement
    ego_in_m: float
    ego_out_m: float
    foe_in_m: float
    foe_out_m: float
    heading_rad: float


@lru_cache(maxsize=64)
def movements(network_path: str, junction_id: str) -> tuple[Movement, ...]:
    """Every vehicle movement through a junction (cached per process)."""
    net = load_net(network_path)
    node = net.getNode(junction_id)
    found = []
    for edge in node.getIncoming():
        if edge.getFunction() not in ("", "normal"):
            continue
        for lane in edge.getLanes():
            for connection in lane.getOutgoing():
                to_lane = connection.getToLane()
                if to_lane.getEdge().getFunction() not in ("", "normal"):
                    continue
                lanes, shape, offsets, length = [], [], [], 0.0
                via = connection.getViaLaneID()
                while via:
                    internal = net.getLane(via)
                    lanes.append(via)
                    offsets.append(length)
                    length += internal.getLength()
                    shape.extend(p[:2] for p in internal.getShape())
                    outgoing = internal.getOutgoing()
                    via = outgoing[0].getViaLaneID() if outgoing else ""
                if not lanes:
                    continue  # no internal lanes (a network built without them)
                exit_shape = [p[:2] for p in to_lane.getShape()]
                found.append(
                    Movement(
                        lane.getID(),
                        lane.getLength(),
                        tuple(lanes),
                        tuple(offsets),
                        to_lane.getID(),
                        to_lane.getEdge().getID(),
                        length,
                        connection.getTLSID(),
                        connection.getTLLinkIndex() if connection.getTLSID() else -1,
                        _sample(shape, exit_shape),
                    )
                )
    return tuple(found)


def _sample(shape, exit_shape) -> np.ndarray:
    """(x, y, f) every SAMPLE_M along ``shape`` and EXIT_M along ``exit_shape`` after it."""
    points = np.array(shape, dtype=float)
    spans = np.hypot(*np.diff(points, axis=0).T)
    keep = np.concatenate([[True], spans > 1e-6])
    points = points[keep]
    s = np.concatenate([[0.0], np.cumsum(spans[spans > 1e-6])])
    exit_points = np.array(exit_shape, dtype=float)
    exit_s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(exit_points, axis=0).T))])
    f = np.arange(0.0, s[-1], SAMPLE_M)
    g = np.arange(0.0, min(EXIT_M, exit_s[-1]) + 1e-9, SAMPLE_M)
    x = np.concatenate([np.interp(f, s, points[:, 0]), np.interp(g, exit_s, exit_points[:, 0])])
    y = np.concatenate([np.interp(f, s, points[:, 1]), np.interp(g, exit_s, exit_points[:, 1])])
    return np.column_stack([x, y, np.concatenate([f, s[-1] + g])])


def zones(
    all_movements: tuple[Movement, ...], ego_points: np.ndarray, ego_approach: str
) -> tuple[Zone, ...]:
    """The conflict zones of a junction's movements with the ego's path through it.

    Args:
        all_movements: The junction's movements (:func:`movements`).
        ego_points: (x, y, s) along the ego's path through the junction, about
            :data:`SAMPLE_M` apart, s its arc length [m].
        ego_approach: The ego's incoming lane: its movements diverge from the ego's own
            (vehicles on them are leaders or followers in its lane), so they have no zone.

    Neighbouring lanes running side by side (e.g. two lanes turning together) are not a
    conflict; a merge onto the ego's outgoing lane is, up to the end of ``ego_points``.
    """
    ego_xy = ego_points[:, :2]
    ego_heading = np.arctan2(*np.gradient(ego_xy, axis=0)[:, ::-1].T)
    found = []
    for movement in all_movements:
        if movement.approach == ego_approach:
            continue
        foe = movement.points
        distance = np.hypot(
            ego_xy[:, None, 0] - foe[None, :, 0], ego_xy[:, None, 1] - foe[None, :, 1]
        )
        close = distance < ZONE_REACH_M
        if not close.any():
            continue
        i, j = np.unravel_index(int(np.argmin(distance)), distance.shape)
        foe_heading = math.atan2(*np.gradient(foe[:, :2], axis=0)[j, ::-1])
        angle = abs(math.remainder(foe_heading - float(ego_heading[i]), 2.0 * math.pi))
        if distance[i, j] > NEIGHBOUR_M and angle < PARALLEL_RAD:
            continue  # a neighbouring lane
        ego_hits = np.nonzero(close.any(axis=1))[0]
        foe_hits = np.nonzero(close.any(axis=0))[0]
        found.append(
            Zone(
                movement,
                float(ego_points[ego_hits[0], 2]),
                float(ego_points[ego_hits[-1], 2]),
                float(foe[foe_hits[0], 2]),
                float(foe[foe_hits[-1], 2]),
                foe_heading,
            )
        )
    return tuple(found)


class JunctionConflicts:
    """The conflict zones of one junction on the ego's path, looked up by a vehicle's lane.

    Attributes:
        zones: All zones, in no particular order.
        first_crossing_m: Arc length of the first zone along the ego's path that is not a
            merge onto its outgoing lane [m] (inf if none).
        wait_m: Arc length where the ego's first internal lane ends when SUMO splits its
            way through the junction there (an internal junction: where a turn waits for
            oncoming traffic), or None.
    """

    def __init__(
        self,
        all_movements: tuple[Movement, ...],
        junction_zones: tuple[Zone, ...],
        ego_to_lane: str,
        wait_m: float | None = None,
    ) -> None:
        """Index ``junction_zones`` by the lanes a vehicle can be on before or inside them."""
        self.zones = junction_zones
        self.wait_m = wait_m
        self._by_internal: dict[str, list[tuple[Zone, float]]] = {}
        self._by_approach: dict[str, list[Zone]] = {}
        self._lengths: dict[str, float] = {}
        self._reachable: dict[str, set[str]] = {}  # approach lane -> edges it connects to
        self._siblings: dict[str, list[str]] = {}  # approach lane -> lanes of its edge
        for movement in all_movements:
            self._lengths[movement.approach] = movement.approach_length_m
            self._reachable.setdefault(movement.approach, set()).add(movement.to_edge)
        for lane in self._reachable:
            self._siblings.setdefault(lane.rsplit("_", 1)[0], []).append(lane)
        for zone in junction_zones:
            movement = zone.movement
            for lane, offset in zip(movement.lanes, movement.offsets_m, strict=True):
                self._by_internal.setdefault(lane, []).append((zone, offset))
            self._by_approach.setdefault(movement.approach, []).append(zone)
        self._internal = {lane for m in all_movements for lane in m.lanes}
        crossings = [z.ego_in_m for z in junction_zones if z.movement.to_lane != ego_to_lane]
        self.first_crossing_m = min(crossings, default=math.inf)

    def knows(self, lane_id: str) -> bool:
        """Whether ``lane_id`` is an approach or internal lane of the junction."""
        return lane_id in self._lengths or lane_id in self._internal

    def of(
        self, lane_id: str, lane_position_m: float, next_edge: str | None
    ) -> list[tuple[Zone, float]]:
        """The zones ahead of a vehicle, each with its front's distance along the movement.

        Args:
            lane_id: Its lane.
            lane_position_m: Its front's position along that lane [m].
            next_edge: The edge its route takes after the current one, None if unknown
                (then every movement from its lane counts). A vehicle on a lane that does
                not lead there will change lanes: the movements of its edge's other lanes
                to that edge count.

        Returns:
            (zone, f) pairs, f the distance of its front from the movement's stop line
            (negative before it) [m]; empty for a vehicle on no lane of the junction's
            movements or whose route leaves them.
        """
        inside = self._by_internal.get(lane_id)
        if inside is not None:
            return [(zone, offset + lane_position_m) for zone, offset in inside]
        length = self._lengths.get(lane_id)
        if length is None:
            return []
        f = lane_position_m - length
        lanes = [lane_id]
        if next_edge is not None and next_edge not in self._reachable[lane_id]:
            lanes = self._siblings[lane_id.rsplit("_", 1)[0]]
        return [
            (zone, f)
            for lane in lanes
            for zone in self._by_approach.get(lane, ())
            if next_edge is None or zone.movement.to_edge == next_edge
        ]


_FOR_PATH: dict[tuple, JunctionConflicts] = {}
_FOR_PATH_MAX = 256


def for_path(network_path: str, path: ReferencePath, stop: StopPoint) -> JunctionConflicts:
    """The conflict zones of the junction at ``stop`` with the path through it.

    The path is compared from 2 m before the stop line to 6 m beyond the junction. Cached
    per process by network, route and stop (the co-simulation and the expert ask for the
    same junctions).
    """
    key = (network_path, path.edges, stop.junction_id, stop.s_m)
    cached = _FOR_PATH.get(key)
    if cached is None:
        if len(_FOR_PATH) >= _FOR_PATH_MAX:
            _FOR_PATH.clear()
        cached = _FOR_PATH[key] = _for_path(network_path, path, stop)
    return cached


def _for_path(network_path: str, path: ReferencePath, stop: StopPoint) -> JunctionConflicts:
    first = bisect.bisect_left(path.s, stop.s_m - 1e-6)  # the approach lane's last point
    last = bisect.bisect_left(path.s, stop.junction_s_m - 1e-6)  # the junction's last
    wait = None
    for k in range(first + 1, last):
        if path.lane_ids[k] != path.lane_ids[k + 1]:
            wait = path.s[k]  # the first internal lane ends: an internal junction
            break
    to_lane = path.lane_ids[min(last + 1, len(path.lane_ids) - 1)]
    s = np.arange(stop.s_m - 2.0, stop.junction_s_m + 6.0, SAMPLE_M)
    xy = np.array([path.point_at(x)[:2] for x in s]).reshape(-1, 2)
    every = movements(network_path, stop.junction_id)
    found = zones(every, np.column_stack([xy, s]), path.lane_ids[first])
    return JunctionConflicts(every, found, to_lane, wait)


def next_edge(route: tuple[str, ...] | None, lane_id: str) -> str | None:
    """The edge a route takes after the one of ``lane_id``.

    None if unknown (no route, an internal lane, an edge not on the route); "" where the
    route ends on that edge.
    """
    if route is None or lane_id.startswith(":"):
        return None
    edge = lane_id.rsplit("_", 1)[0]
    try:
        k = route.index(edge)
    except ValueError:
        return None
    return route[k + 1] if k + 1 < len(route) else ""
