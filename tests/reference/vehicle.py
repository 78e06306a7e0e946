"""Plain-Python reference of the ego model's kernels (:mod:`arcrl_sumo.vehicle.kernels`).

:func:`advance_reference` is one control cycle of the single-track model (the equations
are in :mod:`arcrl_sumo.vehicle.model`'s docstring) and :func:`axle_forces` the
combined-slip Magic Formula tyre of one axle. The compiled ``advance_kernel`` and
``axle_forces_kernel`` must give bitwise the same numbers (tests/test_vehicle.py).

Tyres (Pacejka, *Tire and Vehicle Dynamics*, 2012):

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
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

from arcrl_sumo.vehicle.model import VehicleAction, VehicleState, _checked_inputs
from arcrl_sumo.vehicle.params import AIR_DENSITY, GRAVITY, TyreParams, VehicleParams

_HALF_PI = 0.5 * math.pi


class AxleForces(NamedTuple):
    """Tyre forces of one axle in the wheel frame.

    Attributes:
        longitudinal_n: Force along the wheel heading [N] (negative is braking).
        lateral_n: Force across the wheel heading [N] (positive to the left).
        slip_ratio: Longitudinal slip kappa [-] (-1 is a locked wheel).
        limited: True when ABS/TCS held the slip at the peak, or the wheel locked.
        locked: True when the wheel is locked (only possible with ABS off).
    """

    longitudinal_n: float
    lateral_n: float
    slip_ratio: float
    limited: bool
    locked: bool


def cornering_stiffness(fz: float, fz_nominal: float, tyre: TyreParams) -> float:
    """Cornering stiffness K_y [N/rad] at load ``fz``, exact at the nominal load.

    K_y = c_alpha F_z0 sin(2 atan(F_z / (p_Ky2 F_z0))) / sin(2 atan(1 / p_Ky2)).
    """
    shape = tyre.stiffness_load_shape
    scale = math.sin(2.0 * math.atan(fz / (shape * fz_nominal)))
    return tyre.cornering_stiffness_per_load * fz_nominal * scale / _load_norm(shape)


_NORMS: dict[float, float] = {}


def _load_norm(shape: float) -> float:
    norm = _NORMS.get(shape)
    if norm is None:
        norm = _NORMS[shape] = math.sin(2.0 * math.atan(1.0 / shape))
    return norm


def pure_lateral(
    alpha: float, fz: float, mu: float, tyre: TyreParams, fz_nominal: float | None = None
) -> float:
    """Pure-slip lateral force F_y0 [N] at slip angle ``alpha`` [rad] and load ``fz`` [N].

    ``fz_nominal`` is the load at which the cornering stiffness is c_alpha * F_z (default:
    ``fz`` itself, i.e. exactly proportional).
    """
    c = tyre.shape_lateral
    stiffness = cornering_stiffness(fz, fz_nominal or fz, tyre)
    b = stiffness / (c * mu * fz)
    e = tyre.curvature_lateral
    bx = b * alpha
    return mu * fz * math.sin(c * math.atan(bx - e * (bx - math.atan(bx))))


def pure_longitudinal(kappa: float, fz: float, mu: float, tyre: TyreParams) -> float:
    """Pure-slip longitudinal force F_x0 [N] at slip ratio ``kappa`` (E_x = 0)."""
    c = tyre.shape_longitudinal
    b = tyre.longitudinal_stiffness_per_load / (c * mu)
    return mu * fz * math.sin(c * math.atan(b * kappa))


def weight_x(alpha: float, kappa: float, tyre: TyreParams) -> float:
    """Combined-slip weighting G_x_alpha of the longitudinal force [-]."""
    b = tyre.combined_bx1 * math.cos(math.atan(tyre.combined_bx2 * kappa))
    return math.cos(tyre.combined_cx1 * math.atan(b * alpha))


def weight_y(alpha: float, kappa: float, tyre: TyreParams) -> float:
    """Combined-slip weighting G_y_kappa of the lateral force [-]."""
    b = tyre.combined_by1 * math.cos(math.atan(tyre.combined_by2 * alpha))
    return math.cos(tyre.combined_cy1 * math.atan(b * kappa))


def axle_forces(
    demand_n: float,
    alpha: float,
    fz: float,
    mu: float,
    tyre: TyreParams,
    abs_enabled: bool,
    abs_slip_fraction: float = 1.0,
    fz_nominal: float | None = None,
) -> AxleForces:
    """Forces of an axle asked for ``demand_n`` of longitudinal force at slip angle ``alpha``.

    Args:
        demand_n: Demanded longitudinal force [N] (drive positive, brake negative).
        alpha: Slip angle [rad].
        fz: Vertical load [N] (> 0).
        mu: Tyre-road friction coefficient [-] (> 0).
        tyre: Tyre coefficients.
        abs_enabled: Whether anti-lock braking holds the slip at the peak.
        abs_slip_fraction: Share of the peak slip that ABS holds when braking (rear axles
            are held below the peak for lateral stability).
        fz_nominal: Static load of the axle [N] (cornering stiffness reference).

    Returns:
        The delivered forces and slip.
    """
    c = tyre.shape_longitudinal
    b = tyre.longitudinal_stiffness_per_load / (c * mu)
    peak = mu * fz
    # Two passes: G_x_alpha depends weakly on kappa, start from kappa = 0.
    kappa = 0.0
    limited = False
    for _ in range(2):
        share = demand_n / (peak * weight_x(alpha, kappa, tyre))
        if -0.999 < share < 0.999:
            kappa = math.tan(math.asin(share) / c) / b
            limited = False
        else:
            limited = True
            break
    if limited and demand_n < 0.0 and not abs_enabled:
        # A locked wheel slides: its friction force opposes the contact-point velocity,
        # whatever way the wheel points, so it brakes but cannot steer.
        sliding = -peak * math.sin(c * math.atan(-b))
        return AxleForces(-sliding * math.cos(alpha), sliding * math.sin(alpha), -1.0, True, True)
    if limited:
        target = abs_slip_fraction if demand_n < 0.0 else 1.0
        kappa = math.copysign(target * math.tan(_HALF_PI / c) / b, demand_n)
    fx = peak * math.sin(c * math.atan(b * kappa)) * weight_x(alpha, kappa, tyre)
    fy = pure_lateral(alpha, fz, mu, tyre, fz_nominal) * weight_y(alpha, kappa, tyre)
    resultant = math.hypot(fx, fy)
    if resultant > peak:  # the weighting functions may overshoot the friction circle a little
        fx, fy = fx * peak / resultant, fy * peak / resultant
    return AxleForces(fx, fy, kappa, limited, False)


def advance_reference(
    params: VehicleParams,
    state: VehicleState,
    action: VehicleAction | Sequence[float],
    dt: float,
    mu: float,
    grade_rad: float = 0.0,
) -> VehicleState:
    """One control cycle of ``dt`` seconds from ``state``, in plain Python.

    :func:`arcrl_sumo.vehicle.model.advance` runs the same arithmetic compiled and must
    return bitwise the same state; this readable form is what the equations of
    :mod:`arcrl_sumo.vehicle.model` describe.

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
    # The input checks are not the arithmetic under test: the package's own.
    steer_rate_in, accel_in = _checked_inputs(params, action, dt, mu)
    p = params

    h = dt / p.substeps
    t = state.time_s
    pending = [*state.pending, (t + p.actuation_delay_s, steer_rate_in, accel_in)]
    rate_cmd, accel_cmd = state.steer_rate_cmd, state.accel_cmd

    m, iz = p.mass_kg, p.yaw_inertia_kgm2
    lf, lr = p.cg_to_front_m, p.cg_to_rear_m
    length = lf + lr
    hcg = p.cg_height_m
    weight = m * GRAVITY
    cos_g, sin_g = math.cos(grade_rad), math.sin(grade_rad)
    drag_k = 0.5 * AIR_DENSITY * p.drag_coefficient * p.frontal_area_m2
    roll_force = p.rolling_resistance * weight * cos_g
    decay_drive = math.exp(-h / p.drive_time_constant_s)
    decay_brake = math.exp(-h / p.brake_time_constant_s)
    front_tyre, rear_tyre = p.front_tyre, p.rear_tyre
    fz_front_static, fz_rear_static = p.static_axle_loads()
    v_kin, v_dyn = p.kinematic_below_mps, p.dynamic_above_mps

    x, y, yaw = state.x_m, state.y_m, state.yaw_rad
    vx, vy, r = state.vx_mps, state.vy_mps, state.yaw_rate_rps
    steer = state.steer_rad
    f_drive, f_brake = state.drive_force_n, state.brake_force_n
    ax, ay = state.ax_mps2, state.ay_mps2
    fy_front = state.front_lateral_force_n
    energy, distance = state.energy_j, state.distance_m
    abs_active = locked = tcs = False
    kappa_f = kappa_r = 0.0

    for k in range(p.substeps):
        now = t + k * h
        while pending and pending[0][0] <= now + 1e-9:  # transport delay
            _, rate_cmd, accel_cmd = pending.pop(0)

        # Steering actuator: rate and angle limits.
        steer = min(max(steer + rate_cmd * h, -p.max_steer_rad), p.max_steer_rad)

        # Powertrain and brakes: feed-forward demand, split, first-order lags.
        resist = drag_k * vx * vx + (roll_force if vx > 0.01 else 0.0) + weight * sin_g
        demand = m * accel_cmd + resist
        if demand >= 0.0:
            drive_limit = min(p.max_drive_force_n, p.max_power_w / max(vx, 1.0))
            drive_target, brake_target = min(demand, drive_limit), 0.0
        else:
            drive_target, brake_target = 0.0, min(-demand, p.max_brake_force_n)
        f_drive = drive_target + (f_drive - drive_target) * decay_drive
        f_brake = brake_target + (f_brake - brake_target) * decay_brake

        # Axle loads with longitudinal load transfer (a_x from the previous substep).
        transfer = m * ax * hcg / length
        fz_f = max(weight * cos_g * lr / length - transfer, 0.05 * weight)
        fz_r = max(weight * cos_g * lf / length + transfer, 0.05 * weight)

        # Slip angles, faded out with the kinematic blend: at walking pace the wheels roll
        # where they point (the kinematic motion below), and a slip angle taken from a
        # floored speed would be a spurious lateral force that holds a car with its wheels
        # turned at rest. The speed floor only guards the division.
        u = vx if vx > 0.5 else 0.5
        steer_eff = steer - p.steer_compliance_rad_per_n * fy_front
        slip_weight = min(max((vx - v_kin) / (v_dyn - v_kin), 0.0), 1.0)
        alpha_f = slip_weight * (steer_eff - math.atan2(vy + lf * r, u))
        alpha_r = -slip_weight * math.atan2(vy - lr * r, u)
        share_f = p.brake_front_share
        front = axle_forces(
            f_drive - share_f * f_brake,
            alpha_f,
            fz_f,
            mu,
            front_tyre,
            p.abs_enabled,
            1.0,
            fz_front_static,
        )
        rear = axle_forces(
            -(1.0 - share_f) * f_brake,
            alpha_r,
            fz_r,
            mu,
            rear_tyre,
            p.abs_enabled,
            p.rear_abs_slip_fraction,
            fz_rear_static,
        )
        fx_f, fy_f = front.longitudinal_n, front.lateral_n
        fx_r, fy_r = rear.longitudinal_n, rear.lateral_n
        fy_front = fy_f
        kappa_f, kappa_r = front.slip_ratio, rear.slip_ratio
        braking = f_brake > f_drive
        abs_active |= braking and p.abs_enabled and (front.limited or rear.limited)
        locked |= front.locked or rear.locked
        tcs |= not braking and front.limited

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
            # At rest: brakes and static friction hold the car; no rolling backwards.
            vx_new, vy_dyn, r_dyn = 0.0, 0.0, 0.0
            ax = -vx / h
        # Kinematic blend at low speed (no slip-angle singularity at standstill).
        weight_dyn = min(max((vx_new - v_kin) / (v_dyn - v_kin), 0.0), 1.0)
        if weight_dyn < 1.0:
            r_kin = vx_new * math.tan(steer_eff) / length
            vy_kin = r_kin * lr
            vy_dyn = weight_dyn * vy_dyn + (1.0 - weight_dyn) * vy_kin
            r_dyn = weight_dyn * r_dyn + (1.0 - weight_dyn) * r_kin

        # Energy: drive power over drivetrain efficiency, minus regenerated brake power.
        drive_power = f_drive * vx
        regen_power = min(f_brake * vx, p.max_regen_power_w) * p.regen_efficiency
        energy += (drive_power / p.drivetrain_efficiency - regen_power) * h

        # Semi-implicit update of the pose with the new velocities.
        vx, vy, r = vx_new, vy_dyn, r_dyn
        yaw += r * h
        cos_y, sin_y = math.cos(yaw), math.sin(yaw)
        x += (vx * cos_y - vy * sin_y) * h
        y += (vx * sin_y + vy * cos_y) * h
        distance += math.hypot(vx, vy) * h

    return VehicleState(
        time_s=t + dt,
        x_m=x,
        y_m=y,
        yaw_rad=math.remainder(yaw, 2.0 * math.pi),
        vx_mps=vx,
        vy_mps=vy,
        yaw_rate_rps=r,
        steer_rad=steer,
        drive_force_n=f_drive,
        brake_force_n=f_brake,
        ax_mps2=ax,
        ay_mps2=ay,
        front_lateral_force_n=fy_front,
        front_slip=kappa_f,
        rear_slip=kappa_r,
        abs_active=abs_active,
        wheels_locked=locked,
        traction_limited=tcs,
        energy_j=energy,
        distance_m=distance,
        steer_rate_cmd=rate_cmd,
        accel_cmd=accel_cmd,
        pending=tuple(pending),
    )
