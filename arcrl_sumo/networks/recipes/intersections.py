"""The 42 intersection layouts: self-contained approach-cross-exit networks.

Every layout has approaches of 220 m from the junction centre (at least 150 m of approach
lane once the junction area is cut out), ending at dead-end nodes where a vehicle may turn
around, so each network is strongly connected. Names read legs, control, cross-section and
variant: ``x4_signal_fixed_3x2_pockets`` is a 4-leg fixed-time signal with 3-lane major and
2-lane minor approaches and left-turn pockets.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from arcrl_sumo.networks.plainxml import NetworkSource, Node
from arcrl_sumo.networks.recipes.common import (
    RoadClass,
    RoundaboutLeg,
    add_roundabout,
    add_turn_pocket,
    connect_approach,
    connect_pockets,
)

CATEGORY = "intersections"
APPROACH_M = 220.0
"""Distance from the junction centre to each approach's far end [m]."""

MAJOR_1 = RoadClass(1, 50, 3)
MAJOR_2 = RoadClass(2, 50, 3)
MAJOR_3 = RoadClass(3, 60, 3)
MINOR_1 = RoadClass(1, 50, 1)
MINOR_2 = RoadClass(2, 50, 1)


@dataclass(frozen=True)
class Leg:
    """One approach of an intersection.

    Attributes:
        angle_deg: Direction from the centre [deg], mathematical convention (0 is east).
        road: Cross-section and rank.
        pocket: Add a 50 m exclusive left-turn pocket to the approach.
        end_z_m: Elevation of the approach's far end [m] (the centre is at 0 m).
        visibility_m: Foe visibility distance on this approach [m]; None for SUMO's default.
    """

    angle_deg: float
    road: RoadClass
    pocket: bool = False
    end_z_m: float = 0.0
    visibility_m: float | None = None


def crossing(
    name: str,
    description: str,
    legs: list[Leg],
    node_type: str,
    tls_type: str | None = None,
    meta: dict[str, object] | None = None,
) -> NetworkSource:
    """A single junction ``C`` with one two-way approach per leg."""
    source = NetworkSource(name, CATEGORY, description, meta=dict(meta or {}))
    source.add_node(Node("C", 0.0, 0.0, 0.0, node_type, tls_type))
    _add_legs(source, "C", (0.0, 0.0), legs)
    return source


def _add_legs(
    source: NetworkSource, centre_id: str, centre: tuple[float, float], legs: list[Leg]
) -> None:
    pockets, sight = [], []
    for k, leg in enumerate(legs):
        angle = math.radians(leg.angle_deg)
        end_id = f"{centre_id}_L{k}"
        source.add_node(
            Node(
                end_id,
                centre[0] + APPROACH_M * math.cos(angle),
                centre[1] + APPROACH_M * math.sin(angle),
                leg.end_z_m,
            )
        )
        inbound, _ = source.add_road(
            end_id, centre_id, leg.road.lanes, leg.road.speed_mps, leg.road.priority
        )
        if leg.pocket:
            pockets.append(add_turn_pocket(source, inbound, 50.0))
        elif leg.visibility_m is not None:
            sight.append((inbound, leg.visibility_m))
    connect_pockets(source, pockets)
    for inbound, visibility in sight:
        connect_approach(source, inbound, visibility_m=visibility)


def _four(major: RoadClass, minor: RoadClass, skew_deg: float = 0.0, **kw) -> list[Leg]:
    """Major road east-west, minor road crossing at 90 - skew degrees."""
    return [
        Leg(0.0, major, **kw),
        Leg(90.0 - skew_deg, minor, **kw),
        Leg(180.0, major, **kw),
        Leg(270.0 - skew_deg, minor, **kw),
    ]


def _three(major: RoadClass, minor: RoadClass, skew_deg: float = 0.0, **kw) -> list[Leg]:
    """Major road east-west, minor road from the north at 90 - skew degrees."""
    return [Leg(0.0, major, **kw), Leg(90.0 - skew_deg, minor, **kw), Leg(180.0, major, **kw)]


def _five(road: RoadClass, minor: RoadClass) -> list[Leg]:
    return [
        Leg(0.0, road),
        Leg(72.0, minor),
        Leg(144.0, minor),
        Leg(216.0, road),
        Leg(288.0, minor),
    ]


def staggered(
    name: str, description: str, node_type: str, tls_type: str | None, offset_m: float
) -> NetworkSource:
    """Offset T pair: a side road north at x = -offset/2 and south at x = +offset/2."""
    source = NetworkSource(name, CATEGORY, description, meta={"offset_m": offset_m})
    half = offset_m / 2.0
    source.add_node(Node("W", -half, 0.0, 0.0, node_type, tls_type))
    source.add_node(Node("E", half, 0.0, 0.0, node_type, tls_type))
    source.add_road("W", "E", MAJOR_2.lanes, MAJOR_2.speed_mps, MAJOR_2.priority)
    _add_legs(source, "W", (-half, 0.0), [Leg(180.0, MAJOR_2), Leg(90.0, MINOR_1)])
    _add_legs(source, "E", (half, 0.0), [Leg(0.0, MAJOR_2), Leg(270.0, MINOR_1)])
    return source


def roundabout(
    name: str, description: str, angles: list[float], radius_m: float, ring_lanes: int
) -> NetworkSource:
    """A roundabout whose legs point in the given directions [deg]."""
    road = MAJOR_2 if ring_lanes > 1 else MAJOR_1
    source = NetworkSource(name, CATEGORY, description, meta={"radius_m": radius_m})
    legs = []
    for k, angle in enumerate(angles):
        outer = f"L{k}"
        reach = APPROACH_M + radius_m
        source.add_node(
            Node(
                outer,
                reach * math.cos(math.radians(angle)),
                reach * math.sin(math.radians(angle)),
            )
        )
        legs.append(RoundaboutLeg(angle, outer, road))
    add_roundabout(source, "C", (0.0, 0.0), radius_m, legs, ring_lanes, 30.0)
    return source


SIGHT_M = 1.0
"""Foe visibility on limited-sight approaches [m]: drivers must creep up to the line."""


def _layouts() -> dict[str, Callable[[], NetworkSource]]:
    sight = {"sight_distance_m": 25.0}
    grade = [
        Leg(0.0, MAJOR_2, end_z_m=14.0),
        Leg(90.0, MINOR_1, end_z_m=6.0),
        Leg(180.0, MAJOR_2, end_z_m=-10.0),
        Leg(270.0, MINOR_1, end_z_m=-4.0),
    ]
    pocket_legs = [
        Leg(0.0, MAJOR_3, pocket=True),
        Leg(90.0, MINOR_2, pocket=True),
        Leg(180.0, MAJOR_3, pocket=True),
        Leg(270.0, MINOR_2, pocket=True),
    ]
    t_pockets = [Leg(0.0, MAJOR_2, pocket=True), Leg(90.0, MINOR_1), Leg(180.0, MAJOR_2)]
    limited_x = [
        Leg(0.0, MAJOR_1),
        Leg(90.0, MINOR_1, visibility_m=SIGHT_M),
        Leg(180.0, MAJOR_1),
        Leg(270.0, MINOR_1, visibility_m=SIGHT_M),
    ]
    limited_t = [Leg(0.0, MAJOR_1), Leg(90.0, MINOR_1, visibility_m=SIGHT_M), Leg(180.0, MAJOR_1)]
    limited_rbl = [Leg(a, MINOR_1, visibility_m=SIGHT_M) for a in (0.0, 90.0, 180.0, 270.0)]

    specs: list[tuple[str, str, Callable[[str, str], NetworkSource]]] = [
        # Fixed-time signals.
        (
            "x4_signal_fixed_1x1",
            "4-leg fixed-time signal, 1 lane on every approach, 50 km/h",
            lambda n, d: crossing(n, d, _four(MAJOR_1, MINOR_1), "traffic_light", "static"),
        ),
        (
            "x4_signal_fixed_2x2",
            "4-leg fixed-time signal, 2 lanes on every approach, 50 km/h",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_2), "traffic_light", "static"),
        ),
        (
            "x4_signal_fixed_2x1",
            "4-leg fixed-time signal, 2-lane major and 1-lane minor road",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_1), "traffic_light", "static"),
        ),
        (
            "x4_signal_fixed_3x2_pockets",
            "4-leg fixed-time signal, 3-lane 60 km/h major and 2-lane minor, left-turn pockets "
            "with protected left phases",
            lambda n, d: crossing(n, d, pocket_legs, "traffic_light", "static"),
        ),
        (
            "x4_signal_fixed_skew60",
            "4-leg fixed-time signal, minor road crossing at 60 deg",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_1, 30.0), "traffic_light", "static"),
        ),
        (
            "x4_signal_fixed_grade",
            "4-leg fixed-time signal on a slope: approaches from +14 m to -10 m elevation",
            lambda n, d: crossing(n, d, grade, "traffic_light", "static"),
        ),
        (
            "t3_signal_fixed",
            "T-junction, fixed-time signal, 2-lane major, 1-lane side road",
            lambda n, d: crossing(n, d, _three(MAJOR_2, MINOR_1), "traffic_light", "static"),
        ),
        (
            "t3_signal_fixed_pocket",
            "T-junction, fixed-time signal, left-turn pocket into the side road (protected left)",
            lambda n, d: crossing(n, d, t_pockets, "traffic_light", "static"),
        ),
        (
            "y3_signal_fixed_skew45",
            "Y-junction, fixed-time signal, side road at 45 deg",
            lambda n, d: crossing(n, d, _three(MAJOR_2, MINOR_1, 45.0), "traffic_light", "static"),
        ),
        (
            "x5_signal_fixed",
            "5-leg fixed-time signal, 2-lane main road and three 1-lane legs",
            lambda n, d: crossing(n, d, _five(MAJOR_2, MINOR_1), "traffic_light", "static"),
        ),
        (
            "t3_offset_signal_fixed",
            "Offset T pair 60 m apart on a 2-lane road, both fixed-time signals",
            lambda n, d: staggered(n, d, "traffic_light", "static", 60.0),
        ),
        # Actuated signals.
        (
            "x4_signal_actuated_1x1",
            "4-leg actuated signal, 1 lane on every approach",
            lambda n, d: crossing(n, d, _four(MAJOR_1, MINOR_1), "traffic_light", "actuated"),
        ),
        (
            "x4_signal_actuated_2x2",
            "4-leg actuated signal, 2 lanes on every approach",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_2), "traffic_light", "actuated"),
        ),
        (
            "x4_signal_actuated_3x2_pockets",
            "4-leg actuated signal, 3-lane major and 2-lane minor, protected-left pockets",
            lambda n, d: crossing(n, d, pocket_legs, "traffic_light", "actuated"),
        ),
        (
            "x4_signal_actuated_skew70",
            "4-leg actuated signal, minor road crossing at 70 deg",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_1, 20.0), "traffic_light", "actuated"),
        ),
        (
            "t3_signal_actuated",
            "T-junction, actuated signal, 2-lane major, 1-lane side road",
            lambda n, d: crossing(n, d, _three(MAJOR_2, MINOR_1), "traffic_light", "actuated"),
        ),
        (
            "x5_signal_actuated",
            "5-leg actuated signal",
            lambda n, d: crossing(n, d, _five(MAJOR_2, MINOR_1), "traffic_light", "actuated"),
        ),
        # Priority (yield) junctions.
        (
            "x4_priority_1x1",
            "4-leg priority junction, 1-lane roads, minor road yields",
            lambda n, d: crossing(n, d, _four(MAJOR_1, MINOR_1), "priority"),
        ),
        (
            "x4_priority_2x1",
            "4-leg priority junction, 2-lane major, 1-lane minor",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_1), "priority"),
        ),
        (
            "x4_priority_skew60",
            "4-leg priority junction, minor road crossing at 60 deg",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_1, 30.0), "priority"),
        ),
        (
            "x4_priority_pockets",
            "4-leg priority junction, 2-lane major with left-turn pockets",
            lambda n, d: crossing(
                n,
                d,
                [
                    Leg(0.0, MAJOR_2, pocket=True),
                    Leg(90.0, MINOR_1),
                    Leg(180.0, MAJOR_2, pocket=True),
                    Leg(270.0, MINOR_1),
                ],
                "priority",
            ),
        ),
        (
            "x4_priority_grade",
            "4-leg priority junction on a slope (+14 m to -10 m)",
            lambda n, d: crossing(n, d, grade, "priority"),
        ),
        (
            "t3_priority",
            "T-junction, side road yields, 2-lane major",
            lambda n, d: crossing(n, d, _three(MAJOR_2, MINOR_1), "priority"),
        ),
        (
            "t3_priority_skew45",
            "T-junction, side road at 45 deg yields",
            lambda n, d: crossing(n, d, _three(MAJOR_2, MINOR_1, 45.0), "priority"),
        ),
        (
            "t3_offset_priority",
            "Offset T pair 40 m apart, side roads yield",
            lambda n, d: staggered(n, d, "priority", None, 40.0),
        ),
        (
            "x5_priority",
            "5-leg priority junction, 2-lane main road, three yielding legs",
            lambda n, d: crossing(n, d, _five(MAJOR_2, MINOR_1), "priority"),
        ),
        # Stop-controlled minor roads.
        (
            "x4_priority_stop",
            "4-leg junction, minor road stops (priority-stop)",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_1), "priority_stop"),
        ),
        (
            "t3_priority_stop",
            "T-junction, side road stops (priority-stop)",
            lambda n, d: crossing(n, d, _three(MAJOR_2, MINOR_1), "priority_stop"),
        ),
        (
            "x4_priority_stop_skew60",
            "4-leg priority-stop junction, minor road at 60 deg",
            lambda n, d: crossing(n, d, _four(MAJOR_2, MINOR_1, 30.0), "priority_stop"),
        ),
        # All-way stops.
        (
            "x4_allway_stop",
            "4-leg all-way stop, 1-lane roads",
            lambda n, d: crossing(n, d, _four(MINOR_1, MINOR_1), "allway_stop"),
        ),
        (
            "t3_allway_stop",
            "T-junction all-way stop",
            lambda n, d: crossing(n, d, _three(MINOR_1, MINOR_1), "allway_stop"),
        ),
        (
            "x5_allway_stop",
            "5-leg all-way stop",
            lambda n, d: crossing(n, d, _five(MINOR_1, MINOR_1), "allway_stop"),
        ),
        # Uncontrolled (right-before-left).
        (
            "x4_right_before_left",
            "4-leg uncontrolled junction, right before left",
            lambda n, d: crossing(n, d, _four(MINOR_1, MINOR_1), "right_before_left"),
        ),
        (
            "t3_right_before_left",
            "T-junction uncontrolled, right before left",
            lambda n, d: crossing(n, d, _three(MINOR_1, MINOR_1), "right_before_left"),
        ),
        # Limited sight: foes become visible only at the stop line.
        (
            "x4_priority_limited_sight",
            "4-leg priority junction, minor approaches see foes only 1 m before the line",
            lambda n, d: crossing(n, d, limited_x, "priority", meta=sight),
        ),
        (
            "t3_priority_limited_sight",
            "T-junction, side road sees foes only 1 m before the line",
            lambda n, d: crossing(n, d, limited_t, "priority", meta=sight),
        ),
        (
            "x4_right_before_left_limited_sight",
            "4-leg uncontrolled junction, every approach sees foes only 1 m before the line",
            lambda n, d: crossing(n, d, limited_rbl, "right_before_left", meta=sight),
        ),
        # Roundabouts.
        (
            "roundabout_1lane_3leg",
            "Single-lane roundabout, 3 legs, radius 15 m",
            lambda n, d: roundabout(n, d, [0.0, 120.0, 240.0], 15.0, 1),
        ),
        (
            "roundabout_1lane_4leg",
            "Single-lane roundabout, 4 legs, radius 15 m",
            lambda n, d: roundabout(n, d, [0.0, 90.0, 180.0, 270.0], 15.0, 1),
        ),
        (
            "roundabout_1lane_5leg",
            "Single-lane roundabout, 5 legs, radius 20 m",
            lambda n, d: roundabout(n, d, [0.0, 72.0, 144.0, 216.0, 288.0], 20.0, 1),
        ),
        (
            "roundabout_2lane_4leg",
            "Two-lane roundabout, 4 two-lane legs, radius 25 m",
            lambda n, d: roundabout(n, d, [0.0, 90.0, 180.0, 270.0], 25.0, 2),
        ),
        (
            "roundabout_2lane_5leg",
            "Two-lane roundabout, 5 two-lane legs, radius 30 m",
            lambda n, d: roundabout(n, d, [10.0, 80.0, 150.0, 220.0, 290.0], 30.0, 2),
        ),
    ]
    return {name: (lambda n=name, d=desc, f=build: f(n, d)) for name, desc, build in specs}


RECIPES = _layouts()
