"""Reachable tubes of the tracked vehicles and the ego's predicted footprint.

Time line of one cycle (t = 0 now): each command is taken to act for the actuation delay
``delay_s`` after it is sent (0.35 s: the model's 50 ms transport delay plus the brake and
drive lags, over-approximated). The barrier now, h(s), holds the command in the pipe for
that delay; the barrier after a candidate, h(f(s, a)), holds the pipe command for one
cycle (the transport delay) and then the candidate for the delay. From
then on the ego follows the **backup manoeuvre** of the barriers, friction-limited braking
with the steering angle held. The barriers are evaluated on that manoeuvre's footprint at
``knots`` time knots spanning max(``horizon_s``, time to stop), so h(s) >= 0 means the ego
can still brake to a stop without touching any tube or leaving its lane (a backup-set
barrier; Gurriet et al., 2020). Delaying the state to the end of the actuation delay is the
predictor approach to barriers under input delay (Molnar et al., IEEE TCST, 2022).

Ego motion is a kinematic single-track model with the vehicle's linear understeer gradient
(curvature tan(delta) / (L + K v^2)), integrated in closed form along constant-curvature
arcs. The barriers are linearised by finite differences over a small batch of candidate
commands (the proposal, one step in each action component and full braking), so the
prediction is evaluated per candidate in scalar arithmetic (:class:`EgoPredictor`): with
a handful of rows and knots, numpy's per-call overhead (about a microsecond per operation)
would cost more than the arithmetic itself. The part shared by every candidate of a cycle
(the pipe command's first cycle, and the current state's row) is computed once per cycle.

A tracked vehicle's tube at time t is a capsule (a segment swept by a disc) along its
velocity direction:

- nominal position: constant velocity from the estimate;
- longitudinal reach: braking at up to ``agent_brake_fraction`` mu g (never backwards),
  accelerating at up to ``agent_max_accel_mps2``, plus the velocity uncertainty times t;
- lateral reach: the heading-rate bound ``agent_heading_rate_rps`` (v omega t^2 / 2) plus
  the velocity uncertainty times t, capped at ``agent_lateral_cap_m``;
- its footprint: the segment spans the vehicle's length, the disc its half-width (which
  covers the rectangle);
- velocity uncertainty: ``velocity_sigmas`` standard deviations of the largest velocity
  eigenvalue, capped at ``velocity_sigma_cap_mps`` (a just-initialised track's prior);
- localisation: ``position_sigmas`` standard deviations of the largest eigenvalue of the
  position covariance, times the track's uncertainty multiplier (:class:`MarginAdapter`).

The ego footprint is covered by ``ego_circles`` circles along its length; the barrier of a
track is the smallest signed distance between those circles and the tube over all knots
(:class:`TubeSet`, vectorised over candidates, knots, tracks and circles).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from arcrl_sumo.perception.types import Track
from arcrl_sumo.shield.config import ShieldConfig
from arcrl_sumo.vehicle import VehicleParams, VehicleState

STILL_SPEED_MPS = 0.5
"""A track slower than this moves along its heading rather than its (noisy) velocity."""

BACKUP_COMMAND_MPS2 = -1.0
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

    def stopping_distance(self, decel: float) -> np.ndarray:
        """Distance from the backup start to standstill braking at ``decel``, (B,) [m]."""
        out = []
        for v, a, dead in zip(
            self.speed.tolist(), self.accel.tolist(), self.dead_s.tolist(), strict=True
        ):
            d1, v1 = _travel(v, a, dead)
            out.append(d1 + v1 * v1 / (2.0 * decel))
        return np.array(out)


# -- scalar kinematics (one prediction row at a time) -----------------------------------


def _sinc(x: float) -> float:
    """Normalised sinc sin(pi x) / (pi x), evaluated as :func:`numpy.sinc` does."""
    y = math.pi * x
    return 1.0 if y == 0.0 else math.sin(y) / y


def _arc(s: float, theta: float) -> tuple[float, float]:
    """Along and across displacement of an arc of length s and turn theta."""
    along = s * _sinc(theta / math.pi)
    across = s * math.sin(0.5 * theta) * _sinc(theta / (2.0 * math.pi))
    return along, across


def _travel(v: float, a: float, t: float) -> tuple[float, float]:
    """Distance and final speed after t under constant acceleration a, stopping at 0."""
    v_end = v + a * t
    dist = v * v / (-2.0 * a) if v_end < 0.0 else v * t + 0.5 * a * t * t
    return max(dist, 0.0), max(v_end, 0.0)


def committed_command(state: VehicleState) -> tuple[float, float]:
    """The (steering rate, acceleration) command most recently sent, still in the pipe."""
    if state.pending:
        _, rate, accel = state.pending[-1]
        return float(rate), float(accel)
    return float(state.steer_rate_cmd), float(state.accel_cmd)


@dataclass(frozen=True)
class _Lags:
    """The powertrain lags of :func:`_lag`: brake build-up (fast) and drive decay [s]."""

    fast: float
    drive: float

    @classmethod
    def of(cls, params: VehicleParams) -> _Lags:
        """The lags of a vehicle."""
        return cls(1.5 * params.brake_time_constant_s, params.drive_time_constant_s)


def _lag(lags: _Lags, target: float, current: float) -> float:
    """Time constant of the delivered acceleration towards a command [s].

    Picking up acceleration is taken to be fast (1.5 brake lags: the brake releases, the
    conservative side for every barrier); giving it up is slow while the drive force is
    engaged (it decays with its own lag even under a brake command), blending to the
    brake's build-up as the delivered acceleration falls from 2 m/s^2 to 0. Both agree
    where the command equals the delivered acceleration, so the prediction is continuous.
    """
    if target < current:
        engaged = min(max(current / 2.0, 0.0), 1.0)
        return lags.fast + (lags.drive - lags.fast) * engaged
    return lags.fast


def _lagged(
    v: float, a: float, target: float, lag: float, duration: float
) -> tuple[float, float, float]:
    """Speed, delivered acceleration and distance after holding a command ``target``.

    The delivered acceleration a relaxes to the target with time constant ``lag``
    (closed form); a stop within the phase ends it at rest (distance from the mean
    deceleration).
    """
    e = math.exp(-duration / lag)
    v_end = v + target * duration + (a - target) * lag * (1.0 - e)
    dist = (
        v * duration
        + 0.5 * target * (duration * duration)
        + (a - target) * lag * (duration - lag * (1.0 - e))
    )
    if v_end < 0.0:
        mean = (v_end - v) / max(duration, 1e-9)
        return 0.0, 0.0, max(v * v / max(-2.0 * mean, 1e-9), 0.0)
    return v_end, target + (a - target) * e, max(dist, 0.0)


@lru_cache(maxsize=8)
def _knot_fractions(knots: int) -> tuple[float, ...]:
    """Knot positions on the look-ahead as fractions of its span: 0 first, 1 last."""
    return tuple(np.linspace(0.0, 1.0, knots).tolist())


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
    ) -> None:
        """Precompute what every candidate shares.

        Args:
            state: Ego state now.
            params: Ego parameters (wheelbase, understeer, limits, lags).
            config: Shield constants.
            dt: Control cycle [s].
            backup_decel: Deceleration of the backup braking [m/s^2].
            understeer: ``params.understeer_gradient()``, if already known.
        """
        self.backup_decel = backup_decel
        self._understeer = params.understeer_gradient() if understeer is None else understeer
        self._wheelbase = params.wheelbase_m
        self._max_steer = params.max_steer_rad
        self._lags = _Lags.of(params)
        self._horizon = config.horizon_s
        self._fractions = _knot_fractions(config.knots)
        self._delay = tau = config.delay_s
        self._knots = config.knots
        rate_pipe, accel_pipe = committed_command(state)
        start = (
            state.x_m,
            state.y_m,
            state.yaw_rad,
            max(state.vx_mps, 0.0),
            state.ax_mps2,
            state.steer_rad,
        )
        # Now: the pipe command for the delay, then nothing (a phase of zero length).
        *pose, dist1 = self._segment(*start, rate_pipe, accel_pipe, tau)
        *pose, dist2 = self._segment(*pose, 0.0, accel_pipe, 0.0)
        self._now = self._backup(*pose, tau + 0.0, dist1 + dist2)
        # Candidates: the pipe command for one cycle, then the candidate for the delay.
        *self._after_pipe, self._pipe_travel = self._segment(*start, rate_pipe, accel_pipe, dt)
        self._candidate_start = dt + tau

    def predict(self, candidates, now: bool = True) -> EgoPrediction:
        """Footprints after each candidate, preceded by the current one if ``now``.

        Args:
            candidates: Candidate commands, shape (C, 2): steering rate [rad/s], accel
                [m/s^2].
            now: Put the current row (no candidate) first.
        """
        rows = [self._now] if now else []
        for rate, accel in np.asarray(candidates, dtype=float).reshape(-1, 2).tolist():
            *pose, dist2 = self._segment(*self._after_pipe, rate, accel, self._delay)
            rows.append(self._backup(*pose, self._candidate_start, self._pipe_travel + dist2))
        return self._assemble(rows)

    def _segment(self, x, y, yaw, v, a, steer, rate, target, duration):
        """Hold (steering rate, acceleration command) for ``duration`` from a pose.

        Constant-curvature arc at the mean steering angle and speed; the steering angle
        stops at its limit; the delivered acceleration lags the command (:func:`_lagged`).
        """
        steer_end = min(max(steer + rate * duration, -self._max_steer), self._max_steer)
        v_end, a_end, dist = _lagged(v, a, target, _lag(self._lags, target, a), duration)
        v_mid = 0.5 * (v + v_end)
        kappa = math.tan(0.5 * (steer + steer_end)) / (
            self._wheelbase + self._understeer * v_mid * v_mid
        )
        theta = kappa * dist
        along, across = _arc(dist, theta)
        c, s = math.cos(yaw), math.sin(yaw)
        return (
            x + c * along - s * across,
            y + s * along + c * across,
            yaw + theta,
            v_end,
            a_end,
            steer_end,
            dist,
        )

    def _backup(self, x, y, yaw, v, a, steer, elapsed, travel) -> list[float]:
        """One prediction row: the backup braking from a pose, steering angle held.

        Returns speed, travel, delivered acceleration, steering angle and brake dead time,
        followed by (x, y, yaw, time) at each knot.
        """
        b = self.backup_decel
        # The delivered acceleration a is held for the dead time (the first-order brake lag
        # as an equivalent dead time: the same speed deficit), then the ego brakes at b.
        dead = _lag(self._lags, BACKUP_COMMAND_MPS2, a)
        v_dead = max(v + a * dead, 0.0)
        span = max(self._horizon, dead + v_dead / b)
        dead_travel, dead_speed = _travel(v, a, dead)
        kappa = math.tan(steer) / (self._wheelbase + self._understeer * v * v)
        c, s = math.cos(yaw), math.sin(yaw)
        # _travel for both phases, inlined (this loop is the prediction's innermost).
        half_a, half_brake = 0.5 * a, 0.5 * -b
        row = [v, travel, a, steer, dead, x, y, yaw, elapsed]  # the first knot: the start
        for fraction in self._fractions[1:]:
            t = span * fraction
            if t > dead:
                rest = t - dead
                if dead_speed + -b * rest < 0.0:
                    dist = dead_speed * dead_speed / (-2.0 * -b)
                else:
                    dist = dead_speed * rest + half_brake * rest * rest
                dist = dead_travel + (0.0 if dist < 0.0 else dist)
            else:
                dist = v * v / (-2.0 * a) if v + a * t < 0.0 else v * t + half_a * t * t
                dist = 0.0 if dist < 0.0 else dist
            theta = kappa * dist
            # _arc, inlined.
            y1, y2 = math.pi * (theta / math.pi), math.pi * (theta / (2.0 * math.pi))
            along = dist * (math.sin(y1) / y1 if y1 else 1.0)
            across = dist * math.sin(0.5 * theta) * (math.sin(y2) / y2 if y2 else 1.0)
            row += (
                x + c * along - s * across,
                y + s * along + c * across,
                yaw + theta,
                elapsed + t,
            )
        return row

    def _assemble(self, rows: list[list[float]]) -> EgoPrediction:
        """Stack prediction rows (from :meth:`_backup`) into an :class:`EgoPrediction`."""
        table = np.array(rows, dtype=float).reshape(len(rows), 5 + 4 * self._knots)
        speed, travel, accel, steer, dead = table[:, :5].T
        knots = table[:, 5:].reshape(len(rows), self._knots, 4)
        x, y, yaw, time_s = knots[..., 0], knots[..., 1], knots[..., 2], knots[..., 3]
        return EgoPrediction(
            x=x,
            y=y,
            yaw=yaw,
            time_s=time_s,
            speed=speed,
            travel_m=travel,
            accel=accel,
            steer=steer,
            backup_decel=self.backup_decel,
            dead_s=dead,
        )


def predict_ego(
    state: VehicleState,
    params: VehicleParams,
    config: ShieldConfig,
    candidates: np.ndarray,
    dt: float,
    backup_decel: float,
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
    """
    return EgoPredictor(state, params, config, dt, backup_decel).predict(candidates)


def ego_circle_geometry(params: VehicleParams, config: ShieldConfig) -> tuple[np.ndarray, float]:
    """Offsets (C,) of the ego circles' centres ahead of the centre of gravity, and radius."""
    n = config.ego_circles
    length, width = config.ego_length_m, config.ego_width_m
    centre = params.cg_to_front_m + config.front_overhang_m - 0.5 * length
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
    length, width = config.ego_length_m, config.ego_width_m
    centre = params.cg_to_front_m + config.front_overhang_m - 0.5 * length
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

    def __len__(self) -> int:
        return len(self.ids)

    @classmethod
    def from_tracks(cls, tracks: tuple[Track, ...] | list[Track]) -> TrackArrays:
        """Stack tracks; covariance eigenvalues in closed form (2 x 2 symmetric blocks)."""
        n = len(tracks)
        if n == 0:
            empty = np.zeros(0)
            return cls((), *([empty] * 11), np.zeros(0, dtype=int), empty)
        columns = np.array(
            [
                (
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
                for t in tracks
            ],
            dtype=float,
        ).T.copy()
        cov = np.array([t.covariance for t in tracks], dtype=float)
        x, y, vx, vy, yaw, length, width, existence, missed = columns
        speed = np.hypot(vx, vy)
        still = speed < STILL_SPEED_MPS
        ux = np.where(still, np.cos(yaw), vx / np.maximum(speed, 1e-9))
        uy = np.where(still, np.sin(yaw), vy / np.maximum(speed, 1e-9))
        # The position and the velocity block together: columns 0 and 1 of (N, 2) arrays.
        sigma = np.sqrt(
            _largest_eigenvalue(
                cov[:, (0, 2), (0, 2)], cov[:, (0, 2), (1, 3)], cov[:, (1, 3), (1, 3)]
            )
        )
        return cls(
            ids=tuple(t.track_id for t in tracks),
            x=x,
            y=y,
            vx=vx,
            vy=vy,
            speed=speed,
            ux=ux,
            uy=uy,
            half_length=0.5 * length,
            half_width=0.5 * width,
            sigma_pos=sigma[:, 0],
            sigma_vel=sigma[:, 1],
            missed=missed.astype(int),
            existence=existence,
        )

    def subset(self, index: np.ndarray) -> TrackArrays:
        """The tracks at ``index`` (an integer array)."""
        return TrackArrays(
            tuple(self.ids[k] for k in index.tolist()),
            *(getattr(self, name)[index] for name in _ARRAY_FIELDS),
        )


_ARRAY_FIELDS = (
    "x",
    "y",
    "vx",
    "vy",
    "speed",
    "ux",
    "uy",
    "half_length",
    "half_width",
    "sigma_pos",
    "sigma_vel",
    "missed",
    "existence",
)


def _largest_eigenvalue(a, b, c):
    """Largest eigenvalue of [[a, b], [b, c]] (elementwise), at least 0."""
    return np.maximum(0.5 * (a + c) + np.sqrt(0.25 * (a - c) ** 2 + b * b), 0.0)


class TubeSet:
    """The reachable tubes of a set of tracks (see the module notes) against the ego circles.

    What depends only on the tracks is computed once, at construction; :meth:`separation`
    then evaluates the tubes at the knots of any prediction. Distances are taken in each
    track's frame: with the tube's nominal centre c(t) = p + v t and unit axis u, a point P
    has the along-axis coordinate (P - c(t)) . u and the across-axis one (P - c(t)) x u;
    its distance to the capsule's segment is that of the along coordinate to the
    segment's interval [-back, forward], combined with the across one.

    For the ego circle at offset o ahead of the centre of gravity E with heading h, both
    coordinates are affine in (E, h, t) with per-track coefficients, and the tube's extents
    (back, forward, lateral growth) are polynomials in t with per-track coefficients; each
    is evaluated for every circle, knot and track as one matrix product (a handful of numpy
    calls per batch, whatever the number of tracks). Positions are taken relative to a
    local ``origin`` to keep the products' rounding small.
    """

    def __init__(
        self,
        tracks: TrackArrays,
        multiplier: np.ndarray,
        params: VehicleParams,
        config: ShieldConfig,
        agent_brake: float,
        origin: tuple[float, float] | None = None,
    ) -> None:
        """Per-track coefficients of the tubes.

        Args:
            tracks: The tracks (N).
            multiplier: Uncertainty multiplier per track, (N,) [-].
            params: Ego parameters (the circles' positions).
            config: Shield constants.
            agent_brake: Largest braking of other vehicles [m/s^2].
            origin: Local origin of the positions [m] (default: the tracks' centroid).
        """
        n = len(tracks)
        if origin is None:
            origin = (float(tracks.x.mean()), float(tracks.y.mean())) if n else (0.0, 0.0)
        self.origin = origin
        offsets, self.circle_radius = ego_circle_geometry(params, config)
        x, y = tracks.x - origin[0], tracks.y - origin[1]
        vx, vy, ux, uy, v = tracks.vx, tracks.vy, tracks.ux, tracks.uy, tracks.speed
        # Along and across coordinates of circle j: (x, y, cos, sin, t, 1) @ _frame[j] and
        # @ _frame[C + j], with (x, y) the centre of gravity and (cos, sin) the heading.
        circles = len(offsets)
        o = offsets[:, None]
        frame = np.empty((2 * circles, 6, n))
        along, across = frame[:circles], frame[circles:]
        along[:, 0], along[:, 1], along[:, 2], along[:, 3] = ux, uy, o * ux, o * uy
        along[:, 4], along[:, 5] = -(vx * ux + vy * uy), -(x * ux + y * uy)
        across[:, 0], across[:, 1], across[:, 2], across[:, 3] = -uy, ux, -o * uy, o * ux
        across[:, 4], across[:, 5] = -(vy * ux - vx * uy), -(y * ux - x * uy)
        self._frame = frame
        # Extents at time t: (t^3, t^2, t, 1) @ _extent gives the segment's start on the
        # axis while the track brakes (t < stop time) and once it has stopped, its end,
        # and the lateral growth before the cap.
        spread = (
            config.velocity_sigmas
            * np.minimum(tracks.sigma_vel, config.velocity_sigma_cap_mps)
            * multiplier
        )  # growth of the velocity uncertainty [m/s]
        half_length = tracks.half_length
        accel, turn_half = config.agent_max_accel_mps2, 0.5 * config.agent_heading_rate_rps
        extent = np.zeros((4, 4, n))
        extent[0, 1], extent[0, 2], extent[0, 3] = -0.5 * agent_brake, -spread, -half_length
        extent[1, 2] = -(v + spread)
        extent[1, 3] = v * v / (2.0 * agent_brake) - half_length
        extent[2, 1], extent[2, 2], extent[2, 3] = 0.5 * accel, spread, half_length
        extent[3, 0], extent[3, 1], extent[3, 2] = turn_half * accel, turn_half * v, spread
        self._extent = extent
        self._stop_time = v / agent_brake
        self._radius_now = (
            tracks.half_width + config.position_sigmas * tracks.sigma_pos * multiplier
        )
        self._lateral_cap = config.agent_lateral_cap_m

    def __len__(self) -> int:
        return self._frame.shape[2]

    def subset(self, index: np.ndarray) -> TubeSet:
        """The tubes of the tracks at ``index`` (an integer array)."""
        out = object.__new__(TubeSet)
        out.__dict__.update(self.__dict__)
        out._frame = self._frame[..., index]
        out._extent = self._extent[..., index]
        out._stop_time = self._stop_time[index]
        out._radius_now = self._radius_now[index]
        return out

    def separation(self, prediction: EgoPrediction) -> np.ndarray:
        """Smallest signed distance between the ego circles and each tube over all knots.

        Args:
            prediction: Ego footprints (B rows, K knots).

        Returns:
            (B, N) separations [m] (negative: overlap).
        """
        rows, knots = prediction.x.shape
        circles, n = len(self._frame) // 2, len(self)
        t = prediction.time_s
        # Each ego circle in each track's frame, (C, B, K, N).
        pose = np.empty((rows, knots, 6))
        pose[..., 0] = prediction.x - self.origin[0]
        pose[..., 1] = prediction.y - self.origin[1]
        pose[..., 2] = prediction.cos_yaw
        pose[..., 3] = prediction.sin_yaw
        pose[..., 4] = t
        pose[..., 5] = 1.0
        along, across = (pose.reshape(-1, 6) @ self._frame).reshape(2, circles, rows, knots, n)
        # The tubes at each knot, (B, K, N).
        powers = np.empty((rows, knots, 4))
        t2 = t * t
        powers[..., 0] = t2 * t
        powers[..., 1] = t2
        powers[..., 2] = t
        powers[..., 3] = 1.0
        extents = (powers.reshape(-1, 4) @ self._extent).reshape(4, rows, knots, n)
        rear_braking, rear_stopped, forward, lateral = extents
        rear = np.where(t[..., None] < self._stop_time, rear_braking, rear_stopped)
        radius = self._radius_now + np.minimum(lateral, self._lateral_cap)
        # Squared distance of each circle centre to the tube's segment (in place).
        beyond = np.maximum(along, rear)
        np.minimum(beyond, forward, out=beyond)
        np.subtract(along, beyond, out=beyond)
        np.multiply(beyond, beyond, out=beyond)
        np.multiply(across, across, out=across)
        beyond += across
        nearest = np.sqrt(beyond.min(axis=0))
        return (nearest - radius - self.circle_radius).min(axis=1)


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
        self.reset()

    def reset(self) -> None:
        """Forget every track."""
        self._index: dict[str, int] = {}
        self._state = np.zeros((0, 8))  # x, y, vx, vy, sigma, time, multiplier, count

    def multiplier(self, track_id: str) -> float:
        """Current multiplier of a track (``margin_max`` if unknown)."""
        k = self._index.get(track_id)
        return self.config.margin_max if k is None else float(self._state[k, 6])

    def consistent_count(self, track_id: str) -> int:
        """Consistent estimates of a track since its last shrink or expansion."""
        k = self._index.get(track_id)
        return 0 if k is None else int(self._state[k, 7])

    def update(self, tracks: TrackArrays, time_s: float) -> np.ndarray:
        """Fold in this cycle's estimates; the multiplier of every track, shape (N,)."""
        cfg = self.config
        n = len(tracks)
        index = self._index
        previous = np.array([index.get(i, -1) for i in tracks.ids], dtype=int)
        known = previous >= 0
        # Columns of each track's previous state (zeros for new tracks, masked by known).
        old = self._state[np.where(known, previous, 0)].T if len(self._state) else np.zeros((8, n))
        elapsed = np.maximum(time_s - old[5], 0.0)
        ex = tracks.x - (old[0] + old[2] * elapsed)
        ey = tracks.y - (old[1] + old[3] * elapsed)
        spread = np.sqrt(old[4] ** 2 + tracks.sigma_pos**2 + (tracks.sigma_vel * elapsed) ** 2)
        spike = np.hypot(ex, ey) > cfg.residual_spike_sigmas * np.maximum(spread, 1e-3)
        reset = ~known | spike | (tracks.missed > 0)
        count = np.where(reset, 0, old[7] + 1)
        multiplier = np.where(reset, cfg.margin_max, old[6])
        shrink = ~reset & (count >= cfg.consistent_needed)
        multiplier = np.where(
            shrink, np.maximum(cfg.margin_min, multiplier * cfg.margin_shrink), multiplier
        )
        count = np.where(shrink, 0, count)
        state = np.empty((n, 8))
        state[:, 0] = tracks.x
        state[:, 1] = tracks.y
        state[:, 2] = tracks.vx
        state[:, 3] = tracks.vy
        state[:, 4] = tracks.sigma_pos
        state[:, 5] = time_s
        state[:, 6] = multiplier
        state[:, 7] = count
        self._state = state
        self._index = {track_id: k for k, track_id in enumerate(tracks.ids)}
        return multiplier
