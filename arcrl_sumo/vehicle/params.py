"""Parameters of the ego vehicle: a mid-size front-wheel-drive passenger car.

Values and where they come from:

- Mass, axle distances, yaw inertia and centre-of-gravity height are typical of a mid-size
  sedan (1.6 t, 2.8 m wheelbase, 57% front load). Yaw inertia follows the common estimate
  I_z ~ m * l_f * l_r (a dynamic index of 1; Rajamani, *Vehicle Dynamics and Control*,
  2nd ed., 2012, Ch. 2, uses data of the same order).
- Tyres: Pacejka Magic Formula (Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., 2012, Ch. 4).
  Shape factors C_y = 1.3 (lateral) and C_x = 1.55 (longitudinal) are in the range of that
  book's typical passenger-car values; the lateral shape gives a sliding force of ~0.89 of
  the peak, the longitudinal one a locked-wheel force of ~0.74 of the peak. Cornering and
  longitudinal stiffness are given per unit load (1/rad and 1/unit slip); as in MF-Tyre's
  friction scaling (lambda_mu), the friction coefficient scales the peak D while the
  stiffness B*C*D is kept, so a slippery road saturates earlier without a softer tyre.
  Cornering stiffness depends degressively on load (MF's sin(2 atan(F_z / (p_Ky2 F_z0)))
  with p_Ky2 = 2), so load transfer under braking does not make the car unstable.
- Combined slip: MF weighting functions G_x_alpha and G_y_kappa (Pacejka 2012, Sec. 4.3.2,
  the cos(C atan(B x)) form without shift terms), with coefficients of the order of the
  book's PAC2002 example passenger-car tyre.
- Powertrain: a 110 kW drive limited to the available force at speed, first-order lags of
  0.35 s (drive) and 0.10 s (hydraulic brake build-up), brake share 75% front (front axle
  locks first, as brake proportioning intends), 60% regeneration efficiency. ABS holds the
  front wheels at the friction peak and the rear at 60% of the peak slip (rear-axle
  stability control, at about 7% less rear braking force).
- Resistances: drag coefficient 0.29, frontal area 2.2 m^2, rolling resistance 0.012.
- Steering: road-wheel angle limit 0.55 rad (31.5 deg), rate limit 0.6 rad/s (about 500
  deg/s at the steering wheel with a 15:1 ratio), compliance 2e-6 rad/N (about 0.11 deg of
  road-wheel angle lost per kN of front lateral force).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2]."""

AIR_DENSITY = 1.225
"""Air density at sea level, 15 deg C [kg/m^3]."""


@dataclass(frozen=True)
class TyreParams:
    """Magic Formula coefficients of one axle's tyres (both tyres lumped).

    Attributes:
        cornering_stiffness_per_load: Cornering stiffness over vertical load [1/rad].
        longitudinal_stiffness_per_load: Longitudinal slip stiffness over vertical load [-].
        shape_lateral: Magic Formula C for lateral force [-].
        shape_longitudinal: Magic Formula C for longitudinal force [-].
        curvature_lateral: Magic Formula E for lateral force [-] (must be < 1).
        stiffness_load_shape: MF p_Ky2: cornering stiffness grows with load as
            sin(2 atan(F_z / (p_Ky2 F_z0))), degressively, normalised to the static axle
            load F_z0 [-].
        curvature_longitudinal: Magic Formula E for longitudinal force [-] (0 keeps the
            slip-from-force inversion closed-form).
        combined_bx1: r_Bx1 of the G_x_alpha weighting [-].
        combined_bx2: r_Bx2 of the G_x_alpha weighting [-].
        combined_cx1: r_Cx1 of the G_x_alpha weighting [-].
        combined_by1: r_By1 of the G_y_kappa weighting [-].
        combined_by2: r_By2 of the G_y_kappa weighting [-].
        combined_cy1: r_Cy1 of the G_y_kappa weighting [-].
    """

    cornering_stiffness_per_load: float
    longitudinal_stiffness_per_load: float = 20.0
    shape_lateral: float = 1.3
    shape_longitudinal: float = 1.55
    curvature_lateral: float = -0.5
    stiffness_load_shape: float = 2.0
    curvature_longitudinal: float = 0.0
    combined_bx1: float = 12.35
    combined_bx2: float = 10.77
    combined_cx1: float = 1.09
    combined_by1: float = 6.46
    combined_by2: float = 4.20
    combined_cy1: float = 1.08

    def __post_init__(self) -> None:
        _positive(
            self,
            "cornering_stiffness_per_load",
            "longitudinal_stiffness_per_load",
            "stiffness_load_shape",
        )
        if not 1.0 < self.shape_lateral < 2.0 or not 1.0 < self.shape_longitudinal < 2.0:
            raise ValueError("TyreParams: shape factors must lie in (1, 2) to have a peak")
        if self.curvature_lateral >= 1.0 or self.curvature_longitudinal >= 1.0:
            raise ValueError("TyreParams: curvature factors E must be < 1")
        if self.curvature_longitudinal != 0.0:
            raise ValueError("TyreParams: curvature_longitudinal must be 0 (closed-form slip)")

    def peak_slip(self, mu: float) -> float:
        """Longitudinal slip of the peak force on a road of friction ``mu`` [-].

        With E_x = 0 the pure-slip force D sin(C atan(B kappa)) peaks where
        C atan(B kappa) = pi / 2; B = K / (C D) with K = c_kappa F_z and D = mu F_z.
        """
        b = self.longitudinal_stiffness_per_load / (self.shape_longitudinal * mu)
        return math.tan(math.pi / (2.0 * self.shape_longitudinal)) / b


@dataclass(frozen=True)
class VehicleParams:
    """A complete parameter set of the single-track ego model.

    Attributes:
        mass_kg: Vehicle mass with driver [kg].
        yaw_inertia_kgm2: Yaw moment of inertia [kg m^2].
        cg_to_front_m: Centre of gravity to front axle [m].
        cg_to_rear_m: Centre of gravity to rear axle [m].
        cg_height_m: Centre-of-gravity height (longitudinal load transfer) [m].
        front_tyre: Front axle tyres.
        rear_tyre: Rear axle tyres.
        max_power_w: Peak drive power at the wheels [W].
        max_drive_force_n: Drive force limit at low speed [N].
        max_brake_force_n: Total brake force the hydraulics can apply [N].
        brake_front_share: Share of brake force on the front axle [-].
        rear_abs_slip_fraction: Share of the peak slip at which ABS holds the rear wheels
            [-]; below 1 keeps rear lateral grip (stability) at a small cost in braking.
        drive_time_constant_s: First-order lag of delivered drive force [s].
        brake_time_constant_s: First-order lag of delivered brake force [s].
        drag_coefficient: Aerodynamic drag coefficient c_d [-].
        frontal_area_m2: Frontal area [m^2].
        rolling_resistance: Rolling resistance coefficient [-].
        drivetrain_efficiency: Battery-to-wheel efficiency when driving [-].
        regen_efficiency: Wheel-to-battery efficiency of regenerative braking [-].
        max_regen_power_w: Regenerative braking power limit [W].
        max_steer_rad: Road-wheel steering angle limit [rad].
        max_steer_rate_rad_s: Road-wheel steering rate limit [rad/s].
        steer_compliance_rad_per_n: Effective wheel angle lost per newton of front lateral
            force [rad/N].
        min_accel_mps2: Most negative acceleration command (full braking) [m/s^2].
        max_accel_mps2: Largest acceleration command [m/s^2].
        actuation_delay_s: Transport delay between command and actuators [s]; rounded to
            the integration substep.
        substeps: Fixed integration substeps per control cycle [-].
        kinematic_below_mps: Speed under which the model is purely kinematic [m/s].
        dynamic_above_mps: Speed over which the model is purely dynamic [m/s]; in between
            the two are blended linearly.
        abs_enabled: Anti-lock braking (a test switch; on in every scenario).
        length_m: Body length, bumper to bumper [m].
        width_m: Body width [m].
        front_overhang_m: Front axle to the front bumper [m].
    """

    mass_kg: float = 1600.0
    yaw_inertia_kgm2: float = 3072.0
    cg_to_front_m: float = 1.20
    cg_to_rear_m: float = 1.60
    cg_height_m: float = 0.55
    front_tyre: TyreParams = field(default_factory=lambda: TyreParams(12.0))
    rear_tyre: TyreParams = field(default_factory=lambda: TyreParams(18.0))
    max_power_w: float = 110_000.0
    max_drive_force_n: float = 6500.0
    max_brake_force_n: float = 20_000.0
    brake_front_share: float = 0.75
    rear_abs_slip_fraction: float = 0.6
    drive_time_constant_s: float = 0.35
    brake_time_constant_s: float = 0.10
    drag_coefficient: float = 0.29
    frontal_area_m2: float = 2.2
    rolling_resistance: float = 0.012
    drivetrain_efficiency: float = 0.90
    regen_efficiency: float = 0.60
    max_regen_power_w: float = 60_000.0
    max_steer_rad: float = 0.55
    max_steer_rate_rad_s: float = 0.6
    steer_compliance_rad_per_n: float = 2.0e-6
    min_accel_mps2: float = -11.0
    max_accel_mps2: float = 4.0
    actuation_delay_s: float = 0.05
    substeps: int = 4
    kinematic_below_mps: float = 2.0
    dynamic_above_mps: float = 4.0
    abs_enabled: bool = True
    length_m: float = 4.8
    width_m: float = 1.85
    front_overhang_m: float = 0.95

    def __post_init__(self) -> None:
        _positive(
            self,
            "mass_kg",
            "yaw_inertia_kgm2",
            "cg_to_front_m",
            "cg_to_rear_m",
            "cg_height_m",
            "max_power_w",
            "max_drive_force_n",
            "max_brake_force_n",
            "drive_time_constant_s",
            "brake_time_constant_s",
            "max_steer_rad",
            "max_steer_rate_rad_s",
            "max_accel_mps2",
            "substeps",
            "length_m",
            "width_m",
        )
        for name in (
            "brake_front_share",
            "rear_abs_slip_fraction",
            "drivetrain_efficiency",
            "regen_efficiency",
        ):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"VehicleParams: {name} must lie in [0, 1]")
        if self.min_accel_mps2 >= 0.0:
            raise ValueError("VehicleParams: min_accel_mps2 must be negative")
        if self.actuation_delay_s < 0.0 or self.steer_compliance_rad_per_n < 0.0:
            raise ValueError("VehicleParams: actuation_delay_s and compliance must be >= 0")
        if not 0.0 < self.kinematic_below_mps < self.dynamic_above_mps:
            raise ValueError("VehicleParams: need 0 < kinematic_below_mps < dynamic_above_mps")
        if self.front_overhang_m < 0.0 or self.wheelbase_m + self.front_overhang_m > self.length_m:
            raise ValueError(
                "VehicleParams: front_overhang_m must be >= 0 and the wheelbase plus it "
                "within length_m"
            )

    @property
    def wheelbase_m(self) -> float:
        """Axle distance l_f + l_r [m]."""
        return self.cg_to_front_m + self.cg_to_rear_m

    @property
    def cg_to_front_bumper_m(self) -> float:
        """Centre of gravity to the front bumper, l_f + front overhang [m]."""
        return self.cg_to_front_m + self.front_overhang_m

    @property
    def cg_ahead_of_centre_m(self) -> float:
        """How far the centre of gravity lies ahead of the body's centre [m]."""
        return self.cg_to_front_bumper_m - 0.5 * self.length_m

    def static_axle_loads(self) -> tuple[float, float]:
        """Front and rear vertical loads at rest on a level road [N]."""
        weight = self.mass_kg * GRAVITY
        return (
            weight * self.cg_to_rear_m / self.wheelbase_m,
            weight * self.cg_to_front_m / self.wheelbase_m,
        )

    def cornering_stiffness(self) -> tuple[float, float]:
        """Front and rear axle cornering stiffness at static load [N/rad]."""
        front, rear = self.static_axle_loads()
        return (
            self.front_tyre.cornering_stiffness_per_load * front,
            self.rear_tyre.cornering_stiffness_per_load * rear,
        )

    def understeer_gradient(self) -> float:
        """Linear single-track understeer gradient, compliance steer included [rad/(m/s^2)].

        K = m / L * (l_r / C_f - l_f / C_r) + k_c * m * l_r / L, where the last term is the
        compliance: the front lateral force in a steady turn, m a_y l_r / L, costs k_c of
        wheel angle per newton.
        """
        c_front, c_rear = self.cornering_stiffness()
        m, length = self.mass_kg, self.wheelbase_m
        tyre = m / length * (self.cg_to_rear_m / c_front - self.cg_to_front_m / c_rear)
        return tyre + self.steer_compliance_rad_per_n * m * self.cg_to_rear_m / length


def _positive(obj: object, *names: str) -> None:
    known = {f.name for f in fields(obj)}  # type: ignore[arg-type]
    for name in names:
        assert name in known, name
        value = getattr(obj, name)
        if not value > 0:
            raise ValueError(f"{type(obj).__name__}: {name} must be > 0, got {value}")
