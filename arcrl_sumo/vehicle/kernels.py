"""Compiled (numba) kernels of the ego model: one control cycle with its tyre forces.

:func:`advance_kernel` is the substep loop of :func:`arcrl_sumo.vehicle.model.advance` (the
equations are in that module's docstring), :func:`axle_forces_kernel` the tyres of one axle.
The tests check both bitwise against independent plain-Python references
(``tests/reference/vehicle.py``) on random inputs. Every expression keeps the references'
operation order: numba compiles without fast-math, so LLVM neither reorders nor fuses
floating-point operations, and ``math.sin``, ``atan`` and the rest call the same C library
as CPython. The one exception is ``math.hypot``: CPython computes it with its own
correctly-rounded algorithm, not the C library's, so :func:`hypot` re-implements it.

Tyres: Magic Formula with combined slip (Pacejka, *Tire and Vehicle Dynamics*, 2012).
Pure slip (Sec. 4.3.1, no shifts):
    F = D sin(C atan(B x - E (B x - atan(B x)))),  D = mu F_z,  B = K / (C D),
with K the slip stiffness (cornering stiffness for x = slip angle alpha, longitudinal slip
stiffness for x = slip ratio kappa). Friction scales the peak D and leaves K unchanged.
Combined slip (Sec. 4.3.2, weighting functions without shifts):
    F_x = F_x0(kappa) G_x_alpha,  G_x_alpha = cos(C_xa atan(B_xa alpha)),
          B_xa = r_Bx1 cos(atan(r_Bx2 kappa)),
    F_y = F_y0(alpha) G_y_kappa,  G_y_kappa = cos(C_yk atan(B_yk kappa)),
          B_yk = r_By1 cos(atan(r_By2 alpha)).
The longitudinal slip is quasi-static: the wheel takes the slip that delivers the demanded
force (closed form with E_x = 0). When the demand exceeds what the tyre can give, anti-lock
braking (or traction control when driving) holds the slip at the friction peak; without
ABS a brake demand beyond the peak locks the wheel (kappa = -1), which nearly removes the
lateral force: a locked car does not steer.

Parameters travel as flat float64 arrays (:func:`pack_params`, :func:`pack_tyre`), built
once per parameter object: unboxing one array is cheaper than thirty scalar arguments.
"""

from __future__ import annotations

import math
from dataclasses import fields

import numpy as np
from numba import njit

from arcrl_sumo.contract.packs import check_fields, pack
from arcrl_sumo.vehicle.params import AIR_DENSITY, GRAVITY, TyreParams, VehicleParams

_SPLIT = 134217729.0
"""2**27 + 1: Veltkamp's splitting constant for exact products of doubles."""

_DBL_MIN = 2.2250738585072014e-308
_HALF_PI = 0.5 * math.pi

VEHICLE_FIELDS = (
    "mass_kg",
    "yaw_inertia_kgm2",
    "cg_to_front_m",
    "cg_to_rear_m",
    "cg_height_m",
    "drag_coefficient",
    "frontal_area_m2",
    "rolling_resistance",
    "drive_time_constant_s",
    "brake_time_constant_s",
    "max_steer_rad",
    "max_drive_force_n",
    "max_power_w",
    "max_brake_force_n",
    "brake_front_share",
    "abs_enabled",
    "rear_abs_slip_fraction",
    "steer_compliance_rad_per_n",
    "kinematic_below_mps",
    "dynamic_above_mps",
    "max_regen_power_w",
    "regen_efficiency",
    "drivetrain_efficiency",
    "substeps",
    "static_load_front_n",
    "static_load_rear_n",
)
"""Entries of the packed vehicle parameters (:func:`pack_params`), in order: the
:class:`~arcrl_sumo.vehicle.params.VehicleParams` fields of these names (booleans as 1.0 or
0.0), then the :meth:`~arcrl_sumo.vehicle.params.VehicleParams.static_axle_loads`."""

_DERIVED_FIELDS = ("static_load_front_n", "static_load_rear_n")

TYRE_FIELDS = tuple(f.name for f in fields(TyreParams))
"""Entries of a packed tyre (:func:`pack_tyre`): the TyreParams fields in declaration order."""

STATE_FIELDS = (
    "time_s",
    "x_m",
    "y_m",
    "yaw_rad",
    "vx_mps",
    "vy_mps",
    "yaw_rate_rps",
    "steer_rad",
    "drive_force_n",
    "brake_force_n",
    "ax_mps2",
    "ay_mps2",
    "front_lateral_force_n",
    "energy_j",
    "distance_m",
    "steer_rate_cmd",
    "accel_cmd",
)
"""Entries of the state array of :func:`advance_kernel`: these
:class:`~arcrl_sumo.vehicle.model.VehicleState` fields, in order."""

check_fields(VEHICLE_FIELDS, {f.name for f in fields(VehicleParams)} | set(_DERIVED_FIELDS))
check_fields(TYRE_FIELDS)
check_fields(STATE_FIELDS)

# Indices into the packs (compile-time constants of the kernels).
_MASS = VEHICLE_FIELDS.index("mass_kg")
_IZ = VEHICLE_FIELDS.index("yaw_inertia_kgm2")
_LF = VEHICLE_FIELDS.index("cg_to_front_m")
_LR = VEHICLE_FIELDS.index("cg_to_rear_m")
_HCG = VEHICLE_FIELDS.index("cg_height_m")
_CD = VEHICLE_FIELDS.index("drag_coefficient")
_AREA = VEHICLE_FIELDS.index("frontal_area_m2")
_ROLL = VEHICLE_FIELDS.index("rolling_resistance")
_TAU_DRIVE = VEHICLE_FIELDS.index("drive_time_constant_s")
_TAU_BRAKE = VEHICLE_FIELDS.index("brake_time_constant_s")
_MAX_STEER = VEHICLE_FIELDS.index("max_steer_rad")
_MAX_DRIVE = VEHICLE_FIELDS.index("max_drive_force_n")
_MAX_POWER = VEHICLE_FIELDS.index("max_power_w")
_MAX_BRAKE = VEHICLE_FIELDS.index("max_brake_force_n")
_FRONT_SHARE = VEHICLE_FIELDS.index("brake_front_share")
_ABS = VEHICLE_FIELDS.index("abs_enabled")
_REAR_ABS = VEHICLE_FIELDS.index("rear_abs_slip_fraction")
_COMPLIANCE = VEHICLE_FIELDS.index("steer_compliance_rad_per_n")
_V_KIN = VEHICLE_FIELDS.index("kinematic_below_mps")
_V_DYN = VEHICLE_FIELDS.index("dynamic_above_mps")
_MAX_REGEN = VEHICLE_FIELDS.index("max_regen_power_w")
_REGEN_EFF = VEHICLE_FIELDS.index("regen_efficiency")
_DRIVE_EFF = VEHICLE_FIELDS.index("drivetrain_efficiency")
_SUBSTEPS = VEHICLE_FIELDS.index("substeps")
_FZ_FRONT = VEHICLE_FIELDS.index("static_load_front_n")
_FZ_REAR = VEHICLE_FIELDS.index("static_load_rear_n")

_T_CORNERING = TYRE_FIELDS.index("cornering_stiffness_per_load")
_T_LONGITUDINAL = TYRE_FIELDS.index("longitudinal_stiffness_per_load")
_T_SHAPE_Y = TYRE_FIELDS.index("shape_lateral")
_T_SHAPE_X = TYRE_FIELDS.index("shape_longitudinal")
_T_CURVE_Y = TYRE_FIELDS.index("curvature_lateral")
_T_LOAD_SHAPE = TYRE_FIELDS.index("stiffness_load_shape")
_T_BX1 = TYRE_FIELDS.index("combined_bx1")
_T_BX2 = TYRE_FIELDS.index("combined_bx2")
_T_CX1 = TYRE_FIELDS.index("combined_cx1")
_T_BY1 = TYRE_FIELDS.index("combined_by1")
_T_BY2 = TYRE_FIELDS.index("combined_by2")
_T_CY1 = TYRE_FIELDS.index("combined_cy1")

_S_TIME = STATE_FIELDS.index("time_s")
_S_X = STATE_FIELDS.index("x_m")
_S_Y = STATE_FIELDS.index("y_m")
_S_YAW = STATE_FIELDS.index("yaw_rad")
_S_VX = STATE_FIELDS.index("vx_mps")
_S_VY = STATE_FIELDS.index("vy_mps")
_S_YAW_RATE = STATE_FIELDS.index("yaw_rate_rps")
_S_STEER = STATE_FIELDS.index("steer_rad")
_S_DRIVE = STATE_FIELDS.index("drive_force_n")
_S_BRAKE = STATE_FIELDS.index("brake_force_n")
_S_AX = STATE_FIELDS.index("ax_mps2")
_S_AY = STATE_FIELDS.index("ay_mps2")
_S_FY_FRONT = STATE_FIELDS.index("front_lateral_force_n")
_S_ENERGY = STATE_FIELDS.index("energy_j")
_S_DISTANCE = STATE_FIELDS.index("distance_m")
_S_RATE_CMD = STATE_FIELDS.index("steer_rate_cmd")
_S_ACCEL_CMD = STATE_FIELDS.index("accel_cmd")


def pack_tyre(tyre: TyreParams) -> np.ndarray:
    """The tyre coefficients as a float64 array (:data:`TYRE_FIELDS`; kernel argument)."""
    return pack(TYRE_FIELDS, {name: getattr(tyre, name) for name in TYRE_FIELDS})


def pack_params(params: VehicleParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vehicle, front tyre, rear tyre) parameters as float64 arrays (kernel arguments).

    The vehicle array holds :data:`VEHICLE_FIELDS`.
    """
    values = {
        name: float(getattr(params, name)) for name in VEHICLE_FIELDS if name not in _DERIVED_FIELDS
    }
    values["static_load_front_n"], values["static_load_rear_n"] = params.static_axle_loads()
    vehicle = pack(VEHICLE_FIELDS, values)
    return vehicle, pack_tyre(params.front_tyre), pack_tyre(params.rear_tyre)


@njit(cache=True, inline="always")
def _two_product(x: float, y: float) -> tuple[float, float]:
    """X * y as an unevaluated sum hi + lo, exactly (Dekker)."""
    c = _SPLIT * x
    x_hi = c - (c - x)
    x_lo = x - x_hi
    c = _SPLIT * y
    y_hi = c - (c - y)
    y_lo = y - y_hi
    hi = x * y
    lo = ((x_hi * y_hi - hi) + x_hi * y_lo + x_lo * y_hi) + x_lo * y_lo
    return hi, lo


@njit(cache=True)
def _hypot_scaled(x: float, y: float, largest: float) -> float:
    # Scale by a power of two into [0.5, 1), square and sum exactly in double-length
    # arithmetic, then one differential correction of the square root: the result is what
    # CPython's math.hypot returns (its vector_norm), not what the C library's hypot does.
    _, exponent = math.frexp(largest)
    scale = math.ldexp(1.0, -exponent)
    total, frac1, frac2 = 1.0, 0.0, 0.0
    v = x * scale
    hi, lo = _two_product(v, v)
    s = total + hi
    frac2 += (total - s) + hi
    total = s
    frac1 += lo
    v = y * scale
    hi, lo = _two_product(v, v)
    s = total + hi
    frac2 += (total - s) + hi
    total = s
    frac1 += lo
    h = math.sqrt(total - 1.0 + (frac1 + frac2))
    hi, lo = _two_product(-h, h)
    s = total + hi
    frac2 += (total - s) + hi
    total = s
    frac1 += lo
    v = total - 1.0 + (frac1 + frac2)
    h += v / (2.0 * h)
    return h / scale


@njit(cache=True)
def hypot(x: float, y: float) -> float:
    """sqrt(x**2 + y**2), bitwise equal to CPython's ``math.hypot(x, y)``."""
    x, y = abs(x), abs(y)
    largest = max(x, y)
    if math.isinf(largest):
        return largest
    if math.isnan(x) or math.isnan(y):
        return math.nan
    if largest == 0.0:
        return largest
    _, exponent = math.frexp(largest)
    if exponent < -1023:  # subnormal: 2**-exponent would overflow, rescale first
        return _DBL_MIN * _hypot_scaled(x / _DBL_MIN, y / _DBL_MIN, largest / _DBL_MIN)
    return _hypot_scaled(x, y, largest)


@njit(cache=True, inline="always")
def _weight_x(alpha: float, kappa: float, tyre: np.ndarray) -> float:
    b = tyre[_T_BX1] * math.cos(math.atan(tyre[_T_BX2] * kappa))
    return math.cos(tyre[_T_CX1] * math.atan(b * alpha))


@njit(cache=True, inline="always")
def _weight_y(alpha: float, kappa: float, tyre: np.ndarray) -> float:
    b = tyre[_T_BY1] * math.cos(math.atan(tyre[_T_BY2] * alpha))
    return math.cos(tyre[_T_CY1] * math.atan(b * kappa))


@njit(cache=True)
def axle_forces_kernel(
    demand_n: float,
    alpha: float,
    fz: float,
    mu: float,
    tyre: np.ndarray,
    abs_enabled: bool,
    abs_slip_fraction: float,
    fz_nominal: float,
) -> tuple[float, float, float, bool, bool]:
    """Forces of an axle asked for ``demand_n`` of longitudinal force at slip angle ``alpha``.

    Args:
        demand_n: Demanded longitudinal force [N] (drive positive, brake negative).
        alpha: Slip angle [rad].
        fz: Vertical load [N] (> 0).
        mu: Tyre-road friction coefficient [-] (> 0).
        tyre: Packed tyre coefficients (:func:`pack_tyre`).
        abs_enabled: Whether anti-lock braking holds the slip at the peak.
        abs_slip_fraction: Share of the peak slip that ABS holds when braking (rear axles
            are held below the peak for lateral stability).
        fz_nominal: Static load of the axle [N] (> 0; the cornering stiffness is
            c_alpha F_z0 sin(2 atan(F_z / (p_Ky2 F_z0))) / sin(2 atan(1 / p_Ky2))).

    Returns:
        (longitudinal force [N], lateral force [N], slip ratio, limited, locked).
    """
    c = tyre[_T_SHAPE_X]
    b = tyre[_T_LONGITUDINAL] / (c * mu)
    peak = mu * fz
    kappa = 0.0
    limited = False
    for _ in range(2):
        share = demand_n / (peak * _weight_x(alpha, kappa, tyre))
        if -0.999 < share < 0.999:
            kappa = math.tan(math.asin(share) / c) / b
            limited = False
        else:
            limited = True
            break
    if limited and demand_n < 0.0 and not abs_enabled:
        sliding = -peak * math.sin(c * math.atan(-b))
        return -sliding * math.cos(alpha), sliding * math.sin(alpha), -1.0, True, True
    if limited:
        target = abs_slip_fraction if demand_n < 0.0 else 1.0
        kappa = math.copysign(target * math.tan(_HALF_PI / c) / b, demand_n)
    fx = peak * math.sin(c * math.atan(b * kappa)) * _weight_x(alpha, kappa, tyre)
    # The pure-slip lateral force at the load-dependent cornering stiffness.
    c_y = tyre[_T_SHAPE_Y]
    shape = tyre[_T_LOAD_SHAPE]
    scale = math.sin(2.0 * math.atan(fz / (shape * fz_nominal)))
    norm = math.sin(2.0 * math.atan(1.0 / shape))
    stiffness = tyre[_T_CORNERING] * fz_nominal * scale / norm
    b_y = stiffness / (c_y * mu * fz)
    e = tyre[_T_CURVE_Y]
    bx = b_y * alpha
    pure_y = mu * fz * math.sin(c_y * math.atan(bx - e * (bx - math.atan(bx))))
    fy = pure_y * _weight_y(alpha, kappa, tyre)
    resultant = hypot(fx, fy)
    if resultant > peak:
        fx, fy = fx * peak / resultant, fy * peak / resultant
    return fx, fy, kappa, limited, False


@njit(cache=True)
def advance_kernel(
    p: np.ndarray,
    front_tyre: np.ndarray,
    rear_tyre: np.ndarray,
    pending: np.ndarray,
    state: np.ndarray,
    dt: float,
    mu: float,
    grade_rad: float,
):
    """The substep loop of one control cycle (:func:`arcrl_sumo.vehicle.model.advance`).

    Args:
        p: Packed vehicle parameters (:func:`pack_params`).
        front_tyre: Packed front tyre.
        rear_tyre: Packed rear tyre.
        pending: (n, 3) commands in the transport delay, the new one last: (release time
            [s], steering rate [rad/s], acceleration [m/s^2]).
        state: The state at the start (:data:`STATE_FIELDS`).
        dt: Cycle length [s].
        mu: Tyre-road friction [-].
        grade_rad: Road slope [rad].

    Returns:
        (x, y, yaw (unwrapped), vx, vy, yaw rate, steer, drive force, brake force, ax, ay,
        front lateral force, front slip, rear slip, ABS active, locked, traction limited,
        energy, distance, steering-rate command, acceleration command, commands released).
    """
    substeps = int(p[_SUBSTEPS])
    h = dt / substeps
    t = state[_S_TIME]
    rate_cmd, accel_cmd = state[_S_RATE_CMD], state[_S_ACCEL_CMD]

    m, iz = p[_MASS], p[_IZ]
    lf, lr = p[_LF], p[_LR]
    length = lf + lr
    hcg = p[_HCG]
    weight = m * GRAVITY
    cos_g, sin_g = math.cos(grade_rad), math.sin(grade_rad)
    drag_k = 0.5 * AIR_DENSITY * p[_CD] * p[_AREA]
    roll_force = p[_ROLL] * weight * cos_g
    decay_drive = math.exp(-h / p[_TAU_DRIVE])
    decay_brake = math.exp(-h / p[_TAU_BRAKE])
    fz_front_static, fz_rear_static = p[_FZ_FRONT], p[_FZ_REAR]
    v_kin, v_dyn = p[_V_KIN], p[_V_DYN]
    max_steer = p[_MAX_STEER]
    abs_enabled = p[_ABS] != 0.0
    share_f = p[_FRONT_SHARE]

    x, y, yaw = state[_S_X], state[_S_Y], state[_S_YAW]
    vx, vy, r = state[_S_VX], state[_S_VY], state[_S_YAW_RATE]
    steer = state[_S_STEER]
    f_drive, f_brake = state[_S_DRIVE], state[_S_BRAKE]
    ax, ay = state[_S_AX], state[_S_AY]
    fy_front = state[_S_FY_FRONT]
    energy, distance = state[_S_ENERGY], state[_S_DISTANCE]
    abs_active = locked = tcs = False
    kappa_f = kappa_r = 0.0
    released = 0
    count = pending.shape[0]

    for k in range(substeps):
        now = t + k * h
        while released < count and pending[released, 0] <= now + 1e-9:
            rate_cmd, accel_cmd = pending[released, 1], pending[released, 2]
            released += 1

        steer = min(max(steer + rate_cmd * h, -max_steer), max_steer)

        resist = drag_k * vx * vx + (roll_force if vx > 0.01 else 0.0) + weight * sin_g
        demand = m * accel_cmd + resist
        if demand >= 0.0:
            drive_limit = min(p[_MAX_DRIVE], p[_MAX_POWER] / max(vx, 1.0))
            drive_target, brake_target = min(demand, drive_limit), 0.0
        else:
            drive_target, brake_target = 0.0, min(-demand, p[_MAX_BRAKE])
        f_drive = drive_target + (f_drive - drive_target) * decay_drive
        f_brake = brake_target + (f_brake - brake_target) * decay_brake

        transfer = m * ax * hcg / length
        fz_f = max(weight * cos_g * lr / length - transfer, 0.05 * weight)
        fz_r = max(weight * cos_g * lf / length + transfer, 0.05 * weight)

        u = vx if vx > 0.5 else 0.5
        steer_eff = steer - p[_COMPLIANCE] * fy_front
        slip_weight = min(max((vx - v_kin) / (v_dyn - v_kin), 0.0), 1.0)
        alpha_f = slip_weight * (steer_eff - math.atan2(vy + lf * r, u))
        alpha_r = -slip_weight * math.atan2(vy - lr * r, u)
        fx_f, fy_f, kappa_f, limited_f, locked_f = axle_forces_kernel(
            f_drive - share_f * f_brake,
            alpha_f,
            fz_f,
            mu,
            front_tyre,
            abs_enabled,
            1.0,
            fz_front_static,
        )
        fx_r, fy_r, kappa_r, limited_r, locked_r = axle_forces_kernel(
            -(1.0 - share_f) * f_brake,
            alpha_r,
            fz_r,
            mu,
            rear_tyre,
            abs_enabled,
            p[_REAR_ABS],
            fz_rear_static,
        )
        fy_front = fy_f
        braking = f_brake > f_drive
        abs_active |= braking and abs_enabled and (limited_f or limited_r)
        locked |= locked_f or locked_r
        tcs |= not braking and limited_f

        cos_d, sin_d = math.cos(steer_eff), math.sin(steer_eff)
        drag = drag_k * vx * vx
        rolling = roll_force if vx > 0.01 else 0.0
        force_x = fx_f * cos_d - fy_f * sin_d + fx_r - drag - rolling - weight * sin_g
        force_y = fx_f * sin_d + fy_f * cos_d + fy_r
        moment = lf * (fx_f * sin_d + fy_f * cos_d) - lr * fy_r

        ax = force_x / m
        ay = force_y / m
        vx_new = vx + (ax + r * vy) * h
        vy_dyn = vy + (ay - r * vx) * h
        r_dyn = r + moment / iz * h
        if vx_new <= 0.0:
            vx_new, vy_dyn, r_dyn = 0.0, 0.0, 0.0
            ax = -vx / h
        weight_dyn = min(max((vx_new - v_kin) / (v_dyn - v_kin), 0.0), 1.0)
        if weight_dyn < 1.0:
            r_kin = vx_new * math.tan(steer_eff) / length
            vy_kin = r_kin * lr
            vy_dyn = weight_dyn * vy_dyn + (1.0 - weight_dyn) * vy_kin
            r_dyn = weight_dyn * r_dyn + (1.0 - weight_dyn) * r_kin

        drive_power = f_drive * vx
        regen_power = min(f_brake * vx, p[_MAX_REGEN]) * p[_REGEN_EFF]
        energy += (drive_power / p[_DRIVE_EFF] - regen_power) * h

        vx, vy, r = vx_new, vy_dyn, r_dyn
        yaw += r * h
        cos_y, sin_y = math.cos(yaw), math.sin(yaw)
        x += (vx * cos_y - vy * sin_y) * h
        y += (vx * sin_y + vy * cos_y) * h
        distance += hypot(vx, vy) * h

    return (
        x,
        y,
        yaw,
        vx,
        vy,
        r,
        steer,
        f_drive,
        f_brake,
        ax,
        ay,
        fy_front,
        kappa_f,
        kappa_r,
        abs_active,
        locked,
        tcs,
        energy,
        distance,
        rate_cmd,
        accel_cmd,
        released,
    )
