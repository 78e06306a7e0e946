"""Magic Formula tyre forces with combined slip (Pacejka, *Tire and Vehicle Dynamics*, 2012).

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
from typing import NamedTuple

from arcrl_sumo.vehicle.params import TyreParams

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
