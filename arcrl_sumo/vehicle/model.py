"""Single-track (bicycle) ego model, stepped at 20 Hz with fixed substeps.

Combined-slip tyres, powertrain lag, steering compliance, anti-lock braking and a transport
delay of the command.

States (body frame, SI units): position x, y [m], yaw [rad], longitudinal and lateral
velocity vx, vy [m/s], yaw rate [rad/s], road-wheel steering angle [rad], delivered drive and
brake force [N]. Equations of motion (Rajamani 2012, Ch. 2; Pacejka 2012, Ch. 1):

    m (vx' - r vy) = F_xf cos(d) - F_yf sin(d) + F_xr - F_drag - F_roll - m g sin(grade)
    m (vy' + r vx) = F_xf sin(d) + F_yf cos(d) + F_yr
    I_z r'         = l_f (F_xf sin(d) + F_yf cos(d)) - l_r F_yr

with slip angles a_f = d_eff - atan((vy + l_f r) / vx), a_r = -atan((vy - l_r r) / vx), the
effective wheel angle d_eff = d - k_c F_yf (steering compliance) and axle loads with
longitudinal load transfer F_zf = m g cos(grade) l_r / L - m a_x h / L.

Below a few m/s the slip angles are ill-conditioned (vx in the denominator); there the
lateral states blend linearly into the kinematic bicycle (r = vx tan(d) / L,
vy = r l_r), so the model has no singularity at standstill, and the slip angles fade out
with the same weight (at walking pace the wheels roll where they point: a car with its
wheels turned pulls away). Speed never goes negative: the car has no reverse, and a brake
command holds it at rest.

The acceleration command is a demand: the longitudinal controller feeds forward drag,
rolling resistance and grade, so in the linear range the delivered acceleration settles at
the command after the actuator lags. Drive force is limited by power at speed.

This module knows nothing of SUMO or of a road: mu and grade are inputs of every step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import NamedTuple

import numpy as np

from arcrl_sumo.contract.control import CONTROL_PERIOD_S
from arcrl_sumo.contract.packs import check_fields, check_reader
from arcrl_sumo.vehicle.kernels import STATE_FIELDS, advance_kernel, pack_params
from arcrl_sumo.vehicle.params import AIR_DENSITY, GRAVITY, VehicleParams


class VehicleAction(NamedTuple):
    """A control command.

    Attributes:
        steer_rate_rps: Road-wheel steering rate command [rad/s].
        accel_mps2: Longitudinal acceleration command [m/s^2] (negative brakes).
    """

    steer_rate_rps: float
    accel_mps2: float


@dataclass(frozen=True)
class VehicleState:
    """Complete state of the ego vehicle after a step (immutable).

    Attributes:
        time_s: Simulated time [s].
        x_m: Position of the centre of gravity, east [m].
        y_m: Position of the centre of gravity, north [m].
        yaw_rad: Heading, counter-clockwise from east [rad].
        vx_mps: Longitudinal velocity in the body frame [m/s] (>= 0).
        vy_mps: Lateral velocity in the body frame [m/s].
        yaw_rate_rps: Yaw rate [rad/s].
        steer_rad: Road-wheel steering angle (before compliance) [rad].
        drive_force_n: Delivered drive force [N] (>= 0).
        brake_force_n: Delivered brake force [N] (>= 0).
        ax_mps2: Longitudinal acceleration in the body frame [m/s^2].
        ay_mps2: Lateral acceleration in the body frame [m/s^2].
        front_lateral_force_n: Front axle lateral force [N] (drives compliance).
        front_slip: Front longitudinal slip ratio [-].
        rear_slip: Rear longitudinal slip ratio [-].
        abs_active: ABS held a wheel's slip at the peak during the last step.
        wheels_locked: A wheel was locked during the last step (ABS off only).
        traction_limited: Traction control limited the drive force during the last step.
        energy_j: Net traction energy drawn from the battery since reset [J].
        distance_m: Distance travelled since reset [m].
        steer_rate_cmd: Steering-rate command acting on the actuators now [rad/s].
        accel_cmd: Acceleration command acting on the actuators now [m/s^2].
        pending: Commands still inside the transport delay: (release time [s], steering
            rate [rad/s], acceleration [m/s^2]), oldest first.
    """

    time_s: float = 0.0
    x_m: float = 0.0
    y_m: float = 0.0
    yaw_rad: float = 0.0
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    yaw_rate_rps: float = 0.0
    steer_rad: float = 0.0
    drive_force_n: float = 0.0
    brake_force_n: float = 0.0
    ax_mps2: float = 0.0
    ay_mps2: float = 0.0
    front_lateral_force_n: float = 0.0
    front_slip: float = 0.0
    rear_slip: float = 0.0
    abs_active: bool = False
    wheels_locked: bool = False
    traction_limited: bool = False
    energy_j: float = 0.0
    distance_m: float = 0.0
    steer_rate_cmd: float = 0.0
    accel_cmd: float = 0.0
    pending: tuple[tuple[float, float, float], ...] = ()

    @property
    def speed_mps(self) -> float:
        """Speed over ground [m/s]."""
        return math.hypot(self.vx_mps, self.vy_mps)

    @property
    def energy_kwh(self) -> float:
        """Net traction energy since reset [kWh]."""
        return self.energy_j / 3.6e6


def resistance_force(params: VehicleParams, vx: float, grade_rad: float) -> float:
    """Drag + rolling resistance + grade force opposing forward motion [N]."""
    drag = 0.5 * AIR_DENSITY * params.drag_coefficient * params.frontal_area_m2 * vx * vx
    weight = params.mass_kg * GRAVITY
    rolling = params.rolling_resistance * weight * math.cos(grade_rad) if vx > 0.01 else 0.0
    return drag + rolling + weight * math.sin(grade_rad)


def _checked_inputs(params: VehicleParams, action, dt: float, mu: float) -> tuple[float, float]:
    """The action clipped to the actuator limits, after checking dt, mu and finiteness."""
    if not dt > 0.0:
        raise ValueError(f"dt must be > 0, got {dt}")
    if not mu > 0.0:
        raise ValueError(f"mu must be > 0, got {mu}")
    steer_rate_in = float(action[0])
    accel_in = float(action[1])
    if not (math.isfinite(steer_rate_in) and math.isfinite(accel_in)):
        raise ValueError(f"action must be finite, got {tuple(action)}")
    rate_limit = params.max_steer_rate_rad_s
    steer_rate_in = min(max(steer_rate_in, -rate_limit), rate_limit)
    return steer_rate_in, min(max(accel_in, params.min_accel_mps2), params.max_accel_mps2)


_PACKED: dict[int, tuple[VehicleParams, tuple[np.ndarray, np.ndarray, np.ndarray]]] = {}
"""Packed kernel arrays per parameter object (keyed by id; the object is kept alive in the
entry, so an id is never reused while its entry exists). Hashing the frozen dataclass every
cycle would cost more than the packing saves."""


def _packed(params: VehicleParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    entry = _PACKED.get(id(params))
    if entry is None or entry[0] is not params:
        if len(_PACKED) > 64:  # parameter sweeps: keep the cache small
            _PACKED.clear()
        entry = _PACKED[id(params)] = (params, pack_params(params))
    return entry[1]


def advance(
    params: VehicleParams,
    state: VehicleState,
    action: VehicleAction | Sequence[float],
    dt: float,
    mu: float,
    grade_rad: float = 0.0,
) -> VehicleState:
    """One control cycle of ``dt`` seconds from ``state`` (pure: nothing is mutated).

    The substeps run in a compiled kernel (:func:`arcrl_sumo.vehicle.kernels.advance_kernel`),
    which the tests check bitwise against a plain-Python reference
    (``tests/reference/vehicle.py``).

    Args:
        params: Vehicle parameters.
        state: State at the start of the cycle.
        action: (steering rate [rad/s], acceleration [m/s^2]); clipped to the limits.
        dt: Cycle length [s] (0.05 at 20 Hz).
        mu: Tyre-road friction coefficient [-].
        grade_rad: Road slope along the heading [rad], positive uphill.

    Returns:
        The state at the end of the cycle.
    """
    steer_rate_in, accel_in = _checked_inputs(params, action, dt, mu)
    p = params
    t = state.time_s
    pending = (*state.pending, (t + p.actuation_delay_s, steer_rate_in, accel_in))
    vehicle, front, rear = _packed(p)
    out = advance_kernel(
        vehicle,
        front,
        rear,
        np.array(pending, dtype=np.float64),
        np.array(_kernel_state(state), dtype=np.float64),
        float(dt),
        float(mu),
        float(grade_rad),
    )
    # The kernel returns the state fields x_m .. accel_cmd in declaration order, then the
    # number of commands released from the delay line.
    return _new_state(
        (
            t + dt,
            out[0],
            out[1],
            math.remainder(out[2], 2.0 * math.pi),
            *out[3:21],
            pending[out[21] :],
        )
    )


_STATE_FIELDS = tuple(f.name for f in fields(VehicleState))


def _kernel_state(s: VehicleState) -> tuple[float, ...]:
    """The state's :data:`~arcrl_sumo.vehicle.kernels.STATE_FIELDS` values, in order.

    A literal tuple (checked against the field list at import): faster per cycle than
    ``operator.attrgetter``.
    """
    return (
        s.time_s,
        s.x_m,
        s.y_m,
        s.yaw_rad,
        s.vx_mps,
        s.vy_mps,
        s.yaw_rate_rps,
        s.steer_rad,
        s.drive_force_n,
        s.brake_force_n,
        s.ax_mps2,
        s.ay_mps2,
        s.front_lateral_force_n,
        s.energy_j,
        s.distance_m,
        s.steer_rate_cmd,
        s.accel_cmd,
    )


check_fields(STATE_FIELDS, _STATE_FIELDS)
check_reader(_kernel_state, STATE_FIELDS)


def _new_state(values: tuple) -> VehicleState:
    """A VehicleState from all field values in declaration order.

    Equivalent to ``VehicleState(*values)`` (no field has a post-init step) without the
    frozen dataclass's per-field ``object.__setattr__``, which costs ~6 us per state.
    """
    state = object.__new__(VehicleState)
    state.__dict__.update(zip(_STATE_FIELDS, values, strict=True))
    return state


def warm_up(params: VehicleParams | None = None) -> None:
    """Compile (or load from numba's disk cache) the kernels now, not in the first step."""
    advance(params or VehicleParams(), VehicleState(vx_mps=10.0), (0.1, -1.0), 0.05, 1.0)


class VehicleModel:
    """The ego vehicle: holds a :class:`VehicleState` and steps it.

    Example:
        >>> model = VehicleModel(VehicleParams())
        >>> state = model.reset(VehicleState(vx_mps=10.0))
        >>> state = model.step(VehicleAction(0.0, 1.0), dt=0.05, mu=1.0, grade=0.0)
    """

    def __init__(self, params: VehicleParams | None = None) -> None:
        """Create a model (default: the documented mid-size car)."""
        self.params = params or VehicleParams()
        self.state = VehicleState()
        warm_up(self.params)

    def reset(self, state: VehicleState | None = None, **overrides: float) -> VehicleState:
        """Start from ``state`` (default: at rest at the origin) with field overrides.

        The actuators start consistent with the given speed: steady driving needs no lag.
        """
        base = state or VehicleState()
        base = replace(base, **overrides) if overrides else base
        if base.vx_mps < 0.0:
            raise ValueError(f"vx_mps must be >= 0, got {base.vx_mps}")
        if abs(base.steer_rad) > self.params.max_steer_rad:
            raise ValueError(f"|steer_rad| exceeds max_steer_rad {self.params.max_steer_rad}")
        if base.drive_force_n == 0.0 and base.brake_force_n == 0.0 and base.vx_mps > 0.0:
            hold = resistance_force(self.params, base.vx_mps, 0.0)
            base = replace(base, drive_force_n=hold)
        self.state = base
        return base

    def step(
        self,
        action: VehicleAction | Sequence[float],
        dt: float = CONTROL_PERIOD_S,
        mu: float = 1.0,
        grade: float = 0.0,
    ) -> VehicleState:
        """Advance one control cycle and keep the new state (see :func:`advance`)."""
        self.state = advance(self.params, self.state, action, dt, mu, grade)
        return self.state

    def predict(
        self,
        actions: Sequence[VehicleAction | Sequence[float]],
        dt: float = CONTROL_PERIOD_S,
        mu: float = 1.0,
        grade: float = 0.0,
        state: VehicleState | None = None,
    ) -> list[VehicleState]:
        """States after each of ``actions``, without changing the model.

        Starts from ``state`` (default: the current state); the safety shield uses this to
        look ahead.
        """
        current = self.state if state is None else state
        out = []
        for action in actions:
            current = advance(self.params, current, action, dt, mu, grade)
            out.append(current)
        return out
