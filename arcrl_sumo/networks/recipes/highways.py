"""The five highways: motorway geometry for car following, merging, diverging and weaving.

Each highway has two carriageways either side of a median, with their own nodes, so that a
junction only ever holds one direction's edges; they share the dead-end nodes at both ends,
where vehicles turn around. Ramps meet the mainline tangentially: a ramp's last stretch runs
parallel to the carriageway, exactly where the auxiliary lane it feeds will be, and reaches
its node through a short jog that netconvert cuts away inside the junction. The ramp lane
then flows straight into the auxiliary lane; a ramp meeting the node at a steep angle would
get a tight junction curve and SUMO would slow every merging vehicle to a crawl.

Each ramp ends at a two-way local road that bridges the motorway and also carries the
opposite carriageway's matching ramp (half a diamond interchange). With the dead ends of
the local road and of the mainline, every edge is reachable from every other. The recipes
are pure geometry: nothing is random.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from itertools import pairwise

from arcrl_sumo.networks.plainxml import Connection, Edge, NetworkSource, Node, Point
from arcrl_sumo.networks.recipes.common import (
    Piece,
    Pose,
    RoadClass,
    arc,
    spiral,
    straight,
    trace,
)

CATEGORY = "highways"

LANE_WIDTH_M = 3.5
"""Lane width of every highway network [m] (motorway standard; SUMO's default is 3.2 m)."""

# netconvert's grade smoothing re-cuts elevated edges and snaps their ends back onto the
# node, which undoes a ramp's jog (see KINK_M); the highways' grades stay below 4% anyway.
NETCONVERT_OPTIONS = (
    "--default.lanewidth",
    f"{LANE_WIDTH_M}",
    "--geometry.max-grade.fix",
    "false",
)

SHAPE_STEP_M = 25.0
"""Spacing of shape points along every alignment [m]: smooth curves and vertical profiles."""

BRIDGE_CLEARANCE_M = 7.0
"""Height of a local-road bridge above the motorway [m]."""

MEDIAN_M = 4.0
"""Width between the two carriageways' inner lane edges [m]."""

MEDIAN_TAPER_M = 100.0
"""Length over which the carriageways part from a shared dead end [m]."""

KINK_M = 15.0
"""Length along the mainline of a ramp's final jog onto its node [m].

netconvert forms the junction where the jog leaves the ramp's parallel stretch (so about
this far before the node) and cuts the jog away: the ramp lane meets the auxiliary lane end
to end. netconvert judges a link's direction from the heading about 10 m before the end of
the geometry; a jog longer than that, and shallower than 45 degrees, makes the ramp link
straight ('s'), as a merge is, where a short steep jog would make it a right turn.
"""

LOCAL_REACH_M = 450.0
"""Distance from the motorway to each dead end of a local road [m]."""

MOTORWAY = RoadClass(lanes=3, speed_kmh=120, priority=10)
RAMP = RoadClass(lanes=1, speed_kmh=70, priority=3)
# Local roads outrank ramps, so traffic leaving a ramp yields at the ramp terminal.
LOCAL = RoadClass(lanes=1, speed_kmh=50, priority=4)

Profile = Callable[[float], float]
"""Elevation [m] as a function of station along the mainline [m]."""


def waves(*terms: tuple[float, float]) -> Profile:
    """A vertical profile z(s) = sum of A sin(2 pi s / L) [m].

    Args:
        terms: (amplitude A [m], wavelength L [m]) pairs.
    """

    def profile(station_m: float) -> float:
        return sum(a * math.sin(2.0 * math.pi * station_m / wl) for a, wl in terms)

    return profile


# -- mainline -------------------------------------------------------------------------


def _beside(pose: Pose, length_m: float, side: float) -> tuple[float, float]:
    """A carriageway's node line beside an alignment pose: side +1 right, -1 left [m].

    The carriageways part gradually from the shared dead ends, over :data:`MEDIAN_TAPER_M`.
    """
    taper = min(1.0, pose.station_m / MEDIAN_TAPER_M, (length_m - pose.station_m) / MEDIAN_TAPER_M)
    half = side * taper * MEDIAN_M / 2.0
    heading = math.radians(pose.heading_deg)
    return pose.x + half * math.sin(heading), pose.y - half * math.cos(heading)


def add_mainline(
    source: NetworkSource,
    poses: Sequence[Pose],
    nodes: Sequence[tuple[str, float]],
    lanes: Sequence[tuple[int, int]],
    road: RoadClass,
    profile: Profile,
) -> list[tuple[str, str]]:
    """Add both carriageways of a motorway along an alignment, either side of a median.

    The forward carriageway runs right of the alignment, the backward one left of it, each
    with its own nodes (``<id>_e`` forward, ``<id>_w`` backward), so that a junction holds
    only one direction's edges. They share the two dead-end nodes, where vehicles turn.

    Args:
        source: Network to add to.
        poses: The alignment in the forward direction, from :func:`trace`.
        nodes: (node id, station [m]) of every mainline node in forward order; each station
            must be a pose of ``poses`` (a piece boundary). The first and last nodes are
            the dead ends.
        lanes: (forward, backward) lane counts of each segment between consecutive nodes.
        road: Speed limit and priority of the carriageways.
        profile: Elevation by station [m].

    Returns:
        The (forward, backward) edge ids of each segment.

    Raises:
        ValueError: if a node station is not a pose of the alignment.
    """
    if len(lanes) != len(nodes) - 1:
        raise ValueError(f"{source.name}: {len(nodes)} nodes need {len(nodes) - 1} lane pairs")
    length = poses[-1].station_m
    index, forward_ids, backward_ids = {}, {}, {}
    for k, (node_id, station) in enumerate(nodes):
        matches = [i for i, p in enumerate(poses) if abs(p.station_m - station) < 1e-6]
        if not matches:
            raise ValueError(f"{source.name}: node {node_id!r} at {station} m is not a pose")
        index[node_id] = matches[0]
        pose, z = poses[matches[0]], profile(station)
        if k in (0, len(nodes) - 1):
            source.add_node(Node(node_id, pose.x, pose.y, z, "dead_end"))
            forward_ids[node_id] = backward_ids[node_id] = node_id
            continue
        forward_ids[node_id], backward_ids[node_id] = f"{node_id}_e", f"{node_id}_w"
        for carriageway_node, side in ((f"{node_id}_e", 1.0), (f"{node_id}_w", -1.0)):
            source.add_node(Node(carriageway_node, *_beside(pose, length, side), z))
    edges = []
    for ((a, _), (b, _)), (forward, backward) in zip(pairwise(nodes), lanes, strict=True):
        between = poses[index[a] + 1 : index[b]]
        ids = []
        for start, end, count, side in (
            (forward_ids[a], forward_ids[b], forward, 1.0),
            (backward_ids[b], backward_ids[a], backward, -1.0),
        ):
            shape = [(*_beside(p, length, side), profile(p.station_m)) for p in between]
            if side < 0:
                shape.reverse()
            edge = Edge(
                f"{start}_{end}", start, end, count, road.speed_mps, road.priority, tuple(shape)
            )
            ids.append(source.add_edge(edge).edge_id)
        edges.append((ids[0], ids[1]))
    return edges


def straight_alignment(stations: Sequence[float]) -> list[Pose]:
    """A straight alignment along the x axis (station = easting) with poses at ``stations``.

    Args:
        stations: Increasing node stations [m], starting at 0; the last is the length.
    """
    pieces = [straight(b - a) for a, b in pairwise(stations)]
    return trace(0.0, 0.0, 0.0, pieces, SHAPE_STEP_M)


# -- lane connections -----------------------------------------------------------------


def _connect(source: NetworkSource, from_edge: str, to_edge: str, pairs: Iterable[tuple[int, int]]):
    for from_lane, to_lane in pairs:
        source.connections.append(Connection(from_edge, to_edge, from_lane, to_lane))


def merge(source: NetworkSource, main_in: str, ramp: str, main_out: str) -> None:
    """A ramp joins as a new rightmost lane: through lanes shift left by one."""
    lanes = source.edges[main_in].lanes
    _connect(source, main_in, main_out, ((k, k + 1) for k in range(lanes)))
    _connect(source, ramp, main_out, [(0, 0)])


def diverge(source: NetworkSource, main_in: str, ramp: str, main_out: str) -> None:
    """The rightmost lane leaves as the ramp; the other lanes continue, shifted right."""
    lanes = source.edges[main_in].lanes
    _connect(source, main_in, ramp, [(0, 0)])
    _connect(source, main_in, main_out, ((k, k - 1) for k in range(1, lanes)))


def lane_end(source: NetworkSource, main_in: str, main_out: str) -> None:
    """The rightmost lane ends with no connection: its vehicles must change lanes before."""
    lanes = source.edges[main_in].lanes
    _connect(source, main_in, main_out, ((k, k - 1) for k in range(1, lanes)))


def lane_open(source: NetworkSource, main_in: str, main_out: str) -> None:
    """A new rightmost lane opens with no link into it: vehicles change into it, as at a taper.

    A link into the new lane would have to jump a lane width sideways inside the junction.
    """
    lanes = source.edges[main_in].lanes
    _connect(source, main_in, main_out, ((k, k + 1) for k in range(lanes)))


# -- ramps and interchanges -------------------------------------------------------------


@dataclass(frozen=True)
class RampPlan:
    """Geometry of a diamond-interchange ramp between the mainline and a local road.

    Attributes:
        parallel_m: Straight beside the carriageway next to the merge or diverge node [m].
        turn_deg: Angle between the ramp's approach straight and the mainline [deg].
        radius_m: Radius of the curve that swings the ramp away from the mainline [m].
        spiral_m: Length of each clothoid easing into and out of that curve [m].
        approach_m: Straight between the curve and the local road [m].
    """

    parallel_m: float = 150.0
    turn_deg: float = 30.0
    radius_m: float = 250.0
    spiral_m: float = 60.0
    approach_m: float = 100.0


def on_ramp_points(plan: RampPlan, offset_m: float) -> list[tuple[float, float, float]]:
    """Points of an on-ramp, in a frame with the merge node at the origin and traffic along +u.

    The ramp's centre line runs at ``v = -offset_m`` for the last ``plan.parallel_m`` (the
    centre of the lane it becomes), then jogs onto the node within :data:`KINK_M`.

    Args:
        plan: Ramp geometry.
        offset_m: Distance from the node line to the centre of the ramp's lane [m].

    Returns:
        (u [m], v [m], rise) in driving order from the local-road terminal to the last point
        before the merge node; rise goes from 1 at the terminal (bridge height) smoothly to
        0 where the parallel stretch begins.
    """
    ease = math.degrees(plan.spiral_m / (2.0 * plan.radius_m))  # heading change of a spiral
    curvature = 1.0 / plan.radius_m
    # Traced backwards from the kink: driving backwards, the ramp's right-hand curve away
    # from the mainline is a left-hand one.
    pieces = [
        straight(plan.parallel_m),
        spiral(plan.spiral_m, 0.0, curvature),
        arc(plan.radius_m, plan.turn_deg - 2.0 * ease),
        spiral(plan.spiral_m, curvature, 0.0),
        straight(plan.approach_m),
    ]
    poses = trace(-KINK_M, -offset_m, 180.0, pieces, SHAPE_STEP_M)
    total = poses[-1].station_m
    points = []
    for pose in reversed(poses):
        t = max(0.0, (pose.station_m - plan.parallel_m) / (total - plan.parallel_m))
        points.append((pose.x, pose.y, t * t * (3.0 - 2.0 * t)))
    return points


def off_ramp_points(plan: RampPlan, offset_m: float) -> list[tuple[float, float, float]]:
    """Points of an off-ramp (the mirror image of an on-ramp), diverge node at the origin.

    Returns:
        (u [m], v [m], rise) in driving order from the first point after the diverge node
        to the local-road terminal.
    """
    return [(-u, v, rise) for u, v, rise in reversed(on_ramp_points(plan, offset_m))]


def _ramp_length(points: Sequence[tuple[float, float, float]]) -> float:
    """Plan length [m] of on-ramp points (:func:`on_ramp_points`) up to the merge node."""
    inner = sum(math.dist(a[:2], b[:2]) for a, b in pairwise(points))
    return inner + math.dist(points[-1][:2], (0.0, 0.0))


def add_interchange(
    source: NetworkSource,
    prefix: str,
    node_id: str,
    eastbound: str,
    profile: Profile,
    plan: RampPlan = RampPlan(),
    through_lanes: int = MOTORWAY.lanes,
) -> dict[str, object]:
    """Add half a diamond interchange at a station of a straight west-east mainline.

    The eastbound carriageway (south) gets an on-ramp or an off-ramp at its node there;
    the westbound one gets the mirror ramp of the other kind at its node (an off-ramp
    facing an on-ramp, and vice versa). Both end at a two-way local road that crosses the
    motorway on a bridge and ends in a dead end on either side. The ramp junctions form
    about :data:`KINK_M` upstream of an on-ramp's node and downstream of an off-ramp's, so
    auxiliary lanes are that much longer than the node spacing.

    Args:
        source: Network to add to; the mainline (from :func:`add_mainline`) must run along
            the x axis from x = 0.
        prefix: Prefix of the local road's node ids.
        node_id: Mainline node id where the ramps meet the carriageways (its ``_e`` and
            ``_w`` nodes are used).
        eastbound: "on" or "off": the eastbound ramp's kind.
        profile: Mainline elevation by station [m] (station = easting).
        plan: Ramp geometry.
        through_lanes: Through lanes of each carriageway at the node (the ramps run beside
            them).

    Returns:
        Facts about the interchange: the ramp edge ids by carriageway, the ramp length [m]
        and the easting of the local road [m].
    """
    if eastbound not in ("on", "off"):
        raise ValueError(f"{source.name}: eastbound ramp must be 'on' or 'off', not {eastbound!r}")
    east_node, west_node = f"{node_id}_e", f"{node_id}_w"
    # Ramps are centred on their geometry: a left-edge geometry would lie exactly on the
    # junction outline and netconvert would cut the ramp at the wrong place.
    offset = (through_lanes + 0.5) * LANE_WIDTH_M
    on_points = on_ramp_points(plan, offset)
    off_points = off_ramp_points(plan, offset)

    east, west, east_terminal, west_terminal = _place_ramps(
        source, eastbound, east_node, west_node, on_points, off_points, profile
    )
    x_road = east_terminal[0]
    south, north = _add_local_road(source, prefix, x_road, east_terminal, west_terminal, profile)

    east_ramp, west_ramp = _add_ramps(
        source, eastbound, east_node, west_node, south, north, east, west
    )
    return {
        "east_ramp": east_ramp,
        "west_ramp": west_ramp,
        "ramp_length_m": round(_ramp_length(on_points), 1),
        "local_road_x_m": round(x_road, 1),
    }


def _place_ramps(
    source: NetworkSource,
    eastbound: str,
    east_node: str,
    west_node: str,
    on_points,
    off_points,
    profile: Profile,
):
    """The ramps' points in the world, and the local-road terminal of each (east, west)."""

    # The westbound carriageway is the eastbound one turned by 180 degrees.
    def place(points, carriageway_node, direction):
        node = source.nodes[carriageway_node]
        placed = []
        for u, v, rise in points:
            x, y = node.x + direction * u, node.y + direction * v
            placed.append((x, y, profile(x) + BRIDGE_CLEARANCE_M * rise))
        return placed

    if eastbound == "on":
        east = place(on_points, east_node, +1)
        west = place(off_points, west_node, -1)
        east_terminal, west_terminal = east[0], west[-1]
    else:
        east = place(off_points, east_node, +1)
        west = place(on_points, west_node, -1)
        east_terminal, west_terminal = east[-1], west[0]
    return east, west, east_terminal, west_terminal


def _add_local_road(
    source: NetworkSource,
    prefix: str,
    x_road: float,
    east_terminal: Point,
    west_terminal: Point,
    profile: Profile,
) -> tuple[str, str]:
    """Add the two-way local road over the bridge; returns its south and north node ids."""
    z_bridge = profile(x_road) + BRIDGE_CLEARANCE_M
    south, north = f"{prefix}_s", f"{prefix}_n"
    south_end, north_end = f"{south}_end", f"{north}_end"
    source.add_node(Node(south_end, x_road, -LOCAL_REACH_M, profile(x_road), "dead_end"))
    source.add_node(Node(south, x_road, east_terminal[1], z_bridge))
    source.add_node(Node(north, x_road, west_terminal[1], z_bridge))
    source.add_node(Node(north_end, x_road, LOCAL_REACH_M, profile(x_road), "dead_end"))
    for a, b in ((south_end, south), (south, north), (north, north_end)):
        source.add_road(a, b, LOCAL.lanes, LOCAL.speed_mps, LOCAL.priority)
    return south, north


def _add_ramps(
    source: NetworkSource,
    eastbound: str,
    east_node: str,
    west_node: str,
    south: str,
    north: str,
    east,
    west,
) -> tuple[str, str]:
    """Add the ramp edges between the carriageway nodes and the local road (east, west ids)."""

    def ramp(start: str, end: str, shape: Sequence[Point]) -> str:
        edge = Edge(
            f"{start}_{end}",
            start,
            end,
            RAMP.lanes,
            RAMP.speed_mps,
            RAMP.priority,
            tuple(shape),
            spread_type="center",
        )
        return source.add_edge(edge).edge_id

    if eastbound == "on":
        east_ramp = ramp(south, east_node, east[1:])
        west_ramp = ramp(west_node, north, west[:-1])
    else:
        east_ramp = ramp(east_node, south, east[:-1])
        west_ramp = ramp(north, west_node, west[1:])
    return east_ramp, west_ramp


# -- recipes ----------------------------------------------------------------------------


def _source(name: str, description: str) -> NetworkSource:
    return NetworkSource(name, CATEGORY, description, netconvert_options=NETCONVERT_OPTIONS)


def _max_grade(profile: Profile, length_m: float) -> float:
    """Steepest grade of a profile [%], sampled every metre."""
    steps = int(length_m)
    return 100.0 * max(abs(profile(s + 1.0) - profile(s)) for s in range(steps))


def straight_multilane() -> NetworkSource:
    """A 3.6 km straight 3+3-lane motorway over a crest and a sag."""
    length = 3600.0
    profile = waves((15.0, length))
    source = _source(
        "straight_multilane",
        "Straight 3.6 km motorway, 3 lanes each way at 120 km/h, over a +15 m crest and a "
        "-15 m sag (grades up to 2.6%); dead ends at both ends for turning around.",
    )
    stations = [0.0, 1200.0, 2400.0, length]
    nodes = [("west_end", 0.0), ("km1_2", 1200.0), ("km2_4", 2400.0), ("east_end", length)]
    add_mainline(
        source,
        straight_alignment(stations),
        nodes,
        [(MOTORWAY.lanes, MOTORWAY.lanes)] * 3,
        MOTORWAY,
        profile,
    )
    source.meta = {
        "mainline_length_m": length,
        "lanes_per_direction": MOTORWAY.lanes,
        "speed_kmh": MOTORWAY.speed_kmh,
        "elevation_range_m": [-15.0, 15.0],
        "max_grade_pct": round(_max_grade(profile, length), 2),
    }
    return source


def curved_varying_radius() -> NetworkSource:
    """A 3.25 km 2+2-lane motorway of alternating curves of 1500, 700, 450 and 900 m radius."""
    road = RoadClass(lanes=2, speed_kmh=100, priority=MOTORWAY.priority)
    # (radius [m], turn: +1 left / -1 right, arc length [m]); clothoids of 100 m ease every
    # curve in and out, and 100 m straights separate the curves (nodes sit at their middle).
    curves = [(1500.0, 1, 450.0), (700.0, -1, 400.0), (450.0, 1, 350.0), (900.0, -1, 450.0)]
    spiral_m, gap_m, end_m = 100.0, 100.0, 250.0
    pieces: list[Piece] = [straight(end_m)]
    node_stations = [0.0]
    station = end_m
    for k, (radius, turn, arc_m) in enumerate(curves):
        curvature = turn / radius
        pieces += [
            spiral(spiral_m, 0.0, curvature),
            arc(radius, turn * math.degrees(arc_m / radius)),
            spiral(spiral_m, curvature, 0.0),
        ]
        station += 2.0 * spiral_m + arc_m
        if k < len(curves) - 1:
            pieces += [straight(gap_m / 2.0), straight(gap_m / 2.0)]
            node_stations.append(station + gap_m / 2.0)
            station += gap_m
    pieces.append(straight(end_m))
    length = station + end_m
    node_stations.append(length)
    profile = waves((9.0, 2400.0), (2.0, 900.0))
    source = _source(
        "curved_varying_radius",
        "Curved 3.25 km motorway, 2 lanes each way at 100 km/h: alternating left/right "
        "curves of 1500, 700, 450 and 900 m radius with 100 m clothoid transitions, shape "
        "points every 25 m, rolling elevation within +/-11 m (grades up to 3.8%).",
    )
    ids = ["west_end", *[f"tangent{k}" for k in range(1, len(node_stations) - 1)], "east_end"]
    add_mainline(
        source,
        trace(0.0, 0.0, 0.0, pieces, SHAPE_STEP_M),
        list(zip(ids, node_stations, strict=True)),
        [(road.lanes, road.lanes)] * (len(node_stations) - 1),
        road,
        profile,
    )
    source.meta = {
        "mainline_length_m": round(length, 1),
        "lanes_per_direction": road.lanes,
        "speed_kmh": road.speed_kmh,
        "curve_radii_m": [radius for radius, _, _ in curves],
        "transition_length_m": spiral_m,
        "max_grade_pct": round(_max_grade(profile, length), 2),
    }
    return source


def onramp_merge() -> NetworkSource:
    """A 3 km 3+3-lane motorway with a tangential on-ramp and a 250 m acceleration lane."""
    length, merge_x, accel_m = 3000.0, 1300.0, 250.0
    profile = waves((6.0, 3000.0))
    source = _source(
        "onramp_merge",
        "Straight 3 km motorway, 3 lanes each way at 120 km/h, with a 1-lane 70 km/h "
        "on-ramp joining tangentially at 1.3 km and a 250 m acceleration lane that then "
        "ends; the mirror off-ramp serves the other carriageway; 50 km/h local road on a "
        "bridge.",
    )
    three, four = MOTORWAY.lanes, MOTORWAY.lanes + 1
    stations = [0.0, merge_x, merge_x + accel_m, length]
    (west, west_out), (accel, decel), (east_out, east) = add_mainline(
        source,
        straight_alignment(stations),
        list(zip(["west_end", "merge", "taper", "east_end"], stations, strict=True)),
        [(three, three), (four, four), (three, three)],
        MOTORWAY,
        profile,
    )
    facts = add_interchange(source, "local", "merge", "on", profile)
    # Eastbound: the ramp becomes the acceleration lane, which ends at the taper.
    merge(source, west, facts["east_ramp"], accel)
    lane_end(source, accel, east_out)
    # Westbound: a deceleration lane opens at the taper and leaves as the off-ramp.
    lane_open(source, east, decel)
    diverge(source, decel, facts["west_ramp"], west_out)
    source.meta = {
        "mainline_length_m": length,
        "lanes_per_direction": three,
        "speed_kmh": MOTORWAY.speed_kmh,
        "ramp_speed_kmh": RAMP.speed_kmh,
        "merge_station_m": merge_x,
        "acceleration_lane_m": accel_m,
        "ramp_length_m": facts["ramp_length_m"],
        "ramp_parallel_m": RampPlan().parallel_m,
        "local_road_x_m": facts["local_road_x_m"],
        "merge_edges": {"mainline": west, "ramp": facts["east_ramp"], "accel": accel},
    }
    return source


def offramp_diverge() -> NetworkSource:
    """A 3 km 3+3-lane motorway with a 200 m deceleration lane and a tangential off-ramp."""
    length, diverge_x, decel_m = 3000.0, 1700.0, 200.0
    profile = waves((-6.0, 3000.0))
    source = _source(
        "offramp_diverge",
        "Straight 3 km motorway, 3 lanes each way at 120 km/h, with a 200 m deceleration "
        "lane from 1.5 km and a 1-lane 70 km/h off-ramp diverging tangentially to a 50 km/h "
        "local road on a bridge; the mirror on-ramp serves the other carriageway.",
    )
    three, four = MOTORWAY.lanes, MOTORWAY.lanes + 1
    stations = [0.0, diverge_x - decel_m, diverge_x, length]
    (west, west_out), (decel, accel), (east_out, east) = add_mainline(
        source,
        straight_alignment(stations),
        list(zip(["west_end", "taper", "diverge", "east_end"], stations, strict=True)),
        [(three, three), (four, four), (three, three)],
        MOTORWAY,
        profile,
    )
    facts = add_interchange(source, "local", "diverge", "off", profile)
    # Eastbound: a deceleration lane opens at the taper and leaves as the off-ramp.
    lane_open(source, west, decel)
    diverge(source, decel, facts["east_ramp"], east_out)
    # Westbound: the on-ramp becomes an acceleration lane that ends at the taper.
    merge(source, east, facts["west_ramp"], accel)
    lane_end(source, accel, west_out)
    source.meta = {
        "mainline_length_m": length,
        "lanes_per_direction": three,
        "speed_kmh": MOTORWAY.speed_kmh,
        "ramp_speed_kmh": RAMP.speed_kmh,
        "diverge_station_m": diverge_x,
        "deceleration_lane_m": decel_m,
        "ramp_length_m": facts["ramp_length_m"],
        "local_road_x_m": facts["local_road_x_m"],
        "diverge_edges": {
            "decel": decel,
            "ramp": facts["east_ramp"],
            "mainline": east_out,
        },
    }
    return source


def lane_drop_weaving() -> NetworkSource:
    """A 3.3 km motorway with a 450 m weaving section and a 3-to-2 lane drop each way."""
    length, weave_in, weave_m, drop_x = 3300.0, 1425.0, 450.0, 2800.0
    weave_out = weave_in + weave_m
    profile = waves((5.0, 1650.0))
    source = _source(
        "lane_drop_weaving",
        "Straight 3.3 km motorway at 120 km/h: a 450 m weaving section (on-ramp, auxiliary "
        "lane, off-ramp; 70 km/h ramps to two bridged 50 km/h local roads) on both "
        "carriageways, then 3 lanes drop to 2 (rightmost lane ends) 500 m before each end.",
    )
    three, four, two = MOTORWAY.lanes, MOTORWAY.lanes + 1, MOTORWAY.lanes - 1
    # Symmetric under a half turn about the middle: the westbound drop is at length - drop.
    stations = [0.0, length - drop_x, weave_in, weave_out, drop_x, length]
    ids = ["west_end", "drop_w", "weave_in", "weave_out", "drop_e", "east_end"]
    segments = add_mainline(
        source,
        straight_alignment(stations),
        list(zip(ids, stations, strict=True)),
        [(three, two), (three, three), (four, four), (three, three), (two, three)],
        MOTORWAY,
        profile,
    )
    (_, west_out), (east_a, west_b), (aux_e, aux_w), (east_b, west_a), (east_out, _) = segments
    west_facts = add_interchange(source, "local_w", "weave_in", "on", profile)
    east_facts = add_interchange(source, "local_e", "weave_out", "off", profile)
    # Eastbound: on-ramp at weave_in, the auxiliary lane, off-ramp at weave_out, lane drop.
    merge(source, east_a, west_facts["east_ramp"], aux_e)
    diverge(source, aux_e, east_facts["east_ramp"], east_b)
    lane_end(source, east_b, east_out)
    # Westbound: the same, turned by half a turn.
    merge(source, west_a, east_facts["west_ramp"], aux_w)
    diverge(source, aux_w, west_facts["west_ramp"], west_b)
    lane_end(source, west_b, west_out)
    source.meta = {
        "mainline_length_m": length,
        "lanes_per_direction": three,
        "speed_kmh": MOTORWAY.speed_kmh,
        "ramp_speed_kmh": RAMP.speed_kmh,
        "weaving_length_m": weave_m,
        "weaving_stations_m": [weave_in, weave_out],
        "lane_drop_station_m": drop_x,
        "ramp_length_m": west_facts["ramp_length_m"],
        "local_road_x_m": [west_facts["local_road_x_m"], east_facts["local_road_x_m"]],
        "weaving_edges": {"eastbound": aux_e, "westbound": aux_w},
    }
    return source


RECIPES = {
    "straight_multilane": straight_multilane,
    "curved_varying_radius": curved_varying_radius,
    "onramp_merge": onramp_merge,
    "offramp_diverge": offramp_diverge,
    "lane_drop_weaving": lane_drop_weaving,
}
