"""Route sampling: seeded, drivable in real SUMO, lengths and interactions as measured."""

from __future__ import annotations

import libsumo
import pytest
from helpers import library_net

from arcrl_sumo.networks.graph import load_graph
from arcrl_sumo.networks.registry import discover
from arcrl_sumo.networks.routes import (
    DEFAULT_INTERACTIONS,
    DEFAULT_LENGTH_KM,
    NoRouteError,
    Range,
    describe,
    sample_routes,
)

TOWNS = [e for e in discover() if e.category == "towns"]


def test_same_seed_same_routes_other_seed_other_routes():
    net = library_net("towns", "old_town")
    first = sample_routes(net, 5, 7, DEFAULT_LENGTH_KM["towns"], DEFAULT_INTERACTIONS["towns"])
    again = sample_routes(net, 5, 7, DEFAULT_LENGTH_KM["towns"], DEFAULT_INTERACTIONS["towns"])
    other = sample_routes(net, 5, 8, DEFAULT_LENGTH_KM["towns"], DEFAULT_INTERACTIONS["towns"])
    assert first == again
    assert [r.edges for r in first] != [r.edges for r in other]
    assert len({r.edges for r in first}) == 5


@pytest.mark.parametrize("town", TOWNS, ids=[t.name for t in TOWNS])
def test_every_town_spans_the_whole_route_length_range(town):
    length, interactions = DEFAULT_LENGTH_KM["towns"], DEFAULT_INTERACTIONS["towns"]
    assert (length.low, length.high, interactions.low, interactions.high) == (1.8, 7.4, 6, 31)
    routes = sample_routes(town.path, 12, 0, length, interactions)
    kms = [r.length_m / 1000.0 for r in routes]
    assert all(1.8 <= km <= 7.4 for km in kms)
    assert all(6 <= r.interactions <= 31 for r in routes)
    short = sample_routes(town.path, 2, 1, Range(1.8, 2.1), interactions)
    long = sample_routes(town.path, 2, 1, Range(7.1, 7.4), interactions)
    assert all(r.length_m <= 2100 for r in short) and all(r.length_m >= 7100 for r in long)


def test_interaction_counts_span_6_to_31_across_towns():
    def reachable(count: int) -> bool:
        for town in TOWNS:
            try:
                sample_routes(town.path, 1, 0, DEFAULT_LENGTH_KM["towns"], Range(count, count))
                return True
            except NoRouteError:
                continue
        return False

    assert reachable(6) and reachable(31)


def test_route_measures_are_consistent_with_the_graph():
    graph = load_graph(str(library_net("towns", "mixed_control")))
    for route in sample_routes(graph, 4, 3, Range(2, 5), Range(0, 99)):
        again = describe(graph, route.edges)
        assert again == route
        plain = sum(graph.length_m[graph.index[e]] for e in route.edges)
        # sumolib's edge lengths omit junction-internal lanes: a few per cent of a town route
        assert 1.01 * plain < route.length_m < 1.2 * plain
        assert route.interactions == sum(route.interaction_kinds.values())


def _drive(net: str, edges: tuple[str, ...], step_s: float = 0.5, limit_s: float = 3000.0):
    """Drive one car along a route in real SUMO; returns (arrived, distance driven [m])."""
    libsumo.start(
        [
            "sumo",
            "-n",
            net,
            "--step-length",
            str(step_s),
            "--no-step-log",
            "true",
            "--no-warnings",
            "true",
            "--end",
            str(limit_s),
        ]
    )
    try:
        libsumo.route.add("r", list(edges))
        libsumo.vehicle.add("ego", "r", departLane="best", departSpeed="0")
        distance, arrived = 0.0, False
        while libsumo.simulation.getTime() < limit_s:
            libsumo.simulationStep()
            if "ego" in libsumo.simulation.getArrivedIDList():
                arrived = True
                break
            distance = libsumo.vehicle.getDistance("ego")
        return arrived, distance
    finally:
        libsumo.close()


@pytest.mark.parametrize(
    ("category", "name"),
    [("towns", "grid_regular"), ("towns", "radial_ring"), ("intersections", "x5_signal_fixed")],
)
def test_sumo_drives_a_sampled_route_to_its_end_over_its_length(category, name):
    net = library_net(category, name)
    length = Range(1.8, 2.6) if category == "towns" else DEFAULT_LENGTH_KM[category]
    (route,) = sample_routes(net, 1, 5, length, DEFAULT_INTERACTIONS[category])
    arrived, distance = _drive(str(net), route.edges)
    assert arrived
    # SUMO's odometer, sampled one step before arrival, against our internal-lane-aware length
    assert distance == pytest.approx(route.length_m, rel=0.03)


@pytest.mark.parametrize(
    ("name", "edges", "kinds"),
    [
        ("t3_priority", ("C_L1_C", "C_C_L0"), {"yield": 1}),  # side road into the major road
        ("t3_priority", ("C_L2_C", "C_C_L0"), {}),  # straight on the major road
        ("t3_priority", ("C_L2_C", "C_C_L1"), {"yield": 1}),  # left across oncoming traffic
        ("t3_priority", ("C_L0_C", "C_C_L1"), {}),  # right turn off the major road
        ("x4_signal_fixed_1x1", ("C_L0_C", "C_C_L2"), {"signal": 1}),
        ("x4_allway_stop", ("C_L1_C", "C_C_L3"), {"allway_stop": 1}),
        ("x4_priority_stop", ("C_L1_C", "C_C_L3"), {"stop": 1}),
        ("x4_right_before_left", ("C_L0_C", "C_C_L2"), {"yield": 1}),
    ],
)
def test_interactions_of_known_manoeuvres(name, edges, kinds):
    route = describe(load_graph(str(library_net("intersections", name))), edges)
    assert route.interaction_kinds == kinds
    assert route.junctions == 1


def test_roundabout_entry_yields_once():
    graph = load_graph(str(library_net("intersections", "roundabout_1lane_4leg")))
    route = sample_routes(graph, 1, 0, Range(0.5, 1.5), Range(1, 9))[0]
    assert route.edges[0].startswith("L") and route.interaction_kinds == {"yield": 1}
    assert route.junctions >= 2  # entry node plus ring nodes passed


def test_unreachable_length_is_a_clear_error():
    with pytest.raises(
        NoRouteError, match=r"found 0 of 1 routes .*longest fastest route seen: 0.4"
    ):
        sample_routes(library_net("intersections", "t3_priority"), 1, 0, Range(5, 6), Range(0, 9))


def test_describe_rejects_disconnected_edges():
    graph = load_graph(str(library_net("intersections", "t3_priority")))
    with pytest.raises(KeyError, match="not connected"):
        describe(graph, ("C_L1_C", "C_L0_C"))
    with pytest.raises(KeyError, match="not a passenger edge"):
        describe(graph, ("nope",))


def test_range_parsing():
    assert Range.parse("1.8-7.4") == Range(1.8, 7.4)
    assert Range.parse("6-").high == float("inf")
    assert Range.parse("3") == Range(3, 3)
    with pytest.raises(ValueError, match="not a range"):
        Range.parse("abc")
    with pytest.raises(ValueError, match="invalid range"):
        Range(5, 2)


def test_onramp_vehicles_merge_at_speed_in_sumo():
    """Ramp traffic must really merge: at motorway-like speed, with no teleports."""
    net = library_net("highways", "onramp_merge")
    graph = load_graph(str(net))
    ramp, after = next(
        (k, move.to_index)
        for k, moves in enumerate(graph.transitions)
        for move in moves
        if move.interaction == "merge" and graph.speed_mps[k] < 25.0
    )
    main = next(
        k
        for k, moves in enumerate(graph.transitions)
        for move in moves
        if move.to_index == after and k != ramp
    )
    ramp_route = graph.shortest_tree(ramp)
    main_route = graph.shortest_tree(main)
    end = max(
        (k for k in range(len(graph.edge_ids)) if ramp_route.parent[k] >= 0),
        key=lambda k: ramp_route.length_m[k],
    )
    ramp_edges = [graph.edge_ids[k] for k in ramp_route.path(end)]
    main_edges = [graph.edge_ids[k] for k in main_route.path(end)]
    assert describe(graph, tuple(ramp_edges)).interaction_kinds.get("merge", 0) >= 1
    libsumo.start(
        [
            "sumo",
            "-n",
            str(net),
            "--step-length",
            "0.5",
            "--no-step-log",
            "true",
            "--no-warnings",
            "true",
        ]
    )
    try:
        libsumo.route.add("ramp", ramp_edges)
        libsumo.route.add("main", main_edges)
        for k in range(30):
            libsumo.vehicle.add(
                f"m{k}", "main", depart=str(2.0 * k), departLane="random", departSpeed="max"
            )
            if k % 2 == 0:
                libsumo.vehicle.add(f"r{k}", "ramp", depart=str(2.0 * k), departSpeed="max")
        merge_speeds, arrived = [], set()
        for _ in range(800):
            libsumo.simulationStep()
            arrived |= set(libsumo.simulation.getArrivedIDList())
            for vid in libsumo.vehicle.getIDList():
                if vid.startswith("r") and libsumo.vehicle.getRoadID(vid) == graph.edge_ids[after]:
                    merge_speeds.append(libsumo.vehicle.getSpeed(vid))
            if len(arrived) == 45:
                break
        teleports = libsumo.simulation.getStartingTeleportNumber()
    finally:
        libsumo.close()
    assert len(arrived) == 45 and teleports == 0
    # On the acceleration lane the ramp traffic runs near motorway speed, not ~9 m/s.
    assert sum(merge_speeds) / len(merge_speeds) > 18.0
