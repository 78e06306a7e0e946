"""Controller plugins: registry, entry points, built-in controllers."""

from __future__ import annotations

import importlib.metadata
import itertools
import math
import textwrap

import numpy as np
import pytest
from helpers import run_cli

from arcrl_sumo.control.base import Controller, available, make
from arcrl_sumo.env import EpisodeInfo
from arcrl_sumo.vehicle import VehicleParams


def test_builtin_controllers_are_registered():
    assert {"constant", "random", "expert"} <= set(available())
    with pytest.raises(KeyError, match=r"available: .*constant"):
        make("no-such-controller")


def test_third_party_controller_is_found_through_its_entry_point(tmp_path, monkeypatch):
    (tmp_path / "my_ctrl.py").write_text(
        textwrap.dedent(
            """
            import numpy as np
            from arcrl_sumo.control.base import Controller

            class Creep(Controller):
                def act(self, observation, info):
                    return np.array([0.0, 0.5], dtype=np.float32)
            """
        )
    )
    dist = tmp_path / "my_ctrl-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: my-ctrl\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[arcrl_sumo.controllers]\ncreep = my_ctrl:Creep\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    importlib.invalidate_caches()
    assert "creep" in available()
    controller = make("creep")
    assert isinstance(controller, Controller)
    assert controller.act(np.zeros(3), None).tolist() == [0.0, 0.5]


def _episode(seed: int) -> EpisodeInfo:
    return EpisodeInfo(setup=None, network="n", family="f", split="eval", seed=seed)


def test_random_controller_is_seeded_smooth_and_in_range():
    params = VehicleParams()
    first, second, other = make("random", seed=3), make("random", seed=3), make("random", seed=3)
    first.reset(_episode(7))
    second.reset(_episode(7))
    other.reset(_episode(8))
    a = np.array([first.act(None, None) for _ in range(2000)])
    b = np.array([second.act(None, None) for _ in range(2000)])
    c = np.array([other.act(None, None) for _ in range(2000)])
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert np.all(a[:, 0] >= -params.max_steer_rate_rad_s) and np.all(
        a[:, 0] <= params.max_steer_rate_rad_s
    )
    assert np.all(a[:, 1] >= params.min_accel_mps2) and np.all(a[:, 1] <= params.max_accel_mps2)
    # temporally smoothed: consecutive actions are strongly correlated, yet the range is used
    lag1 = np.corrcoef(a[:-1, 1], a[1:, 1])[0, 1]
    assert lag1 > 0.9
    assert a[:, 1].max() - a[:, 1].min() > 0.5 * (params.max_accel_mps2 - params.min_accel_mps2)


def test_constant_controller():
    assert make("constant", steer_rate_rps=0.1, accel_mps2=-1.0).act(
        None, {}
    ).tolist() == pytest.approx([0.1, -1.0])


def test_simulate_cli_prints_one_json_row_per_episode():
    result = run_cli(
        "simulate",
        "--controller",
        "expert",
        "--network",
        "x4_signal_fixed_1x1",
        "--episodes",
        "2",
        "--seed",
        "0",
        "--json",
    )
    assert result.returncode == 0, result.stderr
    import json

    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [r["episode"] for r in rows] == [0, 1]
    for row in rows:
        assert {
            "completed",
            "collisions",
            "road_departures",
            "signal_violations",
            "distance_km",
            "travel_time_s",
        } <= set(row)
        assert row["network"] == "x4_signal_fixed_1x1"


@pytest.mark.slow
def test_the_expert_completes_nine_of_ten_held_out_nominal_urban_routes():
    # The fast suite drives the expert on one town route and on intersections; this is the
    # first tenth of the README's 120-route run (all 10 completed there, towns included).
    import json

    result = run_cli(
        "simulate", "--controller", "expert", "--family", "nominal-urban", "--episodes", "10",
        "--seed", "0", "--json", "--perception", "truth",
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [r["episode"] for r in rows] == list(range(10))
    assert sum(r["completed"] for r in rows) >= 9, [r["outcome"] for r in rows]
    assert sum(r["collisions"] + r["road_departures"] for r in rows) <= 1


class _StraightPath:
    """A reference path along the x axis with one junction between s = 10 and 25 m."""

    def __init__(self, stop):
        self.stops = [stop]

    def point_at(self, s):
        return (s, 0.0, 0.0)

    def junction_at(self, s):
        return next((p for p in self.stops if p.s_m < s < p.junction_s_m), None)


def _crossing_world(speeds, front_s=2.0):
    """The ego at 10 m/s along +x; a car at x = 18 m, 20 m short of the ego's path,
    driving towards it (+y) at each of ``speeds`` in turn (one world per step)."""
    from types import SimpleNamespace

    from arcrl_sumo.sim.world import Agent
    from arcrl_sumo.vehicle import VehicleState

    ego = VehicleState(x_m=front_s - 3.75, vx_mps=10.0)
    return [
        SimpleNamespace(
            ego=ego,
            front_s_m=front_s,
            agents=(Agent("car", 18.0, -20.0, np.pi / 2, speed, 4.5, 1.8, "car"),),
        )
        for speed in speeds
    ]


def test_expert_with_right_of_way_brakes_only_for_a_car_that_does_not_give_way():
    from arcrl_sumo.sim.roadmap import StopPoint

    stop = StopPoint(10.0, "J", "", -1, False, False, 25.0)
    expert = make("expert")
    expert._path = _StraightPath(stop)
    # Steady speed 2.2 s from the path: it will not stop; the conflict band starts 14 m ahead.
    for world in _crossing_world([8.0, 8.0]):
        expert._track_accelerations(world)
    conflict = expert._first_conflict(world, stop, 10.0, 13.0, committed=True)
    assert conflict == pytest.approx(14.0, abs=1.0)
    # The same car braking hard (it can stop at 3 m/s^2 before the path): it gives way.
    for world in _crossing_world([9.0, 8.0]):
        expert._track_accelerations(world)
    assert expert._accels["car"] < -0.5
    assert expert._first_conflict(world, stop, 10.0, 13.0, committed=True) is None
    # Yielding (no right of way), the braking car still counts: it might not stop.
    assert expert._first_conflict(world, stop, 10.0, 13.0) == pytest.approx(conflict)


def test_expert_keeps_checking_conflicts_inside_the_junction():
    from arcrl_sumo.sim.roadmap import StopPoint

    stop = StopPoint(10.0, "J", "", -1, True, False, 25.0)
    expert = make("expert")
    expert._path = _StraightPath(stop)
    (inside,) = _crossing_world([8.0], front_s=12.0)
    (before,) = _crossing_world([8.0], front_s=5.0)
    (beyond,) = _crossing_world([8.0], front_s=30.0)
    assert expert._current_junction(inside) is stop
    assert expert._current_junction(before) is None
    assert expert._current_junction(beyond) is None


def _lane_change_world(front_s, *agents):
    """The ego at 10 m/s along +x, front bumper at ``front_s``; agents (x, y, speed)."""
    from types import SimpleNamespace

    from arcrl_sumo.sim.world import Agent
    from arcrl_sumo.vehicle import VehicleState

    ego = VehicleState(x_m=front_s - 3.75, vx_mps=10.0)
    cars = tuple(
        Agent(f"car{k}", x, y, 0.0, v, 4.5, 1.8, "car") for k, (x, y, v) in enumerate(agents)
    )
    return SimpleNamespace(ego=ego, front_s_m=front_s, agents=cars)


def _lane_change_expert():
    from types import SimpleNamespace

    from arcrl_sumo.sim.roadmap import LaneChange, StopPoint

    expert = make("expert")
    # The route moves one lane (3.2 m) to the left between s = 30 and 70 m; the edge ends at
    # a junction at s = 150 m.
    change = LaneChange(30.0, 70.0, 1, 1, 3.2, "e_0", "e_1")
    stop = StopPoint(150.0, "J", "", -1, False, False, 165.0)
    expert._path = SimpleNamespace(lane_changes=[change], stops=[stop], length_m=500.0)
    return expert, change


def test_expert_changes_lanes_only_into_a_gap():
    expert, change = _lane_change_expert()
    ego_x = 10.0 - 3.75

    def clear(*agents):
        return expert._target_lane_clear(_lane_change_world(10.0, *agents), change, 10.0)

    # The ego (10 m/s) reaches into the target lane's band 0.389 of its 30 m across, 1.17 s
    # on; a car behind there must then be 2 m + 1 s + its braking distance to 10 m/s at
    # 3 m/s^2 back (front to the ego's rear; the ego's centre is 4.65 m from a car's).
    assert not clear((ego_x, 3.2, 10.0))  # alongside in the target lane
    assert clear((ego_x - 30.0, 3.2, 10.0))  # behind at the ego's speed: 25.4 m >= 12 m
    assert not clear((ego_x - 7.65, 3.2, 10.0))  # the same 3 m behind
    assert not clear((ego_x - 30.0, 3.2, 20.0))  # closing in fast: 13.7 m < 72 m
    assert clear((ego_x - 7.65, 3.2, 0.0))  # standing in a queue: 14.7 m >= 2 m
    assert clear((ego_x + 20.0, 3.2, 10.0))  # ahead: a leader later
    assert clear((ego_x, -3.2, 10.0))  # alongside on the other side
    # A follower in the entry lane keeps seeing the ego's rear in its lane (the
    # co-simulation shows it to it), closing in or not.
    assert clear((ego_x - 20.0, 0.0, 16.0))


def test_expert_waits_behind_the_target_lanes_queue_without_a_gap():
    expert, _ = _lane_change_expert()
    none = np.zeros((0, 10))
    alongside = (76.25, 3.2, 10.0)  # in the target lane beside the ego: no gap
    queue = ((120.0, 3.2, 0.0), (127.0, 3.2, 0.0))  # standing in the target lane
    # The tail's rear (117.75 m) is 37.75 m ahead of the front bumper: the ego waits the
    # move across from rest (11 m) and the minimum gap (3 m) short of it, not 12 m before
    # the junction. (The helper's front_s is 3.75 m ahead of the centre of gravity; the
    # geometric bumper is ``reach`` ahead of it.)
    shift = 3.75 - expert.params.cg_to_front_bumper_m
    world = _lane_change_world(80.0 + shift, alongside, *queue)
    assert expert._lane_change(world, 10.0, none)[2] == pytest.approx(37.75 - 11.0 - 3.0)
    # Too fast to stop there at 3 m/s^2: on to 12 m before the junction (150 m).
    assert expert._lane_change(world, 15.0, none)[2] == pytest.approx(58.0 - shift)
    # A car moving in the target lane is no queue.
    world = _lane_change_world(80.0 + shift, alongside, (120.0, 3.2, 5.0))
    assert expert._lane_change(world, 10.0, none)[2] == pytest.approx(58.0 - shift)
    # Standing behind the tail with the target lane clear beside it, it moves across from
    # rest within the room to the tail (11 m), not over the 20 m it takes with room ahead.
    world = _lane_change_world(103.75 + shift, *queue)  # 14 m behind the tail
    _, _, hold = expert._lane_change(world, 0.0, none)
    assert hold == math.inf and expert._change[2] == pytest.approx(11.0)
    expert._change = None
    world = _lane_change_world(103.75 + shift)
    expert._lane_change(world, 0.0, none)
    assert expert._change[2] == pytest.approx(20.0)


def test_expert_keeps_to_its_lane_until_the_gap_then_moves_across():
    expert, _ = _lane_change_expert()
    none = np.zeros((0, 10))
    # Without a gap (a car alongside in the target lane) halfway along the path's blend
    # (1.6 m across), the offset holds the ego on the entry lane; past the blend it waits
    # 12 m before the junction.
    for front_s, shifted, wait in [(50.0, 1.6, math.inf), (100.0, 3.2, 38.0)]:
        world = _lane_change_world(front_s, (front_s - 3.75, 3.2, 10.0))
        offset, _, hold = expert._lane_change(world, 10.0, none)
        assert offset == pytest.approx(-shifted, abs=1e-9)
        assert hold == pytest.approx(wait)
    # Clear: it starts across, the offset moving from the entry lane to the target lane
    # over 3 s at 10 m/s (30 m travelled), then follows the path.
    offsets, slopes = [], []
    for k in range(13):
        front_s = 50.0 + 3.0 * k
        expert._odometer = front_s
        offset, slope, hold = expert._lane_change(_lane_change_world(front_s), 10.0, none)
        assert hold == math.inf
        offsets.append(offset)
        slopes.append(slope)
    shift = [o + 3.2 * _smoothstep((50.0 + 3.0 * k - 30.0) / 40.0) for k, o in enumerate(offsets)]
    assert shift[0] == pytest.approx(0.0, abs=1e-9)  # still on the entry lane
    assert all(b >= a for a, b in itertools.pairwise(shift))  # moving across, never back
    assert shift[10] == pytest.approx(3.2)  # across after 30 m
    assert offsets[-1] == 0.0  # across and past the blend: on the path
    # The slope handed to the steering is the offset's derivative along the path.
    for k in range(1, 9):
        central = (offsets[k + 1] - offsets[k - 1]) / 6.0
        assert slopes[k] == pytest.approx(central, abs=0.02)


def _smoothstep(u):
    u = min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


def test_expert_extrapolates_a_turning_car_along_its_circle():
    from types import SimpleNamespace

    from arcrl_sumo.sim.roadmap import StopPoint
    from arcrl_sumo.sim.world import Agent
    from arcrl_sumo.vehicle import VehicleState

    stop = StopPoint(10.0, "J", "", -1, True, False, 25.0)
    expert = make("expert")
    expert._path = _StraightPath(stop)
    ego = VehicleState(x_m=2.0 - 3.75, vx_mps=5.0)
    # A car 15 m to the side of the ego's path heading -x at 8 m/s, turning left on a 15 m
    # radius about (35, 0): it crosses the path at x = 20 m after a quarter turn. Straight
    # on, it would never meet the path.
    rate = 8.0 / 15.0

    def world(yaw):  # on the circle, heading along it (counter-clockwise)
        x, y = 35.0 + 15.0 * math.sin(yaw), -15.0 * math.cos(yaw)
        car = Agent("car", x, y, yaw, 8.0, 4.5, 1.8, "car")
        return SimpleNamespace(ego=ego, front_s_m=2.0, agents=(car,))

    first, second = world(math.pi - rate * 0.05), world(math.pi)
    assert expert._first_conflict(second, stop, 5.0, 8.0) is None  # no yaw rate seen yet
    expert._track_accelerations(first)
    expert._track_accelerations(second)
    assert expert._turns["car"] == pytest.approx(rate)
    # The circle comes within the swept width (2.3 m) of the path from x = 17.7 m.
    assert expert._first_conflict(second, stop, 5.0, 8.0) == pytest.approx(16.0, abs=1.0)


def test_expert_treats_a_standing_car_across_its_path_as_a_conflict():
    from types import SimpleNamespace

    from arcrl_sumo.sim.roadmap import StopPoint
    from arcrl_sumo.sim.world import Agent
    from arcrl_sumo.vehicle import VehicleState

    stop = StopPoint(10.0, "J", "", -1, True, False, 25.0)
    expert = make("expert")
    expert._path = _StraightPath(stop)

    def world(*agents):
        ego = VehicleState(x_m=-1.75, vx_mps=5.0)
        return SimpleNamespace(ego=ego, front_s_m=2.0, agents=agents)

    across = Agent("across", 18.0, 0.0, np.pi / 2, 0.0, 4.5, 1.8, "car")
    beside = Agent("beside", 18.0, 3.2, 0.0, 0.0, 4.5, 1.8, "car")  # the next lane
    assert expert._first_conflict(world(across), stop, 5.0, 8.0) == pytest.approx(14.0, abs=1.0)
    assert expert._first_conflict(world(beside), stop, 5.0, 8.0) is None
    # Standing across the path's side with its end 0.2 m short of the ego's left side
    # (half the ego's width counts along the car as well as across it).
    end = Agent("end", 18.0, 2.25 + 0.925 + 0.2, np.pi / 2, 0.0, 4.5, 1.8, "car")
    assert expert._first_conflict(world(end), stop, 5.0, 8.0) == pytest.approx(14.0, abs=1.0)
    # Side by side (waiting head-on to turn across), 0.3 m from the ego's side: passed
    # with 0.15 m to spare; across the path the same 0.3 m is too close (0.4 m).
    close = 0.9 + 0.925 + 0.3
    passing = Agent("passing", 18.0, close, np.pi, 0.0, 4.5, 1.8, "car")
    assert expert._first_conflict(world(passing), stop, 5.0, 8.0) is None
    side = Agent("side", 18.0, 2.25 + 0.925 + 0.3, np.pi / 2, 0.0, 4.5, 1.8, "car")
    assert expert._first_conflict(world(side), stop, 5.0, 8.0) == pytest.approx(14.0, abs=1.0)
    # A footprint the front has passed (it covers the path only behind the front bumper)
    # falls behind as the ego drives on; one that reaches ahead of it blocks.
    # (The ego's front at 14.5 m, inside the junction; the footprint reaches 2.2 m along
    # the path either side of the car's centre; the path's points are 1 m apart.)
    inside = VehicleState(x_m=14.5 - 3.75, vx_mps=0.0)
    passed = Agent("passed", 12.3, 0.0, np.pi / 2, 0.0, 4.5, 1.8, "car")  # covers s = 14
    stand = SimpleNamespace(ego=inside, front_s_m=14.5, agents=(passed,))
    assert expert._conflicts(stand, stop, 0.0, 8.0) == (None, False, False, math.inf)
    reaching = Agent("reaching", 13.0, 0.0, np.pi / 2, 0.0, 4.5, 1.8, "car")  # and s = 15
    stand = SimpleNamespace(ego=inside, front_s_m=14.5, agents=(reaching,))
    blocking = (pytest.approx(-0.5), False, True, pytest.approx(-0.5))
    assert expert._conflicts(stand, stop, 0.0, 8.0) == blocking


def test_expert_inside_a_junction_stays_for_head_on_traffic_and_clears_a_side_crossing():
    from types import SimpleNamespace

    from arcrl_sumo.sim.roadmap import StopPoint
    from arcrl_sumo.sim.world import Agent
    from arcrl_sumo.vehicle import VehicleState

    stop = StopPoint(10.0, "J", "", -1, True, False, 25.0)
    expert = make("expert")
    expert._path = _StraightPath(stop)

    def conflicts(car):  # the ego's front at s = 12 m inside the junction, at 2 m/s
        ego = VehicleState(x_m=12.0 - 3.75, vx_mps=2.0)
        world = SimpleNamespace(ego=ego, front_s_m=12.0, agents=(car,))
        return expert._conflicts(world, stop, 2.0, 8.0)[:3]

    # Coming head-on with the ego's front already in its way: driving on closes in on it.
    distance, hurry, blocked = conflicts(Agent("on", 20.0, 0.5, np.pi, 3.0, 4.5, 1.8, "car"))
    assert distance <= 0.0 and blocked and not hurry
    # Crossing from the right towards the ego's side, 2 m behind its front: clear its way.
    distance, hurry, blocked = conflicts(Agent("side", 10.0, -6.0, np.pi / 2, 5.0, 4.5, 1.8, "c"))
    assert distance <= 0.0 and hurry and not blocked
    # The same crossing 1.5 m ahead of the ego's front: driving on runs into it.
    distance, hurry, blocked = conflicts(Agent("ahead", 13.5, -6.0, np.pi / 2, 5.0, 4.5, 1.8, "c"))
    assert distance <= 0.0 and blocked and not hurry
    # Clearing the side crossing's way, a car standing across the path 4 m on is reported
    # on its own (the crossing's point, behind the front, is the first conflict): the
    # expert stops short of it all the same (route 86 drove into one).
    side = Agent("side", 10.0, -6.0, np.pi / 2, 5.0, 4.5, 1.8, "c")
    across = Agent("across", 18.0, 0.0, np.pi / 2, 0.0, 4.5, 1.8, "car")
    ego = VehicleState(x_m=12.0 - 3.75, vx_mps=2.0)
    world = SimpleNamespace(ego=ego, front_s_m=12.0, agents=(side, across))
    distance, hurry, blocked, standing = expert._conflicts(world, stop, 2.0, 8.0)
    assert distance <= 0.0 and hurry and not blocked
    assert standing == pytest.approx(4.0)  # the footprint, with clearance, from s = 16 m
