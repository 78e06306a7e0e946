"""Conflict zones between the ego's path through a junction and the junction's movements.

On ``x4_priority_1x1``: a four-way junction at (220, 220) of one-lane roads, lanes 3.2 m
wide (centre lines 1.6 m either side of each axis). The ego drives straight from the south
(``C_L3_C``, x = 221.6 northbound) to the north (``C_C_L1``).
"""

from __future__ import annotations

import bisect
from types import SimpleNamespace

import numpy as np
import pytest
from helpers import library_net

from arcrl_sumo.control.base import make
from arcrl_sumo.sim import conflicts
from arcrl_sumo.sim.roadmap import ReferencePath, load_net
from arcrl_sumo.sim.world import Agent
from arcrl_sumo.vehicle import VehicleState

NET = "x4_priority_1x1"
EGO_ROUTE = ("C_L3_C", "C_C_L1")


@pytest.fixture(scope="module")
def junction():
    """(net file, ego path, its stop, its zones) for the ego's straight crossing."""
    path_file = str(library_net("intersections", NET))
    path = ReferencePath(load_net(path_file), EGO_ROUTE)
    stop = path.stops[0]
    s = np.arange(stop.s_m - 2.0, stop.junction_s_m + 6.0, conflicts.SAMPLE_M)
    points = np.column_stack([[path.point_at(x)[:2] for x in s], s])
    every = conflicts.movements(path_file, "C")
    zones = conflicts.zones(every, points, "C_L3_C_0")
    return path_file, path, stop, every, zones


def _zone(zones, approach, to_lane):
    found = [z for z in zones if z.movement.approach == approach and z.movement.to_lane == to_lane]
    return found[0] if found else None


def test_a_right_angle_crossing_spans_the_two_half_widths_either_side(junction):
    _, path, _, _, zones = junction
    # Eastbound straight (y = 218.4) crosses the ego's lane (x = 221.6) at right angles:
    # the zone reaches ZONE_REACH_M either side of the crossing point along both paths
    # (to the 0.5 m sampling).
    zone = _zone(zones, "C_L2_C_0", "C_C_L0_0")
    assert zone is not None
    k = bisect.bisect_left(path.y, 218.4)  # the ego path runs north along x = 221.6
    crossing = path.s[k - 1] + (218.4 - path.y[k - 1]) / (path.y[k] - path.y[k - 1]) * (
        path.s[k] - path.s[k - 1]
    )
    reach = conflicts.ZONE_REACH_M
    assert zone.ego_in_m == pytest.approx(crossing - reach, abs=0.6)
    assert zone.ego_out_m == pytest.approx(crossing + reach, abs=0.6)
    foe_crossing = 221.6 - 208.8  # its stop line is at x = 208.8
    assert zone.foe_in_m == pytest.approx(foe_crossing - reach, abs=0.6)
    assert zone.foe_out_m == pytest.approx(foe_crossing + reach, abs=0.6)
    assert abs(np.cos(zone.heading_rad) - 1.0) < 0.05  # heading east


def test_oncoming_straight_and_own_approach_have_no_zone_and_a_merge_runs_to_the_end(junction):
    _, _, stop, _, zones = junction
    # Southbound straight at x = 218.4 passes 3.2 m from the ego's centre line: no contact.
    assert _zone(zones, "C_L1_C_0", "C_C_L3_0") is None
    # The ego's own approach lane diverges from its movement: leaders and followers.
    assert not [z for z in zones if z.movement.approach == "C_L3_C_0"]
    # A right turn from the east onto the ego's outgoing lane merges: its zone runs to the
    # end of the compared path (6 m beyond the junction).
    merge = _zone(zones, "C_L0_C_0", "C_C_L1_0")
    assert merge is not None
    assert merge.ego_out_m == pytest.approx(stop.junction_s_m + 6.0, abs=0.6)
    assert merge.ego_in_m > stop.s_m + 5.0  # it joins the ego's path late in the junction


def test_a_vehicle_is_placed_on_its_movement_from_its_lane_and_route(junction):
    _, _, _, every, zones = junction
    table = conflicts.JunctionConflicts(every, zones, "C_C_L1_0")
    approach = load_net(junction[0]).getLane("C_L2_C_0")
    before = approach.getLength() - 5.0
    # Routed straight on: the crossing zone, its front 5 m before the stop line.
    straight = table.of("C_L2_C_0", before, "C_C_L0")
    assert [(z.movement.to_lane, f) for z, f in straight] == [("C_C_L0_0", pytest.approx(-5.0))]
    # Routed right (south, away from the ego's path): nothing.
    assert table.of("C_L2_C_0", before, "C_C_L3") == []
    # Route unknown: every movement from its lane that meets the ego's path.
    unknown = {z.movement.to_lane for z, _ in table.of("C_L2_C_0", before, None)}
    assert "C_C_L0_0" in unknown and "C_C_L3_0" not in unknown
    # Its route ends on this edge: it does not enter the junction.
    assert table.of("C_L2_C_0", before, "") == []
    # On the internal lane of the crossing movement: its distance from the stop line.
    crossing = _zone(zones, "C_L2_C_0", "C_C_L0_0")
    lane = crossing.movement.lanes[0]
    assert table.of(lane, 3.0, None) == [(crossing, pytest.approx(3.0))]
    assert table.knows(lane) and table.knows("C_L2_C_0") and not table.knows("C_C_L0_0")
    assert table.first_crossing_m < crossing.ego_in_m + 1e-9


def test_expert_waits_for_a_car_routed_across_but_not_for_one_turning_away(junction):
    path_file, path, stop, _, _ = junction
    expert = make("expert")
    expert._path = path
    expert._network = path_file

    def world(route):
        # The ego 1 m before its stop line at rest; the car 30 m before its own stop line
        # (x = 208.8) at 10 m/s heading east, straight at the ego's path.
        front = stop.s_m - 1.0
        x, y, _ = path.point_at(front - 3.75)
        car = Agent("car", 208.8 - 30.0 - 2.25, 218.4, 0.0, 10.0, 4.5, 1.8, "car")
        lane = load_net(path_file).getLane("C_L2_C_0")
        car = car._replace(lane_id="C_L2_C_0", lane_position_m=lane.getLength() - 30.0)
        return SimpleNamespace(
            ego=VehicleState(x_m=x, y_m=y, yaw_rad=np.pi / 2),
            front_s_m=front,
            agents=(car,),
            routes={"car": route},
        )

    # Straight on it reaches the crossing in about 4 s: too soon for the ego to start and
    # clear it with the accepted gap.
    distance = expert._first_conflict(world(("C_L2_C", "C_C_L0")), stop, 0.0, 13.9)
    assert distance == pytest.approx(1.0 + (218.4 - 208.8) - conflicts.ZONE_REACH_M, abs=0.6)
    # Turning right it never meets the ego's path, although it heads straight at it.
    assert expert._first_conflict(world(("C_L2_C", "C_C_L3")), stop, 0.0, 13.9) is None
    # Without lane data the heading is extrapolated: a conflict (the old, blind view).
    blind = world(("C_L2_C", "C_C_L3"))
    blind.agents = (blind.agents[0]._replace(lane_id=""),)
    assert expert._first_conflict(blind, stop, 0.0, 13.9) is not None


def test_with_right_of_way_the_expert_still_waits_for_a_car_already_inside(junction):
    path_file, path, stop, _, zones = junction
    expert = make("expert")
    expert._path = path
    expert._network = path_file
    movement = _zone(zones, "C_L2_C_0", "C_C_L0_0").movement
    approach = load_net(path_file).getLane("C_L2_C_0").getLength()

    def worlds(lane, position, x):
        # The ego 10 m before its line at 8 m/s; the eastbound car braking from 4.05 to
        # 4 m/s in a step (-1 m/s^2), front at ``x``.
        front = stop.s_m - 10.0
        ex, ey, _ = path.point_at(front - 3.75)
        ego = VehicleState(x_m=ex, y_m=ey, yaw_rad=np.pi / 2, vx_mps=8.0)
        return [
            SimpleNamespace(
                ego=ego,
                front_s_m=front,
                agents=(Agent("car", x - 2.25, 218.4, 0.0, v, 4.5, 1.8, "car", lane, position),),
                routes={"car": ("C_L2_C", "C_C_L0")},
            )
            for v in (4.05, 4.0)
        ]

    def conflict(lane, position, x):
        for world in worlds(lane, position, x):
            expert._track_accelerations(world)
        return expert._first_conflict(world, stop, 8.0, 13.9, committed=True)

    # 10 m before its line, slowing, it can stop: it gives the ego its right of way.
    assert conflict("C_L2_C_0", approach - 10.0, 208.8 - 10.0) is None
    # 2 m past its line, inside the junction, it does not stop for the ego any more.
    inside = movement.lanes[0]
    assert movement.offsets_m[0] == pytest.approx(0.0, abs=0.1)
    assert conflict(inside, 2.0, 208.8 + 2.0) is not None
