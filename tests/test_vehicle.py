"""Ego dynamics against known answers: linear single-track theory, mu g, braking, lags."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arcrl_sumo.vehicle import GRAVITY, VehicleAction, VehicleModel, VehicleParams, VehicleState
from arcrl_sumo.vehicle.model import resistance_force

PARAMS = VehicleParams()
DT = 0.05


def _settle(model: VehicleModel, action, seconds: float, **kw) -> VehicleState:
    state = model.state
    for _ in range(round(seconds / DT)):
        state = model.step(action, DT, **kw)
    return state


@pytest.mark.parametrize(("speed", "steer"), [(10.0, 0.02), (20.0, 0.01), (30.0, 0.004)])
def test_small_slip_cornering_matches_linear_single_track_theory(speed, steer):
    model = VehicleModel(PARAMS)
    model.reset(VehicleState(vx_mps=speed, steer_rad=steer))
    state = _settle(model, (0.0, 0.0), 20.0)
    length, gradient = PARAMS.wheelbase_m, PARAMS.understeer_gradient()
    v = state.vx_mps
    # Steady-state yaw-rate gain: r / delta = v / (L + K v^2)
    assert state.yaw_rate_rps == pytest.approx(v * steer / (length + gradient * v * v), rel=0.02)
    # Understeer gradient from the steady state: K = (delta - L r / v) / a_y, a_y = v r
    lateral = v * state.yaw_rate_rps
    measured = (steer - length * state.yaw_rate_rps / v) / lateral
    assert measured == pytest.approx(gradient, rel=0.05)


def test_understeer_gradient_formula_of_the_parameter_set():
    c_front, c_rear = PARAMS.cornering_stiffness()
    m, lf, lr = PARAMS.mass_kg, PARAMS.cg_to_front_m, PARAMS.cg_to_rear_m
    length = lf + lr
    tyre_only = m / length * (lr / c_front - lf / c_rear)
    no_compliance = replace(PARAMS, steer_compliance_rad_per_n=0.0)
    assert no_compliance.understeer_gradient() == pytest.approx(tyre_only)
    assert PARAMS.understeer_gradient() > tyre_only > 0.0  # understeering car


@pytest.mark.parametrize("mu", [0.4, 0.8, 1.0])
def test_maximum_steady_lateral_acceleration_is_mu_g(mu):
    model = VehicleModel(PARAMS)
    model.reset(VehicleState(vx_mps=15.0))
    peak = 0.0
    for _ in range(round(16.0 / DT)):  # slow steering ramp at constant speed
        state = model.state
        speed_hold = 2.0 * (15.0 - state.vx_mps)
        state = model.step((0.03, speed_hold), DT, mu=mu)
        peak = max(peak, abs(state.ay_mps2))
    assert peak == pytest.approx(mu * GRAVITY, rel=0.07)


def _brake_from(speed: float, mu: float, params: VehicleParams = PARAMS) -> VehicleState:
    model = VehicleModel(params)
    model.reset(VehicleState(vx_mps=speed))
    state = model.state
    while state.vx_mps > 0.0 and state.time_s < 30.0:
        state = model.step((0.0, params.min_accel_mps2), DT, mu=mu)
    return state


def test_braking_from_100_kmh_stops_in_a_plausible_distance_scaling_with_one_over_mu():
    speed = 100 / 3.6
    dry = _brake_from(speed, 1.0)
    assert 35.0 <= dry.x_m <= 45.0
    assert dry.abs_active and not dry.wheels_locked
    # Past the actuator build-up (delay + brake lag) the distance is v^2 / (2 mu g eta):
    build_up = speed * (PARAMS.actuation_delay_s + PARAMS.brake_time_constant_s)
    products = [(_brake_from(speed, mu).x_m - build_up) * mu for mu in (0.4, 0.6, 0.8, 1.0)]
    assert max(products) / min(products) < 1.10
    assert products[-1] == pytest.approx(speed**2 / (2 * GRAVITY), rel=0.10)


def _brake_and_steer(params: VehicleParams) -> tuple[float, VehicleState]:
    model = VehicleModel(params)
    model.reset(VehicleState(vx_mps=25.0))
    locked_seen = False
    state = model.state
    for k in range(round(1.5 / DT)):
        state = model.step((0.1 if k < 10 else 0.0, params.min_accel_mps2), DT, mu=1.0)
        locked_seen |= state.wheels_locked
    return state.yaw_rad, replace(state, wheels_locked=locked_seen)


def test_abs_keeps_the_car_steerable_under_full_braking():
    heading_abs, with_abs = _brake_and_steer(PARAMS)
    heading_locked, without = _brake_and_steer(replace(PARAMS, abs_enabled=False))
    # 0.05 rad of steering under full braking from 25 m/s: ABS turns the car, locked
    # wheels (ABS off) only keep the yaw gained before they locked.
    assert math.degrees(heading_abs) > 5.0
    assert abs(math.degrees(heading_locked)) < 1.0
    assert without.wheels_locked and not with_abs.wheels_locked


def test_locked_wheels_slide_against_their_velocity():
    from reference.vehicle import AxleForces

    from arcrl_sumo.vehicle.kernels import axle_forces_kernel, pack_tyre

    tyre = pack_tyre(PARAMS.front_tyre)
    fz, alpha = 8000.0, 0.05

    def forces(demand_n: float, abs_enabled: bool) -> AxleForces:
        return AxleForces(*axle_forces_kernel(demand_n, alpha, fz, 1.0, tyre, abs_enabled, 1.0, fz))

    free = forces(0.0, True).lateral_n  # no longitudinal demand: the pure-slip lateral force
    abs_held = forces(-1e6, abs_enabled=True)
    locked = forces(-1e6, abs_enabled=False)
    assert abs_held.limited and not abs_held.locked and locked.locked
    assert abs_held.lateral_n > 0.6 * free
    # sliding: the force is antiparallel to the wheel-centre velocity (angle -alpha)
    assert math.atan2(locked.lateral_n, -locked.longitudinal_n) == pytest.approx(alpha)
    assert abs(locked.lateral_n) < 0.1 * free
    # A locked tyre still brakes, below the peak (sliding friction)
    assert 0.5 * fz < -locked.longitudinal_n < -abs_held.longitudinal_n <= fz


@pytest.mark.parametrize(
    ("accel", "tau_attr", "force_attr"),
    [
        (1.0, "drive_time_constant_s", "drive_force_n"),
        (-2.0, "brake_time_constant_s", "brake_force_n"),
    ],
)
def test_actuator_step_reaches_63_percent_at_its_time_constant(accel, tau_attr, force_attr):
    params = replace(PARAMS, actuation_delay_s=0.05, drive_time_constant_s=0.35)
    model = VehicleModel(params)
    model.reset(VehicleState(vx_mps=15.0))
    start = getattr(model.state, force_attr)
    settle = model.predict([(0.0, accel)] * 100)
    final = getattr(settle[-1], force_attr)
    reach_s = params.actuation_delay_s + getattr(params, tau_attr)
    states = model.predict([(0.0, accel)] * round(reach_s / DT))
    fraction = (getattr(states[-1], force_attr) - start) / (final - start)
    assert fraction == pytest.approx(1.0 - math.exp(-1.0), abs=0.03)


def test_transport_delay_holds_the_command_back():
    params = replace(PARAMS, actuation_delay_s=0.2)
    model = VehicleModel(params)
    model.reset(VehicleState(vx_mps=10.0))
    before = model.state.drive_force_n
    states = model.predict([(0.2, 2.0)] * 6)
    assert [s.drive_force_n == before for s in states[:4]] == [True] * 4
    assert [s.steer_rad for s in states[:4]] == [0.0] * 4
    assert states[5].drive_force_n > before and states[5].steer_rad > 0.0


def test_stops_and_holds_without_rolling_back_on_a_hill():
    model = VehicleModel(PARAMS)
    model.reset(VehicleState(vx_mps=5.0))
    uphill = 0.1
    stopped = _settle(model, (0.0, -3.0), 10.0, grade=uphill)
    x_stop = stopped.x_m
    held = _settle(model, (0.0, -3.0), 5.0, grade=uphill)
    assert held.vx_mps == 0.0 and held.x_m == x_stop
    assert all(math.isfinite(v) for v in (held.vy_mps, held.yaw_rate_rps, held.ax_mps2))


def test_low_speed_turn_follows_the_kinematic_bicycle():
    model = VehicleModel(PARAMS)
    model.reset(VehicleState(vx_mps=1.0, steer_rad=0.3))
    state = _settle(model, (0.0, 0.0), 3.0)
    expected = state.vx_mps * math.tan(0.3) / PARAMS.wheelbase_m
    assert state.yaw_rate_rps == pytest.approx(expected, rel=0.05)


def test_feed_forward_holds_speed_on_a_grade_within_power():
    model = VehicleModel(PARAMS)
    hold = resistance_force(PARAMS, 20.0, 0.05)
    model.reset(VehicleState(vx_mps=20.0, drive_force_n=hold))
    state = _settle(model, (0.0, 0.0), 10.0, grade=0.05)
    assert state.vx_mps == pytest.approx(20.0, abs=0.05)
    fast = VehicleModel(PARAMS)
    fast.reset(VehicleState(vx_mps=30.0))
    flat_out = _settle(fast, (0.0, PARAMS.max_accel_mps2), 3.0)
    assert flat_out.drive_force_n <= PARAMS.max_power_w / 30.0 + 1e-6
    assert flat_out.ax_mps2 < PARAMS.max_accel_mps2


def test_energy_of_cruising_and_regeneration():
    model = VehicleModel(PARAMS)
    model.reset(VehicleState(vx_mps=20.0))
    cruise = _settle(model, (0.0, 0.0), 20.0)
    drag = 0.5 * 1.225 * PARAMS.drag_coefficient * PARAMS.frontal_area_m2 * 20.0**2
    rolling = PARAMS.rolling_resistance * PARAMS.mass_kg * GRAVITY
    expected = (drag + rolling) * cruise.distance_m / PARAMS.drivetrain_efficiency
    assert cruise.energy_j == pytest.approx(expected, rel=0.03)
    braked = _settle(model, (0.0, -2.0), 5.0)
    assert braked.energy_j < cruise.energy_j  # regeneration returned energy
    kwh_per_km = cruise.energy_kwh / (cruise.distance_m / 1000.0)
    assert 0.05 < kwh_per_km < 0.25


def test_predict_does_not_mutate_and_equals_stepping():
    model = VehicleModel(PARAMS)
    model.reset(VehicleState(vx_mps=12.0))
    before = model.state
    actions = [VehicleAction(0.1 * math.sin(k / 5), 1.0 - 0.1 * k) for k in range(30)]
    predicted = model.predict(actions, mu=0.7)
    assert model.state == before
    stepped = [model.step(a, DT, mu=0.7) for a in actions]
    assert predicted == stepped


def test_stable_at_35_mps():
    model = VehicleModel(PARAMS)
    model.reset(VehicleState(vx_mps=35.0))
    state = _settle(model, (0.01, 0.0), 0.2)
    state = _settle(model, (0.0, 0.0), 30.0)
    v = state.vx_mps
    theory = v * state.steer_rad / (PARAMS.wheelbase_m + PARAMS.understeer_gradient() * v * v)
    assert state.yaw_rate_rps == pytest.approx(theory, rel=0.02)


def test_bad_inputs_are_refused():
    model = VehicleModel(PARAMS)
    with pytest.raises(ValueError, match="mu must be > 0"):
        model.step((0.0, 0.0), DT, mu=0.0)
    with pytest.raises(ValueError, match="action must be finite"):
        model.step((math.nan, 0.0), DT)
    with pytest.raises(ValueError, match="vx_mps must be >= 0"):
        model.reset(VehicleState(vx_mps=-1.0))
    with pytest.raises(ValueError, match="mass_kg must be > 0"):
        VehicleParams(mass_kg=0.0)


@settings(max_examples=60, deadline=None)
@given(
    actions=st.lists(
        st.tuples(st.floats(-5.0, 5.0), st.floats(-20.0, 20.0)), min_size=1, max_size=80
    ),
    mu=st.floats(0.3, 1.1),
    grade=st.floats(-0.12, 0.12),
    speed=st.floats(0.0, 35.0),
    abs_enabled=st.booleans(),
)
def test_fuzz_never_nan_never_past_limits_never_negative_speed(
    actions, mu, grade, speed, abs_enabled
):
    params = replace(PARAMS, abs_enabled=abs_enabled)
    model = VehicleModel(params)
    previous = model.reset(VehicleState(vx_mps=speed))
    for action in actions:
        state = model.step(action, DT, mu=mu, grade=grade)
        values = [
            getattr(state, f)
            for f in (
                "x_m",
                "y_m",
                "yaw_rad",
                "vx_mps",
                "vy_mps",
                "yaw_rate_rps",
                "steer_rad",
                "energy_j",
                "ay_mps2",
            )
        ]
        assert all(math.isfinite(v) for v in values)
        assert abs(state.steer_rad) <= params.max_steer_rad + 1e-12
        assert abs(state.steer_rad - previous.steer_rad) <= params.max_steer_rate_rad_s * DT + 1e-12
        assert state.vx_mps >= 0.0
        assert state.speed_mps < 60.0
        previous = state


def test_vehicle_package_imports_nothing_of_sumo():
    import subprocess
    import sys

    code = (
        "import sys, arcrl_sumo.vehicle; "
        "print(sorted(m for m in sys.modules "
        "if m.split('.')[0] in ('libsumo', 'sumolib', 'traci')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_same_actions_same_trajectory():
    actions = [(0.2 * math.sin(k / 7), 2.0 * math.cos(k / 11)) for k in range(200)]
    runs = []
    for _ in range(2):
        model = VehicleModel(PARAMS)
        model.reset(VehicleState(vx_mps=8.0))
        runs.append([model.step(a, DT, mu=0.6, grade=0.03) for a in actions])
    assert runs[0] == runs[1]


# -- compiled kernels against the plain-Python references ----------------------------------


def _random_state(rng) -> VehicleState:
    state = VehicleState(
        time_s=rng.uniform(0.0, 100.0),
        x_m=rng.uniform(-500.0, 500.0),
        y_m=rng.uniform(-500.0, 500.0),
        yaw_rad=rng.uniform(-4.0, 4.0),
        vx_mps=rng.choice([0.0, rng.uniform(0.0, 3.0), rng.uniform(0.0, 40.0)]),
        vy_mps=rng.gauss(0.0, 1.0),
        yaw_rate_rps=rng.gauss(0.0, 0.5),
        steer_rad=rng.uniform(-0.5, 0.5),
        drive_force_n=rng.uniform(0.0, 6000.0),
        brake_force_n=rng.choice([0.0, rng.uniform(0.0, 20_000.0)]),
        ax_mps2=rng.gauss(0.0, 3.0),
        ay_mps2=rng.gauss(0.0, 3.0),
        front_lateral_force_n=rng.gauss(0.0, 3000.0),
        energy_j=rng.uniform(0.0, 1e6),
        distance_m=rng.uniform(0.0, 1e4),
        steer_rate_cmd=rng.gauss(0.0, 0.3),
        accel_cmd=rng.uniform(-11.0, 4.0),
    )
    if rng.random() < 0.7:  # a command still in the transport delay, released mid-cycle
        release = state.time_s + rng.choice([0.0, 0.01, 0.03, 0.05])
        state = replace(state, pending=((release, rng.gauss(0.0, 0.3), rng.uniform(-11, 4)),))
    return state


def test_compiled_cycle_is_bitwise_the_python_reference_on_random_inputs():
    import random

    from reference.vehicle import advance_reference

    from arcrl_sumo.vehicle.model import advance

    rng = random.Random(7)
    variants = [
        PARAMS,
        replace(PARAMS, abs_enabled=False),
        replace(PARAMS, substeps=7, actuation_delay_s=0.12),
    ]
    for _ in range(1500):
        params = rng.choice(variants)
        compiled = reference = _random_state(rng)
        action = (rng.uniform(-1.0, 1.0), rng.uniform(-15.0, 6.0))
        mu = rng.choice([1.0, 0.3, rng.uniform(0.1, 1.2)])
        grade = rng.choice([0.0, rng.uniform(-0.1, 0.1)])
        for _ in range(3):
            compiled = advance(params, compiled, action, DT, mu, grade)
            reference = advance_reference(params, reference, action, DT, mu, grade)
        # repr compares every float digit for digit and the types (bool stays bool)
        assert repr(compiled) == repr(reference)


def test_compiled_tyre_forces_are_bitwise_the_python_reference():
    import random

    from reference.vehicle import axle_forces

    from arcrl_sumo.vehicle.kernels import axle_forces_kernel, pack_tyre

    rng = random.Random(3)
    for tyre, fz_nominal in ((PARAMS.front_tyre, 4500.0), (PARAMS.rear_tyre, 3400.0)):
        packed = pack_tyre(tyre)
        for _ in range(3000):
            args = (
                rng.choice([rng.uniform(-3e4, 1e4), rng.uniform(-500.0, 500.0)]),
                rng.gauss(0.0, 0.15),
                rng.uniform(500.0, 9000.0),
                rng.uniform(0.1, 1.2),
            )
            abs_on, fraction = rng.random() < 0.5, rng.choice([1.0, 0.6])
            expected = axle_forces(*args, tyre, abs_on, fraction, fz_nominal)
            got = axle_forces_kernel(*args, packed, abs_on, fraction, fz_nominal)
            assert repr(tuple(got)) == repr(tuple(expected))


def test_compiled_hypot_is_bitwise_cpythons():
    import numpy as np

    from arcrl_sumo.vehicle.kernels import hypot

    rng = np.random.default_rng(0)
    x = rng.normal(0.0, 3.0, 20_000) * np.exp(rng.normal(0.0, 3.0, 20_000))
    y = np.concatenate([x[:5000] * rng.uniform(0.9, 1.1, 5000), rng.normal(0.0, 1e3, 15_000)])
    special = [0.0, -0.0, 5e-324, 1e-310, 1e308, math.inf, -math.inf]
    for a, b in [
        *zip(x.tolist(), y.tolist(), strict=True),
        *zip(special, special[::-1], strict=True),
    ]:
        assert hypot(a, b) == math.hypot(a, b)
    assert math.isnan(hypot(math.nan, 1.0))


def test_pulls_away_from_rest_with_the_wheels_turned():
    # At rest a steered wheel has no slip: the car starts almost as briskly as with straight
    # wheels and on the kinematic circle (a slip angle from a floored speed used to be a
    # lateral force that held it at rest beyond about 0.35 rad of lock).
    def start(steer):
        model = VehicleModel(PARAMS)
        model.reset(VehicleState(steer_rad=steer))
        return _settle(model, (0.0, 1.5), 1.5)

    straight, turned = start(0.0), start(0.45)
    assert straight.vx_mps > 1.0
    assert turned.vx_mps > 0.85 * straight.vx_mps
    expected = turned.vx_mps * math.tan(turned.steer_rad) / PARAMS.wheelbase_m
    assert turned.yaw_rate_rps == pytest.approx(expected, rel=1e-3)


def test_kernel_packs_hold_their_fields_by_name():
    from dataclasses import fields

    import numpy as np

    from arcrl_sumo.contract.packs import check_reader, pack
    from arcrl_sumo.vehicle.kernels import (
        STATE_FIELDS,
        TYRE_FIELDS,
        VEHICLE_FIELDS,
        pack_params,
        pack_tyre,
    )
    from arcrl_sumo.vehicle.model import _kernel_state

    params = replace(PARAMS, abs_enabled=False, substeps=7)
    vehicle, front, rear = pack_params(params)
    assert vehicle.shape == (len(VEHICLE_FIELDS),) and front.shape == (len(TYRE_FIELDS),)
    front_load, rear_load = params.static_axle_loads()
    loads = {"static_load_front_n": front_load, "static_load_rear_n": rear_load}
    for k, name in enumerate(VEHICLE_FIELDS):
        assert vehicle[k] == float(loads[name] if name in loads else getattr(params, name)), name
    assert tuple(f.name for f in fields(type(PARAMS.front_tyre))) == TYRE_FIELDS
    for packed, tyre in ((front, params.front_tyre), (rear, params.rear_tyre)):
        assert packed.tolist() == [getattr(tyre, name) for name in TYRE_FIELDS]
    assert np.array_equal(pack_tyre(params.front_tyre), front)
    state = VehicleState(time_s=1.5, x_m=2.0, accel_cmd=-3.0, energy_j=7.0)
    assert _kernel_state(state) == tuple(getattr(state, name) for name in STATE_FIELDS)
    with pytest.raises(KeyError):
        pack(("a", "b"), {"a": 1.0})
    with pytest.raises(KeyError):
        pack(("a", "b"), {"a": 1.0, "c": 2.0})
    check_reader(lambda s: (s.a, s.b), ("a", "b"))
    with pytest.raises(ValueError):
        check_reader(lambda s: (s.b, s.a), ("a", "b"))
