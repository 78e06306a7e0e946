"""Reachable tubes of the tracked vehicles and the ego's predicted footprint.

Time line of one cycle (t = 0 now): each command is taken to act for the actuation delay
``delay_s`` after it is sent (0.35 s: the model's 50 ms transport delay plus the brake and
drive lags, over-approximated). The barrier now, h(s), holds the command in the pipe for
that delay; the barrier after a candidate, h(f(s, a)), holds the pipe command for one
cycle (the transport delay) and then the candidate for the delay. From
then on the ego follows the **backup manoeuvre** of the barriers, friction-limited braking
with the wheel turning to the lane's curvature-keeping angle at ``backup_steer_rate_rps``
(held without a lane). The barriers are evaluated on that manoeuvre's footprint at
``knots`` time knots spanning max(``horizon_s``, time to stop), so h(s) >= 0 means the ego
can still brake to a stop without touching any tube or leaving its lane (a backup-set
barrier; Gurriet et al., 2020). Delaying the state to the end of the actuation delay is the
predictor approach to barriers under input delay (Molnar et al., IEEE TCST, 2022).

Ego motion is a kinematic single-track model with the vehicle's linear understeer gradient
(curvature tan(delta) / (L + K v^2)), integrated in closed form along constant-curvature
arcs of the rear axle, the centre of gravity l_r ahead of it (so it moves at the sideslip
angle atan(l_r tan(delta) / L) to the heading, as the vehicle model does at low speed).
The barriers are linearised by finite differences over a small batch of candidate commands
(the proposal, one step in each action component and full braking), so the prediction is
evaluated per candidate in compiled scalar arithmetic (:class:`EgoPredictor`
over :mod:`~.kernels`): with a handful of rows and knots, numpy's per-call overhead (about
a microsecond per operation) would cost more than the arithmetic itself. The part shared
by every candidate of a cycle (the pipe command's first cycle, and the current state's
row) is computed once per cycle.

A tracked vehicle's tube at time t is a capsule (a segment swept by a disc) along its
velocity direction (along its heading below :data:`STILL_SPEED_MPS`), grown from the next
measurement for a candidate's row (so that h(f(s, a)) predicts the next h(s)), and frozen
once the row's ego stands (:func:`~.kernels.separation`):

- nominal position: constant velocity from the estimate;
- longitudinal reach: braking at up to ``agent_brake_fraction`` mu g (never backwards),
  accelerating at up to ``agent_max_accel_mps2``, plus the velocity uncertainty times t;
- lateral reach: the heading-rate bound ``agent_heading_rate_rps`` (v omega t^2 / 2) plus
  the velocity uncertainty times t (not for a slow track, which moves along its heading),
  capped at ``agent_lateral_cap_m``;
- its footprint: the segment spans the vehicle's length, the disc its half-width (which
  covers the rectangle);
- velocity uncertainty: ``velocity_sigmas`` standard deviations of the largest velocity
  eigenvalue, capped at ``velocity_sigma_cap_mps`` (a just-initialised track's prior);
- localisation: ``position_sigmas`` standard deviations of the largest eigenvalue of the
  position covariance, times the track's uncertainty multiplier (:class:`MarginAdapter`).

The ego footprint is covered by ``ego_circles`` circles along its length; the barrier of a
track is the smallest signed distance between those circles and the tube over all knots
(:class:`TubeSet`, one compiled loop over tracks, candidates, knots and circles).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from functools import lru_cache

import numpy as np

from arcrl_sumo.contract.packs import check_fields, check_reader, pack
from arcrl_sumo.perception.types import Track
from arcrl_sumo.shield import kernels
from arcrl_sumo.shield.config import ShieldConfig
from arcrl_sumo.vehicle import VehicleParams, VehicleState

STILL_SPEED_MPS = 2.0
"""A track slower than this moves along its heading rather than its (noisy) velocity.

Standing cars' estimated speeds are 0.4 m/s in the median and up to 1-3 m/s at the 90th
percentile (the fused tracker, measured on the expert's stuck episodes); along such a
velocity a queued car's capsule swung across the ego's lane."""

BACKUP_COMMAND_MPS2 = kernels.BACKUP_COMMAND_MPS2
"""Any braking command: the brake lag at the start of the backup is that of a brake."""


@dataclass(frozen=True)
class EgoPrediction:
    """The ego's backup footprint for a batch of candidate commands.

    Row b of every array is one prediction: for :func:`predict_ego`, row 0 is the current
    (delay-compensated) state without a candidate and row b > 0 the state one cycle later
    under candidate b - 1.

    Attributes:
        x: Centre-of-gravity easting at each knot, shape (B, K) [m].
        y: Centre-of-gravity northing, (B, K) [m].
        yaw: Heading, (B, K) [rad].
        time_s: Time from now of each knot, (B, K) [s].
        speed: Speed at the start of the backup, (B,) [m/s].
        travel_m: Distance from now to the start of the backup, (B,) [m].
        accel: Delivered acceleration at the start of the backup, (B,) [m/s^2].
        steer: Steering angle held during the backup, (B,) [rad].
        backup_decel: Backup braking deceleration [m/s^2].
        dead_s: Equivalent dead time of the brake lag at the start of the backup, (B,) [s].
        cos_yaw: cos(yaw), (B, K) [-] (derived).
        sin_yaw: sin(yaw), (B, K) [-] (derived).
    """

    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    time_s: np.ndarray
    speed: np.ndarray
    travel_m: np.ndarray
    accel: np.ndarray
    steer: np.ndarray
    backup_decel: float
    dead_s: np.ndarray
    cos_yaw: np.ndarray = field(init=False, repr=False, compare=False)
    sin_yaw: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # cos(yaw) and sin(yaw), (B, K), computed once for every barrier.
        object.__setattr__(self, "cos_yaw", np.cos(self.yaw))
        object.__setattr__(self, "sin_yaw", np.sin(self.yaw))

    def row_times(self, delay_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Each row's tube growth start and ego rest time (:func:`~.kernels.row_times`)."""
        rows = len(self.speed)
        table = np.zeros((rows, kernels.ROW_HEAD + 4))
        table[:, kernels.ROW_HEAD_FIELDS.index("speed")] = self.speed
        table[:, kernels.ROW_HEAD_FIELDS.index("accel")] = self.accel
        table[:, kernels.ROW_HEAD_FIELDS.index("dead")] = self.dead_s
        table[:, kernels.ROW_HEAD + 3] = self.time_s[:, 0]
        lead, rest = np.empty(rows), np.empty(rows)
        kernels.row_times(table, float(delay_s), float(self.backup_decel), lead, rest)
        return lead, rest

    def stopping_distance(self, decel: float) -> np.ndarray:
        """Distance from the backup start to standstill braking at ``decel``, (B,) [m]."""
        out = []
        for v, a, dead in zip(
            self.speed.tolist(), self.accel.tolist(), self.dead_s.tolist(), strict=True
        ):
            d1, v1 = kernels.travel(v, a, dead)
            out.append(d1 + v1 * v1 / (2.0 * decel))
        return np.array(out)


def committed_command(state: VehicleState) -> tuple[float, float]:
    """The (steering rate, acceleration) command most recently sent, still in the pipe."""
    if state.pending:
        _, rate, accel = state.pending[-1]
        return float(rate), float(accel)
    return float(state.steer_rate_cmd), float(state.accel_cmd)


@lru_cache(maxsize=8)
def _knot_fractions(knots: int) -> np.ndarray:
    """Knot positions on the look-ahead as fractions of its span: 0 first, 1 last."""
    return np.linspace(0.0, 1.0, knots)  # shared by every predictor: not to be written


def ego_constants(
    params: VehicleParams,
    config: ShieldConfig,
    backup_decel: float,
    understeer: float,
    keep_steer: float | None = None,
) -> np.ndarray:
    """The ego constants of the prediction kernels (:data:`~.kernels.EGO_FIELDS`).

    The lags of the delivered acceleration (:func:`~.kernels.lag`): 1.5 brake lags when it
    picks up (the brake releases, the conservative side for every barrier), the drive lag
    when the drive force decays. ``keep_steer``: the lane-keeping angle the backup turns
    the wheel to at ``backup_steer_rate_rps`` (None, without a lane: the wheel held).
    """
    return pack(
        kernels.EGO_FIELDS,
        {
            "wheelbase": params.wheelbase_m,
            "understeer": understeer,
            "max_steer": params.max_steer_rad,
            "lag_fast": 1.5 * params.brake_time_constant_s,
            "lag_drive": params.drive_time_constant_s,
            "horizon": config.horizon_s,
            "b": backup_decel,
            "cg_to_rear": params.cg_to_rear_m,
            "keep_steer": 0.0 if keep_steer is None else keep_steer,
            "unwind_rate": 0.0 if keep_steer is None else config.backup_steer_rate_rps,
        },
    )


class EgoPredictor:
    """The ego's backup footprints of one cycle, for any batch of candidate commands.

    Every command is taken to be held for the delay ``delay_s`` after it is sent (the
    next one cannot act earlier), so the prediction is consistent from one cycle to the
    next: the current row (the barrier h(s) now) holds the command in the pipe for the
    delay; a candidate row (h(f(s, a))) holds the pipe command for one cycle and the
    candidate for the delay after it. The delivered acceleration follows each command with
    the powertrain's first-order lag. The backup braking starts at the end of either.

    The current row and the state after the pipe command's cycle do not depend on the
    candidate and are computed once, at construction.
    """

    def __init__(
        self,
        state: VehicleState,
        params: VehicleParams,
        config: ShieldConfig,
        dt: float,
        backup_decel: float,
        understeer: float | None = None,
        keep_steer: float | None = None,
    ) -> None:
        """Precompute what every candidate shares.

        Args:
            state: Ego state now.
            params: Ego parameters (wheelbase, understeer, limits, lags).
            config: Shield constants.
            dt: Control cycle [s].
            backup_decel: Deceleration of the backup braking [m/s^2].
            understeer: ``params.understeer_gradient()``, if already known.
            keep_steer: The backup's lane-keeping steering angle [rad] (None: the backup
                holds the wheel).
        """
        self.backup_decel = backup_decel
        understeer = params.understeer_gradient() if understeer is None else understeer
        self._ego = ego_constants(params, config, backup_decel, understeer, keep_steer)
        self._fractions = _knot_fractions(config.knots)
        self._knots = config.knots
        self._delay = tau = config.delay_s
        rate_pipe, accel_pipe = committed_command(state)
        start = pack(
            kernels.START_FIELDS,
            {
                "x": state.x_m,
                "y": state.y_m,
                "yaw": state.yaw_rad,
                "speed": max(state.vx_mps, 0.0),
                "accel": state.ax_mps2,
                "steer": state.steer_rad,
            },
        )
        # Now: the pipe command for the delay, then nothing (a phase of zero length).
        # Candidates: the pipe command for one cycle, then the candidate for the delay.
        self._now = np.empty(kernels.ROW_HEAD + 4 * config.knots)
        self._pipe = np.empty(7)  # the pose after the pipe command's cycle, its travel
        kernels.predictor_start(
            start, rate_pipe, accel_pipe, dt, tau, self._ego, self._fractions, self._now, self._pipe
        )
        self._candidate_start = dt + tau

    @property
    def now_row(self) -> np.ndarray:
        """The current row (no candidate), in the layout of :meth:`rows` (read-only use)."""
        return self._now

    @property
    def kernel_state(self) -> tuple:
        """What :func:`~.kernels.predict` takes besides the candidates and the output.

        (current row, pipe pose and travel, candidate start [s], delay [s], ego constants,
        knot fractions).
        """
        return (
            self._now,
            self._pipe,
            self._candidate_start,
            self._delay,
            self._ego,
            self._fractions,
        )

    def rows(self, candidates: np.ndarray, now: bool = True) -> np.ndarray:
        """Prediction rows (:data:`~.kernels.ROW_HEAD` entries, then x, y, yaw, t per knot).

        Args:
            candidates: Candidate commands, float64 of shape (C, 2).
            now: Put the current row (no candidate) first.
        """
        out = np.empty((len(candidates) + int(now), len(self._now)))
        kernels.predict(
            self._now,
            self._pipe,
            self._candidate_start,
            self._delay,
            candidates,
            now,
            self._ego,
            self._fractions,
            out,
        )
        return out

    def predict(self, candidates, now: bool = True) -> EgoPrediction:
        """Footprints after each candidate, preceded by the current one if ``now``.

        Args:
            candidates: Candidate commands, shape (C, 2): steering rate [rad/s], accel
                [m/s^2].
            now: Put the current row (no candidate) first.
        """
        candidates = np.ascontiguousarray(candidates, dtype=float).reshape(-1, 2)
        return self._assemble(self.rows(candidates, now))

    def _assemble(self, table: np.ndarray) -> EgoPrediction:
        """Prediction rows (from :meth:`rows`) as an :class:`EgoPrediction`."""
        rows = len(table)
        head = dict(zip(kernels.ROW_HEAD_FIELDS, table[:, : kernels.ROW_HEAD].T, strict=True))
        knots = table[:, kernels.ROW_HEAD :].reshape(rows, self._knots, 4)
        x, y, yaw, time_s = knots[..., 0], knots[..., 1], knots[..., 2], knots[..., 3]
        return EgoPrediction(
            x=x,
            y=y,
            yaw=yaw,
            time_s=time_s,
            speed=head["speed"],
            travel_m=head["travel"],
            accel=head["accel"],
            steer=head["steer"],
            backup_decel=self.backup_decel,
            dead_s=head["dead"],
        )


def predict_ego(
    state: VehicleState,
    params: VehicleParams,
    config: ShieldConfig,
    candidates: np.ndarray,
    dt: float,
    backup_decel: float,
    keep_steer: float | None = None,
) -> EgoPrediction:
    """Backup footprint from the delayed state (row 0) and after each candidate (rows 1..).

    See :class:`EgoPredictor` (which a shield cycle keeps to predict several batches).

    Args:
        state: Ego state now.
        params: Ego parameters (wheelbase, understeer, limits, lags).
        config: Shield constants.
        candidates: Candidate commands, shape (C, 2): steering rate [rad/s], accel [m/s^2].
        dt: Control cycle [s].
        backup_decel: Deceleration of the backup braking [m/s^2].
        keep_steer: The backup's lane-keeping steering angle [rad] (None: the wheel held).
    """
    predictor = EgoPredictor(state, params, config, dt, backup_decel, keep_steer=keep_steer)
    return predictor.predict(candidates)


def ego_circle_geometry(params: VehicleParams, config: ShieldConfig) -> tuple[np.ndarray, float]:
    """Offsets (C,) of the ego circles' centres ahead of the centre of gravity, and radius."""
    n = config.ego_circles
    length, width = params.length_m, params.width_m
    centre = params.cg_to_front_m + params.front_overhang_m - 0.5 * length
    offsets = np.array([centre + length * ((k + 0.5) / n - 0.5) for k in range(n)])
    return offsets, math.hypot(0.5 * length / n, 0.5 * width)


def ego_circles(
    prediction: EgoPrediction, params: VehicleParams, config: ShieldConfig
) -> tuple[np.ndarray, np.ndarray, float]:
    """Centres (B, K, C) of the circles covering the ego box at each knot, and the radius."""
    offsets, radius = ego_circle_geometry(params, config)
    cx = prediction.x[..., None] + prediction.cos_yaw[..., None] * offsets
    cy = prediction.y[..., None] + prediction.sin_yaw[..., None] * offsets
    return cx, cy, radius


def ego_corner_geometry(
    params: VehicleParams, config: ShieldConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Corners (4,) of the ego box in its frame: ahead of the centre of gravity, left."""
    length, width = params.length_m, params.width_m
    centre = params.cg_to_front_m + params.front_overhang_m - 0.5 * length
    along = centre + 0.5 * length * np.array([1.0, 1.0, -1.0, -1.0])
    across = 0.5 * width * np.array([1.0, -1.0, -1.0, 1.0])
    return along, across


def corners_at(
    prediction: EgoPrediction, along: np.ndarray, across: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Points (B, K, P) at body-frame offsets (``along``, ``across``) at each knot."""
    c, s = prediction.cos_yaw[..., None], prediction.sin_yaw[..., None]
    return (
        prediction.x[..., None] + c * along - s * across,
        prediction.y[..., None] + s * along + c * across,
    )


def ego_corners(
    prediction: EgoPrediction, params: VehicleParams, config: ShieldConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Corners (B, K, 4) of the ego box at each knot."""
    return corners_at(prediction, *ego_corner_geometry(params, config))


@dataclass(frozen=True)
class TrackArrays:
    """Tracks as numpy arrays (one entry per track), for vectorised tubes.

    Attributes:
        ids: Track ids.
        x: Centre easting [m].
        y: Centre northing [m].
        vx: Velocity east [m/s].
        vy: Velocity north [m/s].
        speed: Speed [m/s].
        ux: Unit vector of the motion (velocity, or heading when nearly still), east [-].
        uy: Same, north [-].
        half_length: Half length [m].
        half_width: Half width [m].
        sigma_pos: Standard deviation of the largest position eigenvalue [m].
        sigma_vel: Standard deviation of the largest velocity eigenvalue [m/s].
        missed: Frames without a detection.
        existence: Probability that the object exists [0, 1].
        packed: All the arrays as the rows of one (13, N) float array
            (:data:`~.kernels.TRACK_FIELDS`), for the kernels (see :meth:`matrix`).
    """

    ids: tuple[str, ...]
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    speed: np.ndarray
    ux: np.ndarray
    uy: np.ndarray
    half_length: np.ndarray
    half_width: np.ndarray
    sigma_pos: np.ndarray
    sigma_vel: np.ndarray
    missed: np.ndarray
    existence: np.ndarray
    packed: np.ndarray | None = field(default=None, repr=False, compare=False)

    def __len__(self) -> int:
        return len(self.ids)

    def matrix(self) -> np.ndarray:
        """The arrays packed as the rows of one (13, N) float array (kept once built)."""
        if self.packed is None:
            rows = [np.asarray(getattr(self, name), dtype=float) for name in kernels.TRACK_FIELDS]
            packed = np.array(rows, dtype=float).reshape(len(kernels.TRACK_FIELDS), -1)
            object.__setattr__(self, "packed", packed)
        return self.packed

    @classmethod
    def from_tracks(cls, tracks: tuple[Track, ...] | list[Track]) -> TrackArrays:
        """Stack tracks; covariance eigenvalues in closed form (2 x 2 symmetric blocks)."""
        n = len(tracks)
        count = len(kernels.TRACK_FIELDS)
        if n == 0:
            arrays = dict.fromkeys(kernels.TRACK_FIELDS, np.zeros(0))
            arrays["missed"] = np.zeros(0, dtype=int)
            return cls(ids=(), **arrays, packed=np.zeros((count, 0)))
        # One flat list and one concatenation: numpy's conversion of nested sequences (shape
        # discovery per element) costs more than the attribute reads.
        flat: list[float] = []
        extend = flat.extend
        for t in tracks:
            extend(_track_inputs(t))
        columns = np.array(flat, dtype=float).reshape(n, len(kernels.TRACK_INPUT_FIELDS))
        cov = np.concatenate([t.covariance for t in tracks], dtype=float).reshape(n, 4, 4)
        # One row per field (contiguous views), the position and velocity sigmas from the
        # largest eigenvalue of each 2 x 2 block.
        out = np.empty((count, n))
        kernels.track_columns(columns, cov, STILL_SPEED_MPS, out)
        arrays = dict(zip(kernels.TRACK_FIELDS, out, strict=True))
        arrays["missed"] = arrays["missed"].astype(int)
        return cls(ids=tuple(t.track_id for t in tracks), **arrays, packed=out)

    def subset(self, index: np.ndarray) -> TrackArrays:
        """The tracks at ``index`` (an integer array)."""
        return TrackArrays(
            tuple(self.ids[k] for k in index.tolist()),
            **{name: getattr(self, name)[index] for name in kernels.TRACK_FIELDS},
        )


def _track_inputs(t: Track) -> tuple[float, ...]:
    """A track's :data:`~.kernels.TRACK_INPUT_FIELDS` values, in order (checked below)."""
    return (
        t.x_m,
        t.y_m,
        t.vx_mps,
        t.vy_mps,
        t.yaw_rad,
        t.length_m,
        t.width_m,
        t.existence,
        t.missed_frames,
    )


check_reader(_track_inputs, kernels.TRACK_INPUT_FIELDS)

check_fields(kernels.TRACK_INPUT_FIELDS, {f.name for f in fields(Track)})
check_fields(kernels.TRACK_FIELDS, {f.name for f in fields(TrackArrays)})
check_fields(kernels.RULE_FIELDS, {f.name for f in fields(ShieldConfig)})


def tube_setup(config: ShieldConfig, origin: tuple[float, float], agent_brake: float) -> np.ndarray:
    """The setup scalars (:data:`~.kernels.SETUP_FIELDS`) of :func:`~.kernels.tube_rows`.

    Only what it reads is set: the inflation constants, the local origin, the agents'
    braking.
    """
    values = dict.fromkeys(kernels.SETUP_FIELDS, 0.0)
    values.update(
        position_sigmas=config.position_sigmas,
        velocity_sigmas=config.velocity_sigmas,
        velocity_sigma_cap=config.velocity_sigma_cap_mps,
        origin_x=origin[0],
        origin_y=origin[1],
        agent_brake=agent_brake,
        still_speed=STILL_SPEED_MPS,
    )
    return pack(kernels.SETUP_FIELDS, values)


def tube_constants(config: ShieldConfig, agent_brake: float) -> np.ndarray:
    """The tube constants (:data:`~.kernels.TUBE_CONST_FIELDS`) of :func:`~.kernels.separation`."""
    return pack(
        kernels.TUBE_CONST_FIELDS,
        {
            "agent_brake": agent_brake,
            "agent_max_accel": config.agent_max_accel_mps2,
            "half_heading_rate": 0.5 * config.agent_heading_rate_rps,
            "lateral_cap": config.agent_lateral_cap_m,
        },
    )


class TubeSet:
    """The reachable tubes of a set of tracks (see the module notes) against the ego circles.

    What depends only on the tracks is computed once, at construction (one row of
    :data:`~.kernels.TUBE_FIELDS` per track); :meth:`separation` then evaluates the tubes
    at the knots of any prediction (:func:`~.kernels.separation`). Distances are taken in
    each track's frame: with the tube's nominal centre c(t) = p + v t and unit axis u, a
    point P has the along-axis coordinate (P - c(t)) . u and the across-axis one
    (P - c(t)) x u; its distance to the capsule's segment is that of the along coordinate
    to the segment's interval [-back, forward], combined with the across one. The extents
    (back, forward, lateral growth) are polynomials in t with per-track coefficients.
    Positions are taken relative to a local ``origin`` to keep the rounding small.
    """

    def __init__(
        self,
        tracks: TrackArrays,
        multiplier: np.ndarray,
        params: VehicleParams,
        config: ShieldConfig,
        agent_brake: float,
        origin: tuple[float, float] | None = None,
        index: np.ndarray | None = None,
        geometry: tuple[np.ndarray, float] | None = None,
    ) -> None:
        """Per-track coefficients of the tubes.

        Args:
            tracks: The tracks (N).
            multiplier: Uncertainty multiplier per track, (N,) [-].
            params: Ego parameters (the circles' positions).
            config: Shield constants.
            agent_brake: Largest braking of other vehicles [m/s^2].
            origin: Local origin of the positions [m] (default: the tracks' centroid).
            index: Keep only the tracks at these indices (default: all).
            geometry: :func:`ego_circle_geometry`, if already known.
        """
        n = len(tracks)
        if origin is None:
            origin = (float(tracks.x.mean()), float(tracks.y.mean())) if n else (0.0, 0.0)
        self.origin = origin
        if geometry is None:
            geometry = ego_circle_geometry(params, config)
        self.offsets, self.circle_radius = geometry
        if index is None:
            index = np.arange(n)
        self.tubes = np.empty((len(index), len(kernels.TUBE_FIELDS)))
        setup = tube_setup(config, origin, agent_brake)
        kernels.tube_rows(
            tracks.matrix(),
            np.asarray(multiplier, dtype=float),
            np.asarray(index, dtype=np.int64),
            setup,
            self.tubes,
        )
        self.consts = tube_constants(config, agent_brake)

    @classmethod
    def from_rows(
        cls,
        tubes: np.ndarray,
        origin: tuple[float, float],
        geometry: tuple[np.ndarray, float],
        consts: np.ndarray,
    ) -> TubeSet:
        """Tubes whose rows (:func:`~.kernels.tube_rows`) are already computed.

        Args:
            tubes: Tube rows, (N, 12).
            origin: Their local origin [m].
            geometry: :func:`ego_circle_geometry`.
            consts: :func:`tube_constants`.
        """
        out = object.__new__(cls)
        out.origin = origin
        out.offsets, out.circle_radius = geometry
        out.tubes = tubes
        out.consts = consts
        return out

    def __len__(self) -> int:
        return len(self.tubes)

    def subset(self, index: np.ndarray) -> TubeSet:
        """The tubes of the tracks at ``index`` (an integer array)."""
        out = object.__new__(TubeSet)
        out.__dict__.update(self.__dict__)
        out.tubes = self.tubes[index]
        return out

    def separation(self, prediction: EgoPrediction, delay_s: float) -> np.ndarray:
        """Smallest signed distance between the ego circles and each tube over all knots.

        Args:
            prediction: Ego footprints (B rows, K knots).
            delay_s: The predictor's actuation delay (the rows' growth start and rest
                times, :func:`~.kernels.row_times`) [s].

        Returns:
            (B, N) separations [m] (negative: overlap).
        """
        lead, rest = prediction.row_times(delay_s)
        out = np.empty((prediction.x.shape[0], len(self)))
        self.separation_into(
            prediction.x,
            prediction.y,
            prediction.cos_yaw,
            prediction.sin_yaw,
            prediction.time_s,
            0.0,
            out,
            0,
            lead,
            rest,
        )
        return out

    def separation_into(
        self, x, y, cos_yaw, sin_yaw, t, shift, out, column, lead=None, rest=None
    ) -> None:
        """:meth:`separation` from knot arrays (B, K), plus ``shift``, into ``out`` columns.

        ``lead`` and ``rest`` (B,) are the rows' :func:`~.kernels.row_times` (default: the
        tubes grow from now and the ego never stands).
        """
        rows = len(x)
        kernels.separation(
            np.ascontiguousarray(x),
            np.ascontiguousarray(y),
            np.ascontiguousarray(cos_yaw),
            np.ascontiguousarray(sin_yaw),
            np.ascontiguousarray(t),
            np.zeros(rows) if lead is None else np.ascontiguousarray(lead, dtype=float),
            np.full(rows, math.inf) if rest is None else np.ascontiguousarray(rest, dtype=float),
            self.origin[0],
            self.origin[1],
            self.tubes,
            self.offsets,
            self.circle_radius,
            self.consts,
            shift,
            out,
            column,
        )


class MarginAdapter:
    """Per-track multiplier on the uncertainty inflation of the tubes.

    A new track starts at ``margin_max``. An estimate is consistent when the track was
    detected this frame (``missed_frames == 0``) and its position innovation against the
    constant-velocity prediction of the previous estimate is within
    ``residual_spike_sigmas`` standard deviations (the two position deviations and the
    velocity deviation over the elapsed time, combined). The multiplier shrinks by
    ``margin_shrink`` (down to ``margin_min``) only after ``consistent_needed``
    consecutive consistent estimates, the count starting over after each shrink; a missed
    detection or a residual spike sets it back to ``margin_max`` at once. A track absent
    for a cycle is forgotten (it comes back as new).
    """

    def __init__(self, config: ShieldConfig) -> None:
        """Start with no track memory."""
        self.config = config
        self._rule = pack(
            kernels.RULE_FIELDS,
            {name: float(getattr(config, name)) for name in kernels.RULE_FIELDS},
        )
        self.reset()

    def reset(self) -> None:
        """Forget every track."""
        self._index: dict[str, int] = {}
        self._state = np.zeros((0, len(kernels.MARGIN_STATE_FIELDS)))

    def multiplier(self, track_id: str) -> float:
        """Current multiplier of a track (``margin_max`` if unknown)."""
        k = self._index.get(track_id)
        return self.config.margin_max if k is None else float(self._state[k, _MULTIPLIER])

    def consistent_count(self, track_id: str) -> int:
        """Consistent estimates of a track since its last shrink or expansion."""
        k = self._index.get(track_id)
        return 0 if k is None else int(self._state[k, _COUNT])

    def update(self, tracks: TrackArrays, time_s: float) -> np.ndarray:
        """Fold in this cycle's estimates; the multiplier of every track, shape (N,)."""
        n = len(tracks)
        index = self._index
        previous = np.array([index.get(i, -1) for i in tracks.ids], dtype=np.int64)
        state, multiplier = np.empty((n, len(kernels.MARGIN_STATE_FIELDS))), np.empty(n)
        kernels.margin_update(
            previous, self._state, tracks.matrix(), float(time_s), self._rule, state, multiplier
        )
        self._state = state
        self._index = {track_id: k for k, track_id in enumerate(tracks.ids)}
        return multiplier


_MULTIPLIER = kernels.MARGIN_STATE_FIELDS.index("multiplier")
_COUNT = kernels.MARGIN_STATE_FIELDS.index("count")
