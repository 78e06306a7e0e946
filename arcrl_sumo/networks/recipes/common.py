"""Geometry helpers shared by the network recipes: turn pockets, roundabouts, turn classes."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from arcrl_sumo.networks.plainxml import (
    Connection,
    Edge,
    NetworkSource,
    Node,
    Point,
    Roundabout,
    arc_points,
)

KMH = 1.0 / 3.6
"""Multiply km/h by this to get m/s."""

Elevation = Callable[[float, float], float]


def flat(_x: float, _y: float) -> float:
    """Zero elevation everywhere [m]."""
    return 0.0


@dataclass(frozen=True)
class RoadClass:
    """Cross-section and rank of a street class.

    Attributes:
        lanes: Lanes per direction.
        speed_kmh: Speed limit [km/h].
        priority: Road priority (higher is major).
    """

    lanes: int
    speed_kmh: float
    priority: int

    @property
    def speed_mps(self) -> float:
        """Speed limit [m/s]."""
        return self.speed_kmh * KMH


def _end_heading(source: NetworkSource, edge: Edge, at_end: bool) -> float:
    """Heading [deg] of an edge where it touches its end (at_end) or start node."""
    start, end = source.nodes[edge.from_node], source.nodes[edge.to_node]
    points = [(start.x, start.y), *[(p[0], p[1]) for p in edge.shape], (end.x, end.y)]
    (x0, y0), (x1, y1) = (points[-2], points[-1]) if at_end else (points[0], points[1])
    return math.degrees(math.atan2(y1 - y0, x1 - x0))


def turn_angle(source: NetworkSource, incoming: str, outgoing: str) -> float:
    """Signed turn angle [deg] from an incoming to an outgoing edge (positive is left)."""
    a = _end_heading(source, source.edges[incoming], at_end=True)
    b = _end_heading(source, source.edges[outgoing], at_end=False)
    return (b - a + 180.0) % 360.0 - 180.0


def classify_turn(angle_deg: float) -> str:
    """Name of a turn by its angle: straight, left, right or uturn."""
    if abs(angle_deg) > 160.0:
        return "uturn"
    if angle_deg > 35.0:
        return "left"
    if angle_deg < -35.0:
        return "right"
    return "straight"


def add_turn_pocket(source: NetworkSource, edge_id: str, length_m: float) -> str:
    """Split the last ``length_m`` of a straight edge into a pocket with one extra left lane.

    The pocket's lane connections are written by :func:`connect_pockets` once every edge of
    the network exists, so that the extra lane is an exclusive left-turn lane (netconvert
    then gives signalised approaches a protected-left phase).

    Returns:
        The id of the pocket edge, which ends at the original junction.
    """
    edge = source.edges.pop(edge_id)
    if edge.shape:
        raise ValueError(f"{source.name}: turn pocket on curved edge {edge_id!r} unsupported")
    start, end = source.nodes[edge.from_node], source.nodes[edge.to_node]
    length = math.dist((start.x, start.y), (end.x, end.y))
    if length < length_m + 40.0:
        raise ValueError(f"{source.name}: edge {edge_id!r} too short for a {length_m} m pocket")
    frac = 1.0 - length_m / length
    split = source.add_node(
        Node(
            f"{edge_id}_pocket",
            start.x + frac * (end.x - start.x),
            start.y + frac * (end.y - start.y),
            start.z + frac * (end.z - start.z),
        )
    )
    source.add_edge(
        Edge(edge_id, edge.from_node, split.node_id, edge.lanes, edge.speed_mps, edge.priority)
    )
    pocket = source.add_edge(
        Edge(
            f"{edge_id}_pocket",
            split.node_id,
            edge.to_node,
            edge.lanes + 1,
            edge.speed_mps,
            edge.priority,
        )
    )
    return pocket.edge_id


def connect_approach(
    source: NetworkSource,
    edge_id: str,
    exclusive_left: bool = False,
    visibility_m: float | None = None,
) -> None:
    """Write explicit lane connections for every movement of one approach (no U-turn).

    Right turns leave from the rightmost lane, left turns from the leftmost, straight
    movements lane by lane. With ``exclusive_left`` the leftmost lane turns left only (a
    turn pocket; netconvert then gives a signalised approach a protected-left phase).

    Args:
        source: The network, with every edge already added.
        edge_id: The approach edge.
        exclusive_left: Reserve the leftmost lane for left turns.
        visibility_m: Foe visibility distance for these connections [m] (limited sight).
    """
    approach = source.edges[edge_id]
    by_turn: dict[str, list[Edge]] = {}
    for out in source.edges.values():
        if out.from_node == approach.to_node:
            turn = classify_turn(turn_angle(source, edge_id, out.edge_id))
            by_turn.setdefault(turn, []).append(out)
    has_left = bool(by_turn.get("left"))
    through_lanes = approach.lanes - 1 if exclusive_left and has_left else approach.lanes
    left_lane = approach.lanes - 1

    def link(out: Edge, from_lane: int, to_lane: int) -> None:
        source.connections.append(
            Connection(edge_id, out.edge_id, from_lane, to_lane, visibility_m)
        )

    for out in by_turn.get("straight", []):
        for lane in range(through_lanes):
            link(out, lane, min(lane, out.lanes - 1))
    for out in by_turn.get("right", []):
        link(out, 0, 0)
    for out in by_turn.get("left", []):
        link(out, left_lane, out.lanes - 1)


def connect_pockets(source: NetworkSource, pocket_ids: Sequence[str]) -> None:
    """Connect turn pockets so that their extra (leftmost) lane turns left only."""
    for pocket_id in pocket_ids:
        connect_approach(source, pocket_id, exclusive_left=True)


@dataclass(frozen=True)
class RoundaboutLeg:
    """One approach of a roundabout.

    Attributes:
        angle_deg: Direction of the leg from the centre [deg], mathematical convention.
        outer_node: Id of the node at the far end of the leg (must exist).
        road: Cross-section of the approach road.
    """

    angle_deg: float
    outer_node: str
    road: RoadClass


def add_roundabout(
    source: NetworkSource,
    prefix: str,
    centre: tuple[float, float],
    radius_m: float,
    legs: Sequence[RoundaboutLeg],
    ring_lanes: int,
    ring_speed_kmh: float,
    elevation: Elevation = flat,
) -> list[str]:
    """Add a roundabout: a counter-clockwise ring with one node per leg, and the legs.

    The ring edges share one priority above every leg's, and the ring is declared
    explicitly, so that netconvert makes entering traffic yield to circulating traffic.

    Returns:
        The ids of the ring nodes, in counter-clockwise order.
    """
    cx, cy = centre
    ordered = sorted(legs, key=lambda leg: leg.angle_deg % 360.0)
    ring_priority = max(leg.road.priority for leg in legs) + 1
    ring_nodes = []
    for k, leg in enumerate(ordered):
        angle = math.radians(leg.angle_deg)
        x, y = cx + radius_m * math.cos(angle), cy + radius_m * math.sin(angle)
        ring_nodes.append(source.add_node(Node(f"{prefix}_r{k}", x, y, elevation(x, y))).node_id)
    ring_edges = []
    for k, leg in enumerate(ordered):
        nxt = ordered[(k + 1) % len(ordered)]
        start = leg.angle_deg % 360.0
        end = nxt.angle_deg % 360.0
        if end <= start:
            end += 360.0
        shape: list[Point] = [
            (x, y, elevation(x, y)) for x, y in arc_points(cx, cy, radius_m, start, end, 6.0)
        ]
        a, b = ring_nodes[k], ring_nodes[(k + 1) % len(ordered)]
        edge = source.add_edge(
            Edge(
                f"{a}_{b}",
                a,
                b,
                ring_lanes,
                ring_speed_kmh * KMH,
                ring_priority,
                tuple(shape),
            )
        )
        ring_edges.append(edge.edge_id)
    for k, leg in enumerate(ordered):
        source.add_road(
            leg.outer_node, ring_nodes[k], leg.road.lanes, leg.road.speed_mps, leg.road.priority
        )
    source.roundabouts.append(Roundabout(tuple(ring_nodes), tuple(ring_edges)))
    return ring_nodes


@dataclass(frozen=True)
class Pose:
    """A point on a road alignment.

    Attributes:
        x: Easting [m].
        y: Northing [m].
        heading_deg: Direction of travel [deg], mathematical convention (0 is east).
        station_m: Distance along the alignment from its start [m].
    """

    x: float
    y: float
    heading_deg: float
    station_m: float


@dataclass(frozen=True)
class Piece:
    """One piece of a road alignment whose curvature varies linearly along it.

    Constant curvature gives a straight (0) or a circular arc; a change of curvature gives a
    clothoid (Euler spiral) transition, the easement real roads use between a straight and a
    curve so that lateral acceleration builds up gradually.

    Attributes:
        length_m: Length of the piece [m].
        curvature_start: Curvature at the start [1/m], positive turning left.
        curvature_end: Curvature at the end [1/m]; None for the start curvature (an arc).
    """

    length_m: float
    curvature_start: float = 0.0
    curvature_end: float | None = None

    def curvature_at(self, s: float) -> float:
        """Curvature [1/m] at distance ``s`` [m] from the start of the piece."""
        end = self.curvature_start if self.curvature_end is None else self.curvature_end
        return self.curvature_start + (end - self.curvature_start) * s / self.length_m


def straight(length_m: float) -> Piece:
    """A straight piece of ``length_m`` [m]."""
    return Piece(length_m)


def arc(radius_m: float, angle_deg: float) -> Piece:
    """A circular arc of ``radius_m`` [m] turning ``angle_deg`` [deg] (positive is left)."""
    curvature = math.copysign(1.0 / radius_m, angle_deg)
    return Piece(radius_m * math.radians(abs(angle_deg)), curvature)


def spiral(length_m: float, curvature_start: float, curvature_end: float) -> Piece:
    """A clothoid transition of ``length_m`` [m] between two curvatures [1/m]."""
    return Piece(length_m, curvature_start, curvature_end)


def trace(
    x: float, y: float, heading_deg: float, pieces: Sequence[Piece], step_m: float = 25.0
) -> list[Pose]:
    """Poses along an alignment made of pieces, from a start pose.

    The heading is integrated exactly (curvature is linear in each piece) and the position
    numerically in sub-metre steps, which keeps the error far below a centimetre over
    kilometres. Every piece boundary is a returned pose, so tangent points are exact.

    Args:
        x: Start easting [m].
        y: Start northing [m].
        heading_deg: Start heading [deg], mathematical convention.
        pieces: The pieces, in driving order.
        step_m: Target spacing of the returned poses along each piece [m].

    Returns:
        Poses from the start to the end of the alignment, both included.
    """
    poses = [Pose(x, y, heading_deg, 0.0)]
    heading, station = math.radians(heading_deg), 0.0
    for piece in pieces:
        samples = max(1, math.ceil(piece.length_m / step_m))
        substeps = max(1, math.ceil(piece.length_m / samples / 0.25))
        ds = piece.length_m / (samples * substeps)
        s = 0.0
        for _ in range(samples):
            for _ in range(substeps):
                # Midpoint rule: heading at the middle of the substep.
                mid = heading + piece.curvature_at(s) * ds / 2.0
                mid += (piece.curvature_at(s + ds) - piece.curvature_at(s)) * ds / 8.0
                x += ds * math.cos(mid)
                y += ds * math.sin(mid)
                heading += (piece.curvature_at(s) + piece.curvature_at(s + ds)) * ds / 2.0
                s += ds
            poses.append(Pose(x, y, math.degrees(heading), station + s))
        station += piece.length_m
    return poses
