"""Barrier functions h_j (metres, h >= 0 safe) and their linearisation in the action.

Each barrier is evaluated on the ego's backup footprint (:mod:`arcrl_sumo.shield.tubes`):

- **collision** (one per track): smallest signed distance between the ego circles and the
  track's reachable tube over the knots, minus ``collision_margin_m``. Tracks entirely
  behind the ego's rear and moving its way are left out (a follower's responsibility, as
  in RSS), as are tracks that cannot come near the ego on the horizon (prefilter).
- **lane_left / lane_right**: how far each corner of the ego box stays inside the edge of
  the road the route may use (its lane; on an edge where the route changes lanes, every
  lane from the entry to the driven one, wherever in traffic the change is made) plus
  ``lane_allowance_m``, from the local reference-path polyline (map geometry).
- **signal**: distance to the stop line minus the backup braking distance (v^2 / (2 b)
  after the brake lag) minus ``signal_margin_m``, when p_red + p_amber exceeds
  ``signal_probability``. If not even braking at the friction limit stops the ego before
  the line (the amber dilemma), the line is not constrained: the ego goes through; between
  the two the barrier is negative and the QP brakes as hard as its box allows.

Linearisation: forward differences over the batch of the prediction, the proposal a0 and
one step of ``FD_STEP`` in each component, give h(f(s, a)) ~ h(f(s, a0)) + g (a - a0)
(with a secant to full braking where the proposal overlaps a tube, see :func:`linearise`);
the shield re-linearises at the QP solution (SQP steps). The
discrete-time barrier condition (Eq. 13) h(f(s, a)) + (alpha_h - 1) h(s) >= -xi becomes the
QP row g a + xi >= r with r = (1 - alpha_h) h(s) - h(f(s, a0)) + g a0; h(s) is capped at
``barrier_cap_m`` there, and the condition never asks more than full braking achieves
(:func:`violation_of`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from arcrl_sumo.contract.packs import pack
from arcrl_sumo.shield import kernels
from arcrl_sumo.shield.config import ShieldConfig
from arcrl_sumo.shield.inputs import LaneGeometry
from arcrl_sumo.shield.tubes import (
    STILL_SPEED_MPS,
    EgoPrediction,
    TrackArrays,
    TubeSet,
    ego_corner_geometry,
)
from arcrl_sumo.vehicle import VehicleParams, VehicleState

FD_STEP_STEER_RATE = 0.05
"""Finite-difference step of the steering rate [rad/s]."""

FD_STEP_ACCEL = 0.5
"""Finite-difference step of the acceleration [m/s^2]. It goes up: below a standstill more
braking changes nothing, so a step down would read a zero gradient exactly where
accelerating matters most."""

FD_STEP = np.array([FD_STEP_STEER_RATE, FD_STEP_ACCEL])
"""Both finite-difference steps: steering rate [rad/s] and acceleration [m/s^2]."""


class Linearised(NamedTuple):
    """Barrier rows linearised around the proposal.

    Attributes:
        gradient: g, shape (n, 2).
        rhs: r, shape (n,).
        violation: (1 - alpha_h) h(s) - h(f(s, a0)): > 0 where the proposal violates.
        h_now: h(s), shape (n,).
    """

    gradient: np.ndarray
    rhs: np.ndarray
    violation: np.ndarray
    h_now: np.ndarray


def candidates_for(proposal: np.ndarray, full_brake: float) -> np.ndarray:
    """The batch of the linearisation: a0, a0 + step_u, a0 + step_a, and a0 at full braking."""
    rate, accel = (float(v) for v in np.asarray(proposal, dtype=float).reshape(2))
    return np.array(
        [
            [rate, accel],
            [rate + FD_STEP_STEER_RATE, accel],
            [rate, accel + FD_STEP_ACCEL],
            [rate, float(full_brake)],
        ]
    )


def violation_of(
    h_now: np.ndarray,
    h_after: np.ndarray,
    alpha_h: float,
    cap: float = math.inf,
    floor: np.ndarray | None = None,
) -> np.ndarray:
    """The required barrier minus h(f(s, a)): > 0 where the barrier condition fails at a.

    Required: (1 - alpha_h) min(h(s), cap) (Eq. 13), or the ``floor`` where that is less
    and not below h(f(s, a)). The cap (``barrier_cap_m``) keeps the decay condition from
    binding far from danger: a barrier of 8 m may fall to 0.8 cap in one cycle, not only
    to 6.4 m. The floor, given while the ego stands, is the barrier after full braking
    (staying put): a standing ego that a tube reaches cannot recover the barrier, so the
    condition asks only that it not move into it (waiting is not an intervention). Where
    h(s) >= 0 and staying put keeps it so, the condition still keeps h >= 0: forward
    invariance holds.
    """
    required = (1.0 - alpha_h) * np.minimum(h_now, cap)
    if floor is not None:
        lower = (h_after <= floor) & (floor < required)
        required = np.where(lower, floor, required)
    return required - h_after


def linearise(
    h: np.ndarray,
    proposal: np.ndarray,
    alpha_h: float,
    full_brake: float,
    cap: float = math.inf,
    standing: bool = False,
) -> Linearised:
    """Rows of the barrier condition from barrier values on the batch.

    Where the proposal's footprint already overlaps a tube (h(f(s, a0)) < 0), the
    distance is flat along the tube's axis and the forward difference in acceleration
    reads no effect of braking; there the acceleration slope is the secant to full
    braking when that is steeper.

    Args:
        h: Barrier values, shape (5, n): h(s), h(f(s, a0)), the two steps, full braking.
        proposal: a0 [rad/s, m/s^2].
        alpha_h: Barrier rate [-].
        full_brake: The full-braking acceleration of the last batch row [m/s^2].
        cap: Barrier cap of the decay condition (:func:`violation_of`) [m].
        standing: The ego stands (:func:`linearise_rows`).
    """
    return linearise_rows(h[0], h[1:], proposal, alpha_h, full_brake, cap, standing)


def linearise_rows(
    h_now: np.ndarray,
    h_after: np.ndarray,
    proposal: np.ndarray,
    alpha_h: float,
    full_brake: float,
    cap: float = math.inf,
    standing: bool = False,
) -> Linearised:
    """:func:`linearise` with h(s) given apart.

    Args:
        h_now: h(s), shape (n,).
        h_after: Barrier values after the batch of :func:`candidates_for`, shape (4, n).
        proposal: a0 [rad/s, m/s^2].
        alpha_h: Barrier rate [-].
        full_brake: The full-braking acceleration of the last batch row [m/s^2].
        cap: Barrier cap of the decay condition (:func:`violation_of`) [m].
        standing: The ego stands: full braking (the last batch row) is the floor of the
            condition (:func:`violation_of`).
    """
    h_prop = h_after[0]
    proposal = np.asarray(proposal, dtype=float)
    gradient = np.empty((len(h_prop), 2))
    gradient[:, 0] = (h_after[1] - h_prop) / FD_STEP_STEER_RATE
    slope_accel = (h_after[2] - h_prop) / FD_STEP_ACCEL
    span = full_brake - float(proposal[1])
    if span < -1e-6:
        secant = (h_after[3] - h_prop) / span
        slope_accel = np.where((h_prop < 0.0) & (secant < slope_accel), secant, slope_accel)
    gradient[:, 1] = slope_accel
    violation = violation_of(h_now, h_prop, alpha_h, cap, h_after[3] if standing else None)
    rhs = violation + gradient @ proposal
    return Linearised(gradient, rhs, violation, h_now)


def interacting(
    tracks: TrackArrays,
    ego: VehicleState,
    speed_bound: float,
    backup_decel: float,
    multiplier: np.ndarray,
    params: VehicleParams,
    config: ShieldConfig,
    dt: float,
    constants: dict[str, float] | None = None,
) -> np.ndarray:
    """Indices of the tracks that can come near the ego on the horizon (prefilter).

    Left out: tracks farther than the ego's and their own reach (plus footprints and
    inflation) can close, tracks entirely behind the ego's rear moving its way, and tracks
    less likely to exist than ``min_existence``.

    Args:
        tracks: All tracks.
        ego: Ego state now.
        speed_bound: Most speed the ego can have at the start of its backup [m/s].
        backup_decel: Backup braking [m/s^2].
        multiplier: Uncertainty multiplier per track.
        params: Ego parameters.
        config: Shield constants.
        dt: Control cycle [s].
        constants: :func:`interaction_constants` of ``config``, if already known.
    """
    if len(tracks) == 0:
        return np.zeros(0, dtype=int)
    setup = interaction_setup(ego, speed_bound, backup_decel, params, config, dt, constants)
    out = np.empty(len(tracks), dtype=np.int64)
    count = kernels.prefilter(tracks.matrix(), np.asarray(multiplier, dtype=float), setup, out)
    return out[:count]


def interaction_setup(
    ego: VehicleState,
    speed_bound: float,
    backup_decel: float,
    params: VehicleParams,
    config: ShieldConfig,
    dt: float,
    constants: dict[str, float] | None = None,
    tubes: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> np.ndarray:
    """The setup scalars (:data:`~.kernels.SETUP_FIELDS`) of the prefilter.

    Args:
        ego: Ego state now.
        speed_bound: Most speed the ego can have at the start of its backup [m/s].
        backup_decel: Backup braking [m/s^2].
        params: Ego parameters.
        config: Shield constants.
        dt: Control cycle [s].
        constants: :func:`interaction_constants` of ``config``, if already known.
        tubes: The tubes' local origin and the agents' braking (origin_x, origin_y,
            agent_brake), for :func:`~.kernels.cycle_tracks`.
    """
    ego_reach, t_max, rear = interaction_reach(speed_bound, backup_decel, params, config, dt)
    if constants is None:
        constants = interaction_constants(config)
    origin_x, origin_y, agent_brake = tubes
    return pack(
        kernels.SETUP_FIELDS,
        {
            "ego_x": float(ego.x_m),
            "ego_y": float(ego.y_m),
            "ego_yaw": float(ego.yaw_rad),
            "ego_reach": ego_reach,
            "t_max": t_max,
            "rear": rear,
            **constants,
            "origin_x": origin_x,
            "origin_y": origin_y,
            "agent_brake": agent_brake,
            "still_speed": STILL_SPEED_MPS,
        },
    )


def interaction_reach(
    speed_bound: float,
    backup_decel: float,
    params: VehicleParams,
    config: ShieldConfig,
    dt: float,
) -> tuple[float, float, float]:
    """The ego's side of the prefilter: its reach [m], the horizon [s], its rear [m].

    A track is near when its distance is at most the ego's reach plus its own: its speed
    and the largest acceleration over the horizon, its footprint, its inflation (position
    and velocity uncertainty times its multiplier), the lateral cap, the collision margin
    and 1 m. It is behind when it moves the ego's way (the cosine of the angle between
    the headings above 0.5) and its front is behind the ego's rear.
    """
    lead = dt + config.delay_s
    t_max = lead + max(config.horizon_s, speed_bound / backup_decel)
    ego_reach = speed_bound * t_max + 0.5 * math.hypot(params.length_m, params.width_m)
    rear = params.cg_to_front_bumper_m - params.length_m
    return ego_reach, t_max, rear


def interaction_constants(config: ShieldConfig) -> dict[str, float]:
    """The prefilter's constants (of :data:`~.kernels.SETUP_FIELDS`), by name."""
    return {
        "agent_max_accel": float(config.agent_max_accel_mps2),
        "position_sigmas": float(config.position_sigmas),
        "velocity_sigmas": float(config.velocity_sigmas),
        "velocity_sigma_cap": float(config.velocity_sigma_cap_mps),
        "lateral_cap": float(config.agent_lateral_cap_m),
        "collision_margin": float(config.collision_margin_m),
        "min_existence": float(config.min_existence),
    }


def collision_barriers(
    prediction: EgoPrediction,
    tracks: TrackArrays,
    multiplier: np.ndarray,
    params: VehicleParams,
    config: ShieldConfig,
    agent_brake: float,
) -> np.ndarray:
    """Collision barrier of each track on each batch row, shape (B, N) [m]."""
    if len(tracks) == 0:
        return np.zeros((prediction.x.shape[0], 0))
    tubes = TubeSet(tracks, multiplier, params, config, agent_brake)
    return tubes.separation(prediction, config.delay_s) - config.collision_margin_m


class LaneBarrier:
    """The lane-edge barriers of one lane window (:func:`~.kernels.lane_barriers`).

    Each corner of the ego box is assigned the polyline segment nearest to it; its signed
    offset from that segment's line (positive left) is held against the extent on that
    side of the road the route may use (its lane, or the lanes of the route's lane change)
    plus ``lane_allowance_m``. A corner beyond a vertex is equally near to the
    segments on both sides of it, so the arithmetic is kept exactly as written (the first
    of exactly tied segments wins).
    """

    def __init__(self, lane: LaneGeometry, params: VehicleParams, config: ShieldConfig) -> None:
        """The lane polyline, the segments' edges and the ego's corners."""
        self.x = np.ascontiguousarray(lane.x, dtype=float)
        self.y = np.ascontiguousarray(lane.y, dtype=float)
        self.edge = np.ascontiguousarray(lane.left + config.lane_allowance_m, dtype=float)
        self.edge_right = np.ascontiguousarray(lane.right + config.lane_allowance_m, dtype=float)
        self.corners = ego_corner_geometry(params, config)

    @classmethod
    def of_window(
        cls,
        lane: LaneGeometry,
        lo: int,
        hi: int,
        corners: tuple[np.ndarray, np.ndarray],
        allowance: float,
    ) -> LaneBarrier:
        """The barriers of points ``lo..hi`` of ``lane``, the corners already known."""
        out = object.__new__(cls)
        out.x = np.ascontiguousarray(lane.x[lo : hi + 1], dtype=float)
        out.y = np.ascontiguousarray(lane.y[lo : hi + 1], dtype=float)
        out.edge = np.ascontiguousarray(lane.left[lo:hi] + allowance, dtype=float)
        out.edge_right = np.ascontiguousarray(lane.right[lo:hi] + allowance, dtype=float)
        out.corners = corners
        return out

    def barriers(self, prediction: EgoPrediction) -> np.ndarray:
        """Left and right lane-edge barriers on each batch row, shape (B, 2) [m]."""
        out = np.empty((prediction.x.shape[0], 2))
        self.barriers_into(
            prediction.x, prediction.y, prediction.cos_yaw, prediction.sin_yaw, out, 0
        )
        return out

    def barriers_into(self, x, y, cos_yaw, sin_yaw, out, column) -> None:
        """:meth:`barriers` from knot arrays (B, K) into columns of ``out``."""
        kernels.lane_barriers(
            np.ascontiguousarray(x),
            np.ascontiguousarray(y),
            np.ascontiguousarray(cos_yaw),
            np.ascontiguousarray(sin_yaw),
            self.x,
            self.y,
            self.edge,
            self.edge_right,
            *self.corners,
            out,
            column,
        )


def lane_barriers(
    prediction: EgoPrediction, lane: LaneGeometry, params: VehicleParams, config: ShieldConfig
) -> np.ndarray:
    """Left and right lane-edge barriers on each batch row, shape (B, 2) [m]."""
    return LaneBarrier(lane, params, config).barriers(prediction)


def signal_constrained(
    prediction: EgoPrediction,
    stop_distance_m: float,
    p_red: float,
    p_amber: float,
    config: ShieldConfig,
    friction_limit: float,
) -> bool:
    """Whether the stop line is constrained, decided on row 0 of ``prediction`` (now).

    It is when the signal is likely red or amber, unless not even braking at the friction
    limit stops the ego before the line with the margin given up (the amber dilemma: go
    through rather than stop in the junction).
    """
    if not math.isfinite(stop_distance_m) or p_red + p_amber <= config.signal_probability:
        return False
    limit = max(friction_limit, prediction.backup_decel)
    distance = stop_distance_m - float(prediction.travel_m[0]) - config.signal_margin_m
    return (
        not distance + config.signal_margin_m - float(prediction.stopping_distance(limit)[0]) < 0.0
    )


def signal_constrained_row(
    row: np.ndarray,
    stop_distance_m: float,
    p_red: float,
    p_amber: float,
    config: ShieldConfig,
    friction_limit: float,
    backup_decel: float,
) -> bool:
    """:func:`signal_constrained` on a prediction row (:meth:`~.tubes.EgoPredictor.rows`)."""
    if not math.isfinite(stop_distance_m) or p_red + p_amber <= config.signal_probability:
        return False
    limit = max(friction_limit, backup_decel)
    head = dict(zip(kernels.ROW_HEAD_FIELDS, row[: kernels.ROW_HEAD].tolist(), strict=True))
    speed, travelled, accel, dead = head["speed"], head["travel"], head["accel"], head["dead"]
    distance = stop_distance_m - travelled - config.signal_margin_m
    d1, v1 = kernels.travel(speed, accel, dead)
    return not distance + config.signal_margin_m - (d1 + v1 * v1 / (2.0 * limit)) < 0.0


def signal_values(
    prediction: EgoPrediction, stop_distance_m: float, config: ShieldConfig
) -> np.ndarray:
    """Stop-line barrier on each batch row, shape (B,) [m] (where constrained)."""
    distance = stop_distance_m - prediction.travel_m - config.signal_margin_m
    return distance - prediction.stopping_distance(prediction.backup_decel)


def signal_barrier(
    prediction: EgoPrediction,
    stop_distance_m: float,
    p_red: float,
    p_amber: float,
    config: ShieldConfig,
    friction_limit: float,
) -> np.ndarray | None:
    """Stop-line barrier on each batch row, shape (B,) [m], or None when unconstrained."""
    if not signal_constrained(prediction, stop_distance_m, p_red, p_amber, config, friction_limit):
        return None
    return signal_values(prediction, stop_distance_m, config)
