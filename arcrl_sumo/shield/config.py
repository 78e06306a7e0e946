"""The shield's parameters: fixed before any test, independent of the policy and the reward.

Nothing here is learned or adapted online except the per-track uncertainty multiplier,
whose rule (shrink only after 10 consistent estimates, expand at once) is itself fixed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from arcrl_sumo.vehicle import GRAVITY


@dataclass(frozen=True)
class ShieldConfig:
    """Every constant of the shield, with its unit.

    Attributes:
        alpha_h: Discrete-time barrier rate alpha_h in (0, 1]: each barrier may shrink by at
            most this fraction per cycle, h(f(s, a)) >= (1 - alpha_h) h(s) (Eq. 13) [-].
        barrier_cap_m: The decay condition holds min(h(s), cap) rather than h(s): a barrier
            far from danger may shrink faster than alpha_h, to 0.8 cap in one cycle [m].
        weight_steer_rate: W[0, 0], cost of a steering-rate correction [1/(rad/s)^2].
        weight_accel: W[1, 1], cost of an acceleration correction [1/(m/s^2)^2].
        slack_penalty: rho, L1 penalty on the barrier slacks xi [1/m].
        sqp_iterations: Re-linearisations at the solution while the (nonlinear) barrier
            conditions are violated there (sequential QP steps) [-].
        sqp_tolerance_m: Violation of a barrier condition at the solution, beyond its slack,
            that triggers another SQP step [m].
        slack_threshold_m: A solution needing more slack than this on any barrier is
            infeasible: the emergency controller takes over [m].
        handover_tolerance_m: A hard barrier (collision, lane) that a projected action
            leaves below minus this, and below its value now, hands over to the emergency
            command where that does better [m].
        budget_s: Time budget of one shield cycle (tubes, barriers, QP); a QP cycle
            slower than this is discarded for the emergency command [s].
        budget_mode: What an overrun of ``budget_s`` does. ``record`` (the default, for
            simulation and evaluation): the cycle's wall and CPU times are measured and an
            overrun is recorded (``ShieldReport.overrun``, counted per episode), never acted
            on, so an episode is a function of its seed alone, whatever the machine's load.
            ``cpu``: a QP cycle over the budget in the thread's CPU time is replaced (a
            preemption by another process is not the shield being late). ``wall``: the same
            on wall time (a dedicated real-time core, where the two coincide).
        delay_s: Actuation delay covered by the prediction: the candidate command acts from
            this time on, the previous one before it (transport delay plus brake and drive
            lags, over-approximated) [s].
        horizon_s: Shortest look-ahead of the barriers after the delay; longer where the
            ego needs longer to stop under the backup braking [s].
        knots: Time knots on the look-ahead (the first at its start) [-].
        ego_backup_decel_fraction: The ego's braking in the barriers' backup manoeuvre is
            this fraction of the friction limit mu g [-].
        backup_steer_rate_rps: In the backup manoeuvre the wheel turns towards the lane's
            curvature-keeping angle atan(L kappa) at this rate (half the steering-rate
            limit; the emergency and backup commands turn it that way): a wheel held at
            0.02 rad over a 25 m braking distance would predict 2 m of drift on a
            straight road [rad/s].
        agent_brake_fraction: Other vehicles may brake at up to this fraction of mu g [-].
        agent_max_accel_mps2: Other vehicles may accelerate at up to this [m/s^2].
        agent_heading_rate_rps: Other vehicles may turn at up to this heading rate [rad/s].
        agent_lateral_cap_m: Lateral growth of a tube (heading rate and lateral velocity
            uncertainty together) is capped here: vehicles keep their lane over the short
            horizon; a lane change shows in their next velocity estimates [m].
        position_sigmas: Position inflation in standard deviations of the largest
            eigenvalue of the position covariance [-].
        velocity_sigmas: Velocity inflation (times the elapsed time) in standard
            deviations of the largest eigenvalue of the velocity covariance [-].
        velocity_sigma_cap_mps: Velocity standard deviations above this are taken as this:
            a track perception has just initialised carries an uninformative velocity prior
            (10 m/s) whose tube would cover the whole road ahead [m/s].
        min_existence: Tracks less likely than this to exist are not constrained [-].
        collision_margin_m: Separation kept on top of the tubes [m].
        ego_circles: Circles covering the ego's footprint (along its length) [-].
        max_collision_rows: Most tracks constrained in one QP (the most critical ones) [-].
        lane_allowance_m: The ego's corners may reach this far beyond the lane edge (over a
            lane marking, inside the road) [m].
        signal_margin_m: Stop this far before the stop line [m].
        signal_probability: Constrain the stop line when p_red + p_amber exceeds this [-].
        emergency_decel_fraction: Emergency braking command as a fraction of mu g (ABS
            holds the wheels at the friction peak) [-].
        emergency_lateral_gain: Stanley gain of the emergency lane keeping [-].
        emergency_steer_gain: Steering-rate gain towards the lane-keeping angle [1/s]:
            about 1 / ``delay_s``, so the rate, held for the delay as the barriers predict
            every command, brings the wheel to the target rather than past it.
        friction_decel_fraction: Commands below -fraction * mu g are pointless (friction
            limit) and are clipped by the actuator box [-].
        correction_rate_steer: Most change of the steering-rate correction per cycle
            [rad/s].
        correction_rate_accel: Most change of the acceleration correction per cycle
            [m/s^2].
        command_rate_steer: Most change of the projected steering-rate command per cycle
            [rad/s].
        command_rate_accel: Most change of the projected acceleration command per cycle
            [m/s^2].
        margin_min: Smallest uncertainty multiplier (nominal inflation) [-].
        margin_max: Largest multiplier, used for new tracks and after a miss or spike [-].
        margin_shrink: Factor applied to the multiplier after each run of consistent
            estimates [-].
        consistent_needed: Consecutive consistent estimates before a shrink [-].
        residual_spike_sigmas: A position innovation above this many standard deviations
            is a residual spike [-].
    """

    alpha_h: float = 0.2
    barrier_cap_m: float = 1.0
    weight_steer_rate: float = 25.0
    weight_accel: float = 1.0
    slack_penalty: float = 1000.0
    sqp_iterations: int = 2
    sqp_tolerance_m: float = 0.02
    slack_threshold_m: float = 0.3
    handover_tolerance_m: float = 0.01
    budget_s: float = 0.004
    budget_mode: str = "record"
    delay_s: float = 0.35
    horizon_s: float = 1.5
    knots: int = 5
    ego_backup_decel_fraction: float = 0.75
    backup_steer_rate_rps: float = 0.3
    agent_brake_fraction: float = 0.9
    agent_max_accel_mps2: float = 2.0
    agent_heading_rate_rps: float = 0.25
    agent_lateral_cap_m: float = 0.4
    position_sigmas: float = 2.0
    velocity_sigmas: float = 2.0
    velocity_sigma_cap_mps: float = 0.5
    min_existence: float = 0.3
    collision_margin_m: float = 0.2
    ego_circles: int = 5
    max_collision_rows: int = 10
    lane_allowance_m: float = 0.3
    signal_margin_m: float = 1.0
    signal_probability: float = 0.5
    emergency_decel_fraction: float = 1.0
    emergency_lateral_gain: float = 1.5
    emergency_steer_gain: float = 3.0
    friction_decel_fraction: float = 1.0
    correction_rate_steer: float = 0.3
    correction_rate_accel: float = 4.0
    command_rate_steer: float = 0.6
    command_rate_accel: float = 6.0
    margin_min: float = 1.0
    margin_max: float = 2.0
    margin_shrink: float = 0.8
    consistent_needed: int = 10
    residual_spike_sigmas: float = 3.0

    def __post_init__(self) -> None:
        if self.budget_mode not in ("record", "cpu", "wall"):
            raise ValueError(
                f"ShieldConfig: budget_mode must be record, cpu or wall, got {self.budget_mode!r}"
            )
        if not 0.0 < self.alpha_h <= 1.0:
            raise ValueError(f"ShieldConfig: alpha_h must lie in (0, 1], got {self.alpha_h}")
        if self.knots < 2 or self.ego_circles < 1 or self.max_collision_rows < 1:
            raise ValueError("ShieldConfig: knots >= 2, ego_circles >= 1, rows >= 1")
        for name in (
            "weight_steer_rate",
            "weight_accel",
            "slack_penalty",
            "budget_s",
            "horizon_s",
            "ego_backup_decel_fraction",
            "agent_brake_fraction",
            "correction_rate_steer",
            "correction_rate_accel",
            "command_rate_steer",
            "command_rate_accel",
            "margin_min",
        ):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"ShieldConfig: {name} must be > 0")
        if not self.margin_min <= self.margin_max or not 0.0 < self.margin_shrink < 1.0:
            raise ValueError("ShieldConfig: need margin_min <= margin_max, 0 < shrink < 1")

    @property
    def rows(self) -> int:
        """Fixed number of barrier rows of the QP: collision rows, two lane edges, signal."""
        return self.max_collision_rows + 3


def friction_decel(fraction: float, friction: float, grade_rad: float) -> float:
    """Deceleration available at ``fraction`` of the friction limit on a grade [m/s^2].

    Uphill the grade helps braking: b = g (fraction mu cos(grade) + sin(grade)), at least
    0.5 m/s^2.
    """
    b = GRAVITY * (fraction * friction * math.cos(grade_rad) + math.sin(grade_rad))
    return max(b, 0.5)
