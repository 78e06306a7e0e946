"""Facts the issue asks of the network library, measured on the committed .net.xml files."""

from __future__ import annotations

import math
from collections import Counter
from functools import cache

import pytest
import sumolib
from helpers import library_net

from arcrl_sumo.networks.library import LIBRARY_ROOT
from arcrl_sumo.networks.registry import discover
from arcrl_sumo.networks.validation import validate

ENTRIES = discover()
BY_CATEGORY = Counter(e.category for e in ENTRIES)


@cache
def _net(path: str) -> sumolib.net.Net:
    return sumolib.net.readNet(path, withInternal=True, withPrograms=True)


def _entries(category: str):
    return [e for e in ENTRIES if e.category == category]


def test_library_has_8_towns_42_intersections_5_highways():
    assert BY_CATEGORY == {"towns": 8, "intersections": 42, "highways": 5}
    assert all(e.path.is_relative_to(LIBRARY_ROOT) for e in ENTRIES)


@pytest.mark.parametrize("entry", ENTRIES, ids=[e.name for e in ENTRIES])
def test_every_library_network_is_valid(entry):
    verdict = validate(entry.path, entry.category)
    assert verdict.ok, verdict.line()
    assert verdict.warnings == () or entry.category == "towns", verdict.line()


def test_town_speed_limits_and_lanes_follow_the_design():
    for entry in _entries("towns"):
        net = _net(str(entry.path))
        speeds = {round(e.getSpeed() * 3.6) for e in net.getEdges(withInternal=False)}
        assert min(speeds) >= 30 and max(speeds) <= 70, (entry.name, speeds)
        lanes = {
            e.getLaneNumber()
            for e in net.getEdges(withInternal=False)
            if not e.getID().endswith("_pocket")
        }
        assert lanes <= {1, 2, 3}, (entry.name, lanes)


def test_towns_mix_every_kind_of_junction_control():
    kinds = Counter()
    tls_types = set()
    for entry in _entries("towns"):
        net = _net(str(entry.path))
        kinds.update(n.getType() for n in net.getNodes())
        tls_types |= {p.getType() for t in net.getTrafficLights() for p in t.getPrograms().values()}
        if entry.name == "suburban_roundabouts":
            assert len(net.getRoundabouts()) >= 20
    for kind in ("traffic_light", "priority", "priority_stop", "allway_stop", "right_before_left"):
        assert kinds[kind] > 0, kind
    assert tls_types >= {"static", "actuated"}


def _left_link_states(net: sumolib.net.Net) -> tuple[bool, bool]:
    """Whether some signal gives a left turn a protected (G) and some a permissive (g) green."""
    protected = permissive = False
    for tls in net.getTrafficLights():
        lefts = {
            index
            for con in tls.getConnections()
            for index in [con[2]]
            if con[0].getEdge() and _is_left(net, con)
        }
        for program in tls.getPrograms().values():
            for phase in program.getPhases():
                for index in lefts:
                    protected |= phase.state[index] == "G"
                    permissive |= phase.state[index] == "g"
    return protected, permissive


def _is_left(net, con) -> bool:
    from_lane, to_lane, _ = con
    for c in from_lane.getOutgoing():
        if c.getToLane() == to_lane:
            return c.getDirection() == "l"
    return False


def test_signals_have_protected_and_permissive_left_turns():
    protected = _left_link_states(_net(str(library_net("towns", "multilane_arterials"))))[0]
    permissive = _left_link_states(_net(str(library_net("towns", "grid_regular"))))[1]
    assert protected and permissive


def test_roundabouts_run_counter_clockwise():
    for entry in [e for e in ENTRIES if e.name.startswith("roundabout")]:
        net = _net(str(entry.path))
        (ring,) = net.getRoundabouts()
        points = [net.getNode(n).getCoord() for n in ring.getNodes()]
        # Order the ring nodes along the ring edges and take the signed (shoelace) area.
        edges = [net.getEdge(e) for e in ring.getEdges()]
        order = [edges[0].getFromNode()]
        while len(order) < len(edges):
            order.append(next(e.getToNode() for e in edges if e.getFromNode() == order[-1]))
        xy = [n.getCoord() for n in order]
        pairs = zip(xy, xy[1:] + xy[:1], strict=True)
        area = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in pairs) / 2
        assert area > 0, entry.name
        assert len(points) == len(edges)


def test_intersection_approaches_are_at_least_150_m():
    for entry in _entries("intersections"):
        net = _net(str(entry.path))
        for node in net.getNodes():
            if (
                len(node.getIncoming()) == 1
                and len(node.getOutgoing()) == 1
                and not any(e.getFromNode() == e.getToNode() for e in node.getIncoming())
            ):
                # A dead-end approach end: the approach is the chain from here to the junction.
                (out,) = node.getOutgoing()
                length = out.getLength()
                nxt = out.getToNode()
                while len(nxt.getOutgoing()) == 2 and len(nxt.getIncoming()) == 1:
                    # a pocket split: continue along the pocket edge
                    step = next(e for e in nxt.getOutgoing() if e.getToNode() != node)
                    length += step.getLength()
                    nxt = step.getToNode()
                assert length >= 150.0, (entry.name, out.getID(), length)


def test_highways_are_at_least_2_5_km():
    for entry in _entries("highways"):
        net = _net(str(entry.path))
        fastest = max(e.getSpeed() for e in net.getEdges())
        mainline = sum(e.getLength() for e in net.getEdges() if e.getSpeed() == fastest)
        # both carriageways carry the top speed: half the sum is one direction's length
        assert mainline / 2.0 >= 2500.0, (entry.name, mainline)


def test_elevation_varies_on_some_networks():
    hilly = []
    for entry in ENTRIES:
        zs = [n.getCoord3D()[2] for n in _net(str(entry.path)).getNodes()]
        if max(zs) - min(zs) > 5.0:
            hilly.append(entry.name)
    assert len(hilly) >= 4, hilly
    assert any(e.category == "towns" for e in ENTRIES if e.name in hilly)
    assert any(e.category == "intersections" for e in ENTRIES if e.name in hilly)


def test_town_extent_allows_long_routes():
    for entry in _entries("towns"):
        xmin, ymin, xmax, ymax = _net(str(entry.path)).getBoundary()
        assert math.hypot(xmax - xmin, ymax - ymin) >= 7000.0, entry.name
