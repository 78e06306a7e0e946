"""The shield's friction bound: estimated from the ego's own measurements, never read from
the true friction of a shifted road (``arcrl_sumo/shield/friction.py``)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import fixed_source, library_net, park_car, quiet_setup

from arcrl_sumo.contract import StepContext
from arcrl_sumo.control.base import Controller
from arcrl_sumo.control.shielded import ShieldedController
from arcrl_sumo.env import DriveEnv
from arcrl_sumo.shield import FrictionEstimator
from arcrl_sumo.shield.friction import EVENT_STEPS
from arcrl_sumo.vehicle import VehicleAction, VehicleModel, VehicleParams, VehicleState

DT = 0.05


def _brake(mu: float, accel: float, speed: float = 20.0, start: float = 1.0):
    """Brake the vehicle model at ``accel`` on ``mu``: (bounds, ABS flags) per cycle."""
    model = VehicleModel(VehicleParams())
    model.reset(VehicleState(vx_mps=speed))
    estimator = FrictionEstimator()
    estimator.reset(start)
    bounds, abs_steps = [], []
    for _ in range(400):
        state = model.step(VehicleAction(0.0, accel), dt=DT, mu=mu, grade=0.0)
        bounds.append(estimator.update(state, 0.0))
        abs_steps.append(state.abs_active)
        if state.vx_mps < 0.5:
            break
    return np.array(bounds), np.array(abs_steps)


@pytest.mark.parametrize("mu", [0.38, 0.5, 0.6, 0.82])
def test_braking_at_the_limit_on_a_slippery_road_lowers_the_bound_to_the_road(mu):
    bounds, abs_steps = _brake(mu, -11.0)
    first = int(np.argmax(abs_steps))
    assert abs_steps.any() and bounds[first - 1] == 1.0  # nothing known before the event
    # The bound is the road's friction within 7 % (never above it), EVENT_STEPS cycles in.
    assert 0.93 * mu <= bounds[first + EVENT_STEPS - 1] <= mu
    assert 0.93 * mu <= bounds[-1] <= mu


def test_partial_braking_just_past_the_limit_reads_low_not_high():
    bounds, abs_steps = _brake(0.38, -4.0)  # 4 m/s^2 asked, 3.7 available
    assert abs_steps.any()
    assert 0.33 < bounds[-1] <= 0.38  # conservative: at most the true friction


def test_a_dry_road_leaves_the_bound_at_its_start_value():
    bounds, abs_steps = _brake(1.0, -11.0)  # a full ABS stop on mu 1.0
    assert abs_steps.sum() > 10
    assert (bounds == 1.0).all()


def test_the_bound_rises_with_what_the_road_delivers_never_past_the_start():
    estimator = FrictionEstimator()
    estimator.reset(0.9)
    estimator.bound = 0.4  # after an event on a wet patch
    # 5 m/s^2 delivered without ABS (at rest: no drag, no rolling resistance): the road
    # holds at least 0.51 now.
    assert estimator.update(VehicleState(ax_mps2=-5.0), 0.0) == pytest.approx(5.0 / 9.81)
    assert estimator.update(VehicleState(ax_mps2=-9.5), 0.0) == 0.9
    with pytest.raises(ValueError, match="start friction"):
        estimator.reset(0.0)


# -- real SUMO: a shielded run across a live friction shift ----------------------------


class _Script(Controller):
    """Speed up, one firm braking after the shift, then full throttle at a parked car."""

    def reset(self, episode) -> None:
        self.step = 0

    def act(self, observation, context: StepContext | None):
        self.step += 1
        if self.step <= 40:
            return np.array([0.0, 2.0])
        if self.step <= 60:
            return np.array([0.0, -6.0])
        return np.array([0.0, 4.0])


def test_a_shielded_run_across_a_friction_shift_tightens_and_stops_short_of_a_parked_car():
    net = library_net("intersections", "x4_priority_2x1")
    setup = quiet_setup(
        net,
        ("C_L2_C", "C_C_L0"),
        start_offset_m=20.0,
        start_speed_mps=8.0,
        shift_at_step=10,
        shift_friction=0.38,
    )
    env = DriveEnv(episode_source=fixed_source(setup), perception="truth")
    controller = ShieldedController(_Script())
    bounds, frictions, abs_steps = [], [], []
    try:
        obs, info = env.reset(seed=0)
        api = env.sim.api
        park_car(api, 170.0)
        park_car(api, 170.0, "parked_left", lane=1)  # both lanes: no way round it
        controller.reset(info["episode"])
        for _ in range(500):
            obs, _, terminated, truncated, info = env.step(controller.act(obs, info["context"]))
            world = info["world"]
            bounds.append(controller.diagnostics()["shield_friction"])
            frictions.append(world.friction)
            abs_steps.append(world.ego.abs_active)
            assert not terminated and not truncated, info["metrics"].as_dict()
        gap = api.vehicle.getLanePosition("parked") - 4.5 - api.vehicle.getLanePosition("ego")
        speed = world.ego.vx_mps
    finally:
        env.close()
    bounds, frictions, abs_steps = np.array(bounds), np.array(frictions), np.array(abs_steps)
    shifted = int(np.argmax(frictions < 1.0))
    assert frictions[shifted] == 0.38 and shifted == 9  # the shift at step 10 (index 9)
    # Unannounced: the shield plans with 1.0 until the first braking at the road's limit
    # (bounds[k] is what cycle k planned with, from the state after cycle k - 1) ...
    first_abs = int(np.argmax(abs_steps))
    assert first_abs > shifted and (bounds[: first_abs + 1] == 1.0).all()
    # ... and with the road's friction (within 7 %, never above it) EVENT_STEPS cycles
    # after the first cycle with ABS: 0.1 s.
    tightened = int(np.argmax(bounds < 0.5))
    assert tightened - first_abs == EVENT_STEPS
    assert 0.38 * 0.93 <= bounds[tightened] <= 0.38
    # Later events, with the shield's braking held at the bound, may read lower (one axle
    # at its peak): never above the road, not far below it.
    assert (bounds[tightened:] >= 0.38 * 0.85).all() and (bounds[tightened:] <= 0.38).all()
    # Full throttle at the parked car afterwards: braked in time on the slippery road.
    assert info["metrics"].collisions == 0
    assert speed < 0.1 and 0.0 < gap < 15.0
