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
arcs; it is vectorised over a batch of candidate commands, which is how the barriers are
linearised by finite differences (three candidates: the proposal and one step in each
action component).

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
track is the smallest signed distance between those circles and the tube over all knots.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from arcrl_sumo.perception.types import Track
from arcrl_sumo.shield.config import ShieldConfig
from arcrl_sumo.vehicle import VehicleParams, VehicleState


@dataclass(frozen=True)
class EgoPrediction:
    """The ego's backup footprint for a batch of candidate commands.

    Row 0 of every array is the current (delay-compensated) state without a candidate;
    row b > 0 is the state one cycle later under candidate b - 1.

    Attributes:
        x: Centre-of-gravity easting at each knot, shape (B, K) [m].
        y: Centre-of-gravity northing, (B, K) [m].
        yaw: Heading, (B, K) [rad].
        time_s: Time from now of each knot, (B, K) [s].
        speed: Speed at the start of the backup, (B,) [m/s].
        accel: Delivered acceleration at the start of the backup, (B,) [m/s^2].
        travel_m: Distance from now to the start of the backup, (B,) [m].
        steer: Steering angle held during the backup, (B,) [rad].
        backup_decel: Backup braking deceleration [m/s^2].
        dead_s: Equivalent dead time of the brake lag at the start of the backup, (B,) [s].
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

    def stopping_distance(self, decel: float) -> np.ndarray:
        """Distance from the backup start to standstill braking at ``decel``, (B,) [m]."""
        d1, v1 = _travel(self.speed, self.accel, self.dead_s)
        return d1 + v1 * v1 / (2.0 * decel)


def _arc(s, theta):
    """Along and across displacement of an arc of length s and turn theta (vectorised)."""
    along = s * np.sinc(theta / np.pi)
    across = s * np.sin(0.5 * theta) * np.sinc(theta / (2.0 * np.pi))
    return along, across


def _travel(v, a, t):
    """Distance and final speed after t under constant acceleration a, stopping at 0."""
    v_end = v + a * t
    stopped = v_end < 0.0
    a_safe = np.where(stopped, a, 1.0)
    dist = np.where(stopped, v * v / (-2.0 * a_safe), v * t + 0.5 * a * t * t)
    return np.maximum(dist, 0.0), np.maximum(v_end, 0.0)


def committed_command(state: VehicleState) -> tuple[float, float]:
    """The (steering rate, acceleration) command most recently sent, still in the pipe."""
    if state.pending:
        _, rate, accel = state.pending[-1]
        return float(rate), float(accel)
    return float(state.steer_rate_cmd), float(state.accel_cmd)


def _lag(params: VehicleParams, target, current):
    """Time constant of the delivered acceleration towards a command [s].

    Picking up acceleration is taken to be fast (1.5 brake lags: the brake releases, the
    conservative side for every barrier); giving it up is slow while the drive force is
    engaged (it decays with its own lag even under a brake command), blending to the
    brake's build-up as the delivered acceleration falls from 2 m/s^2 to 0. Both agree
    where the command equals the delivered acceleration, so the prediction is continuous.
    """
    fast = 1.5 * params.brake_time_constant_s
    engaged = np.clip(np.asarray(current) / 2.0, 0.0, 1.0)
    slow = fast + (params.drive_time_constant_s - fast) * engaged
    return np.where(np.asarray(target) < np.asarray(current), slow, fast)


def _lagged(v, a, target, lag, duration):
    """Speed, delivered acceleration and distance after holding a command ``target``.

    The delivered acceleration a relaxes to the target with time constant ``lag``
    (closed form); a stop within the phase ends it at rest (distance from the mean
    deceleration).
    """
    e = np.exp(-duration / lag)
    v_end = v + target * duration + (a - target) * lag * (1.0 - e)
    dist = (
        v * duration
        + 0.5 * target * duration**2
        + (a - target) * lag * (duration - lag * (1.0 - e))
    )
    a_end = target + (a - target) * e
    stopped = v_end < 0.0
    mean = np.where(stopped, (v_end - v) / np.maximum(duration, 1e-9), -1.0)
    dist = np.where(stopped, v * v / np.maximum(-2.0 * mean, 1e-9), dist)
    return np.maximum(v_end, 0.0), np.where(stopped, 0.0, a_end), np.maximum(dist, 0.0)


def _segment(x, y, yaw, v, a, steer, rate, target, duration, params, understeer):
    """Hold (steering rate, acceleration command) for ``duration`` from a pose.

    Constant-curvature arc at the mean steering angle and speed; the steering angle stops
    at its limit; the delivered acceleration lags the command (:func:`_lagged`).
    """
    max_steer = params.max_steer_rad
    steer_end = np.clip(steer + rate * duration, -max_steer, max_steer)
    v_end, a_end, dist = _lagged(v, a, target, _lag(params, target, a), duration)
    v_mid = 0.5 * (v + v_end)
    kappa = np.tan(0.5 * (steer + steer_end)) / (params.wheelbase_m + understeer * v_mid * v_mid)
    theta = kappa * dist
    along, across = _arc(dist, theta)
    c, s = np.cos(yaw), np.sin(yaw)
    return (
        x + c * along - s * across,
        y + s * along + c * across,
        yaw + theta,
        v_end,
        a_end,
        steer_end,
        dist,
    )


def backup_profile(v, a, decel, dead_s, times):
    """Distance travelled at ``times`` (..., K) under the backup braking.

    The delivered acceleration a is held for the dead time ``dead_s`` (the first-order
    brake lag as an equivalent dead time: the same speed deficit), then the ego brakes at
    ``decel`` to a stop.
    """
    v, a, dead_s = v[:, None], a[:, None], np.asarray(dead_s)[:, None]
    first = np.minimum(times, dead_s)
    d1, v1 = _travel(v, a, first)
    rest = np.maximum(times - dead_s, 0.0)
    d2, _ = _travel(v1, -decel, rest)
    return d1 + d2


def predict_ego(
    state: VehicleState,
    params: VehicleParams,
    config: ShieldConfig,
    candidates: np.ndarray,
    dt: float,
    backup_decel: float,
) -> EgoPrediction:
    """Backup footprint from the delayed state (row 0) and after each candidate (rows 1..).

    Every command is taken to be held for the delay ``delay_s`` after it is sent (the
    next one cannot act earlier), so the prediction is consistent from one cycle to the
    next: row 0 (the barrier h(s) now) holds the command in the pipe for the delay; a
    candidate row (h(f(s, a))) holds the pipe command for one cycle and the candidate for
    the delay after it. The delivered acceleration follows each command with the
    powertrain's first-order lag. The backup braking starts at the end of either.

    Args:
        state: Ego state now.
        params: Ego parameters (wheelbase, understeer, limits, lags).
        config: Shield constants.
        candidates: Candidate commands, shape (C, 2): steering rate [rad/s], accel [m/s^2].
        dt: Control cycle [s].
        backup_decel: Deceleration of the backup braking [m/s^2].
    """
    understeer = params.understeer_gradient()
    tau = config.delay_s
    rate_pipe, accel_pipe = committed_command(state)
    cand = np.asarray(candidates, dtype=float).reshape(-1, 2)
    count = cand.shape[0] + 1
    # Phase 1: the pipe command, for the delay (row 0) or one cycle (candidate rows).
    first = np.full(count, dt)
    first[0] = tau
    x, y, yaw, v, a, steer, dist1 = _segment(
        state.x_m,
        state.y_m,
        state.yaw_rad,
        max(state.vx_mps, 0.0),
        state.ax_mps2,
        state.steer_rad,
        rate_pipe,
        np.full(count, accel_pipe),
        first,
        params,
        understeer,
    )
    # Phase 2: the candidate for the delay (none for row 0).
    second = np.full(count, tau)
    second[0] = 0.0
    rate = np.concatenate(([0.0], cand[:, 0]))
    accel = np.concatenate(([accel_pipe], cand[:, 1]))
    x, y, yaw, v, a, steer, dist2 = _segment(
        x, y, yaw, v, a, steer, rate, accel, second, params, understeer
    )

    # Backup: braking at backup_decel after the brake lag, steering angle held.
    b = backup_decel
    dead = _lag(params, -1.0, a)
    v_dead = np.maximum(v + a * dead, 0.0)
    span = np.maximum(config.horizon_s, dead + v_dead / b)
    fractions = np.linspace(0.0, 1.0, config.knots)
    dt_k = span[:, None] * fractions[None, :]
    sk = backup_profile(v, a, b, dead, dt_k)
    kappa = np.tan(steer) / (params.wheelbase_m + understeer * v * v)
    theta = kappa[:, None] * sk
    along_k, across_k = _arc(sk, theta)
    c1, s1 = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    return EgoPrediction(
        x=x[:, None] + c1 * along_k - s1 * across_k,
        y=y[:, None] + s1 * along_k + c1 * across_k,
        yaw=yaw[:, None] + theta,
        time_s=(first + second)[:, None] + dt_k,
        speed=v,
        accel=a,
        travel_m=dist1 + dist2,
        steer=steer,
        backup_decel=b,
        dead_s=dead,
    )


def ego_circles(
    prediction: EgoPrediction, params: VehicleParams, config: ShieldConfig
) -> tuple[np.ndarray, np.ndarray, float]:
    """Centres (B, K, C) of the circles covering the ego box at each knot, and the radius."""
    n = config.ego_circles
    length, width = config.ego_length_m, config.ego_width_m
    centre = params.cg_to_front_m + config.front_overhang_m - 0.5 * length
    offsets = centre + length * ((np.arange(n) + 0.5) / n - 0.5)
    radius = math.hypot(0.5 * length / n, 0.5 * width)
    c, s = np.cos(prediction.yaw)[..., None], np.sin(prediction.yaw)[..., None]
    cx = prediction.x[..., None] + c * offsets
    cy = prediction.y[..., None] + s * offsets
    return cx, cy, radius


def ego_corners(
    prediction: EgoPrediction, params: VehicleParams, config: ShieldConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Corners (B, K, 4) of the ego box at each knot."""
    length, width = config.ego_length_m, config.ego_width_m
    centre = params.cg_to_front_m + config.front_overhang_m - 0.5 * length
    along = centre + 0.5 * length * np.array([1.0, 1.0, -1.0, -1.0])
    across = 0.5 * width * np.array([1.0, -1.0, -1.0, 1.0])
    c, s = np.cos(prediction.yaw)[..., None], np.sin(prediction.yaw)[..., None]
    return (
        prediction.x[..., None] + c * along - s * across,
        prediction.y[..., None] + s * along + c * across,
    )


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
        rows = np.array(
            [(t.x_m, t.y_m, t.vx_mps, t.vy_mps, t.yaw_rad, t.length_m, t.width_m) for t in tracks],
            dtype=float,
        )
        cov = np.stack([np.asarray(t.covariance, dtype=float) for t in tracks])
        x, y, vx, vy, yaw, length, width = rows.T
        speed = np.hypot(vx, vy)
        still = speed < 0.5
        ux = np.where(still, np.cos(yaw), vx / np.maximum(speed, 1e-9))
        uy = np.where(still, np.sin(yaw), vy / np.maximum(speed, 1e-9))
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
            sigma_pos=np.sqrt(_largest_eigenvalue(cov[:, 0, 0], cov[:, 0, 1], cov[:, 1, 1])),
            sigma_vel=np.sqrt(_largest_eigenvalue(cov[:, 2, 2], cov[:, 2, 3], cov[:, 3, 3])),
            missed=np.array([t.missed_frames for t in tracks], dtype=int),
            existence=np.array([t.existence for t in tracks], dtype=float),
        )

    def subset(self, index: np.ndarray) -> TrackArrays:
        """The tracks at ``index`` (an integer array)."""
        return TrackArrays(
            tuple(self.ids[k] for k in index),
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


@dataclass(frozen=True)
class Tubes:
    """Capsules of the tracked vehicles at each knot: segment (ax, ay)-(bx, by), radius.

    Every array has shape (B, K, N): batch rows and knots of the ego prediction, tracks.
    """

    ax: np.ndarray
    ay: np.ndarray
    bx: np.ndarray
    by: np.ndarray
    radius: np.ndarray


def reachable_tubes(
    tracks: TrackArrays,
    time_s: np.ndarray,
    multiplier: np.ndarray,
    config: ShieldConfig,
    agent_brake: float,
) -> Tubes:
    """Tubes of ``tracks`` at the knot times ``time_s`` (B, K) (see the module notes).

    Args:
        tracks: The tracks (N).
        time_s: Time from now of each knot, (B, K) [s].
        multiplier: Uncertainty multiplier per track, (N,) [-].
        config: Shield constants.
        agent_brake: Largest braking of other vehicles [m/s^2].
    """
    t = time_s[..., None]  # (B, K, 1)
    v = tracks.speed
    stop_t = v / agent_brake
    braking = np.where(t < stop_t, v * t - 0.5 * agent_brake * t * t, v * v / (2.0 * agent_brake))
    sigma_vel = np.minimum(tracks.sigma_vel, config.velocity_sigma_cap_mps)
    vel_spread = config.velocity_sigmas * sigma_vel * multiplier * t
    back = v * t - braking + vel_spread + tracks.half_length
    forward = 0.5 * config.agent_max_accel_mps2 * t * t + vel_spread + tracks.half_length
    lateral = np.minimum(
        0.5 * (v + config.agent_max_accel_mps2 * t) * config.agent_heading_rate_rps * t * t
        + vel_spread,
        config.agent_lateral_cap_m,
    )
    radius = tracks.half_width + config.position_sigmas * tracks.sigma_pos * multiplier + lateral
    cx = tracks.x + tracks.vx * t
    cy = tracks.y + tracks.vy * t
    return Tubes(
        ax=cx - back * tracks.ux,
        ay=cy - back * tracks.uy,
        bx=cx + forward * tracks.ux,
        by=cy + forward * tracks.uy,
        radius=radius,
    )


def separation(
    circles_x: np.ndarray, circles_y: np.ndarray, circle_radius: float, tubes: Tubes
) -> np.ndarray:
    """Smallest signed distance between the ego circles and each tube over all knots.

    Args:
        circles_x: Ego circle centres, (B, K, C) [m].
        circles_y: Same, northing.
        circle_radius: Ego circle radius [m].
        tubes: Tubes, arrays of shape (B, K, N).

    Returns:
        (B, N) separations [m] (negative: overlap).
    """
    px = circles_x[:, :, None, :]  # (B, K, 1, C)
    py = circles_y[:, :, None, :]
    ax, ay = tubes.ax[..., None], tubes.ay[..., None]  # (B, K, N, 1)
    dx, dy = tubes.bx[..., None] - ax, tubes.by[..., None] - ay
    norm = dx * dx + dy * dy
    u = np.clip(((px - ax) * dx + (py - ay) * dy) / np.maximum(norm, 1e-12), 0.0, 1.0)
    ex, ey = ax + u * dx - px, ay + u * dy - py
    distance = np.sqrt(ex * ex + ey * ey).min(axis=-1)  # (B, K, N)
    return (distance - tubes.radius - circle_radius).min(axis=1)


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
        previous = np.array([self._index.get(i, -1) for i in tracks.ids], dtype=int)
        known = previous >= 0
        old = self._state[np.where(known, previous, 0)] if len(self._state) else np.zeros((n, 8))
        elapsed = np.maximum(time_s - old[:, 5], 0.0)
        ex = tracks.x - (old[:, 0] + old[:, 2] * elapsed)
        ey = tracks.y - (old[:, 1] + old[:, 3] * elapsed)
        spread = np.sqrt(old[:, 4] ** 2 + tracks.sigma_pos**2 + (tracks.sigma_vel * elapsed) ** 2)
        spike = np.hypot(ex, ey) > cfg.residual_spike_sigmas * np.maximum(spread, 1e-3)
        reset = ~known | spike | (tracks.missed > 0)
        count = np.where(reset, 0, old[:, 7] + 1)
        multiplier = np.where(reset, cfg.margin_max, old[:, 6])
        shrink = ~reset & (count >= cfg.consistent_needed)
        multiplier = np.where(
            shrink, np.maximum(cfg.margin_min, multiplier * cfg.margin_shrink), multiplier
        )
        count = np.where(shrink, 0, count)
        self._state = np.column_stack(
            (
                tracks.x,
                tracks.y,
                tracks.vx,
                tracks.vy,
                tracks.sigma_pos,
                np.full(n, time_s),
                multiplier,
                count,
            )
        )
        self._index = {track_id: k for k, track_id in enumerate(tracks.ids)}
        return multiplier
