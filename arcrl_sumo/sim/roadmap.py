"""Map geometry the platform owns: the ego's reference path and the drivable area.

SUMO cannot be asked about an ego that has left every lane (it returns invalid positions and
stale signal data), so road departure, stop-line crossing and progress are computed here
from the network geometry, independently of SUMO's own view of the ego.
"""

from __future__ import annotations

import bisect
import itertools
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, fields
from functools import lru_cache

import numpy as np
import sumolib

from arcrl_sumo.sim.kernels import project as project_kernel
from arcrl_sumo.sim.kernels import search, search_window

CELL_M = 40.0
"""Grid cell size of the drivable-area index [m]."""

EXACT_WITHIN_M = 3.0
"""The drivable area's distance is exact up to this far beyond the road (each lane is
indexed in every cell within this of its rectangle); farther out it is at least this.
Indexing the rectangles alone gave a point 0.3 m beyond a lane's edge, in the next cell,
the distance of whatever lane that cell held: 17.5 m, a false road departure."""

HEADING_BLEND_M = 1.5
"""Distance on each side of a path vertex over which its turn is blended [m]."""

LANE_CHANGE_M = 40.0
"""Length along the edge of a route's change by one lane [m] (at most 60% of the edge).

SUMO maps the ego onto one lane: while its body straddles two, the vehicles of the other lane
do not see it. A short change (about 3 s at urban speed) keeps that time short."""

LANE_CHANGE_START_M = 15.0
"""A route's lane change starts this far into the edge (at most 20% of it), away from the
end of the edge where queues stand [m]."""

LANE_CHANGE_STEP_M = 1.0
"""Point spacing of the path through a lane change [m]."""

KEEP_RIGHT_COST = 0.4
"""Cost, in lane changes, of each edge driven one lane further left than the route needs.

Drivers keep right and move over for a turn on its approach: a left lane shared by through
traffic and left turns waiting for gaps in the oncoming flow queues far longer than the
right one. Staying left along more than two edges costs more than one change."""

SHORT_EDGE_M = 100.0
"""An approach shorter than this is changed on from the edge before it [m]."""


@dataclass(frozen=True)
class StopPoint:
    """A point along the reference path where the route enters a junction.

    Attributes:
        s_m: Arc length of the stop line along the path [m].
        junction_id: The junction entered.
        tls_id: Controlling traffic light, or "" if unsignalised.
        link_index: Link index of the connection at that traffic light (-1 if none).
        must_yield: The connection does not have right of way (minor, stop, all-way,
            right-before-left, or a permissive signal movement).
        stop_sign: The connection has a stop sign or all-way stop.
        junction_s_m: Arc length where the path leaves the junction [m].
    """

    s_m: float
    junction_id: str
    tls_id: str
    link_index: int
    must_yield: bool
    stop_sign: bool
    junction_s_m: float


@dataclass(frozen=True)
class LaneChange:
    """A change of lane the route requires along an edge (the path blends across).

    Attributes:
        s_start_m: Arc length where the path starts to leave the entry lane [m].
        s_end_m: Arc length where it runs on the centre of the target lane [m].
        side: +1 to the left, -1 to the right.
        lanes: Lanes crossed.
        offset_m: Distance between the two lanes' centre lines [m].
        from_lane: SUMO lane entered.
        to_lane: SUMO lane driven on from the end of the change.
    """

    s_start_m: float
    s_end_m: float
    side: int
    lanes: int
    offset_m: float
    from_lane: str
    to_lane: str

    def blend_at(self, s: float) -> tuple[float, float]:
        """The path's shift from the entry lane towards the target at arc length ``s``.

        Returns (shift [m, >= 0], its slope along the path [-]): the smoothstep blend
        the path runs across the change.
        """
        length = self.s_end_m - self.s_start_m
        u = min(max((s - self.s_start_m) / length, 0.0), 1.0)
        return self.offset_m * u * u * (3.0 - 2.0 * u), self.offset_m * 6.0 * u * (1.0 - u) / length


@dataclass(frozen=True)
class PathProjection:
    """The ego pose relative to the reference path.

    Attributes:
        s_m: Arc length of the closest path point [m].
        lateral_m: Signed lateral offset, positive to the left of the path [m].
        heading_error_rad: Ego heading minus the path heading (interpolated between vertex
            headings, so continuous along the path), wrapped to (-pi, pi] [rad].
        segment: Index of the path segment (from point ``segment`` to ``segment + 1``).
        lane_id: SUMO lane (or internal lane) containing that segment.
    """

    s_m: float
    lateral_m: float
    heading_error_rad: float
    segment: int
    lane_id: str


def field_names(cls: type) -> tuple[str, ...]:
    """The dataclass's field names in declaration order (for :func:`new_frozen`)."""
    return tuple(f.name for f in fields(cls))


def new_frozen(cls: type, names: tuple[str, ...], values: tuple):
    """``cls(*values)`` for a frozen dataclass without post-init, ~0.1 us per field faster.

    The per-step records (projections, events, world snapshots) are built many times per
    control cycle; a frozen dataclass's ``__init__`` sets each field through
    ``object.__setattr__``, this fills the instance dictionary at once (same object).
    """
    record = object.__new__(cls)
    record.__dict__.update(zip(names, values, strict=True))
    return record


_PROJECTION_FIELDS = field_names(PathProjection)


class ReferencePath:
    """Lane-centre polyline of a route, junction-internal lanes included.

    The lane on each edge is chosen by dynamic programming over the connections so that the
    path keeps right and changes lanes rarely (see :func:`_choose_lanes`); a change is blended
    smoothly over a short stretch early on the edge (:data:`LANE_CHANGE_M`,
    :data:`LANE_CHANGE_START_M`), recorded in :attr:`lane_changes`.
    """

    def __init__(self, net: sumolib.net.Net, edges: Sequence[str]) -> None:
        """Build the path of ``edges`` (consecutive edges must be connected)."""
        self.edges = tuple(edges)
        lanes = _choose_lanes(net, self.edges)
        xs, ys, zs, lane_ids, speed, widths, stops, changes, road = _trace_route(
            net, self.edges, lanes
        )
        self.x = xs
        self.y = ys
        self.z = zs
        self.lane_ids = lane_ids
        self.speed_limit = speed
        self.width = widths
        # How far the road the path may use reaches left and right of each point: the
        # lanes between the entry and the driven lane on an edge with a lane change, the
        # lane itself elsewhere (:func:`_road_extent`) [m].
        self.road_left = [left for left, _ in road]
        self.road_right = [right for _, right in road]
        self.s = _arc_lengths(list(zip(xs, ys, strict=True)))
        self.length_m = self.s[-1]
        # Array copies for vectorised lookups (the preview in the observation).
        self.s_array, self.x_array, self.y_array = np.array(self.s), np.array(xs), np.array(ys)
        self.heading = [
            math.atan2(ys[k + 1] - ys[k], xs[k + 1] - xs[k]) for k in range(len(xs) - 1)
        ] or [0.0]
        self.heading_array = np.array(self.heading)
        # Turn at each vertex (between segment k-1 and k): the heading is blended over
        # HEADING_BLEND_M on both sides of a vertex, so it is continuous along the polyline
        # (junction arcs have only a few vertices) and exact along straight segments.
        count = len(self.heading)
        self.vertex_turn = (
            [0.0]
            + [
                math.remainder(self.heading[k] - self.heading[k - 1], 2.0 * math.pi)
                for k in range(1, count)
            ]
            + [0.0]
        )
        self.vertex_turn_array = np.array(self.vertex_turn)
        self.stops: list[StopPoint] = self._stop_points(stops)
        self._stop_s = [p.s_m for p in self.stops]
        self.lane_changes = self._lane_changes(changes)

    def _stop_points(self, stops) -> list[StopPoint]:
        """The traced stops as :class:`StopPoint` records (needs :attr:`s`, :attr:`lane_ids`)."""
        lane_ids = self.lane_ids
        points: list[StopPoint] = []
        for index, junction, tls, link, must_yield, stop in stops:
            # Points are labelled by the lane whose shape added them; the junction ends at
            # the last point added by an internal lane.
            last = index
            while last + 1 < len(lane_ids) and lane_ids[last + 1].startswith(":"):
                last += 1
            points.append(
                StopPoint(self.s[index], junction, tls, link, must_yield, stop, self.s[last])
            )
        return points

    def _lane_changes(self, changes) -> list[LaneChange]:
        """The traced lane changes as :class:`LaneChange` records (needs :attr:`s`)."""
        return [
            LaneChange(
                self.s[first] + start,
                self.s[first] + end,
                1 if lane.getIndex() > entry_lane.getIndex() else -1,
                abs(lane.getIndex() - entry_lane.getIndex()),
                offset,
                entry_lane.getID(),
                lane.getID(),
            )
            for first, start, end, offset, entry_lane, lane in changes
        ]

    def __eq__(self, other: object) -> bool:
        """Paths are equal when they follow the same points (same route on the same net)."""
        if not isinstance(other, ReferencePath):
            return NotImplemented
        return self.edges == other.edges and self.x == other.x and self.y == other.y

    __hash__ = None  # list-backed: compared by value, not hashable

    # -- queries -----------------------------------------------------------------------

    def project(
        self,
        x: float,
        y: float,
        yaw: float,
        hint: int = 0,
        window: int = 40,
        search_all: bool = True,
    ) -> PathProjection:
        """Closest point of the path to (x, y), searched near segment ``hint`` first.

        Args:
            x: Easting [m].
            y: Northing [m].
            yaw: Heading [rad].
            hint: Segment index to search around (the previous projection's).
            window: Segments searched on each side of the hint before a full search.
            search_all: Search the whole path when the window finds nothing within 25 m
                (the ego after a jump); off for other vehicles, which may be far from it.
        """
        s, lateral, error, segment = project_kernel(
            self.x_array,
            self.y_array,
            self.s_array,
            self.heading_array,
            self.vertex_turn_array,
            x,
            y,
            yaw,
            hint,
            window,
            search_all,
            HEADING_BLEND_M,
        )
        return new_frozen(
            PathProjection,
            _PROJECTION_FIELDS,
            (s, lateral, error, segment, self.lane_ids[segment + 1]),
        )

    def locate(
        self, x: float, y: float, origin_s: float, reach_m: float
    ) -> tuple[float, float, int]:
        """(arc length [m], lateral offset [m], segment) of the closest point near ``origin_s``.

        The light form of :meth:`project` for other vehicles: only the segments within
        ``reach_m`` of arc length ``origin_s`` on both sides (vehicles behind the ego as
        well as ahead) are searched, and no heading error is worked out. A point beyond
        either end of that stretch is placed along the end segment's line (so a vehicle
        past the end of the route keeps its distance instead of standing at the end).
        """
        start, stop = search_window(self.s_array, origin_s, reach_m)
        _, segment, t = search(self.x_array, self.y_array, x, y, start, stop)
        x0, y0 = self.x[segment], self.y[segment]
        dx, dy = self.x[segment + 1] - x0, self.y[segment + 1] - y0
        if ((segment == start and t == 0.0) or (segment == stop - 1 and t == 1.0)) and (dx or dy):
            t = ((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy)
        heading = self.heading[segment]
        lateral = -math.sin(heading) * (x - x0) + math.cos(heading) * (y - y0)
        return self.s[segment] + t * (self.s[segment + 1] - self.s[segment]), lateral, segment

    def point_at(self, s: float) -> tuple[float, float, float]:
        """Position (x, y) [m] and heading [rad] at arc length ``s`` (clamped to the path)."""
        s = min(max(s, 0.0), self.length_m)
        k = min(max(bisect.bisect_right(self.s, s) - 1, 0), len(self.x) - 2)
        span = self.s[k + 1] - self.s[k]
        t = 0.0 if span == 0.0 else (s - self.s[k]) / span
        return (
            self.x[k] + t * (self.x[k + 1] - self.x[k]),
            self.y[k] + t * (self.y[k + 1] - self.y[k]),
            self.heading[k],
        )

    def grade_at(self, segment: int) -> float:
        """Road slope of a segment [rad], positive uphill along the path."""
        run = self.s[segment + 1] - self.s[segment] if segment + 1 < len(self.s) else 0.0
        if run <= 0.0:
            return 0.0
        return math.atan2(self.z[segment + 1] - self.z[segment], run)

    def speed_limit_at(self, segment: int) -> float:
        """Speed limit of the lane of a segment [m/s]."""
        return self.speed_limit[min(segment + 1, len(self.speed_limit) - 1)]

    def width_at(self, segment: int) -> float:
        """Width of the lane of a segment [m]."""
        return self.width[min(segment + 1, len(self.width) - 1)]

    def next_stop(self, s: float) -> StopPoint | None:
        """The first stop point at or after arc length ``s``."""
        k = bisect.bisect_left(self._stop_s, s)
        return self.stops[k] if k < len(self.stops) else None

    def junction_at(self, s: float) -> StopPoint | None:
        """The stop point of the junction that arc length ``s`` lies in, or None."""
        k = bisect.bisect_left(self._stop_s, s) - 1
        if k >= 0 and s < self.stops[k].junction_s_m:
            return self.stops[k]
        return None


def _trace_route(net, edges: tuple[str, ...], lanes):
    """The path's points of ``edges`` on the chosen ``lanes``, its stops and lane changes.

    Returns the point lists (x, y, z, lane id, speed limit, width), the stops (index of the
    last point before the junction, junction, signal, link, must yield, stop sign), the
    lane changes (index of the edge's first point, blend window, entry and target lane)
    and each point's road extent (left, right of the point, :func:`_road_extent`).
    """
    xs: list[float] = []
    ys: list[float] = []
    zs: list[float] = []
    lane_ids: list[str] = []
    speed: list[float] = []
    widths: list[float] = []
    stops: list[tuple[int, str, str, int, bool, bool]] = []
    changes: list[tuple[int, float, float, float, object, object]] = []
    road: list[tuple[float, float]] = []

    def add(shape, lane_id: str, lane, entry_lane=None, weights=None) -> int:
        # Points closer than 5 cm to the last one (a lane's start is the previous
        # lane's end) are skipped; each point is labelled by the lane that added it.
        # Returns the index of the shape's first point.
        first = len(xs)
        if xs and math.hypot(shape[0][0] - xs[-1], shape[0][1] - ys[-1]) < 0.05:
            first -= 1
        for k, (x, y, z) in enumerate(shape):
            if xs and math.hypot(x - xs[-1], y - ys[-1]) < 0.05:
                continue
            xs.append(x)
            ys.append(y)
            zs.append(z)
            lane_ids.append(lane_id)
            speed.append(lane.getSpeed())
            widths.append(lane.getWidth())
            road.append(_road_extent(lane, entry_lane, 1.0 if weights is None else weights[k]))
        return first

    for k, edge_id in enumerate(edges):
        lane, entry_lane = lanes[k]
        edge = net.getEdge(edge_id)
        shape, window, weights = _edge_lane_shape(entry_lane, lane)
        first = add(shape, lane.getID(), lane, entry_lane, weights)
        if window is not None:
            changes.append((first, *window, entry_lane, lane))
        if k + 1 == len(edges):
            break
        connection = _connection(lane, net.getEdge(edges[k + 1]), lanes[k + 1][1].getIndex())
        stops.append(
            (
                len(xs) - 1,
                edge.getToNode().getID(),
                connection.getTLSID(),
                connection.getTLLinkIndex() if connection.getTLSID() else -1,
                (connection.getTLSID() != "" and connection.getState() == "o")
                or connection.getState() in ("m", "=", "s", "w"),
                connection.getState() in ("s", "w"),
            )
        )
        via = connection.getViaLaneID()
        while via:
            internal = net.getLane(via)
            add(_shape3(internal), via, internal)
            outgoing = internal.getOutgoing()
            via = outgoing[0].getViaLaneID() if outgoing else ""
    return xs, ys, zs, lane_ids, speed, widths, stops, changes, road


def _road_extent(lane, entry_lane=None, weight: float = 1.0) -> tuple[float, float]:
    """How far the road the path may use reaches left and right of a point [m].

    The point lies between the centres of ``entry_lane`` and ``lane`` at the blend
    ``weight`` (1: on ``lane``'s centre). On an edge where the route changes lanes the road
    is every lane from the entry lane to the driven one (the expert times its change by
    the gaps in traffic, not where the path blends it); elsewhere, and inside junctions,
    the lane itself (SUMO's traffic reacts to the ego on its route's lane).
    """
    half = 0.5 * lane.getWidth()
    if entry_lane is None or entry_lane.getIndex() == lane.getIndex():
        return half, half
    lanes = sorted(lane.getEdge().getLanes(), key=lambda item: item.getIndex())
    lo = min(lane.getIndex(), entry_lane.getIndex())
    hi = max(lane.getIndex(), entry_lane.getIndex())
    centres, edge = {}, 0.0  # from the right edge of lane lo (SUMO numbers from the right)
    for other in lanes[lo : hi + 1]:
        centres[other.getIndex()] = edge + 0.5 * other.getWidth()
        edge += other.getWidth()
    start, end = centres[entry_lane.getIndex()], centres[lane.getIndex()]
    position = start + weight * (end - start)
    return edge - position, position


def _shape3(lane) -> list[tuple[float, float, float]]:
    return [(p[0], p[1], p[2] if len(p) > 2 else 0.0) for p in lane.getShape3D()]


def _connection(lane, to_edge, to_lane_index: int):
    candidates = [c for c in lane.getOutgoing() if c.getTo() == to_edge]
    if not candidates:
        raise KeyError(f"lane {lane.getID()} has no connection to {to_edge.getID()}")
    for c in candidates:
        if c.getToLane().getIndex() == to_lane_index:
            return c
    return candidates[0]


def _choose_lanes(net, edges: Sequence[str]):
    """(lane driven, lane entered) per edge, by dynamic programming over lanes (Viterbi).

    The cost of a path is its lane changes, a change on an edge shorter than
    :data:`SHORT_EDGE_M` counting 1.5, plus :data:`KEEP_RIGHT_COST` per lane per edge driven
    left of the rightmost lane that continues on the route (on the edge before a short
    approach, left of the rightmost lane that approach needs), plus 0.01 per lane index
    (right lanes win ties). So the path keeps right and moves over for a turn on its
    approach, or on the edge before a short one.
    """
    edge_objs = [net.getEdge(e) for e in edges]
    lane_sets = [[lane for lane in e.getLanes() if lane.allows("passenger")] for e in edge_objs]
    count = len(edge_objs)
    # The rightmost lane of each edge with a connection onward along the route.
    needed = []
    for k in range(count):
        onward = [
            lane.getIndex()
            for lane in lane_sets[k]
            if k == count - 1 or any(c.getTo() == edge_objs[k + 1] for c in lane.getOutgoing())
        ]
        needed.append(min(onward, default=0))
    free = list(needed)
    for k in range(count - 1):
        if edge_objs[k + 1].getLength() < SHORT_EDGE_M:
            free[k] = max(needed[k], needed[k + 1])
    inf = math.inf

    def keep_right(k: int, index: int) -> float:
        return KEEP_RIGHT_COST * max(index - free[k], 0) + 0.01 * index

    cost = [{lane.getIndex(): keep_right(0, lane.getIndex()) for lane in lane_sets[0]}]
    back: list[dict[int, tuple[int, int]]] = [{}]
    for k in range(1, count):
        here: dict[int, float] = {}
        arrows: dict[int, tuple[int, int]] = {}
        weight = 1.5 if edge_objs[k].getLength() < SHORT_EDGE_M else 1.0
        for lane in lane_sets[k]:
            best, arrow = inf, None
            stay = keep_right(k, lane.getIndex())
            for prev in lane_sets[k - 1]:
                base = cost[-1].get(prev.getIndex(), inf)
                for c in prev.getOutgoing():
                    if c.getTo() != edge_objs[k]:
                        continue
                    entry = c.getToLane().getIndex()
                    change = weight * abs(entry - lane.getIndex())
                    total = base + change + stay
                    if total < best:
                        best, arrow = total, (prev.getIndex(), entry)
            if arrow is not None:
                here[lane.getIndex()] = best
                arrows[lane.getIndex()] = arrow
        if not here:
            raise KeyError(f"route not drivable between {edges[k - 1]} and {edges[k]}")
        cost.append(here)
        back.append(arrows)
    final = min(cost[-1], key=lambda idx: (cost[-1][idx], idx))
    driven = [0] * count
    entered = [0] * count
    driven[-1] = final
    for k in range(count - 1, 0, -1):
        prev, entry = back[k][driven[k]]
        entered[k] = entry
        driven[k - 1] = prev
    entered[0] = driven[0]
    return [
        (edge_objs[k].getLane(driven[k]), edge_objs[k].getLane(entered[k])) for k in range(count)
    ]


def _edge_lane_shape(entry_lane, lane):
    """Shape along an edge, changing from the entry lane to the driven lane if they differ.

    Returns the points, for a change its (start, end) arc lengths along the shape and the
    distance between the two lane centres (else None), and each point's blend weight (0 on
    the entry lane's centre, 1 on the driven lane's). The change is a smoothstep blend over
    :data:`LANE_CHANGE_M` per lane crossed, starting :data:`LANE_CHANGE_START_M` into the
    edge (both shortened on a short edge); before it the points are the entry lane's, after
    it the driven lane's.
    """
    target = _shape3(lane)
    if entry_lane.getIndex() == lane.getIndex():
        return target, None, [1.0] * len(target)
    source = _shape3(entry_lane)
    a_lengths, b_lengths = _arc_lengths(source), _arc_lengths(target)
    total = b_lengths[-1]
    crossed = abs(lane.getIndex() - entry_lane.getIndex())
    length = min(LANE_CHANGE_M * crossed, 0.6 * total)
    start = min(LANE_CHANGE_START_M, 0.2 * total)
    f0, f1 = start / total, (start + length) / total
    steps = max(int(length / LANE_CHANGE_STEP_M), 8)
    blend = [f0 + (f1 - f0) * k / steps for k in range(steps + 1)]
    f1 = blend[-1]
    fractions = (
        [f / a_lengths[-1] for f in a_lengths if f / a_lengths[-1] < f0]
        + blend
        + [f / total for f in b_lengths if f / total > f1]
    )
    out, weights = [], []
    for f in fractions:
        a, b = _at_fraction(source, a_lengths, f), _at_fraction(target, b_lengths, f)
        w = min(max((f - f0) / (f1 - f0), 0.0), 1.0)
        w = w * w * (3.0 - 2.0 * w)  # smoothstep: no lateral jump in heading or position
        out.append(tuple(a[i] + w * (b[i] - a[i]) for i in range(3)))
        weights.append(w)
    lengths = _arc_lengths(out)
    k0 = fractions.index(f0)
    middle = 0.5 * (f0 + f1)
    a, b = _at_fraction(source, a_lengths, middle), _at_fraction(target, b_lengths, middle)
    window = (lengths[k0], lengths[k0 + steps], math.hypot(b[0] - a[0], b[1] - a[1]))
    return out, window, weights


def _arc_lengths(points) -> list[float]:
    cumulative = [0.0]
    for a, b in itertools.pairwise(points):
        cumulative.append(cumulative[-1] + math.hypot(b[0] - a[0], b[1] - a[1]))
    return cumulative


def _at_fraction(points, cumulative: list[float], fraction: float) -> tuple[float, ...]:
    """The point at ``fraction`` of a polyline's length (linear between vertices)."""
    target = cumulative[-1] * fraction
    j = min(max(bisect.bisect_right(cumulative, target) - 1, 0), len(points) - 2)
    span = cumulative[j + 1] - cumulative[j]
    t = 0.0 if span == 0.0 else (target - cumulative[j]) / span
    return tuple(a + t * (b - a) for a, b in zip(points[j], points[j + 1], strict=True))


class DrivableArea:
    """Union of lane rectangles and junction polygons, indexed on a grid.

    A point is on the road when it lies within half a lane width of a lane's centre line
    or inside a junction's polygon.
    """

    def __init__(self, net: sumolib.net.Net) -> None:
        """Index every passenger lane (normal and internal) and junction of ``net``."""
        self._segments: dict[tuple[int, int], list[tuple[float, float, float, float, float]]] = {}
        self._polygons: dict[tuple[int, int], list[list[tuple[float, float]]]] = {}
        self._last_hit: tuple[float, float, float, float, float] | None = None
        for edge in net.getEdges(withInternal=True):
            for lane in edge.getLanes():
                if not lane.allows("passenger"):
                    continue
                half = 0.5 * lane.getWidth()
                reach = half + EXACT_WITHIN_M
                shape = lane.getShape()
                for (x0, y0, *_), (x1, y1, *_) in itertools.pairwise(shape):
                    segment = (x0, y0, x1, y1, half)
                    for cell in _cells_of_box(
                        min(x0, x1) - reach,
                        min(y0, y1) - reach,
                        max(x0, x1) + reach,
                        max(y0, y1) + reach,
                    ):
                        self._segments.setdefault(cell, []).append(segment)
        for node in net.getNodes():
            polygon = [(p[0], p[1]) for p in node.getShape()]
            if len(polygon) < 3:
                continue
            xs, ys = [p[0] for p in polygon], [p[1] for p in polygon]
            for cell in _cells_of_box(min(xs), min(ys), max(xs), max(ys)):
                self._polygons.setdefault(cell, []).append(polygon)

    def outside_m(self, x: float, y: float) -> float:
        """How far (x, y) lies beyond the drivable area [m]; 0 on the road.

        Exact up to :data:`EXACT_WITHIN_M` beyond the road; at least that farther out.
        """
        # Successive queries (the corners of one box, the next step's box) mostly fall on
        # the lane rectangle that held the last point: test it first.
        last = self._last_hit
        if last is not None and _beyond(last, x, y) <= 0.0:
            return 0.0
        cell = (math.floor(x / CELL_M), math.floor(y / CELL_M))
        worst = math.inf
        for segment in self._segments.get(cell, ()):
            beyond = _beyond(segment, x, y)
            if beyond <= 0.0:
                self._last_hit = segment
                return 0.0
            worst = min(worst, beyond)
        for polygon in self._polygons.get(cell, ()):
            if _inside(polygon, x, y):
                return 0.0
        return worst if worst < math.inf else CELL_M


def _beyond(segment: tuple[float, float, float, float, float], x: float, y: float) -> float:
    """Distance of (x, y) beyond a lane rectangle (negative inside) [m]."""
    x0, y0, x1, y1, half = segment
    dx, dy = x1 - x0, y1 - y0
    norm = dx * dx + dy * dy
    t = ((x - x0) * dx + (y - y0) * dy) / norm if norm > 0.0 else 0.0
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    return math.hypot(x0 + t * dx - x, y0 + t * dy - y) - half


def _cells_of_box(x0: float, y0: float, x1: float, y1: float):
    for i in range(math.floor(x0 / CELL_M), math.floor(x1 / CELL_M) + 1):
        for j in range(math.floor(y0 / CELL_M), math.floor(y1 / CELL_M) + 1):
            yield (i, j)


def _inside(polygon: list[tuple[float, float]], x: float, y: float) -> bool:
    inside = False
    n = len(polygon)
    for k in range(n):
        x0, y0 = polygon[k]
        x1, y1 = polygon[(k + 1) % n]
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside


@lru_cache(maxsize=4)
def load_net(path: str) -> sumolib.net.Net:
    """A sumolib network with internal lanes and signal programs.

    Cached per process while the file is unchanged: the object is shared, not to be
    modified.
    """
    return _load_net(str(path), os.stat(path).st_mtime_ns)


@lru_cache(maxsize=4)
def _load_net(path: str, mtime_ns: int) -> sumolib.net.Net:
    return sumolib.net.readNet(path, withInternal=True, withPrograms=True)


@lru_cache(maxsize=4)
def drivable_area(path: str) -> DrivableArea:
    """The drivable area of a network file (cached per process)."""
    return DrivableArea(load_net(path))
