"""Co-simulation in real SUMO: the expert drives, SUMO traffic reacts, events are caught."""

from __future__ import annotations

import dataclasses
import itertools
import math

import gymnasium as gym
import numpy as np
import pytest
import sumolib
from gymnasium.utils.env_checker import check_env
from helpers import fixed_source, library_net, quiet_setup

import arcrl_sumo
from arcrl_sumo.contract import (
    COST_CHANNELS,
    OBSERVATION_LAYOUT,
    OBSERVATION_SIZE,
    REWARD_TERMS,
    decode,
)
from arcrl_sumo.control.base import make
from arcrl_sumo.env import DriveEnv
from arcrl_sumo.networks.graph import load_graph
from arcrl_sumo.sim.traffic import TrafficPlan
from arcrl_sumo.sim.world import EGO_ID, EpisodeSetup


def _run(env: DriveEnv, controller, seed: int = 0):
    obs, info = env.reset(seed=seed)
    controller.reset(info["episode"])
    observations = [obs]
    while True:
        obs, _, terminated, truncated, info = env.step(controller.act(obs, info["context"]))
        observations.append(obs)
        if terminated or truncated:
            return info, observations


@pytest.fixture
def expert():
    return make("expert")


def test_expert_completes_a_signalised_intersection_in_traffic(expert):
    env = DriveEnv(family="nominal-urban", network="x4_signal_fixed_2x2", split="eval")
    try:
        info, _ = _run(env, expert, seed=0)
    finally:
        env.close()
    metrics = info["metrics"]
    assert metrics.outcome == "completed" and metrics.completed
    assert metrics.collisions == metrics.signal_violations == metrics.road_departures == 0
    assert metrics.distance_km * 1000 == pytest.approx(
        info["episode"].spec.route_length_m, rel=0.08
    )
    assert env.sim.traffic.count > 10  # real background traffic was there


def test_expert_completes_a_town_route_in_traffic(expert):
    env = DriveEnv(family="nominal-urban", network="mixed_control", split="train")
    try:
        info, _ = _run(env, expert, seed=4)
    finally:
        env.close()
    assert info["metrics"].outcome == "completed", info["metrics"].as_dict()
    assert info["episode"].spec.category == "towns"


def test_sumo_holds_a_moving_window_of_the_ego_route(expert):
    # moveToXY matches the ego against every lane of the route SUMO holds: SUMO gets the
    # route from the ego's edge to 400 m beyond (at least 3 edges), moved on edge by edge.
    env = DriveEnv(family="nominal-urban", network="grid_regular", split="eval")
    try:
        obs, info = env.reset(seed=1)
        expert.reset(info["episode"])
        edges, graph, api = env.sim.setup.route_edges, env.sim.graph, env.sim.api
        seen = set()
        for step in range(8000):
            obs, _, terminated, truncated, info = env.step(expert.act(obs, info["context"]))
            if terminated or truncated or len(seen) == 3:
                break
            if step % 10:
                continue
            held = api.vehicle.getRoute(EGO_ID)[api.vehicle.getRouteIndex(EGO_ID) :]
            start = edges.index(held[0])
            assert tuple(held) == edges[start : start + len(held)]
            ahead = sum(graph.length_m[graph.index[e]] for e in held[1:-1])
            assert start + len(held) == len(edges) or (ahead < 400.0 and len(held) >= 3)
            seen.add(start)
    finally:
        env.close()
    assert len(edges) > 10 and len(seen) == 3  # a long route; the window moved on twice


def test_expert_merges_from_an_onramp_in_dense_traffic(expert):
    net = library_net("highways", "onramp_merge")
    graph = load_graph(str(net))
    ramp = next(
        k
        for k, moves in enumerate(graph.transitions)
        for move in moves
        if move.interaction == "merge" and graph.speed_mps[k] < 25.0
    )
    tree = graph.shortest_tree(ramp)
    end = max(
        (k for k in range(len(graph.edge_ids)) if tree.parent[k] >= 0),
        key=lambda k: tree.length_m[k],
    )
    edges = [graph.edge_ids[k] for k in tree.path(end)]
    plan = TrafficPlan(None, 25.0, {"car": 1.0}, {"nominal": 1.0}, 3)
    car = {"vClass": "passenger", "length": "4.5", "width": "1.8", "tau": "1.2", "speedFactor": "1"}
    setup = EpisodeSetup(
        str(net), tuple(edges), plan, lambda c, p, r: dict(car), warmup_s=10.0, time_limit_s=300.0
    )
    env = DriveEnv(episode_source=fixed_source(setup))
    try:
        info, _ = _run(env, expert)
        assert env.sim.traffic.count > 50
    finally:
        env.close()
    assert info["metrics"].outcome == "completed", info["metrics"].as_dict()


def _add_on_ego_route(api, vehicle_id: str, position_m: float, speed_mps: float) -> None:
    """A background car on the ego's route and lane, ``position_m`` along its first edge."""
    api.vehicle.add(
        vehicle_id,
        "ego_route",
        typeID="car__nominal__0",
        depart="now",
        departLane="0",
        departPos=str(position_m),
        departSpeed=str(speed_mps),
    )


def _straight_route():
    net = library_net("intersections", "x4_priority_2x1")
    return net, ("C_L2_C", "C_C_L0")  # west to east along the major road


def test_sumo_follower_slows_behind_the_braking_ego():
    net, edges = _straight_route()
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, edges, start_offset_m=60.0, start_speed_mps=10.0)
        )
    )
    try:
        env.reset(seed=0)
        api = env.sim.api
        _add_on_ego_route(api, "follower", 30.0, 10.0)
        api.vehicle.setLaneChangeMode("follower", 0)  # it must follow, not overtake
        for _ in range(20):
            env.step((0.0, 0.0))
        before = api.vehicle.getSpeed("follower")
        assert before > 8.0
        for _ in range(40):
            _, _, terminated, _, info = env.step((0.0, -6.0))
            assert not terminated
        after = api.vehicle.getSpeed("follower")
        behind = api.vehicle.getLanePosition("follower") < api.vehicle.getLanePosition(EGO_ID)
        assert behind and api.vehicle.getLaneID("follower") == api.vehicle.getLaneID(EGO_ID)
    finally:
        env.close()
    assert after < before - 3.0  # it braked for the ego (which it does not overtake)
    assert info["metrics"].collisions == 0


@pytest.mark.parametrize("depth", [247.4, 251.0])
def test_follower_whose_way_parts_from_the_egos_stays_behind_it_in_the_junction(depth):
    # The ego turns left and stands just inside a priority junction, all of it past the
    # stop line on the turn's internal lane; the car that stood behind it goes straight
    # on. SUMO does not show it the ego (another internal lane) and lets it up to its stop
    # line, 1.2 m from the ego's rear corner, and on through the ego once the junction
    # is clear. Held as a follower, it keeps its standstill gap behind the ego; also
    # where the ego has turned 0.55 rad from its heading, farther into the junction.
    net = library_net("towns", "mixed_control")
    edges = ("n14_4_n13_4", "n13_4_n13_3")  # the stop line 244.0 m along the first edge
    env = _truth_env(net, edges, start_offset_m=241.0, start_speed_mps=0.0)
    expert = make("expert")  # for its steering
    try:
        observation, info = env.reset(seed=0)
        api = env.sim.api
        api.route.add("straight", ["n14_4_n13_4", "n13_4_n12_4"])
        api.vehicle.add(
            "behind", "straight", typeID="car__nominal__0", depart="now", departLane="0",
            departPos="180", departSpeed="8",
        )  # fmt: skip
        for _ in range(300):  # it comes up behind the standing ego
            observation, _, _, _, info = env.step((0.0, -1.0))
        for _ in range(400):  # the ego creeps into the junction and stops there
            front = info["world"].front_s_m
            steer = float(expert.act(observation, info["context"])[0])
            accel = 0.8 if front < depth else -3.0
            observation, _, terminated, _, info = env.step((steer, accel))
            assert not terminated, info["events"]
            if front > depth and info["world"].ego.speed_mps < 0.01:
                break
        assert api.vehicle.getLaneID(EGO_ID) == ":n13_4_5_0"
        assert info["world"].front_s_m - 4.8 > 244.0  # all of it past the line
        leaders, gaps, held = set(), [], []
        for _ in range(200):
            _, _, terminated, _, info = env.step((0.0, 0.0))
            assert not terminated, info["events"]
            leaders.add((api.vehicle.getLeader("behind", 30.0) or ("",))[0])
            world = info["world"]
            car = next(a for a in world.agents if a.vehicle_id == "behind")
            gaps.append(_gap_to_ego_rear(world.ego, car))
            held.append("behind" in env.sim.give_way.yielding)
        turned = abs(math.remainder(car.yaw - world.ego.yaw_rad, 2.0 * math.pi))
    finally:
        env.close()
    assert leaders == {""}  # SUMO shows it no leader
    assert all(held[-50:]) and (turned > 0.5) == (depth > 250.0)
    assert min(gaps) > 2.3 and max(gaps[-50:]) < 2.8  # its minGap (2.5 m) behind


def _gap_to_ego_rear(ego, car) -> float:
    """From ``car``'s front bumper to the part of the ego ahead in its lane band [m]."""
    from arcrl_sumo.sim.events import Box
    from arcrl_sumo.sim.kernels import follower_gap

    back = 0.5 * 4.8 - (1.2 + 0.95)  # the box centre behind the CG (CG to front bumper)
    c, s = math.cos(ego.yaw_rad), math.sin(ego.yaw_rad)
    box = Box(ego.x_m - back * c, ego.y_m - back * s, ego.yaw_rad, 4.8, 1.85)
    return follower_gap(*box, car.x, car.y, car.yaw, car.length, 0.5 * car.width + 0.3)


def test_follower_in_a_lane_the_ego_straddles_into_brakes_for_it():
    # SUMO places the ego on the lane nearest its front bumper: 1.45 m left of its lane's
    # centre, that is still its own lane, while its left side reaches 0.3 m into the body
    # of a car coming up in the left lane. That car brakes for it (as its car-following
    # would behind the ego) instead of driving into its side.
    net, edges = _straight_route()
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, edges, start_offset_m=60.0, start_speed_mps=5.0)
        ),
        perception="truth",
    )
    try:
        env.reset(seed=0)
        api, model = env.sim.api, env.sim.model
        state = model.state
        left = 1.45
        model.reset(
            dataclasses.replace(
                state,
                x_m=state.x_m - left * math.sin(state.yaw_rad),
                y_m=state.y_m + left * math.cos(state.yaw_rad),
            )
        )
        api.vehicle.add(
            "fast", "ego_route", typeID="car__nominal__0", depart="now", departLane="1",
            departPos="20", departSpeed="12",
        )  # fmt: skip
        api.vehicle.setLaneChangeMode("fast", 0)
        lanes, speeds, gaps = set(), [], []
        for _ in range(200):
            _, _, terminated, _, info = env.step((0.0, 0.0))
            assert not terminated, info["events"]
            lanes.add((api.vehicle.getLaneIndex(EGO_ID), api.vehicle.getLaneIndex("fast")))
            speeds.append(api.vehicle.getSpeed("fast"))
            gaps.append(api.vehicle.getLanePosition(EGO_ID) - api.vehicle.getLanePosition("fast"))
    finally:
        env.close()
    assert lanes == {(0, 1)}  # SUMO kept each on its own lane throughout
    assert speeds[0] > 11.0 and max(speeds[-20:]) < 6.0  # it slowed to the ego's speed
    assert min(gaps) > 4.5 + 2.0  # and stayed behind it (4.5 m long, SUMO's minGap 2.5)
    assert info["metrics"].collisions == 0


def _stand_in_the_junction(env, front_past_line_m: float):
    """Drive the ego (straight, minor road) to stand ``front_past_line_m`` past its line."""
    stop = env.sim.path.stops[0]
    target = stop.s_m + front_past_line_m
    for _ in range(400):
        world = env.world
        left = target - world.front_s_m
        v = world.ego.vx_mps
        if v < 0.05 and left < 0.5:
            return
        accel = -v * v / (2.0 * max(left, 0.05)) if left < 12.0 else 0.0
        _, _, terminated, _, info = env.step((0.0, accel))
        assert not terminated, info["events"]
    raise AssertionError("the ego did not come to stand")


@pytest.mark.parametrize("give_way", [True, False])
def test_vehicle_with_right_of_way_stops_for_the_ego_standing_in_its_way(give_way, monkeypatch):
    # The ego, turning left off the minor road, stands 12 m past its stop line across the
    # major road's eastbound lanes. A car with right of way comes along the major road.
    # SUMO alone lets it drive into the ego (the remote-controlled ego stands before its
    # own crossing point, where a SUMO vehicle waiting to turn would be out of the way);
    # the co-simulation has it stop behind the ego's conflict zone.
    from arcrl_sumo.sim.giveway import GiveWay

    if not give_way:
        monkeypatch.setattr(GiveWay, "_junction_give_way", lambda self, *a: None)
    net = library_net("intersections", "x4_priority_2x1")
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, ("C_L3_C", "C_C_L2"), start_offset_m=150.0, start_speed_mps=6.0)
        ),
        perception="truth",
    )
    try:
        env.reset(seed=0)
        _stand_in_the_junction(env, 12.0)
        api = env.sim.api
        api.route.add("major", ["C_L2_C", "C_C_L0"])
        start = api.lane.getLength("C_L2_C_0") - 70.0
        api.vehicle.add(
            "major", "major", typeID="car__nominal__0", depart="now", departLane="0",
            departPos=str(start), departSpeed="12",
        )  # fmt: skip
        api.vehicle.setLaneChangeMode("major", 0)
        env.sim.traffic.routes["major"] = ("C_L2_C", "C_C_L0")
        outcome = None
        for _ in range(300):
            _, _, terminated, truncated, info = env.step((0.0, 0.0))
            if terminated or truncated:
                outcome = info["metrics"].outcome
                break
        speed = api.vehicle.getSpeed("major") if outcome is None else None
    finally:
        env.close()
    if give_way:
        # 15 s later it has stopped short of the ego and waits there.
        assert outcome is None and speed < 0.1
    else:
        assert outcome == "collision"  # SUMO alone drives into the ego


@pytest.mark.parametrize("courtesy", [True, False])
def test_vehicle_in_the_target_lane_lets_the_waiting_ego_in(courtesy, monkeypatch):
    # The route turns left at the end of n3_10_n2_10, from its left lane only; the ego
    # enters in the right lane. The expert, kept from changing, waits 12 m before the end.
    # A car comes up the left lane: SUMO's vehicles let in one that signals, the ego
    # signals nothing, so the co-simulation has the car stop behind the ego's rear. Once
    # the expert may change again, it moves across in front of the car.
    from arcrl_sumo.control.expert import ExpertController
    from arcrl_sumo.sim.giveway import GiveWay

    if not courtesy:
        monkeypatch.setattr(GiveWay, "_lane_change_courtesy", lambda self, *a: None)
    edges = ("n3_11_n3_10", "n3_10_n2_10", "n2_10_n2_9")
    net = library_net("towns", "mixed_control")
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, edges, start_offset_m=190.0, time_limit_s=300.0)
        ),
        perception="truth",
    )
    expert = ExpertController()
    closed = monkeypatch.context()
    with closed as patch:
        patch.setattr(ExpertController, "_target_lane_clear", lambda self, *a: False)
        try:
            observation, info = env.reset(seed=0)
            api = env.sim.api
            expert.reset(info["episode"])
            change = env.sim.path.lane_changes[0]
            assert (change.from_lane, change.to_lane) == ("n3_10_n2_10_0", "n3_10_n2_10_1")
            standing = 0
            for _ in range(2400):
                observation, _, terminated, _, info = env.step(
                    expert.act(observation, info["context"])
                )
                assert not terminated, info["events"]
                standing = standing + 1 if info["world"].ego.vx_mps < 0.05 else 0
                if standing >= 20 and api.vehicle.getLaneID(EGO_ID) == change.from_lane:
                    break  # (not at the red light before)
            assert standing >= 20 and api.vehicle.getLaneID(EGO_ID) == change.from_lane
            ego_position = api.vehicle.getLanePosition(EGO_ID)  # front bumper
            assert api.lane.getLength(change.from_lane) - ego_position == pytest.approx(12, abs=1)
            api.route.add("left", list(edges[1:]))
            api.vehicle.add(
                "left", "left", typeID="car__nominal__0", depart="now", departLane="1",
                departPos=str(ego_position - 60.0), departSpeed="10",
            )  # fmt: skip
            api.vehicle.setLaneChangeMode("left", 0)
            positions = []
            for _ in range(200):
                observation, _, terminated, _, info = env.step(
                    expert.act(observation, info["context"])
                )
                assert not terminated, info["events"]
                if "left" in api.vehicle.getIDList():
                    positions.append(api.vehicle.getLanePosition("left"))
            passed = max(positions) > ego_position or "left" not in api.vehicle.getIDList()
            car_speed = api.vehicle.getSpeed("left") if not passed else None
        except BaseException:
            env.close()
            raise
    if not courtesy:
        env.close()
        assert passed  # it drove on past the waiting ego
        return
    try:
        # 10 s later it stands behind the ego's rear (4.8 m) with its minGap (2.5 m).
        assert not passed and car_speed < 0.1
        assert ego_position - 4.8 - max(positions) == pytest.approx(2.5, abs=0.5)
        lane = None
        for _ in range(200):  # the expert may change lanes again: it moves across
            observation, _, terminated, _, info = env.step(expert.act(observation, info["context"]))
            assert not terminated, info["events"]
            lane = api.vehicle.getLaneID(EGO_ID)
            if lane == change.to_lane:
                break
        assert lane == change.to_lane
        assert api.vehicle.getLanePosition("left") < api.vehicle.getLanePosition(EGO_ID)
    finally:
        env.close()


def _truth_env(net, edges, **setup) -> DriveEnv:
    """An environment on a quiet setup of ``edges`` with ground-truth perception."""
    return DriveEnv(
        episode_source=fixed_source(quiet_setup(net, edges, **setup)), perception="truth"
    )


def test_forced_collision_is_detected():
    # Ground-truth perception: the cost is computed from the truth, so the observed TTC
    # matches it exactly.
    env = _truth_env(*_straight_route(), start_offset_m=20.0, start_speed_mps=8.0)
    try:
        env.reset(seed=0)
        api = env.sim.api
        _add_on_ego_route(api, "parked", 90.0, 0.0)
        api.vehicle.setSpeed("parked", 0.0)
        outcome, risks = None, []
        for _ in range(400):
            obs, _, terminated, truncated, info = env.step((0.0, 1.0))
            if terminated or truncated:
                outcome = info
                break
            # The collision-risk cost is this step's TTC to the parked car in the observation.
            row = next(r for r in decode(obs)["agents"] if r[9] > 0.5)
            gap = row[0] - 0.5 * (4.8 + row[5])
            ttc = gap / (info["world"].ego.vx_mps - row[2])
            risks.append((info["costs"]["collision"], 0.5 * max(0.0, (2.0 - ttc) / 2.0)))
    finally:
        env.close()
    assert outcome is not None
    assert any(expected > 0.0 for _, expected in risks)
    assert [cost for cost, _ in risks] == pytest.approx([e for _, e in risks], abs=1e-4)
    assert outcome["events"].collision_with == ("parked",)
    assert outcome["costs"]["collision"] == 1.0
    assert outcome["metrics"].outcome == "collision" and outcome["metrics"].collisions == 1


def test_forced_red_light_run_is_detected():
    net = library_net("intersections", "x4_signal_fixed_1x1")
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, ("C_L2_C", "C_C_L0"), start_offset_m=120.0, start_speed_mps=10.0)
        )
    )
    try:
        env.reset(seed=0)
        api = env.sim.api
        tls = api.trafficlight.getIDList()[0]
        size = len(api.trafficlight.getRedYellowGreenState(tls))
        result = None
        for _ in range(400):
            api.trafficlight.setRedYellowGreenState(tls, "r" * size)
            _, _, terminated, truncated, info = env.step((0.0, 0.0))
            if terminated or truncated:
                result = info
                break
    finally:
        env.close()
    assert result is not None and result["events"].red_light
    assert result["costs"]["red_light"] == 1.0
    assert result["metrics"].outcome == "red_light" and result["metrics"].signal_violations == 1


def test_road_departure_is_detected_and_terminates():
    net, edges = _straight_route()
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, edges, start_offset_m=40.0, start_speed_mps=8.0)
        )
    )
    try:
        env.reset(seed=0)
        for _ in range(200):
            _, _, terminated, _, info = env.step((0.3, 0.0))  # keep steering left
            if terminated:
                break
    finally:
        env.close()
    assert info["events"].road_departure and info["metrics"].outcome == "road_departure"
    assert info["costs"]["road_departure"] == 1.0


def test_sumo_error_ends_the_episode_and_the_next_reset_works():
    net, edges = _straight_route()
    env = DriveEnv(episode_source=fixed_source(quiet_setup(net, edges)))
    try:
        env.reset(seed=0)
        env.sim.api.vehicle.remove(EGO_ID)  # SUMO loses the ego: the next push fails
        _, _, terminated, truncated, info = env.step((0.0, 0.0))
        assert truncated and not terminated
        assert info["error"] and info["metrics"].outcome == "error"
        _obs, _ = env.reset(seed=1)
        _, _, terminated, truncated, info = env.step((0.0, 0.0))
        assert not (terminated or truncated) and info["error"] == ""
    finally:
        env.close()


def test_error_after_the_ego_push_leaves_the_next_simulation_working(monkeypatch):
    # An error between moveToXY and the SUMO step (here raised in the give-way) ends the
    # episode. libsumo keeps that pending move past close, and the next simulation of the
    # process crashed (segfault) or failed to insert its ego; the co-simulation now lets
    # SUMO apply it first.
    from arcrl_sumo.sim.giveway import GiveWay

    def fail(self, *args):
        raise RuntimeError("failure inside the step")

    net, edges = _straight_route()
    env = DriveEnv(episode_source=fixed_source(quiet_setup(net, edges)), perception="truth")
    with monkeypatch.context() as patch:
        patch.setattr(GiveWay, "step", fail)
        try:
            env.reset(seed=0)
            _, _, _, truncated, info = env.step((0.0, 0.0))
        finally:
            env.close()
    assert truncated and "failure inside the step" in info["error"]
    other = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(
                library_net("towns", "mixed_control"),
                ("n3_11_n3_10", "n3_10_n2_10"),
                start_offset_m=190.0,
            )
        ),
        perception="truth",
    )
    try:
        other.reset(seed=0)
        for _ in range(20):
            _, _, terminated, truncated, info = other.step((0.0, 0.0))
            assert not (terminated or truncated), info["events"]
    finally:
        other.close()


def test_agents_are_every_vehicle_whose_centre_is_within_the_context_radius():
    # SUMO's context radius runs between front bumpers; the subscription must reach a long
    # vehicle whose centre is just inside the 70 m radius ahead (its front 6 m farther).
    net, edges = _straight_route()
    plan = TrafficPlan(None, None, {"car": 0.5, "bus": 0.5}, {"nominal": 1.0}, 0)
    sizes = {"car": ("4.5", "1.8"), "bus": ("12.0", "2.5")}

    def sampler(vclass, profile, rng):
        length, width = sizes[vclass]
        return {"vClass": "passenger", "length": length, "width": width, "decel": "4.5"}

    setup = EpisodeSetup(
        str(net),
        edges,
        plan,
        sampler,
        warmup_s=0.0,
        time_limit_s=60.0,
        start_offset_m=20.0,
        start_speed_mps=0.0,
    )
    env = DriveEnv(episode_source=fixed_source(setup), perception="truth")
    try:
        env.reset(seed=0)
        api, ego = env.sim.api, env.world.ego
        lane = int(api.vehicle.getLaneID(EGO_ID).rsplit("_", 1)[1])
        front_x, front_y = api.vehicle.getPosition(EGO_ID)  # SUMO's: the front bumper
        cg_s = api.vehicle.getLanePosition(EGO_ID) - math.hypot(
            front_x - ego.x_m, front_y - ego.y_m
        )
        # Centres 69.8 m ahead in the ego's lane and 70.2 m away in the next (3.2 m over).
        ahead = {"inside": (lane, 69.8), "outside": (1 - lane, math.sqrt(70.2**2 - 3.2**2))}
        for vid, (lane_index, centre_ahead) in ahead.items():
            api.vehicle.add(
                vid,
                "ego_route",
                typeID="bus__nominal__0",
                depart="now",
                departLane=str(lane_index),
                departPos=f"{cg_s + centre_ahead + 6.0:.3f}",  # SUMO's: the front bumper
                departSpeed="0",
            )
            api.vehicle.setSpeed(vid, 0.0)
        env.step((0.0, 0.0))
        world = env.world
        distance = {}
        for vid in ("inside", "outside"):
            x, y = api.vehicle.getPosition(vid)
            yaw = math.radians(90.0 - api.vehicle.getAngle(vid))
            cx, cy = x - 6.0 * math.cos(yaw), y - 6.0 * math.sin(yaw)
            distance[vid] = math.hypot(cx - world.ego.x_m, cy - world.ego.y_m)
        seen = {agent.vehicle_id for agent in world.agents}
    finally:
        env.close()
    assert 69.5 < distance["inside"] < 70.0 < distance["outside"] < 70.5
    assert "inside" in seen and "outside" not in seen


def test_same_seed_same_episode(expert):
    runs = []
    for _ in range(2):
        env = DriveEnv(family="nominal-urban", network="x4_right_before_left", split="eval")
        try:
            info, observations = _run(env, make("expert"), seed=4)
        finally:
            env.close()
        runs.append((info["metrics"].as_dict(), np.stack(observations)))
    assert runs[0][0] == runs[1][0]
    assert np.array_equal(runs[0][1], runs[1][1])


def test_environment_passes_the_gymnasium_checker():
    env = gym.make(arcrl_sumo.ENV_ID, family="nominal-urban", network="t3_priority").unwrapped
    try:
        check_env(env, skip_render_check=True)
    finally:
        env.close()


def test_observation_layout_is_named_and_consistent():
    names = OBSERVATION_LAYOUT["_names"]
    assert len(names) == OBSERVATION_SIZE == len(set(names))
    net, edges = _straight_route()
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, edges, start_offset_m=30.0, start_speed_mps=7.0)
        )
    )
    try:
        obs, _ = env.reset(seed=0)
        parts = decode(obs)
        assert parts["agents"].shape == (12, 10)
        assert parts["ego"][0] == pytest.approx(7.0, abs=0.05)
        # the path runs straight ahead: preview points lie on the ego's x axis
        preview = parts["path"][2:].reshape(-1, 2)
        assert np.all(np.abs(preview[:, 1]) < 0.2)
        assert np.all(np.diff(preview[:, 0]) > 0)
        # the only junction ahead: its stop line lies between the ego and the route end
        assert 0.0 < parts["stop"][0] < 200.0 and parts["stop"][1] == 0.0
        # The scalar pack is built by name: exactly the layout's scalar entries, in order,
        # each where the layout puts it.
        from arcrl_sumo.contract.observation import SCALAR_NAMES
        from arcrl_sumo.env.observation import scalar_values

        named = scalar_values(env.world, env.sim.path, env.perception, 0, 120.0)
        assert tuple(named) == SCALAR_NAMES
        index = {name: k for k, name in enumerate(names)}
        assert obs[index["ego.vx_mps"]] == np.float32(named["ego.vx_mps"])
        assert obs[index["stop.distance_m"]] == np.float32(named["stop.distance_m"])
        assert obs[index["perception.signal_confidence"]] == np.float32(
            named["perception.signal_confidence"]
        )
    finally:
        env.close()


def test_reward_terms_and_costs_are_named_dicts():
    net, edges = _straight_route()
    env = DriveEnv(episode_source=fixed_source(quiet_setup(net, edges)))
    try:
        env.reset(seed=0)
        _, reward, _, _, info = env.step((0.0, 1.0))
    finally:
        env.close()
    assert tuple(info["reward_terms"]) == REWARD_TERMS
    assert set(REWARD_TERMS) == {"progress", "speed", "lawful", "comfort", "completion"}
    assert tuple(info["costs"]) == COST_CHANNELS
    assert set(COST_CHANNELS) == {"collision", "road_departure", "red_light", "jerk"}
    assert reward == pytest.approx(sum(info["reward_terms"].values()))
    assert info["reward_terms"]["progress"] > 0.0


def test_reference_paths_follow_the_lanes_without_jumps():
    from arcrl_sumo.networks.routes import Range, sample_routes
    from arcrl_sumo.sim.roadmap import ReferencePath, load_net

    for category, name in [("towns", "multilane_arterials"), ("towns", "suburban_roundabouts")]:
        path_file = str(library_net(category, name))
        net = load_net(path_file)
        for route in sample_routes(path_file, 6, 2, Range(1.8, 7.4), Range(0, 99)):
            path = ReferencePath(net, route.edges)
            assert path.length_m == pytest.approx(route.length_m, rel=0.01)
            for k in range(1, len(path.heading) - 1):
                short = path.s[k + 1] - path.s[k] < 5.0
                turn_in = abs(math.remainder(path.heading[k] - path.heading[k - 1], 2 * math.pi))
                turn_out = abs(math.remainder(path.heading[k + 1] - path.heading[k], 2 * math.pi))
                # a short sideways segment between two turns would be a jump between lanes
                assert not (short and turn_in > 1.0 and turn_out > 1.0), (name, route.edges)


def test_route_lane_changes_are_short_and_end_on_the_lane_centres():
    from arcrl_sumo.networks.routes import Range, sample_routes
    from arcrl_sumo.sim.roadmap import LANE_CHANGE_M, ReferencePath, load_net

    path_file = str(library_net("towns", "multilane_arterials"))
    net = load_net(path_file)
    changes = 0
    for route in sample_routes(path_file, 8, 3, Range(1.8, 7.4), Range(0, 99)):
        path = ReferencePath(net, route.edges)
        for change in path.lane_changes:
            changes += 1
            assert 0.0 < change.s_end_m - change.s_start_m <= LANE_CHANGE_M * change.lanes + 0.5
            source, target = net.getLane(change.from_lane), net.getLane(change.to_lane)
            width = 0.5 * (source.getWidth() + target.getWidth())

            def off(lane, s, path=path):
                x, y, _ = path.point_at(s)
                return sumolib.geomhelper.distancePointToPolygon((x, y), lane.getShape())

            assert off(source, change.s_start_m - 1.0) < 0.05  # on the entry lane before
            assert off(target, change.s_end_m + 1.0) < 0.05  # on the driven lane after
            middle = 0.5 * (change.s_start_m + change.s_end_m)
            assert off(source, middle) == pytest.approx(0.5 * width * change.lanes, abs=0.3)
            # Sideways progress is monotone: never back towards the entry lane.
            s_values = np.linspace(change.s_start_m, change.s_end_m, 20)
            offsets = [off(source, s) for s in s_values]
            assert all(b >= a - 0.02 for a, b in itertools.pairwise(offsets))
    assert changes >= 3  # the sample exercises lane changes


# -- compiled geometry kernels against the plain-Python references -------------------------


def _paths():
    from arcrl_sumo.networks.routes import Range, sample_routes
    from arcrl_sumo.sim.roadmap import ReferencePath, load_net

    path_file = str(library_net("towns", "multilane_arterials"))
    net = load_net(path_file)
    return [
        ReferencePath(net, r.edges)
        for r in sample_routes(path_file, 3, 1, Range(1.8, 7.4), Range(0, 99))
    ]


def _near_path(path, rng, spread=6.0, around=None):
    """A random point near the path (sometimes far off it) and a segment hint.

    ``around``: (arc length, reach) of the stretch of path the point is near [m].
    """
    if around is None:
        s = rng.uniform(0.0, path.length_m)
    else:
        s = rng.uniform(max(around[0] - around[1], 0.0), min(around[0] + around[1], path.length_m))
    x, y, heading = path.point_at(s)
    scale = spread if rng.random() < 0.9 else 60.0
    hint = int(np.searchsorted(path.s_array, s)) + int(rng.integers(-3, 4))
    hint = min(max(hint, 0), len(path.x) - 2)
    return x + rng.normal(0.0, scale), y + rng.normal(0.0, scale), heading, hint


def test_compiled_path_search_and_projection_match_the_python_reference():
    from reference.sim import project_reference, search_reference

    from arcrl_sumo.sim.kernels import search

    rng = np.random.default_rng(1)
    for path in _paths():
        for _ in range(400):
            x, y, heading, hint = _near_path(path, rng)
            yaw = heading + rng.normal(0.0, 0.5)
            start, stop = max(0, hint - 8), min(len(path.x) - 1, hint + 8)
            assert search(path.x_array, path.y_array, x, y, start, stop) == (
                search_reference(path, x, y, start, stop)
            )
            window = int(rng.integers(1, 40))
            projected = path.project(x, y, yaw, hint, window)
            assert repr(projected) == repr(project_reference(path, x, y, yaw, hint, window))


def test_leader_keeps_its_observation_slot_beside_a_queue():
    # 15 cars stand within 23 m of the ego in the next lane and the two oncoming lanes;
    # the leader, 30 m ahead in the ego's lane, is farther than all of them. Nearest first
    # it would get none of the 12 slots; it comes first, the follower second.
    env = _truth_env(*_straight_route(), start_offset_m=100.0, start_speed_mps=0.0)
    try:
        env.reset(seed=0)
        api = env.sim.api
        api.route.add("west", ["C_C_L2"])  # the oncoming lanes beside the ego
        front = api.vehicle.getLanePosition(EGO_ID)
        cars = [("lead", "ego_route", 0, front + 30.0), ("follow", "ego_route", 0, front - 40.0)]
        for k in range(5):
            offset = -14.0 + 8.0 * k
            cars.append((f"next{k}", "ego_route", 1, front + offset))
            for lane in (0, 1):  # the oncoming lanes (their positions count from the east)
                cars.append((f"west{lane}{k}", "west", lane, 208.8 - front - offset + 4.5))
        for vid, route, lane, position in cars:
            api.vehicle.add(
                vid, route, typeID="car__nominal__0", depart="now", departLane=str(lane),
                departPos=f"{position:.1f}", departSpeed="0",
            )  # fmt: skip
            api.vehicle.setSpeed(vid, 0.0)
        for _ in range(40):  # SUMO inserts one car per lane and step
            observation, _, _, _, info = env.step((0.0, 0.0))
        world = info["world"]
        assert len(world.agents) == len(cars)  # all of them within 70 m
        rows = decode(observation)["agents"]
    finally:
        env.close()
    assert rows[:, 9].sum() == 12  # every slot taken
    (lead_s, lead_d), (follow_s, follow_d) = rows[0, :2], rows[1, :2]
    # (Centre to centre: a car's centre is 2.25 m behind its front, the ego's 2.4 m.)
    assert lead_s == pytest.approx(30.0 - 2.25 + 2.4, abs=0.1) and abs(lead_d) < 0.3
    assert follow_s == pytest.approx(-40.0 - 2.25 + 2.4, abs=0.1)
    assert abs(follow_d) < 0.3
    others = np.hypot(rows[2:, 0], rows[2:, 1])
    assert others.max() < 25.0 and all(np.diff(others) >= 0.0)  # then nearest first


def _frenet_row(path, window, origin, x, y, yaw, speed, length, width):
    """The Python reference of one object's row of ``frenet_rows`` (``window``: segments)."""
    from reference.sim import search_reference

    (start, stop), (origin_s, origin_d, ego_yaw) = window, origin
    _, k, t = search_reference(path, x, y, start, stop)
    if (k == start and t == 0.0) or (k == stop - 1 and t == 1.0):
        dx, dy = path.x[k + 1] - path.x[k], path.y[k + 1] - path.y[k]
        t = ((x - path.x[k]) * dx + (y - path.y[k]) * dy) / (dx * dx + dy * dy)
    h = path.heading[k]
    lateral = -math.sin(h) * (x - path.x[k]) + math.cos(h) * (y - path.y[k])
    s = path.s[k] + t * (path.s[k + 1] - path.s[k])
    vx, vy = speed * math.cos(yaw), speed * math.sin(yaw)
    return (
        s - origin_s,
        lateral - origin_d,
        math.cos(h) * vx + math.sin(h) * vy,
        -math.sin(h) * vx + math.cos(h) * vy,
        math.remainder(yaw - ego_yaw, 2.0 * math.pi),
        length,
        width,
        0.0,
        1.0,
    )


def test_compiled_frenet_rows_match_the_python_reference():
    from arcrl_sumo.sim.kernels import frenet_rows, leader_ttc

    rng = np.random.default_rng(2)
    reach = 90.0
    for path in _paths():
        last = len(path.x) - 1
        for _ in range(60):
            ego_yaw = rng.uniform(-4.0, 4.0)
            origin_s, origin_d = rng.uniform(0.0, path.length_m), rng.normal(0.0, 1.0)
            n = int(rng.integers(0, 15))
            objects = np.array(
                [
                    (
                        *_near_path(path, rng, 10.0, around=(origin_s, 1.3 * reach))[:2],
                        rng.uniform(-4.0, 4.0),  # yaw
                        rng.uniform(0.0, 20.0),  # speed
                        rng.uniform(4.0, 12.0),  # length
                        rng.uniform(1.6, 2.6),  # width
                    )
                    for _ in range(n)
                ]
            ).reshape(n, 6)
            objects[: n // 3, :2] = objects[0, :2] if n else 0.0  # ties keep their order
            rows = np.empty((n, 9))
            frenet_rows(
                path.x_array,
                path.y_array,
                path.s_array,
                path.heading_array,
                objects,
                True,
                reach,
                origin_s,
                origin_d,
                ego_yaw,
                rows,
            )
            # The segments searched: those reaching within ``reach`` of the origin.
            near = [
                k
                for k in range(last)
                if path.s[k + 1] >= origin_s - reach and path.s[k] <= origin_s + reach
            ]
            start, stop = (near[0], near[-1] + 1) if near else (last - 1, last)
            expected = [
                _frenet_row(path, (start, stop), (origin_s, origin_d, ego_yaw), *row)
                for row in objects.tolist()
            ]
            # Nearest first, but the nearest ahead and behind in the lane band lead.
            in_lane = [r for r in expected if abs(r[1]) < 1.6]
            lead = min((r for r in in_lane if r[0] > 0.0), key=lambda r: r[0], default=None)
            follow = max((r for r in in_lane if r[0] <= 0.0), key=lambda r: r[0], default=None)
            first = {id(lead): -2.0, id(follow): -1.0}
            expected.sort(key=lambda r: first.get(id(r), r[0] * r[0] + r[1] * r[1]))
            assert [tuple(r) for r in rows.tolist()] == expected
            best = math.inf
            for s, d, v_s, _, _, length, width, _, _ in expected:
                if s <= 0.0 or abs(d) > 0.5 * (1.85 + width):
                    continue
                closing = 8.0 - v_s
                if closing > 1e-6:
                    best = min(best, max(s - 0.5 * (4.8 + length), 0.0) / closing)
            assert leader_ttc(rows, 8.0, 4.8, 1.85) == best


def test_compiled_frenet_rows_of_tracks_match_the_python_reference():
    # The environment's call for perceived tracks (polar=False): the origin is the ego's
    # centre, half its length behind the front bumper.
    from types import SimpleNamespace

    from reference.sim import frenet_reference

    from arcrl_sumo.env import FRENET_REACH_M
    from arcrl_sumo.perception import Track
    from arcrl_sumo.sim.kernels import frenet_rows
    from arcrl_sumo.vehicle import VehicleParams

    params = VehicleParams()
    rng = np.random.default_rng(5)
    for path in _paths():
        for _ in range(40):
            front_s = rng.uniform(0.0, path.length_m)
            origin = (front_s - 0.5 * params.length_m, 1.3 * FRENET_REACH_M)
            world = SimpleNamespace(
                front_s_m=front_s,
                projection=SimpleNamespace(lateral_m=rng.normal(0.0, 1.0)),
                ego=SimpleNamespace(yaw_rad=rng.uniform(-4.0, 4.0)),
            )
            tracks = []
            for k in range(int(rng.integers(0, 15))):
                a = rng.normal(size=(4, 4)) * rng.uniform(0.05, 1.0)
                tracks.append(
                    Track(
                        f"t{k}",
                        *_near_path(path, rng, 10.0, around=origin)[:2],
                        rng.normal(0.0, 8.0),
                        rng.normal(0.0, 8.0),
                        rng.uniform(-4.0, 4.0),
                        rng.uniform(4.0, 12.0),
                        rng.uniform(1.6, 2.6),
                        covariance=a @ a.T,
                        existence=rng.uniform(0.2, 1.0),
                    )
                )
            objects = np.array(
                [
                    (
                        t.x_m, t.y_m, t.vx_mps, t.vy_mps, t.yaw_rad, t.length_m, t.width_m,
                        t.position_std_m, t.existence,
                    )
                    for t in tracks
                ],
                dtype=np.float64,
            ).reshape(len(tracks), 9)  # fmt: skip
            rows = np.empty((len(tracks), 9))
            frenet_rows(
                path.x_array, path.y_array, path.s_array, path.heading_array, objects, False,
                FRENET_REACH_M, world.front_s_m - 0.5 * params.length_m,
                world.projection.lateral_m, world.ego.yaw_rad, rows,
            )  # fmt: skip
            expected = frenet_reference(path, world, tuple(tracks), params)
            assert [tuple(r) for r in rows.tolist()] == expected


def test_route_keeps_right_and_moves_over_for_a_left_turn_on_its_approach():
    # Along five edges straight on, then left at n5_13: both lanes go straight, only the
    # left one turns. The path keeps to the right lane and changes on the turn's approach;
    # it used to take the left lane from the start (no change at all), where through cars
    # queue behind left-turners waiting for gaps (route 27: 977 s in queues).
    from arcrl_sumo.sim.roadmap import ReferencePath, load_net

    edges = (
        "n11_13_n10_13", "n10_13_n9_13", "n9_13_n8_13", "n8_13_n7_13", "n7_13_n6_13",
        "n6_13_n5_13", "n5_13_n5_12",
    )  # fmt: skip
    path = ReferencePath(load_net(str(library_net("towns", "grid_irregular"))), edges)
    driven = {lane.rsplit("_", 1)[0]: lane for lane in path.lane_ids if lane[0] != ":"}
    assert [driven[e][-2:] for e in edges[:5]] == ["_0"] * 5
    (change,) = path.lane_changes
    assert (change.from_lane, change.to_lane) == ("n6_13_n5_13_0", "n6_13_n5_13_1")


def test_an_agent_far_along_a_densely_sampled_path_keeps_its_distance():
    # A lane change's blend is sampled every metre. Searched over a fixed number of
    # segments, a car 40 m ahead there was placed at the window's end, 8 m ahead and
    # beside the lane's centre line: a phantom leader the expert braked at 11 m/s^2 for.
    from arcrl_sumo.env import FRENET_REACH_M
    from arcrl_sumo.sim.kernels import frenet_rows
    from arcrl_sumo.sim.roadmap import ReferencePath, load_net

    edges = ("n3_11_n3_10", "n3_10_n2_10", "n2_10_n2_9")
    path = ReferencePath(load_net(str(library_net("towns", "mixed_control"))), edges)
    origin = path.lane_changes[0].s_start_m + 2.0
    dense = np.count_nonzero(np.abs(path.s_array - origin) < 40.0)
    assert dense > 30  # the premise: many short segments around the ego

    def row(x, y):
        rows = np.empty((1, 9))
        objects = np.array([[x, y, 0.0, 5.0, 4.5, 1.8]])
        frenet_rows(
            path.x_array, path.y_array, path.s_array, path.heading_array, objects, True,
            FRENET_REACH_M, origin, 0.0, 0.0, rows,
        )  # fmt: skip
        located = path.locate(x, y, origin, FRENET_REACH_M)
        assert (located[0] - origin, located[1]) == pytest.approx(rows[0, :2], abs=1e-9)
        return rows[0]

    for ahead in (-60.0, -25.0, 12.0, 40.0, 65.0):
        x, y, heading = path.point_at(origin + ahead)
        s, d = row(x, y)[:2]
        assert s == pytest.approx(ahead, abs=0.05) and abs(d) < 0.05
        left = row(x - 3.2 * math.sin(heading), y + 3.2 * math.cos(heading))
        assert left[0] == pytest.approx(ahead, abs=0.3) and left[1] == pytest.approx(3.2, abs=0.1)
    # Beyond the end of the route: along the last segment's line, not at the end.
    x, y, heading = path.point_at(path.length_m)
    near_end = path.length_m - 30.0
    rows = np.empty((1, 9))
    beyond = (x + 20.0 * math.cos(heading), y + 20.0 * math.sin(heading))
    objects = np.array([[*beyond, 0.0, 0.0, 4.5, 1.8]])
    frenet_rows(
        path.x_array, path.y_array, path.s_array, path.heading_array, objects, True,
        FRENET_REACH_M, near_end, 0.0, 0.0, rows,
    )  # fmt: skip
    assert rows[0, 0] == pytest.approx(50.0, abs=0.05) and abs(rows[0, 1]) < 0.05


def test_compiled_scalar_helpers_match_python_and_numpy():
    from reference.sim import boxes_overlap

    from arcrl_sumo.sim.events import Box
    from arcrl_sumo.sim.kernels import interp, overlapping, remainder

    rng = np.random.default_rng(3)
    values = rng.normal(0.0, 10.0, 5000) * np.exp(rng.normal(0.0, 2.0, 5000))
    multiples = np.round(rng.normal(0.0, 5.0, 200)) * math.pi  # the halfway cases
    for v in [*values.tolist(), *multiples.tolist(), 0.0, -0.0]:
        assert repr(remainder(v, 2.0 * math.pi)) == repr(math.remainder(v, 2.0 * math.pi))
    xp = np.cumsum(rng.uniform(0.05, 20.0, 300)) - 1.0
    fp = rng.normal(0.0, 500.0, 300)
    x = np.concatenate([rng.uniform(-30.0, xp[-1] + 30.0, 2000), xp[::7]])
    assert [interp(v, xp, fp) for v in x.tolist()] == np.interp(x, xp, fp).tolist()
    lows, highs = (-12, -12, -4, 0, 3, 1.5), (12, 12, 4, 9, 14, 2.8)  # x y yaw v length width
    objects = np.column_stack(
        [rng.uniform(lo, hi, 500) for lo, hi in zip(lows, highs, strict=True)]
    )
    hits = np.empty(len(objects), dtype=np.int64)
    for ego in (Box(0.3, -0.2, 0.4, 4.8, 1.85), Box(-2.0, 1.0, -2.9, 12.0, 2.5)):
        count = overlapping(objects, ego.x, ego.y, ego.yaw, ego.length, ego.width, hits)
        expected = [
            k
            for k, (x, y, yaw, _, length, width) in enumerate(objects.tolist())
            if boxes_overlap(ego, Box(x, y, yaw, length, width))
        ]
        assert 10 < len(expected) < 400  # both verdicts are exercised
        assert hits[:count].tolist() == expected


def test_compiled_follower_gaps_match_the_python_reference_and_a_hand_case():
    from reference.sim import follower_gap

    from arcrl_sumo.sim import kernels
    from arcrl_sumo.sim.events import Box
    from arcrl_sumo.sim.kernels import follower_gaps, remainder

    # By hand: a car 1.7 m to the left of the ego's centre line, 20 m behind it, heading
    # the same way; its band (0.9 + 0.3 m) reaches down to 0.5 m left, into the ego's left
    # half (0.925 m), so the nearest part of the ego in its lane is on the ego's rear:
    # 20 - 2.4 - 2.25 m ahead of the car's front.
    ego = Box(0.0, 0.0, 0.0, 4.8, 1.85)
    car = np.array([[-20.0, 1.7, 0.0, 10.0, 4.5, 1.8]])
    out, gaps = np.empty(1, dtype=np.int64), np.empty(1)
    assert follower_gaps(car, *ego, 0.3, 0.6, 1.0, out, gaps) == 1
    assert gaps[0] == pytest.approx(20.0 - 2.4 - 2.25)
    assert follower_gap(ego, -20.0, 1.7, 0.0, 4.5, 1.2) == pytest.approx(gaps[0])
    car[0, 1] = 2.9  # its band ends 1.7 m left: clear of the ego (0.925 m)
    assert follower_gaps(car, *ego, 0.3, 0.6, 1.0, out, gaps) == 0
    car[0, 1] = 0.5  # on the ego's lane: SUMO shows it the ego itself
    assert follower_gaps(car, *ego, 0.3, 0.6, 1.0, out, gaps) == 0

    rng = np.random.default_rng(5)
    lows, highs = (-40, -5, -0.8, 0, 3, 1.5), (10, 5, 0.8, 9, 14, 2.8)  # x y yaw v length width
    objects = np.column_stack(
        [rng.uniform(lo, hi, 800) for lo, hi in zip(lows, highs, strict=True)]
    )
    out, gaps = np.empty(len(objects), dtype=np.int64), np.empty(len(objects))
    for ego in (Box(0.3, -0.2, 0.2, 4.8, 1.85), Box(-2.0, 1.0, -0.5, 4.8, 1.85)):
        count = follower_gaps(objects, *ego, 0.3, 0.6, 1.0, out, gaps)
        expected = []
        for k, (x, y, yaw, _, length, width) in enumerate(objects.tolist()):
            if abs(remainder(yaw - ego.yaw, 2.0 * math.pi)) > 0.6:
                continue
            if abs((ego.y - y) * math.cos(yaw) - (ego.x - x) * math.sin(yaw)) < 1.0:
                continue
            gap = follower_gap(ego, x, y, yaw, length, 0.5 * width + 0.3)
            # The one-vehicle kernel (the give-way's) is the same arithmetic.
            assert kernels.follower_gap(*ego, x, y, yaw, length, 0.5 * width + 0.3) == gap
            if math.isfinite(gap):
                expected.append((k, gap))
        assert 20 < len(expected) < 400  # both verdicts are exercised
        assert list(zip(out[:count].tolist(), gaps[:count].tolist(), strict=True)) == expected


def test_expert_waits_at_sumos_waiting_point_for_a_permissive_left_turn():
    # A left turn on a permissive green (g) against a continuous oncoming stream: the
    # expert drives past the stop line to SUMO's internal-junction waiting point (as SUMO's
    # own left-turners do) and waits there, not at the line through the whole green; once
    # the stream ends it turns.
    from arcrl_sumo.control.expert import INSIDE_MIN_M
    from arcrl_sumo.sim import conflicts

    net = library_net("towns", "grid_irregular")
    edges = ("n4_4_n5_4", "n5_4_n5_5")  # link 13 of n5_4, "g" in phase 2
    env = _truth_env(net, edges, start_offset_m=200.0, start_speed_mps=8.0, time_limit_s=200.0)
    expert = make("expert")
    try:
        observation, info = env.reset(seed=0)
        api = env.sim.api
        api.trafficlight.setPhase("n5_4", 2)
        api.trafficlight.setPhaseDuration("n5_4", 1000.0)
        api.route.add("oncoming", ["n6_4_n5_4", "n5_4_n4_4"])
        start = api.lane.getLength("n6_4_n5_4_0") - 150.0
        stop = env.sim.path.stops[0]
        wait = conflicts.for_path(env.sim.setup.network_path, env.sim.path, stop).wait_m
        expert.reset(info["episode"])
        standing, passed = [], set()
        for step in range(1200):
            if step < 700 and step % 50 == 0:  # every 2.5 s at 12 m/s, for 35 s
                api.vehicle.add(
                    f"on{step}", "oncoming", typeID="car__nominal__0", depart="now",
                    departPos=str(start), departSpeed="12",
                )  # fmt: skip
            observation, _, terminated, truncated, info = env.step(
                expert.act(observation, info["context"])
            )
            assert not terminated, info["events"]
            world = info["world"]
            if 100 < step < 700 and world.ego.speed_mps < 0.05:
                standing.append(world.front_s_m)
            passed |= {a.vehicle_id for a in world.agents if a.lane_id.startswith("n5_4_n4_4")}
            if world.front_s_m > stop.junction_s_m + 10.0 or truncated:
                break
    finally:
        env.close()
    assert wait is not None and len(standing) > 200  # it waited there for over 10 s
    assert stop.s_m + INSIDE_MIN_M < min(standing) and max(standing) < wait
    assert len(passed) >= 10  # the stream went by it
    assert world.front_s_m > stop.junction_s_m + 10.0  # through the junction, unhurt


def test_car_already_inside_a_conflict_zone_the_ego_occupies_stops_short_of_its_side():
    # The ego stands in a junction on its way straight through; a car turning left from the
    # side has crept past the entry of their conflict zone (1.2 m along its internal lane)
    # with the ego's body ahead of it. SUMO does not register the remote-controlled ego as
    # passing and drove it into the ego's side (route 47); it now brakes for the body.
    from arcrl_sumo.sim.events import ego_box
    from arcrl_sumo.sim.giveway import FOLLOWER_MARGIN_M, INSIDE_MARGIN_M
    from arcrl_sumo.sim.kernels import follower_gap

    net = library_net("towns", "mixed_control")
    edges = ("n14_10_n13_10", "n13_10_n12_10")  # straight through n13_10
    env = _truth_env(net, edges, start_offset_m=180.0, start_speed_mps=6.0)
    try:
        env.reset(seed=0)
        api = env.sim.api
        lights = api.trafficlight.getRedYellowGreenState("n13_10")
        api.trafficlight.setRedYellowGreenState("n13_10", "G" * len(lights))
        _stand_in_the_junction(env, 15.5)  # across the side road's way
        assert api.vehicle.getLaneID(EGO_ID) == ":n13_10_1_0"
        api.route.add("left", ["n13_11_n13_10", "n13_10_n14_10"])
        api.vehicle.add(
            "side", "left", typeID="car__nominal__0", depart="now", departPos="100",
            departSpeed="0",
        )  # fmt: skip
        env.step((0.0, 0.0))
        api.vehicle.moveTo("side", ":n13_10_17_0", 1.2)
        api.vehicle.setSpeed("side", 1.0)
        env.step((0.0, 0.0))
        api.vehicle.setSpeed("side", -1.0)  # back to its own driving
        for _ in range(200):
            _, _, terminated, _, info = env.step((0.0, 0.0))
            assert not terminated, info["events"]
        world = info["world"]
        car = next(a for a in world.agents if a.vehicle_id == "side")
        box = ego_box(env.sim.params, world.ego)
        band = 0.5 * car.width + FOLLOWER_MARGIN_M
        gap = follower_gap(*box, car.x, car.y, car.yaw, car.length, band)
    finally:
        env.close()
    assert car.lane_id == ":n13_10_17_0" and car.speed < 0.05
    assert INSIDE_MARGIN_M - 0.5 < gap < INSIDE_MARGIN_M + 1.5  # short of the side, unhurt


def test_the_drivable_area_distance_is_exact_near_the_road():
    """The grid index gives the brute-force distance beyond the nearest lane rectangle.

    Points from 0 to 2.5 m beyond lane edges (where departures are judged, 0.5 m), at
    random along every lane of a town: the index once answered a point 0.3 m beyond an
    edge, in the next grid cell, with the distance of another lane 17.5 m away.
    """
    from arcrl_sumo.sim.roadmap import DrivableArea, _beyond, _inside

    net = sumolib.net.readNet(str(library_net("towns", "one_way_pairs")), withInternal=True)
    area = DrivableArea(net)
    lanes = [
        lane for edge in net.getEdges(withInternal=True) for lane in edge.getLanes()
        if lane.allows("passenger")
    ]  # fmt: skip
    segments = [
        (x0, y0, x1, y1, 0.5 * lane.getWidth())
        for lane in lanes
        for (x0, y0, *_), (x1, y1, *_) in itertools.pairwise(lane.getShape())
    ]
    polygons = [[(p[0], p[1]) for p in n.getShape()] for n in net.getNodes()]
    polygons = [p for p in polygons if len(p) >= 3]
    rng = np.random.default_rng(7)
    checked = 0
    for lane in rng.choice(np.array(lanes, dtype=object), 150):
        shape = np.array([p[:2] for p in lane.getShape()])
        k = int(rng.integers(0, len(shape) - 1))
        (x0, y0), (x1, y1) = shape[k], shape[k + 1]
        length = math.hypot(x1 - x0, y1 - y0)
        if length < 1e-6:
            continue
        t = rng.uniform(0.0, 1.0)
        nx, ny = -(y1 - y0) / length, (x1 - x0) / length
        offset = rng.choice([-1.0, 1.0]) * (0.5 * lane.getWidth() + rng.uniform(0.0, 2.5))
        x, y = x0 + t * (x1 - x0) + offset * nx, y0 + t * (y1 - y0) + offset * ny
        inside = any(_inside(p, x, y) for p in polygons)
        expected = 0.0 if inside else max(min(_beyond(s, x, y) for s in segments), 0.0)
        assert area.outside_m(x, y) == pytest.approx(expected, abs=1e-9), (lane.getID(), x, y)
        checked += 1
    assert checked > 100


def test_the_path_knows_how_far_the_road_reaches_beside_its_lane():
    """On an edge where the route changes lanes: every lane from the entry to the driven one.

    There left + right = those lanes' widths, measured from the point (the entry lane's
    centre before the blend, the driven lane's after it); elsewhere the lane alone.
    """
    from arcrl_sumo.sim.roadmap import ReferencePath

    net = sumolib.net.readNet(str(library_net("towns", "multilane_arterials")), withInternal=True)
    checked = 0
    routes = (
        (first.getID(), second.getID(), third.getID())
        for first in net.getEdges()
        for second in first.getOutgoing()
        for third in second.getOutgoing()
    )
    for route in routes:
        path = ReferencePath(net, route)
        if len(path.lane_changes) == 1:
            change = path.lane_changes[0]
            entry, driven = net.getLane(change.from_lane), net.getLane(change.to_lane)
            edge = entry.getEdge()
            lo, hi = sorted((entry.getIndex(), driven.getIndex()))
            union = [w for w in edge.getLanes() if lo <= w.getIndex() <= hi]
            total = sum(w.getWidth() for w in union)

            def centre(lane, union=union):
                below = sum(w.getWidth() for w in union if w.getIndex() < lane.getIndex())
                return below + 0.5 * lane.getWidth()

            for s_m, lane_id, width, left, right in zip(
                path.s, path.lane_ids, path.width, path.road_left, path.road_right, strict=True
            ):
                if lane_id != change.to_lane:  # the next edge and the junction: the lane
                    assert left == pytest.approx(0.5 * width)
                    assert right == pytest.approx(0.5 * width)
                    continue
                assert left + right == pytest.approx(total)
                if s_m <= change.s_start_m - 1e-6:
                    assert right == pytest.approx(centre(entry))
                elif s_m >= change.s_end_m + 1e-6:
                    assert right == pytest.approx(centre(driven))
                checked += 1
            if checked > 20:
                return
    raise AssertionError(f"too few lane-change points on multilane_arterials: {checked}")
