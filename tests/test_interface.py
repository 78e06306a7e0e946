"""The action interfaces and the observation-only base driver, on real SUMO episodes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from arcrl_sumo import contract
from arcrl_sumo.control.base import Controller, make
from arcrl_sumo.control.interface import ActionInterface, ComposedController
from arcrl_sumo.vehicle import VehicleParams

NETWORK = "x4_signal_fixed_1x1"


class _Constant(Controller):
    """A policy that proposes the same action every cycle."""

    def __init__(self, action) -> None:
        self.action = np.asarray(action, dtype=np.float32)

    def act(self, observation, context):
        return self.action


class _NoWorld:
    """A step context whose every attribute access fails: proof that nothing reads it."""

    def __getattr__(self, name):
        raise AssertionError(f"the base driver read context.{name}")


def _env():
    from arcrl_sumo.env import DriveEnv

    return DriveEnv(family="nominal-urban", network=NETWORK, split="eval")


def test_the_interfaces_define_the_policy_box():
    raw = ActionInterface()
    low, high = raw.policy_bounds()
    np.testing.assert_array_equal(
        np.stack([low, high]), np.asarray(contract.action_bounds(VehicleParams()), np.float32)
    )
    residual = ActionInterface(kind="residual", steer_rate_radps=0.2, accel_mps2=1.5)
    low, high = residual.policy_bounds()
    np.testing.assert_allclose(low, [-0.2, -1.5])
    np.testing.assert_allclose(high, [0.2, 1.5])
    # A symmetric box: the affine map's unit 0 is no correction.
    assert ActionInterface.from_dict(residual.as_dict()) == residual
    assert ActionInterface.from_dict(None) == raw  # checkpoints from before interfaces
    with pytest.raises(ValueError, match=r"action\.kind"):
        ActionInterface(kind="torque")
    with pytest.raises(ValueError, match=r"action\.accel_mps2"):
        ActionInterface(kind="residual", accel_mps2=-1.0)


class _Counting(Controller):
    """A policy whose k-th action is (0.01 k, 0.1 k): tells which call an action came from."""

    def __init__(self) -> None:
        self.calls = 0

    def act(self, observation, context):
        self.calls += 1
        return np.array([0.01 * self.calls, 0.1 * self.calls], dtype=np.float32)


def test_a_slower_policy_holds_its_action_and_a_raw_command_is_filtered():
    observation = np.zeros(contract.OBSERVATION_SIZE, np.float32)
    # 10 Hz over the 20 Hz plant: asked every other cycle, its action held in between.
    held = ComposedController(_Counting(), ActionInterface(policy_hz=10.0))
    executed, decisions = [], []
    held.reset(None)
    for _ in range(6):
        executed.append(held.act(observation, None))
        decisions.append(held.decision)
    assert held.policy.calls == 3
    assert decisions == [True, False] * 3
    for k in range(3):
        expected = np.array([0.01 * (k + 1), 0.1 * (k + 1)], np.float32)
        np.testing.assert_array_equal(executed[2 * k], expected)
        np.testing.assert_array_equal(executed[2 * k + 1], expected)
    held.reset(None)  # a new episode starts with a decision
    held.act(observation, None)
    assert held.decision and held.policy.calls == 4

    # A raw command through the filter: a step to a constant command reaches the plant as
    # c (1 - (1 - g)^n), g = 1 - exp(-dt / tau); a zero command stays zero acceleration.
    tau, command = 0.3, np.array([0.2, 2.0])
    gain = 1.0 - math.exp(-contract.CONTROL_PERIOD_S / tau)
    filtered = ComposedController(
        _Constant(command), ActionInterface(time_constant_s=tau, policy_hz=20.0)
    )
    filtered.reset(None)
    for n in range(1, 40):
        np.testing.assert_allclose(
            filtered.act(observation, None), command * (1.0 - (1.0 - gain) ** n), rtol=1e-5
        )
        assert filtered.decision
    still = ComposedController(_Constant([0.0, 0.0]), ActionInterface(time_constant_s=tau))
    still.reset(None)
    assert not np.any(still.act(observation, None))

    assert ActionInterface().filter_s == 0.0 and not ActionInterface().composes
    assert ActionInterface(kind="residual").filter_s == 0.15
    assert ActionInterface(policy_hz=10.0).composes
    assert ActionInterface(policy_hz=5.0).hold_steps == 4
    with pytest.raises(ValueError, match=r"action\.policy_hz: 7 does not divide"):
        ActionInterface(policy_hz=7.0)
    # A raw record from before policy_hz stored the residual's filter it never applied.
    old = {"kind": "raw", "steer_rate_radps": 0.15, "accel_mps2": 2.0,
           "time_constant_s": 0.15, "steer_jerk_mps3": None}  # fmt: skip
    assert ActionInterface.from_dict(old).filter_s == 0.0
    assert ActionInterface.from_dict({**old, "kind": "residual"}).filter_s == 0.15


def test_the_base_driver_completes_a_route_from_the_observation_alone():
    from arcrl_sumo.experiment.episode import start, step

    env = _env()
    base = make("base")
    totals = dict.fromkeys(contract.COST_CHANNELS, 0.0)
    try:
        observation, info = start(env, base, 1)
        while True:
            # Every cycle the base is handed a context it cannot read.
            record = step(env, base, observation, {**info, "context": _NoWorld()})
            for name in totals:
                totals[name] += record.info["costs"][name]
            if record.done:
                break
            observation, info = record.next_observation, record.info
    finally:
        env.close()
    metrics = record.info["metrics"]
    assert metrics.outcome == "completed", metrics.as_dict()
    assert metrics.signal_violations == 0 and metrics.collisions == 0
    # The episode's row carries each cost channel summed over its steps.
    assert metrics.costs == pytest.approx(totals) and set(metrics.costs) == set(totals)


def test_a_zero_residual_drives_exactly_like_the_base_and_a_constant_one_is_filtered():
    from arcrl_sumo.experiment.episode import run_episode, start, step

    interface = ActionInterface(kind="residual", time_constant_s=0.2)
    env = _env()
    try:
        base = run_episode(env, make("base"), 0)
        zero = run_episode(env, ComposedController(_Constant([0.0, 0.0]), interface), 0)
        assert zero.steps == base.steps
        assert zero.metrics.as_dict() == base.metrics.as_dict()

        # A constant correction reaches the executed action through the first-order filter:
        # after n cycles, r (1 - (1 - g)^n) with g = 1 - exp(-dt / tau).
        residual = np.array([0.05, -0.5])
        composed = ComposedController(_Constant(residual), interface)
        observation, info = start(env, composed, 2)
        gain = 1.0 - math.exp(-contract.CONTROL_PERIOD_S / 0.2)
        low, high = contract.action_bounds(VehicleParams())
        for n in range(1, 30):
            record = step(env, composed, observation, info)
            expected = residual * (1.0 - (1.0 - gain) ** n)
            np.testing.assert_allclose(composed.residual, expected, rtol=1e-6)
            np.testing.assert_allclose(
                record.action,
                np.clip(composed.base_action + expected, low, high).astype(np.float32),
                atol=1e-6,
            )
            np.testing.assert_array_equal(composed.policy_action, residual.astype(np.float32))
            observation, info = record.next_observation, record.info
    finally:
        env.close()


def test_residual_rollouts_store_the_policy_action_and_keep_the_car_on_the_road():
    # Uniform exploration over the whole residual box (the warm-up's policy) on top of the
    # base: the stored actions are the corrections, and the car stays on the road and
    # completes routes (raw steering-rate noise leaves the road within seconds). Creeping
    # over a red stop line under +-2 m/s^2 noise does happen: that is what learning is for.
    from arcrl_sumo.experiment.policies import RandomPolicy
    from arcrl_sumo.experiment.rollout import EnvSpec, flatten, make_pool

    interface = ActionInterface(kind="residual")
    low, high = interface.policy_bounds()
    spec = EnvSpec(families={"nominal-urban": 1.0}, networks=(NETWORK,), action=interface)
    pool = make_pool(spec, 1, seed=0)
    try:
        transitions, episodes = flatten(pool.collect(RandomPolicy(low, high, seed=1), 3000))
    finally:
        pool.close()
    actions = np.stack([t.action for t in transitions])
    assert np.all(actions >= low) and np.all(actions <= high)
    assert actions.std(axis=0) == pytest.approx((high - low) / math.sqrt(12.0), rel=0.1)
    assert episodes, "no episode ended in 3,000 steps"
    assert any(e["outcome"] == "completed" for e in episodes), episodes
    assert all(e["road_departures"] == 0 and e["collisions"] == 0 for e in episodes), episodes
    assert sum(t.costs["road_departure"] for t in transitions) == 0


def test_dart_demonstrations_execute_noise_and_label_the_clean_correction():
    from arcrl_sumo.experiment.episode import start, step
    from arcrl_sumo.experiment.policies import Demonstrator

    interface = ActionInterface(kind="residual")
    noise = np.array([0.1, 0.5])
    teacher = Demonstrator(interface, noise, seed=4)
    teacher.bind(0)
    expert, base = make("expert"), make("base")
    r_low, r_high = interface.policy_bounds()
    low, high = np.asarray(contract.action_bounds(VehicleParams()))
    env = _env()
    executed_minus_clean, clipped_labels = [], 0
    try:
        observation, info = start(env, teacher, 5)
        expert.reset(info["episode"])
        base.reset(info["episode"])
        for _ in range(400):
            # The same expert and base, run beside the teacher on the same cycle.
            clean = expert.act(observation, info["context"])
            correction = clean - base.act(observation, None)
            record = step(env, teacher, observation, info)
            label = np.clip(correction, r_low, r_high)
            np.testing.assert_allclose(teacher.policy_action, label, atol=1e-6)
            clipped_labels += int(np.any(label != correction))
            inside = np.all((record.action > low + 1e-3) & (record.action < high - 1e-3))
            if inside:
                executed_minus_clean.append(record.action - clean)
            if record.done:
                break
            observation, info = record.next_observation, record.info
    finally:
        env.close()
    # The executed action is the clean one plus N(0, noise^2) (seeded Monte Carlo, 400 draws:
    # the sample std is within 15% of sigma with overwhelming probability).
    deviations = np.array(executed_minus_clean)
    assert len(deviations) > 300
    np.testing.assert_allclose(deviations.std(axis=0), noise, rtol=0.15)
    assert np.all(np.abs(deviations.mean(axis=0)) < 4.0 * noise / math.sqrt(len(deviations)))
    assert clipped_labels < len(deviations)  # most corrections fit the residual box


def test_the_steering_correction_keeps_its_lateral_jerk_at_speed():
    # j = v^2 rate / L: with steer_jerk_mps3 the executed steering correction is scaled by
    # min(1, j L / (v^2 rate_max)); the acceleration correction is not.
    from arcrl_sumo.experiment.episode import start, step

    params = VehicleParams()
    interface = ActionInterface(
        kind="residual", steer_rate_radps=0.15, time_constant_s=0.0, steer_jerk_mps3=2.0
    )
    composed = ComposedController(_Constant([0.15, 0.5]), interface)
    env = _env()
    scales = []
    try:
        observation, info = start(env, composed, 2)
        for _ in range(60):
            speed = float(observation[contract.OBSERVATION_LAYOUT["ego"].start])
            record = step(env, composed, observation, info)
            scale = min(1.0, 2.0 * params.wheelbase_m / max(speed**2, 1e-6) / 0.15)
            assert composed.correction == pytest.approx([0.15 * scale, 0.5])
            lateral_jerk = speed**2 * composed.correction[0] / params.wheelbase_m
            assert lateral_jerk <= 2.0 * (1.0 + 1e-6)
            scales.append(scale)
            observation, info = record.next_observation, record.info
    finally:
        env.close()
    assert min(scales) < 0.5  # the route's speeds are above v_ref = 6.1 m/s
