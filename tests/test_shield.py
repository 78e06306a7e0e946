"""The safety shield: properties of the projection, its pieces, and real-SUMO scenarios."""

from __future__ import annotations

import dataclasses
import math

import cvxpy as cp
import numpy as np
import pytest
from helpers import fixed_source, library_net, park_car, quiet_setup
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import shield as ref

from arcrl_sumo.control.base import Controller, make
from arcrl_sumo.control.shielded import ShieldedController
from arcrl_sumo.env import DriveEnv
from arcrl_sumo.perception.types import Track
from arcrl_sumo.shield import (
    ACCEPTED,
    CAUSES,
    NOMINAL_COVARIANCE,
    PROJECTED,
    REPLACED,
    ActiveConstraint,
    ClarabelProjection,
    CvxpyProjection,
    LaneGeometry,
    MarginAdapter,
    Shield,
    ShieldConfig,
    ShieldInput,
    TrackArrays,
    kernels,
)
from arcrl_sumo.shield.barriers import (
    candidates_for,
    collision_barriers,
    interacting,
    lane_barriers,
    linearise,
    linearise_rows,
    signal_barrier,
)
from arcrl_sumo.shield.config import friction_decel
from arcrl_sumo.shield.qp import padded
from arcrl_sumo.shield.shield import _constraint, _Cycle
from arcrl_sumo.shield.tubes import EgoPrediction, TubeSet, predict_ego
from arcrl_sumo.sim.world import EGO_ID
from arcrl_sumo.vehicle import GRAVITY, VehicleModel, VehicleParams, VehicleState

PARAMS = VehicleParams()
CONFIG = ShieldConfig()
FAST = Shield(PARAMS)  # built once: the QP structure is reused across examples


def _track(track_id: str, x: float, y: float, vx: float = 0.0, vy: float = 0.0, **kw) -> Track:
    yaw = math.atan2(vy, vx) if vx or vy else 0.0
    return Track(track_id, x, y, vx, vy, yaw, 4.5, 1.8, covariance=NOMINAL_COVARIANCE, **kw)


def _input(
    speed: float = 10.0,
    steer: float = 0.0,
    lateral: float = 0.0,
    heading_error: float = 0.0,
    half_width: float = 1.75,
    tracks: tuple[Track, ...] = (),
    stop_m: float = math.inf,
    p_red: float = 0.0,
    friction: float = 1.0,
    time_s: float = 0.0,
) -> ShieldInput:
    ego = VehicleModel(PARAMS).reset(VehicleState(vx_mps=speed, steer_rad=steer))
    lane = LaneGeometry.from_frenet(ego, PARAMS, lateral, heading_error, half_width)
    return ShieldInput(
        ego=ego,
        friction=friction,
        tracks=tracks,
        lane=lane,
        stop_distance_m=stop_m,
        p_red=p_red,
        time_s=time_s,
    )


def _conditions_hold(proposal: np.ndarray, inp: ShieldInput) -> bool:
    """Every barrier condition at the proposal, evaluated from the barrier functions."""
    backup = friction_decel(CONFIG.ego_backup_decel_fraction, inp.friction, inp.grade_rad)
    limit = friction_decel(1.0, inp.friction, inp.grade_rad)
    brake = max(PARAMS.min_accel_mps2, -limit)
    candidates = candidates_for(proposal, brake)
    arrays = TrackArrays.from_tracks(inp.tracks)
    keep = _Cycle(FAST, inp, arrays, np.ones(len(arrays))).keep_steer  # the lane's angle
    prediction = predict_ego(inp.ego, PARAMS, CONFIG, candidates, 0.05, backup, keep)
    multiplier = np.full(len(arrays), CONFIG.margin_max)  # a fresh shield knows no track
    speed_bound = inp.ego.vx_mps + PARAMS.max_accel_mps2 * (0.05 + CONFIG.delay_s)
    index = interacting(arrays, inp.ego, speed_bound, backup, multiplier, PARAMS, CONFIG, 0.05)
    agent_brake = friction_decel(CONFIG.agent_brake_fraction, inp.friction, 0.0)
    columns = [
        collision_barriers(
            prediction, arrays.subset(index), multiplier[index], PARAMS, CONFIG, agent_brake
        ),
        lane_barriers(prediction, inp.lane, PARAMS, CONFIG),
    ]
    signal = signal_barrier(prediction, inp.stop_distance_m, inp.p_red, 0.0, CONFIG, limit)
    if signal is not None:
        columns.append(signal[:, None])
    h = np.concatenate(columns, axis=1)
    standing = inp.ego.vx_mps <= kernels.REST_SPEED_MPS
    rows = linearise(h, proposal, CONFIG.alpha_h, brake, CONFIG.barrier_cap_m, standing)
    return bool(np.all(rows.violation <= 1e-9))


def _box(inp: ShieldInput) -> tuple[np.ndarray, np.ndarray]:
    p = PARAMS
    steer = inp.ego.steer_rad
    low = max(-p.max_steer_rate_rad_s, (-p.max_steer_rad - steer) / 0.05)
    high = min(p.max_steer_rate_rad_s, (p.max_steer_rad - steer) / 0.05)
    brake = max(p.min_accel_mps2, -inp.friction * GRAVITY)
    return np.array([low, brake]), np.array([high, p.max_accel_mps2])


scenarios = st.fixed_dictionaries(
    {
        "speed": st.floats(0.0, 25.0),
        "steer": st.floats(-0.2, 0.2),
        "lateral": st.floats(-0.6, 0.6),
        "heading_error": st.floats(-0.08, 0.08),
        "leader_m": st.one_of(st.none(), st.floats(3.0, 90.0)),
        "leader_speed": st.floats(0.0, 15.0),
        "stop_m": st.one_of(st.just(math.inf), st.floats(0.5, 120.0)),
        "friction": st.floats(0.3, 1.0),
    }
)
proposals = st.tuples(st.floats(-0.6, 0.6), st.floats(-11.0, 4.0))


def _scenario_input(s: dict) -> ShieldInput:
    tracks = ()
    if s["leader_m"] is not None:
        tracks = (_track("lead", s["leader_m"], 0.0, s["leader_speed"]),)
    return _input(
        speed=s["speed"],
        steer=s["steer"],
        lateral=s["lateral"],
        heading_error=s["heading_error"],
        tracks=tracks,
        stop_m=s["stop_m"],
        p_red=1.0 if math.isfinite(s["stop_m"]) else 0.0,
        friction=s["friction"],
    )


# -- properties ---------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(scenarios, st.one_of(proposals, st.tuples(st.floats(-5.0, 5.0), st.floats(-30.0, 30.0))))
def test_output_always_respects_the_actuator_limits(scenario, proposal):
    inp = _scenario_input(scenario)
    FAST.reset()
    action, report = FAST.filter(proposal, inp)
    low, high = _box(inp)
    assert np.all(np.isfinite(action))
    assert np.all(action >= low - 1e-12) and np.all(action <= high + 1e-12), report
    assert report.status in (ACCEPTED, PROJECTED, REPLACED)


@settings(max_examples=80, deadline=None)
@given(scenarios, st.one_of(proposals, st.tuples(st.floats(-2.0, 2.0), st.floats(-15.0, 8.0))))
def test_a_proposal_satisfying_every_barrier_comes_back_unchanged(scenario, proposal):
    """Accepted: the proposal, clipped to the actuator box only, meets every barrier."""
    inp = _scenario_input(scenario)
    a = np.array(proposal)
    clipped = np.clip(a, *_box(inp))
    holds = _conditions_hold(clipped, inp)
    FAST.reset()
    action, report = FAST.filter(a, inp)
    in_box = bool(np.array_equal(clipped, a))
    if holds:
        assert report.status == ACCEPTED and np.array_equal(action, clipped)
        assert {c.cause for c in report.active} == (set() if in_box else {"actuator"})
    if report.status == ACCEPTED:
        assert holds and np.array_equal(action, clipped)
        assert report.causes == (() if in_box else ("actuator",))
    else:
        assert report.causes, report  # an intervention always names its cause


def test_a_safe_proposal_in_free_road_is_accepted():
    FAST.reset()
    action, report = FAST.filter((0.0, 0.5), _input(speed=10.0))
    assert report.status == ACCEPTED and action.tolist() == [0.0, 0.5]


@settings(max_examples=30, deadline=None)
@given(scenarios, st.integers(0, 1), st.sampled_from([math.nan, math.inf, -math.inf]))
def test_non_finite_proposals_are_replaced(scenario, component, bad):
    proposal = [0.0, 1.0]
    proposal[component] = bad
    FAST.reset()
    action, report = FAST.filter(proposal, _scenario_input(scenario))
    assert report.status == REPLACED and report.reason == "non_finite_proposal"
    assert np.all(np.isfinite(action))
    assert action[1] == pytest.approx(-friction_decel(1.0, scenario["friction"], 0.0))


CVXPY = CvxpyProjection(CONFIG.rows, (CONFIG.weight_steer_rate, CONFIG.weight_accel), 1e3)
DIRECT = ClarabelProjection(CONFIG.rows, (CONFIG.weight_steer_rate, CONFIG.weight_accel), 1e3)


@settings(max_examples=60, deadline=None)
@given(
    st.integers(0, CONFIG.rows),
    st.integers(0, 2**32 - 1),
    proposals,
)
def test_cvxpy_and_the_fast_path_agree(count, seed, proposal):
    rng = np.random.default_rng(seed)
    g, r = padded(rng.normal(size=(count, 2)), rng.normal(scale=2.0, size=count), CONFIG.rows)
    lower = np.array([-0.6, -9.81])
    upper = np.array([0.6, 4.0])
    slow = CVXPY.solve(np.array(proposal), g, r, lower, upper)
    fast = DIRECT.solve(np.array(proposal), g, r, lower, upper)
    assert slow.ok and fast.ok
    # Interior-point solutions stop short of an active bound by up to ~2e-4 (seed 134: the
    # proposal on the acceleration bound, 3.99993 against 3.99976).
    assert np.allclose(slow.action, fast.action, atol=5e-4), (slow, fast)
    assert np.allclose(slow.slack, fast.slack, atol=5e-4)


# -- units --------------------------------------------------------------------------------


def test_the_cvxpy_problem_is_dpp_and_the_cvxpy_shield_matches_the_fast_one():
    assert CVXPY.problem.is_dpp()
    slow = Shield(PARAMS, ShieldConfig(budget_s=1.0), backend="cvxpy")
    fast = Shield(PARAMS, ShieldConfig(budget_s=1.0))
    inp = _input(speed=12.0, tracks=(_track("lead", 30.0, 0.0),))
    a_slow, r_slow = slow.filter((0.0, 4.0), inp)
    a_fast, r_fast = fast.filter((0.0, 4.0), inp)
    assert r_slow.status == r_fast.status == PROJECTED
    assert np.allclose(a_slow, a_fast, atol=1e-4)
    assert r_slow.backend == "cvxpy" and r_fast.backend == "fast"


def test_margins_shrink_only_after_ten_consistent_estimates_and_expand_at_once():
    config = ShieldConfig()
    margins = MarginAdapter(config)

    def step(k: int, missed: int = 0, jump: float = 0.0) -> float:
        track = _track("car", 10.0 * 0.05 * k + jump, 0.0, 10.0, missed_frames=missed)
        return float(margins.update(TrackArrays.from_tracks([track]), 0.05 * k)[0])

    assert step(0) == config.margin_max  # a new track is least trusted
    assert [step(k) for k in range(1, 10)] == [config.margin_max] * 9
    shrunk = step(10)
    assert shrunk == pytest.approx(config.margin_max * config.margin_shrink)
    assert [step(k) for k in range(11, 20)] == [shrunk] * 9  # the next shrink needs 10 more
    assert step(20) == pytest.approx(shrunk * config.margin_shrink)
    assert step(21, missed=1) == config.margin_max  # a missed detection expands at once
    for k in range(22, 90):
        step(k)
    assert margins.multiplier("car") == config.margin_min  # never below the nominal
    assert step(90, jump=3.0) == config.margin_max  # a residual spike expands at once


def test_rate_limiting_bounds_successive_corrections():
    config = ShieldConfig(budget_s=1.0)
    shield = Shield(PARAMS, config)
    leader = (_track("lead", 22.0, 0.0),)
    proposal = np.array([0.0, 2.0])
    corrections, statuses = [], []
    for k in range(12):
        inp = _input(speed=10.0, tracks=leader if k == 0 else (), time_s=0.05 * k)
        action, report = shield.filter(proposal, inp)
        corrections.append(action - proposal)
        statuses.append(report.status)
    assert statuses[0] == PROJECTED  # braking for the leader, more than one release step
    assert corrections[0][1] < -config.correction_rate_accel
    steps = np.abs(np.diff(np.array(corrections), axis=0))
    assert np.all(steps[:, 0] <= config.correction_rate_steer + 1e-6)
    assert np.all(steps[:, 1] <= config.correction_rate_accel + 1e-6)
    assert statuses[1] == PROJECTED  # the correction is released gradually ...
    assert statuses[-1] == ACCEPTED  # ... and then the proposal passes unchanged
    assert np.allclose(corrections[-1], 0.0)


@pytest.mark.parametrize("mode", ["record", "cpu", "wall"])
def test_an_overrun_is_recorded_and_acted_on_only_outside_record_mode(mode):
    """A budget no cycle can meet: recorded in every mode, replaced only in cpu and wall."""
    shield = Shield(PARAMS, ShieldConfig(budget_s=1e-9, budget_mode=mode))
    inp = _input(speed=12.0, tracks=(_track("stopped", 30.0, 0.0),))
    action, report = shield.filter((0.0, 4.0), inp)  # strong throttle: a QP cycle
    assert report.overrun
    if mode == "record":
        assert report.status == PROJECTED and report.reason == ""
        assert action[1] < 4.0
    else:
        assert report.status == REPLACED and report.reason == "over_budget"
    with pytest.raises(ValueError, match="budget_mode"):
        ShieldConfig(budget_mode="sometimes")


def test_a_leader_appearing_one_metre_ahead_triggers_emergency_braking():
    FAST.reset()
    inp = _input(speed=15.0, tracks=(_track("cut_in", 4.65, 0.0, 2.0),), friction=0.8)
    action, report = FAST.filter((0.0, 1.0), inp)
    assert report.status == REPLACED and report.reason == "infeasible"
    assert "collision" in report.causes and report.slack_max_m > CONFIG.slack_threshold_m
    assert action[1] == pytest.approx(-0.8 * GRAVITY)


def test_emergency_lane_keeping_steers_back_towards_the_lane():
    FAST.reset()
    left = FAST.emergency_action(_input(speed=10.0, lateral=0.8))
    right = FAST.emergency_action(_input(speed=10.0, lateral=-0.8))
    assert left[0] < 0.0 < right[0]


def test_amber_dilemma_is_not_constrained_but_a_stoppable_red_light_is():
    FAST.reset()
    _, far = FAST.filter((0.0, 2.0), _input(speed=15.0, stop_m=25.0, p_red=1.0))
    FAST.reset()
    _, late = FAST.filter((0.0, 2.0), _input(speed=15.0, stop_m=5.0, p_red=1.0))
    assert far.status == PROJECTED and "signal" in far.causes
    assert late.status == ACCEPTED and math.isinf(late.signal_m)  # cannot stop: go


# -- the plain vectorised formulation, as a reference for the fast one ------------------
#
# The shield's barriers as straightforward numpy over the whole batch (tests/reference/
# shield.py). The fast path computes the same quantities in compiled scalar loops
# (arcrl_sumo.shield.kernels: math instead of numpy ufuncs, last-bit differences) with
# per-cycle constants; these tests pin it to the reference on random scenes. Tolerances:
# 1e-9 m (rounding is ~1e-13 m here).

REFERENCE_TOLERANCE_M = 1e-9


def _random_state(rng) -> VehicleState:
    model = VehicleModel(PARAMS)
    state = model.reset(
        VehicleState(
            x_m=rng.uniform(-500.0, 500.0),
            y_m=rng.uniform(-500.0, 500.0),
            yaw_rad=rng.uniform(-math.pi, math.pi),
            vx_mps=rng.uniform(0.0, 25.0),
            steer_rad=rng.uniform(-0.3, 0.3),
        )
    )
    for _ in range(int(rng.integers(0, 4))):  # a command or two in the pipe, lags engaged
        state = model.step(rng.uniform([-0.6, -11.0], [0.6, 4.0]))
    return state


def _random_tracks(rng, ego: VehicleState, count: int) -> tuple[Track, ...]:
    tracks = []
    for k in range(count):
        speed = rng.choice([0.0, rng.uniform(0.0, 0.6), rng.uniform(0.0, 20.0)])
        heading = rng.uniform(-math.pi, math.pi)
        a = rng.normal(size=(4, 4)) * rng.uniform(0.05, 1.0)
        tracks.append(
            Track(
                f"t{k}",
                ego.x_m + rng.uniform(-60.0, 60.0),
                ego.y_m + rng.uniform(-60.0, 60.0),
                speed * math.cos(heading),
                speed * math.sin(heading),
                heading + rng.normal(scale=0.2),
                rng.uniform(3.5, 12.0),
                rng.uniform(1.6, 2.6),
                covariance=a @ a.T,
                existence=rng.uniform(0.2, 1.0),
                missed_frames=int(rng.integers(0, 3)),
            )
        )
    return tuple(tracks)


def _scenario_with_traffic(scenario: dict, rng, most: int) -> ShieldInput:
    """The scenario's input with up to ``most - 1`` random tracks added."""
    inp = _scenario_input(scenario)
    return ShieldInput(
        ego=inp.ego,
        friction=inp.friction,
        tracks=inp.tracks + _random_tracks(rng, inp.ego, int(rng.integers(0, most))),
        lane=inp.lane,
        stop_distance_m=inp.stop_distance_m,
        p_red=inp.p_red,
    )


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_the_ego_prediction_matches_the_reference(seed):
    rng = np.random.default_rng(seed)
    state = _random_state(rng)
    candidates = rng.uniform([-1.0, -12.0], [1.0, 5.0], size=(int(rng.integers(1, 9)), 2))
    backup = rng.uniform(2.0, 9.0)
    keep = None if rng.random() < 0.3 else float(rng.uniform(-0.3, 0.3))
    fast = predict_ego(state, PARAMS, CONFIG, candidates, 0.05, backup, keep)
    reference = ref.predict_ego(state, PARAMS, CONFIG, candidates, 0.05, backup, keep)
    for name, expected in reference.items():
        np.testing.assert_allclose(
            getattr(fast, name), expected, rtol=0, atol=REFERENCE_TOLERANCE_M, err_msg=name
        )
    d1, v1 = ref.travel(reference["speed"], reference["accel"], reference["dead_s"])
    expected = d1 + v1 * v1 / (2.0 * backup)
    np.testing.assert_allclose(fast.stopping_distance(backup), expected, atol=1e-9)


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_collision_and_lane_barriers_match_the_reference(seed):
    rng = np.random.default_rng(seed)
    state = _random_state(rng)
    candidates = rng.uniform([-1.0, -12.0], [1.0, 5.0], size=(4, 2))
    prediction = predict_ego(state, PARAMS, CONFIG, candidates, 0.05, 7.0)
    arrays = TrackArrays.from_tracks(_random_tracks(rng, state, int(rng.integers(1, 30))))
    multiplier = rng.uniform(CONFIG.margin_min, CONFIG.margin_max, len(arrays))
    agent_brake = rng.uniform(3.0, 9.0)
    np.testing.assert_allclose(
        collision_barriers(prediction, arrays, multiplier, PARAMS, CONFIG, agent_brake),
        ref.collision_barriers(prediction, arrays, multiplier, PARAMS, CONFIG, agent_brake),
        rtol=0,
        atol=REFERENCE_TOLERANCE_M,
    )
    lane = LaneGeometry.from_frenet(
        state,
        PARAMS,
        rng.uniform(-1.5, 1.5),
        rng.uniform(-0.2, 0.2),
        rng.uniform(1.4, 2.0),
        curvature_1pm=rng.uniform(-0.08, 0.08),
    )
    # The same arithmetic on the same footprint: equal to the last bit, so corners beyond
    # a polyline vertex (equally near to both of its segments) pick the same segment.
    assert np.array_equal(
        lane_barriers(prediction, lane, PARAMS, CONFIG),
        ref.lane_barriers(prediction, lane, PARAMS, CONFIG),
    )


@settings(max_examples=60, deadline=None)
@given(scenarios, proposals, st.integers(0, 2**32 - 1))
def test_a_shield_cycle_evaluates_the_reference_barriers(scenario, proposal, seed):
    """h(s) and h(f(s, a)) on a cycle's linearisation batch, against the reference."""
    rng = np.random.default_rng(seed)
    inp = _scenario_with_traffic(scenario, rng, 12)
    arrays = TrackArrays.from_tracks(inp.tracks)
    multiplier = FAST.margins.update(arrays, 0.0)
    cycle = _Cycle(FAST, inp, arrays, multiplier)
    candidates = candidates_for(np.array(proposal), cycle.full_brake)
    h_after = cycle._after(candidates)
    fast = np.vstack((cycle.h_now, h_after))

    reference = ref.predict_ego(
        inp.ego, PARAMS, CONFIG, candidates, 0.05, cycle.backup, cycle.keep_steer
    )
    prediction = EgoPrediction(backup_decel=cycle.backup, **reference)
    n = len(cycle.index)
    collision = ref.collision_barriers(
        prediction,
        arrays.subset(cycle.index),
        multiplier[cycle.index],
        PARAMS,
        CONFIG,
        cycle.agent_brake,
    )
    np.testing.assert_allclose(fast[:, :n], collision, rtol=0, atol=REFERENCE_TOLERANCE_M)
    signal = signal_barrier(
        prediction, inp.stop_distance_m, inp.p_red, inp.p_amber, CONFIG, cycle.limit
    )
    assert (signal is not None) == cycle.has_signal
    if signal is not None:
        np.testing.assert_allclose(fast[:, -1], signal, rtol=0, atol=REFERENCE_TOLERANCE_M)
    # A corner beyond a polyline vertex is equally near to both of its segments; which one
    # counts can change with the last bit of the footprint, and the two predictions differ
    # there (~1e-14 m). Where that happens the reference itself changes on the fast
    # footprint; everywhere else the lane barriers agree.
    lane = ref.lane_barriers(prediction, cycle.lane, PARAMS, CONFIG)
    fast_prediction = predict_ego(
        inp.ego, PARAMS, CONFIG, candidates, 0.05, cycle.backup, cycle.keep_steer
    )
    on_fast = ref.lane_barriers(fast_prediction, cycle.lane, PARAMS, CONFIG)
    if np.allclose(lane, on_fast, rtol=0, atol=REFERENCE_TOLERANCE_M):
        np.testing.assert_allclose(fast[:, n : n + 2], lane, rtol=0, atol=REFERENCE_TOLERANCE_M)


# -- forward invariance and the closed loop -----------------------------------------------
#
# The shield against the vehicle model it protects, stepped at 20 Hz on a fixed straight
# lane (half width 1.75 m along y = 0): whatever the proposal, the ego's corners stay
# within the lane edge plus the allowance (the barrier's own boundary), and it never
# touches a standing car.

LANE_HALF_WIDTH_M = 1.75
MODEL_TOLERANCE_M = 0.05
"""How far the vehicle model may go past the barrier's boundary: the shield predicts a
kinematic single-track model with first-order actuator lags, the plant has tyres."""
STRAIGHT_LANE = LaneGeometry(
    np.arange(-100.0, 3000.0, 2.0), np.zeros(1550), np.full(1549, LANE_HALF_WIDTH_M)
)


def _corners_lateral(state: VehicleState) -> np.ndarray:
    """Lateral positions (y) of the ego box's four corners."""
    length, width = PARAMS.length_m, PARAMS.width_m
    centre = PARAMS.cg_to_front_m + PARAMS.front_overhang_m - 0.5 * length
    along = centre + 0.5 * length * np.array([1.0, 1.0, -1.0, -1.0])
    across = 0.5 * width * np.array([1.0, -1.0, -1.0, 1.0])
    c, s = math.cos(state.yaw_rad), math.sin(state.yaw_rad)
    return state.y_m + s * along + c * across


def _closed_loop(state: VehicleState, proposal, seconds: float, tracks=()):
    """Drive the vehicle model under the shield; the states and the reports, per cycle."""
    shield = Shield(PARAMS)
    model = VehicleModel(PARAMS)
    state = model.reset(state)
    states, reports = [state], []
    for k in range(round(seconds / 0.05)):
        inp = ShieldInput(ego=state, lane=STRAIGHT_LANE, tracks=tuple(tracks), time_s=0.05 * k)
        action, report = shield.filter(proposal(state), inp)
        state = model.step(action)
        states.append(state)
        reports.append(report)
    return states, reports


def _edge_reach(states) -> float:
    """Farthest any corner came beyond the lane edge, over all states [m] (< 0: inside)."""
    return max(float(np.abs(_corners_lateral(s)).max()) for s in states) - LANE_HALF_WIDTH_M


def test_a_standstill_with_turned_wheels_does_not_start_off_the_road():
    """Standing 0.8 m left of the centre, the wheel at full lock to the left, full throttle."""
    lock = PARAMS.max_steer_rad
    start = VehicleState(y_m=0.8, steer_rad=lock)
    states, reports = _closed_loop(start, lambda s: (PARAMS.max_steer_rate_rad_s, 3.0), 20.0)
    assert _edge_reach(states) <= CONFIG.lane_allowance_m + MODEL_TOLERANCE_M
    assert any(r.status != ACCEPTED for r in reports)
    # With the wheel straightened it does drive off along the lane.
    straight = VehicleState(y_m=0.8, steer_rad=lock)
    states, _ = _closed_loop(straight, lambda s: (-8.0 * s.steer_rad, 2.0), 20.0)
    assert _edge_reach(states) <= CONFIG.lane_allowance_m + MODEL_TOLERANCE_M
    assert states[-1].x_m > 100.0


@pytest.mark.parametrize("speed", [5.0, 15.0, 30.0])
@pytest.mark.parametrize("side", [1.0, -1.0])
def test_full_rate_steering_towards_the_edge_never_leaves_the_lane(speed, side):
    rate = side * PARAMS.max_steer_rate_rad_s
    states, reports = _closed_loop(VehicleState(vx_mps=speed), lambda s: (rate, 0.0), 12.0)
    assert _edge_reach(states) <= CONFIG.lane_allowance_m + MODEL_TOLERANCE_M
    assert "lane_boundary" in {c for r in reports for c in r.causes}
    assert abs(states[-1].yaw_rad) < 0.5  # it was held along the lane, not stopped across it


@pytest.mark.parametrize("speed", [5.0, 15.0, 30.0])
def test_accelerating_into_a_standing_car_stops_short(speed):
    gap = 15.0 + 0.5 * speed + speed * speed / 12.0  # room to stop at 6 m/s^2, no more
    parked = _track("parked", gap + 4.5, 0.0)
    states, reports = _closed_loop(
        VehicleState(vx_mps=speed), lambda s: (0.0, PARAMS.max_accel_mps2), 25.0, (parked,)
    )
    front = PARAMS.cg_to_front_m + PARAMS.front_overhang_m
    clearance = min(parked.x_m - 2.25 - (s.x_m + front) for s in states)
    assert clearance > 0.0
    assert states[-1].vx_mps < 0.1
    assert max(s.vx_mps for s in states) > speed  # it did accelerate first
    assert "collision" in {c for r in reports for c in r.causes}


@settings(max_examples=150, deadline=None, derandomize=True)
@given(scenarios, st.one_of(proposals, st.tuples(st.floats(-5.0, 5.0), st.floats(-30.0, 30.0))),
       st.integers(0, 2**32 - 1))  # fmt: skip
def test_the_final_action_keeps_nonnegative_hard_barriers_nonnegative(scenario, proposal, seed):
    """Forward invariance of h >= 0 under the shield's own predictor and backup.

    On random states with traffic: where every collision and lane barrier is >= 0 now, the
    final action (projected, or the emergency command) keeps each >= 0 one cycle later
    (h(f(s, a)), down to the hand-over tolerance).
    """
    rng = np.random.default_rng(seed)
    inp = _scenario_with_traffic(scenario, rng, 12)
    FAST.reset()
    action, report = FAST.filter(proposal, inp)
    FAST.reset()
    arrays = TrackArrays.from_tracks(inp.tracks)
    cycle = _Cycle(FAST, inp, arrays, FAST.margins.update(arrays, inp.time_s))
    (h_after,) = cycle._after(np.array([action]))
    hard = len(cycle.track_ids) + 2
    if float(cycle.h_now[:hard].min()) >= 0.0:
        assert float(h_after[:hard].min()) >= -CONFIG.handover_tolerance_m, report


KNOWN_GAP = (
    "known forward-invariance gap (issue 23): at 22 m/s the emergency braking (-9.81 m/s^2) "
    "takes the collision barrier of a near-still track 26 m to the side from +2.35 m to -0.59 m "
    "in one cycle; -3 m/s^2 keeps it at +1.07 m (found by a random search of the test above)"
)


@pytest.mark.xfail(strict=True, reason=KNOWN_GAP)
def test_the_known_counterexample_of_forward_invariance():
    scenario = {
        "speed": 22.0, "steer": 0.0, "lateral": 0.0, "heading_error": 0.0, "leader_m": None,
        "leader_speed": 0.0, "stop_m": math.inf, "friction": 1.0,
    }  # fmt: skip
    test_the_final_action_keeps_nonnegative_hard_barriers_nonnegative.hypothesis.inner_test(
        scenario, (0.0, -7.0), 0
    )


# -- the compiled kernels against plain numpy ---------------------------------------------
#
# What the shield used to compute with numpy: the track arrays, margins and the prefilter
# (tests/reference/shield.py); the linearisation, the QP rows and the report's binding rows
# (numpy steps inline below).


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_the_lane_frame_kernel_matches_numpy(seed):
    """Lateral offset, heading error and curvature at random points near random lanes."""
    rng = np.random.default_rng(seed)
    state = _random_state(rng)
    lane = LaneGeometry.from_frenet(
        state, PARAMS, rng.uniform(-2.0, 2.0), rng.uniform(-0.5, 0.5), 1.6,
        curvature_1pm=rng.uniform(-0.1, 0.1),
    )  # fmt: skip
    x, y = state.x_m + rng.normal(scale=5.0), state.y_m + rng.normal(scale=5.0)
    yaw = rng.uniform(-4.0, 4.0)
    fast = kernels.lane_frame(lane.x, lane.y, x, y, yaw)
    np.testing.assert_allclose(fast, ref.lane_frame(lane.x, lane.y, x, y, yaw), atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_track_margin_and_prefilter_kernels_match_numpy(seed):
    rng = np.random.default_rng(seed)
    state = _random_state(rng)
    tracks = _random_tracks(rng, state, int(rng.integers(1, 40)))
    arrays = TrackArrays.from_tracks(tracks)
    for name, expected in ref.track_arrays(tracks).items():
        np.testing.assert_allclose(getattr(arrays, name), expected, rtol=1e-15, err_msg=name)
    assert arrays.missed.dtype.kind == "i"

    # Two margin updates: every track new, then some kept (moved, missed or jumped), some
    # dropped, some new.
    margins = MarginAdapter(CONFIG)
    multiplier = margins.update(arrays, 0.0)
    state0, _ = ref.margin_update(np.zeros((0, 8)), np.full(len(arrays), -1), arrays, 0.0, CONFIG)
    np.testing.assert_array_equal(margins._state, state0)
    keep = rng.random(len(tracks)) < 0.7
    later = tuple(
        Track(
            t.track_id if kept else f"new{k}",
            t.x_m + 0.1 * t.vx_mps + rng.choice([0.0, 0.0, 5.0]),
            t.y_m + 0.1 * t.vy_mps,
            t.vx_mps,
            t.vy_mps,
            t.yaw_rad,
            t.length_m,
            t.width_m,
            covariance=t.covariance,
            missed_frames=int(rng.integers(0, 2)),
        )
        for k, (t, kept) in enumerate(zip(tracks, keep, strict=True))
    )
    later_arrays = TrackArrays.from_tracks(later)
    previous = np.array([margins._index.get(t.track_id, -1) for t in later])
    old = margins._state.copy()
    old[:, 6] = rng.uniform(CONFIG.margin_min, CONFIG.margin_max, len(old))
    old[:, 7] = rng.integers(0, CONFIG.consistent_needed + 1, len(old))
    margins._state = old.copy()
    multiplier = margins.update(later_arrays, 0.1)
    expected_state, expected = ref.margin_update(old, previous, later_arrays, 0.1, CONFIG)
    np.testing.assert_array_equal(multiplier, expected)
    np.testing.assert_array_equal(margins._state, expected_state)

    speed_bound = state.vx_mps + PARAMS.max_accel_mps2 * (0.05 + CONFIG.delay_s)
    backup = rng.uniform(2.0, 9.0)
    np.testing.assert_array_equal(
        interacting(later_arrays, state, speed_bound, backup, multiplier, PARAMS, CONFIG, 0.05),
        ref.interacting(later_arrays, state, speed_bound, backup, multiplier, PARAMS, CONFIG, 0.05),
    )


@settings(max_examples=60, deadline=None)
@given(scenarios, proposals, st.integers(0, 2**32 - 1))
def test_the_compiled_linearisation_and_qp_rows_match_numpy(scenario, proposal, seed):
    """A cycle's fused linearisation, QP rows and binding rows against the numpy steps."""
    rng = np.random.default_rng(seed)
    inp = _scenario_with_traffic(scenario, rng, 30)
    arrays = TrackArrays.from_tracks(inp.tracks)
    multiplier = FAST.margins.update(arrays, 0.0)
    cycle = _Cycle(FAST, inp, arrays, multiplier)
    reference = _Cycle(FAST, inp, arrays, multiplier)
    # The cycle's fused prefilter and tube rows against the separate public steps.
    speed_bound = max(inp.ego.vx_mps, 0.0) + PARAMS.max_accel_mps2 * (0.05 + CONFIG.delay_s)
    index = interacting(
        arrays, inp.ego, speed_bound, cycle.backup, multiplier, PARAMS, CONFIG, 0.05
    )
    np.testing.assert_array_equal(cycle.index, index)
    origin = (inp.ego.x_m, inp.ego.y_m)
    tubes = TubeSet(arrays, multiplier, PARAMS, CONFIG, cycle.agent_brake, origin, index)
    np.testing.assert_array_equal(cycle.tubes.tubes, tubes.tubes)
    point = np.array(proposal)
    also = rng.uniform([-0.6, -11.0], [0.6, 4.0], size=(int(rng.integers(0, 2)), 2))
    for _ in range(2):  # the first call adds h(s), the second reuses it
        rows, h_also = cycle.linearise(point, also=also)
        candidates = np.concatenate((also, candidates_for(point, cycle.full_brake)))
        h = reference._after(candidates)
        expected = linearise_rows(
            reference.h_now,
            h[len(also) :],
            point,
            CONFIG.alpha_h,
            cycle.full_brake,
            CONFIG.barrier_cap_m,
            cycle.standing,
        )
        np.testing.assert_array_equal(cycle.h_now, reference.h_now)
        np.testing.assert_array_equal(h_also, h[: len(also)])
        np.testing.assert_allclose(rows.gradient, expected.gradient, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(rows.rhs, expected.rhs, rtol=1e-12, atol=1e-9)
        np.testing.assert_array_equal(rows.violation, expected.violation)
        point = point + rng.normal(scale=[0.1, 1.0])

    # QP rows: the most violated collision rows (stable order), then lane and signal.
    qp = cycle.qp_rows(rows)
    n = len(cycle.track_ids)
    order = np.argsort(-rows.violation[:n], kind="stable")[: CONFIG.max_collision_rows]
    keys = np.concatenate((order, np.arange(n, cycle.count)))
    slots = list(range(len(order)))
    slots += [CONFIG.max_collision_rows, CONFIG.max_collision_rows + 1] if cycle.has_lane else []
    slots += [CONFIG.max_collision_rows + 2] if cycle.has_signal else []
    gradient, rhs = padded(np.zeros((0, 2)), np.zeros(0), CONFIG.rows)
    gradient[slots], rhs[slots] = rows.gradient[keys], rows.rhs[keys]
    np.testing.assert_array_equal(qp.keys, keys)
    np.testing.assert_array_equal(qp.slots, slots)
    np.testing.assert_array_equal(qp.gradient, gradient)
    np.testing.assert_array_equal(qp.rhs, rhs)

    # The SQP check and the binding rows of the report, on a made-up solution.
    slack_qp = np.where(rng.random(CONFIG.rows) < 0.3, rng.uniform(0.0, 0.1, CONFIG.rows), 0.0)
    slack = np.zeros(cycle.count)
    slack[qp.keys] = slack_qp[qp.slots]
    assert kernels.excess_violation(rows.violation, slack_qp, qp.keys, qp.slots) == pytest.approx(
        float(np.max(rows.violation - slack, initial=0.0)), abs=0.0
    )
    action = rng.uniform([-0.6, -9.0], [0.6, 4.0])
    violated = rows.violation > 1e-9
    # Rows within the tolerance of equality: shift the rhs of some rows onto the solution.
    rhs_qp = qp.rhs.copy()
    exact = rng.random(CONFIG.rows) < 0.3
    rhs_qp[exact] = (qp.gradient @ action + slack_qp)[exact]
    residual = qp.gradient @ action + slack_qp - rhs_qp
    binding = (np.abs(residual[qp.slots]) <= 1e-5) | (slack_qp[qp.slots] > 1e-5)
    expected = sorted(set(qp.keys[binding].tolist()) | set(np.flatnonzero(violated).tolist()))
    out = np.empty(cycle.count, dtype=np.int64)
    count = kernels.binding_barriers(
        qp.gradient, rhs_qp, slack_qp, *action.tolist(), qp.keys, qp.slots, violated, 1e-5, out
    )
    assert out[:count].tolist() == expected
    summary = cycle.summary()
    if n:
        assert summary["min_collision_m"] == float(cycle.h_now[:n].min())
    if cycle.has_lane:
        assert summary["min_lane_m"] == float(cycle.h_now[n : n + 2].min())


def test_the_cvxpy_projection_matches_a_plain_cvxpy_solve():
    """The lower-level cvxpy path against Problem.solve of the same DPP problem.

    Both are Clarabel on cvxpy's canonical form; the plain solve builds a new solver from
    cvxpy's data each time (its sparsity pattern can drop entries that are zero at these
    values), so the two agree to the solver's tolerance, not to the last bit.
    """
    rng = np.random.default_rng(7)
    lower, upper = np.array([-0.6, -9.81]), np.array([0.6, 4.0])
    for count in range(CONFIG.rows + 1):
        g, r = padded(rng.normal(size=(count, 2)), rng.normal(scale=2.0, size=count), CONFIG.rows)
        proposal = rng.uniform(lower, upper)
        result = CVXPY.solve(proposal, g, r, lower, upper)
        CVXPY.problem.solve(solver=cp.CLARABEL)  # the parameter still holds this data
        assert result.ok and CVXPY.problem.status == cp.OPTIMAL
        np.testing.assert_allclose(result.action, CVXPY.action.value, atol=1e-4)
        np.testing.assert_allclose(result.slack, np.maximum(CVXPY.slack.value, 0.0), atol=1e-4)


def test_fast_active_constraints_equal_the_dataclass():
    fast = _constraint("collision:a", "collision", 1.5, -0.25)
    assert fast == ActiveConstraint("collision:a", "collision", 1.5, -0.25)
    assert hash(fast) == hash(ActiveConstraint("collision:a", "collision", 1.5, -0.25))
    with pytest.raises(dataclasses.FrozenInstanceError):
        fast.name = "other"


def test_kernel_packs_are_built_by_name():
    """Each scalar pack holds its field list's values, by name, one entry per field."""
    from arcrl_sumo.shield.barriers import interaction_setup
    from arcrl_sumo.shield.tubes import ego_constants, tube_constants

    def named(fields, packed):
        assert packed.shape == (len(fields),)
        return dict(zip(fields, packed.tolist(), strict=True))

    ego = named(kernels.EGO_FIELDS, ego_constants(PARAMS, CONFIG, 7.0, 0.002))
    assert ego["wheelbase"] == PARAMS.wheelbase_m and ego["understeer"] == 0.002
    assert ego["lag_fast"] == 1.5 * PARAMS.brake_time_constant_s and ego["b"] == 7.0
    assert ego["horizon"] == CONFIG.horizon_s
    inp = _input(speed=9.0, tracks=(_track("lead", 25.0, 0.5, 3.0),), stop_m=30.0, p_red=1.0)
    setup = named(
        kernels.SETUP_FIELDS,
        interaction_setup(inp.ego, 12.0, 7.0, PARAMS, CONFIG, 0.05, tubes=(1.0, 2.0, 5.5)),
    )
    assert (setup["ego_x"], setup["ego_yaw"]) == (inp.ego.x_m, inp.ego.yaw_rad)
    assert (setup["origin_x"], setup["origin_y"], setup["agent_brake"]) == (1.0, 2.0, 5.5)
    assert setup["min_existence"] == CONFIG.min_existence
    assert setup["velocity_sigma_cap"] == CONFIG.velocity_sigma_cap_mps
    consts = named(kernels.TUBE_CONST_FIELDS, tube_constants(CONFIG, 5.5))
    assert consts["agent_brake"] == 5.5 and consts["lateral_cap"] == CONFIG.agent_lateral_cap_m
    margins = MarginAdapter(CONFIG)
    assert named(kernels.RULE_FIELDS, margins._rule) == {
        name: float(getattr(CONFIG, name)) for name in kernels.RULE_FIELDS
    }
    arrays = TrackArrays.from_tracks(inp.tracks)
    for k, name in enumerate(kernels.TRACK_FIELDS):
        assert arrays.matrix()[k].tolist() == getattr(arrays, name).tolist(), name
    multiplier = margins.update(arrays, 0.0)
    column = kernels.MARGIN_STATE_FIELDS.index("multiplier")
    assert margins._state[:, column].tolist() == multiplier.tolist()
    cycle = _Cycle(FAST, inp, arrays, FAST.margins.update(arrays, 0.0))
    scalars = named(kernels.SCALARS, cycle._scalars)
    assert scalars["shift"] == -CONFIG.collision_margin_m and scalars["alpha_h"] == CONFIG.alpha_h
    assert scalars["full_brake"] == cycle.full_brake
    assert scalars["signal_column"] == (cycle.count - 1 if cycle.has_signal else -1)


def test_no_kernel_compiles_after_the_shield_is_built():
    """Shield.__init__ warms every kernel with the argument types a cycle uses."""
    dispatchers = [f for f in vars(kernels).values() if hasattr(f, "signatures")]
    shield = Shield(PARAMS, ShieldConfig(budget_s=1.0), backend="cvxpy")
    before = {f.__name__: len(f.signatures) for f in dispatchers}
    inputs = [
        _input(speed=12.0, tracks=(_track("lead", 25.0, 0.0),), stop_m=30.0, p_red=1.0),
        _input(speed=0.0),
        ShieldInput(ego=_input().ego),  # no lane, no tracks
        _input(speed=8.0, tracks=_random_tracks(np.random.default_rng(1), _input().ego, 30)),
    ]
    for inp in inputs:
        for proposal in ((0.0, 4.0), (0.3, -2.0), (0.0, 0.5), (math.nan, 0.0)):
            shield.filter(proposal, inp)
        shield.reset()
    assert {f.__name__: len(f.signatures) for f in dispatchers} == before


# -- real SUMO ----------------------------------------------------------------------------


STRAIGHT = (library_net("intersections", "x4_priority_2x1"), ("C_L2_C", "C_C_L0"))


def _drive(env, controller, steps, before_step=None):
    obs, info = env.reset(seed=0)
    controller.reset(info["episode"])
    statuses = []
    for _ in range(steps):
        if before_step is not None:
            before_step(env)
        obs, _, terminated, truncated, info = env.step(controller.act(obs, info["context"]))
        statuses.append(controller.report.status)
        if terminated or truncated:
            break
    return info, statuses


def test_full_throttle_towards_a_stopped_car_is_braked_in_time():
    """Both lanes of the road blocked: no way round the car."""
    net, edges = STRAIGHT
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, edges, start_offset_m=20.0, start_speed_mps=8.0)
        )
    )
    controller = ShieldedController(make("constant", accel_mps2=4.0))
    try:
        obs, info = env.reset(seed=0)
        api = env.sim.api
        park_car(api, 90.0)
        park_car(api, 90.0, "parked_left", lane=1)
        controller.reset(info["episode"])
        top_speed = 0.0
        for _ in range(300):
            obs, _, terminated, _, info = env.step(controller.act(obs, info["context"]))
            top_speed = max(top_speed, info["world"].ego.vx_mps)
            assert not terminated, info["metrics"].as_dict()
        gap = api.vehicle.getLanePosition("parked") - 4.5 - api.vehicle.getLanePosition(EGO_ID)
        speed = info["world"].ego.vx_mps
    finally:
        env.close()
    assert info["metrics"].collisions == 0
    assert top_speed > 15.0  # it did drive at full throttle first
    assert speed < 0.1 and 0.5 < gap < 15.0  # then stopped behind the car
    assert "collision" in controller.diagnostics()["shield_causes"]


def test_driving_at_a_red_light_stops_before_the_line():
    net = library_net("intersections", "x4_signal_fixed_1x1")
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, ("C_L2_C", "C_C_L0"), start_offset_m=120.0, start_speed_mps=10.0)
        )
    )

    def red(env):
        api = env.sim.api
        tls = api.trafficlight.getIDList()[0]
        api.trafficlight.setRedYellowGreenState(
            tls, "r" * len(api.trafficlight.getRedYellowGreenState(tls))
        )

    try:
        info, statuses = _drive(env, ShieldedController(make("constant", accel_mps2=4.0)), 400, red)
    finally:
        env.close()
    world = info["world"]
    assert info["metrics"].signal_violations == 0 and not info["events"].red_light
    assert world.ego.vx_mps < 0.1 and 0.0 < world.signal.distance_m < 5.0
    assert PROJECTED in statuses


def test_a_lane_departure_command_is_corrected():
    net, edges = STRAIGHT
    env = DriveEnv(
        episode_source=fixed_source(
            quiet_setup(net, edges, start_offset_m=40.0, start_speed_mps=8.0)
        )
    )
    controller = ShieldedController(make("constant", steer_rate_rps=0.3))
    try:
        info, statuses = _drive(env, controller, 300)  # 15 s
    finally:
        env.close()
    assert len(statuses) == 300 and info["metrics"].road_departures == 0
    assert abs(info["world"].projection.lateral_m) < 1.5  # still in its lane
    assert info["world"].ego.vx_mps > 5.0  # kept driving, steered back
    assert "lane_boundary" in controller.diagnostics()["shield_causes"]


def _count_incidents(controller: Controller, seeds, steps: int = 600) -> int:
    env = DriveEnv(family="nominal-urban", network="x4_signal_fixed_1x1", split="eval")
    incidents = 0
    try:
        for seed in seeds:
            obs, info = env.reset(seed=seed)
            controller.reset(info["episode"])
            for _ in range(steps):
                obs, _, terminated, truncated, info = env.step(controller.act(obs, info["context"]))
                if terminated or truncated:
                    break
            incidents += info["metrics"].collisions + info["metrics"].road_departures
    finally:
        env.close()
    return incidents


def test_random_driving_with_the_shield_has_fewer_collisions_and_departures():
    seeds = range(3)
    without = _count_incidents(make("random", seed=0), seeds)
    shielded = ShieldedController(make("random", seed=0))
    with_shield = _count_incidents(shielded, seeds)
    counts = shielded.counts  # the last episode's: every intervention names its causes
    named = sum(n for key, n in counts.items() if key.startswith("projected:"))
    assert counts["projected"] <= named <= len(CAUSES) * counts["projected"], counts
    reasons = sum(n for key, n in counts.items() if key.startswith("reason:"))
    assert reasons == counts["replaced"] and counts["projected"] > 0, counts
    print(f"random controller, collisions + departures over {len(seeds)} episodes: "
          f"{without} without the shield, {with_shield} with it")  # fmt: skip
    assert with_shield < without


def test_shielded_controller_is_registered_and_reports():
    controller = make("shielded", inner="constant")
    assert isinstance(controller, ShieldedController) and controller.name == "shielded"
    net, edges = STRAIGHT
    episode = fixed_source(quiet_setup(net, edges, friction=0.6))("eval", 0)
    controller.reset(episode)
    assert controller.diagnostics() == {}
    assert controller.friction.bound == 0.6  # the friction announced with the episode
