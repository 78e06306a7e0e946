"""Compiled kernels of the shield's per-cycle arithmetic (numba, cached on disk).

A shield cycle evaluates a handful of small arrays (up to 40 tracks, 5 knots, 5 circles,
4 corners, 5 candidates): with numpy each operation costs about a microsecond of call
overhead whatever its size, and a cycle made of hundreds of them spent most of its time
there. These kernels do the same arithmetic in compiled loops over plain float64 arrays,
so a cycle makes a few compiled calls instead. The mathematics is that of the modules that
call them (:mod:`~.tubes`, :mod:`~.barriers`), whose docstrings describe it; the tests
pin the kernels to plain numpy references (``tests/reference/shield.py``).

Layouts shared by the kernels:

- ego constants ``ego`` (see :data:`EGO_FIELDS`): wheelbase, understeer gradient, steering
  limit, the two lags of the delivered acceleration, the barrier horizon, the backup
  braking, the centre of gravity's distance to the rear axle and the backup's steering
  (its lane-keeping angle and rate);
- a prediction row (:data:`ROW_HEAD` entries, then four per knot): speed, travel,
  delivered acceleration, steering angle and brake dead time at the start of the backup,
  then (x, y, yaw, time) at each knot;
- a packed track matrix (:data:`TRACK_FIELDS`, one row per field, one column per track)
  and the setup scalars of the prefilter and the tubes (:data:`SETUP_FIELDS`);
- a tube row (:data:`TUBE_FIELDS`): the track's position relative to the local origin,
  velocity, unit axis, speed, half length, velocity-uncertainty growth, radius now, stop
  time and sideways velocity-uncertainty growth.

Every kernel is compiled with ``cache=True`` (numba's on-disk cache, next to this file);
:func:`warm_up` runs each once on tiny inputs and ``Shield.__init__`` then runs a
synthetic cycle, so neither compilation nor loading the cache lands in a shield cycle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from arcrl_sumo.contract.packs import check_fields, pack

EGO_FIELDS = (
    "wheelbase", "understeer", "max_steer", "lag_fast", "lag_drive", "horizon", "b",
    "cg_to_rear", "keep_steer", "unwind_rate",
)  # fmt: skip
"""Entries of the ego constants array, in order."""

START_FIELDS = ("x", "y", "yaw", "speed", "accel", "steer")
"""Entries of the start pose of :func:`predictor_start`, in order."""

ROW_HEAD_FIELDS = ("speed", "travel", "accel", "steer", "dead")
"""Entries of a prediction row before the knots (at the start of the backup), in order."""

ROW_HEAD = len(ROW_HEAD_FIELDS)
"""Entries of a prediction row before the knots."""

TUBE_FIELDS = (
    "x", "y", "vx", "vy", "ux", "uy", "v", "half_length", "spread", "radius", "stop",
    "side_spread",
)  # fmt: skip
"""Columns of a tube row, in order."""

TUBE_CONST_FIELDS = ("agent_brake", "agent_max_accel", "half_heading_rate", "lateral_cap")
"""Entries of the tube constants of :func:`separation`, in order."""

TRACK_INPUT_FIELDS = (
    "x_m", "y_m", "vx_mps", "vy_mps", "yaw_rad", "length_m", "width_m", "existence",
    "missed_frames",
)  # fmt: skip
"""Columns of the track input of :func:`track_columns`: these Track attributes, in order."""

TRACK_FIELDS = (
    "x", "y", "vx", "vy", "speed", "ux", "uy", "half_length", "half_width", "sigma_pos",
    "sigma_vel", "missed", "existence",
)  # fmt: skip
"""Rows of a packed track matrix (TrackArrays.matrix), in order."""

SETUP_FIELDS = (
    "ego_x", "ego_y", "ego_yaw", "ego_reach", "t_max", "rear", "agent_max_accel",
    "position_sigmas", "velocity_sigmas", "velocity_sigma_cap", "lateral_cap",
    "collision_margin", "min_existence", "origin_x", "origin_y", "agent_brake", "still_speed",
)  # fmt: skip
"""Entries of the setup scalars of :func:`prefilter` and :func:`tube_rows`, in order."""

RULE_FIELDS = (
    "residual_spike_sigmas", "margin_max", "margin_min", "margin_shrink", "consistent_needed",
)  # fmt: skip
"""Entries of the margin rule of :func:`margin_update`: these ShieldConfig fields, in order."""

MARGIN_STATE_FIELDS = ("x", "y", "vx", "vy", "sigma", "time", "multiplier", "count")
"""Columns of the margin state of :func:`margin_update` (one row per track), in order."""

SCALARS = (
    "candidate_start", "delay", "origin_x", "origin_y", "circle_radius", "shift", "stop",
    "signal_margin", "signal_column", "full_brake", "alpha_h", "barrier_cap", "standing",
)  # fmt: skip
"""Entries of the per-cycle scalars of :func:`linearised_batch`, in order."""

for _fields in (
    EGO_FIELDS, START_FIELDS, ROW_HEAD_FIELDS, TUBE_FIELDS, TUBE_CONST_FIELDS,
    TRACK_INPUT_FIELDS, TRACK_FIELDS, SETUP_FIELDS, RULE_FIELDS, MARGIN_STATE_FIELDS, SCALARS,
):  # fmt: skip
    check_fields(_fields)

BACKUP_COMMAND_MPS2 = -1.0
"""Any braking command: the brake lag at the start of the backup is that of a brake."""

REST_SPEED_MPS = 0.3
"""Below this speed the ego counts as standing for the tubes (:func:`separation`): a
creeping start-off (0.1 m/s after the delay) must not make every tube grow for as long
as the start-off lasts."""

# Indices into the packs (compile-time constants of the kernels).
_WHEELBASE = EGO_FIELDS.index("wheelbase")
_UNDERSTEER = EGO_FIELDS.index("understeer")
_MAX_STEER = EGO_FIELDS.index("max_steer")
_LAG_FAST = EGO_FIELDS.index("lag_fast")
_LAG_DRIVE = EGO_FIELDS.index("lag_drive")
_HORIZON = EGO_FIELDS.index("horizon")
_BACKUP = EGO_FIELDS.index("b")
_CG_TO_REAR = EGO_FIELDS.index("cg_to_rear")
_KEEP_STEER = EGO_FIELDS.index("keep_steer")
_UNWIND_RATE = EGO_FIELDS.index("unwind_rate")

_START_X = START_FIELDS.index("x")
_START_Y = START_FIELDS.index("y")
_START_YAW = START_FIELDS.index("yaw")
_START_SPEED = START_FIELDS.index("speed")
_START_ACCEL = START_FIELDS.index("accel")
_START_STEER = START_FIELDS.index("steer")

_ROW_SPEED = ROW_HEAD_FIELDS.index("speed")
_ROW_TRAVEL = ROW_HEAD_FIELDS.index("travel")
_ROW_ACCEL = ROW_HEAD_FIELDS.index("accel")
_ROW_STEER = ROW_HEAD_FIELDS.index("steer")
_ROW_DEAD = ROW_HEAD_FIELDS.index("dead")

_TX = TUBE_FIELDS.index("x")
_TY = TUBE_FIELDS.index("y")
_TVX = TUBE_FIELDS.index("vx")
_TVY = TUBE_FIELDS.index("vy")
_TUX = TUBE_FIELDS.index("ux")
_TUY = TUBE_FIELDS.index("uy")
_TV = TUBE_FIELDS.index("v")
_THL = TUBE_FIELDS.index("half_length")
_TSPREAD = TUBE_FIELDS.index("spread")
_TRADIUS = TUBE_FIELDS.index("radius")
_TSTOP = TUBE_FIELDS.index("stop")
_TSIDE = TUBE_FIELDS.index("side_spread")

_C_AGENT_BRAKE = TUBE_CONST_FIELDS.index("agent_brake")
_C_AGENT_ACCEL = TUBE_CONST_FIELDS.index("agent_max_accel")
_C_TURN_HALF = TUBE_CONST_FIELDS.index("half_heading_rate")
_C_LATERAL_CAP = TUBE_CONST_FIELDS.index("lateral_cap")

_IN_X = TRACK_INPUT_FIELDS.index("x_m")
_IN_Y = TRACK_INPUT_FIELDS.index("y_m")
_IN_VX = TRACK_INPUT_FIELDS.index("vx_mps")
_IN_VY = TRACK_INPUT_FIELDS.index("vy_mps")
_IN_YAW = TRACK_INPUT_FIELDS.index("yaw_rad")
_IN_LENGTH = TRACK_INPUT_FIELDS.index("length_m")
_IN_WIDTH = TRACK_INPUT_FIELDS.index("width_m")
_IN_EXISTENCE = TRACK_INPUT_FIELDS.index("existence")
_IN_MISSED = TRACK_INPUT_FIELDS.index("missed_frames")

_X = TRACK_FIELDS.index("x")
_Y = TRACK_FIELDS.index("y")
_VX = TRACK_FIELDS.index("vx")
_VY = TRACK_FIELDS.index("vy")
_SPEED = TRACK_FIELDS.index("speed")
_UX = TRACK_FIELDS.index("ux")
_UY = TRACK_FIELDS.index("uy")
_HALF_LENGTH = TRACK_FIELDS.index("half_length")
_HALF_WIDTH = TRACK_FIELDS.index("half_width")
_SIGMA_POS = TRACK_FIELDS.index("sigma_pos")
_SIGMA_VEL = TRACK_FIELDS.index("sigma_vel")
_MISSED = TRACK_FIELDS.index("missed")
_EXISTENCE = TRACK_FIELDS.index("existence")

_SET_EGO_X = SETUP_FIELDS.index("ego_x")
_SET_EGO_Y = SETUP_FIELDS.index("ego_y")
_SET_EGO_YAW = SETUP_FIELDS.index("ego_yaw")
_SET_EGO_REACH = SETUP_FIELDS.index("ego_reach")
_SET_T_MAX = SETUP_FIELDS.index("t_max")
_SET_REAR = SETUP_FIELDS.index("rear")
_SET_AGENT_ACCEL = SETUP_FIELDS.index("agent_max_accel")
_SET_POS_SIGMAS = SETUP_FIELDS.index("position_sigmas")
_SET_VEL_SIGMAS = SETUP_FIELDS.index("velocity_sigmas")
_SET_VEL_CAP = SETUP_FIELDS.index("velocity_sigma_cap")
_SET_LATERAL_CAP = SETUP_FIELDS.index("lateral_cap")
_SET_MARGIN = SETUP_FIELDS.index("collision_margin")
_SET_MIN_EXISTENCE = SETUP_FIELDS.index("min_existence")
_SET_ORIGIN_X = SETUP_FIELDS.index("origin_x")
_SET_ORIGIN_Y = SETUP_FIELDS.index("origin_y")
_SET_AGENT_BRAKE = SETUP_FIELDS.index("agent_brake")
_SET_STILL_SPEED = SETUP_FIELDS.index("still_speed")

_RULE_SPIKE = RULE_FIELDS.index("residual_spike_sigmas")
_RULE_MAX = RULE_FIELDS.index("margin_max")
_RULE_MIN = RULE_FIELDS.index("margin_min")
_RULE_SHRINK = RULE_FIELDS.index("margin_shrink")
_RULE_NEEDED = RULE_FIELDS.index("consistent_needed")

_M_X = MARGIN_STATE_FIELDS.index("x")
_M_Y = MARGIN_STATE_FIELDS.index("y")
_M_VX = MARGIN_STATE_FIELDS.index("vx")
_M_VY = MARGIN_STATE_FIELDS.index("vy")
_M_SIGMA = MARGIN_STATE_FIELDS.index("sigma")
_M_TIME = MARGIN_STATE_FIELDS.index("time")
_M_MULTIPLIER = MARGIN_STATE_FIELDS.index("multiplier")
_M_COUNT = MARGIN_STATE_FIELDS.index("count")

_SC_CANDIDATE_START = SCALARS.index("candidate_start")
_SC_DELAY = SCALARS.index("delay")
_SC_ORIGIN_X = SCALARS.index("origin_x")
_SC_ORIGIN_Y = SCALARS.index("origin_y")
_SC_CIRCLE_RADIUS = SCALARS.index("circle_radius")
_SC_SHIFT = SCALARS.index("shift")
_SC_STOP = SCALARS.index("stop")
_SC_SIGNAL_MARGIN = SCALARS.index("signal_margin")
_SC_SIGNAL_COLUMN = SCALARS.index("signal_column")
_SC_FULL_BRAKE = SCALARS.index("full_brake")
_SC_ALPHA_H = SCALARS.index("alpha_h")
_SC_BARRIER_CAP = SCALARS.index("barrier_cap")
_SC_STANDING = SCALARS.index("standing")


# -- ego prediction -------------------------------------------------------------------------


@njit(cache=True)
def lag(fast: float, drive: float, target: float, current: float) -> float:
    """Time constant of the delivered acceleration towards a command [s].

    Picking up acceleration is taken to be fast (``fast``: 1.5 brake lags, the brake
    releases, the conservative side for every barrier); giving it up is slow while the
    drive force is engaged (it decays with its own lag ``drive`` even under a brake
    command), blending to the brake's build-up as the delivered acceleration ``current``
    falls from 2 m/s^2 to 0. Both agree where the command equals the delivered
    acceleration, so the prediction is continuous.
    """
    if target < current:
        engaged = min(max(current / 2.0, 0.0), 1.0)
        return fast + (drive - fast) * engaged
    return fast


@njit(cache=True)
def travel(v: float, a: float, t: float):
    """Distance and final speed after t under constant acceleration a, stopping at 0."""
    v_end = v + a * t
    dist = v * v / (-2.0 * a) if v_end < 0.0 else v * t + 0.5 * a * t * t
    return max(dist, 0.0), max(v_end, 0.0)


@njit(cache=True)
def _sinc(x: float) -> float:
    """Normalised sinc sin(pi x) / (pi x), as numpy.sinc evaluates it."""
    y = math.pi * x
    return 1.0 if y == 0.0 else math.sin(y) / y


@njit(cache=True)
def advance(x, y, yaw, dist, theta, cg_to_rear):
    """The centre of gravity after the rear axle drives an arc of ``dist`` turning ``theta``.

    Kinematic single-track motion: the rear axle moves along its heading (no rear slip
    angle), so the centre of gravity, ``cg_to_rear`` ahead of it, moves at the sideslip
    angle atan(l_r tan(delta) / L) to the heading. (Moving the centre of gravity along
    its heading instead under-predicts the turn by that angle: 0.34 rad at full lock, a
    lateral error of 3.5 cm per cycle at 2 m/s.)
    """
    along = dist * _sinc(theta / math.pi)
    across = dist * math.sin(0.5 * theta) * _sinc(theta / (2.0 * math.pi))
    c, s = math.cos(yaw), math.sin(yaw)
    rear_x = x - cg_to_rear * c + c * along - s * across
    rear_y = y - cg_to_rear * s + s * along + c * across
    return (
        rear_x + cg_to_rear * math.cos(yaw + theta),
        rear_y + cg_to_rear * math.sin(yaw + theta),
    )


@njit(cache=True)
def segment(x, y, yaw, v, a, steer, rate, target, duration, ego):
    """Hold (steering rate, acceleration command ``target``) for ``duration`` from a pose.

    A constant-curvature arc at the mean steering angle and speed; the steering angle
    stops at its limit; the delivered acceleration relaxes to the command with the time
    constant of :func:`lag` (closed form), and a stop within the phase ends it at rest
    (distance from the mean deceleration).

    Returns:
        The pose at its end (x, y, yaw, speed, delivered acceleration, steering angle) and
        the distance travelled.
    """
    max_steer = ego[_MAX_STEER]
    steer_end = min(max(steer + rate * duration, -max_steer), max_steer)
    tau = lag(ego[_LAG_FAST], ego[_LAG_DRIVE], target, a)
    # The first-order lag in closed form.
    e = math.exp(-duration / tau)
    v_end = v + target * duration + (a - target) * tau * (1.0 - e)
    dist = (
        v * duration
        + 0.5 * target * (duration * duration)
        + (a - target) * tau * (duration - tau * (1.0 - e))
    )
    if v_end < 0.0:
        mean = (v_end - v) / max(duration, 1e-9)
        v_end, a_end, dist = 0.0, 0.0, max(v * v / max(-2.0 * mean, 1e-9), 0.0)
    else:
        a_end, dist = target + (a - target) * e, max(dist, 0.0)
    v_mid = 0.5 * (v + v_end)
    kappa = math.tan(0.5 * (steer + steer_end)) / (
        ego[_WHEELBASE] + ego[_UNDERSTEER] * v_mid * v_mid
    )
    theta = kappa * dist
    x_end, y_end = advance(x, y, yaw, dist, theta, ego[_CG_TO_REAR])
    return x_end, y_end, yaw + theta, v_end, a_end, steer_end, dist


@njit(cache=True)
def backup_distance(v, a, dead, dead_travel, dead_speed, b, t) -> float:
    """Distance of the backup after t: the delivered acceleration for ``dead``, then -b."""
    if t > dead:
        dist, _ = travel(dead_speed, -b, t - dead)
        return dist + dead_travel
    dist, _ = travel(v, a, t)
    return dist


@njit(cache=True)
def backup_steer(steer, keep, rate, t) -> float:
    """The backup's steering angle after t: from ``steer`` towards ``keep`` at ``rate``."""
    gap = keep - steer
    step = rate * t
    if abs(gap) <= step:
        return keep
    return steer + step if gap > 0.0 else steer - step


@njit(cache=True)
def backup_row(x, y, yaw, v, a, steer, elapsed, travelled, ego, fractions, out) -> None:
    """One prediction row into ``out``: the backup braking from a pose.

    The backup brakes at b after the brake's dead time and turns the wheel from its angle
    towards the lane-keeping angle ``keep_steer`` at ``unwind_rate`` (0: the wheel held),
    integrated as constant-curvature arcs between the knots (and the moment the wheel
    reaches its target, where that falls between two), each at its mean steering angle.
    The knots span max(horizon, time to stop) from ``elapsed``; the row holds the speed,
    ``travelled``, the delivered acceleration, steering angle and dead time at the start,
    then (x, y, yaw, time) at each knot.
    """
    b = ego[_BACKUP]
    # The delivered acceleration is held for the dead time (the brake lag as an equivalent
    # dead time), then the ego brakes at b.
    dead = lag(ego[_LAG_FAST], ego[_LAG_DRIVE], BACKUP_COMMAND_MPS2, a)
    v_dead = max(v + a * dead, 0.0)
    span = max(ego[_HORIZON], dead + v_dead / b)
    dead_travel, dead_speed = travel(v, a, dead)
    keep, rate, lr = ego[_KEEP_STEER], ego[_UNWIND_RATE], ego[_CG_TO_REAR]
    unwound = abs(keep - steer) / rate if rate > 0.0 else math.inf
    scale = 1.0 / (ego[_WHEELBASE] + ego[_UNDERSTEER] * v * v)
    out[_ROW_SPEED], out[_ROW_TRAVEL], out[_ROW_ACCEL] = v, travelled, a
    out[_ROW_STEER], out[_ROW_DEAD] = steer, dead
    out[5], out[6], out[7], out[8] = x, y, yaw, elapsed  # the first knot: the start
    t0, d0, s0 = 0.0, 0.0, steer
    for k in range(1, len(fractions)):
        t = span * fractions[k]
        if t0 < unwound < t:  # the wheel reaches its target within this arc: split it
            d1 = backup_distance(v, a, dead, dead_travel, dead_speed, b, unwound)
            s1 = backup_steer(steer, keep, rate, unwound)
            theta = math.tan(0.5 * (s0 + s1)) * scale * (d1 - d0)
            x, y = advance(x, y, yaw, d1 - d0, theta, lr)
            yaw += theta
            t0, d0, s0 = unwound, d1, s1
        d1 = backup_distance(v, a, dead, dead_travel, dead_speed, b, t)
        s1 = backup_steer(steer, keep, rate, t) if rate > 0.0 else steer
        theta = math.tan(0.5 * (s0 + s1)) * scale * (d1 - d0)
        x, y = advance(x, y, yaw, d1 - d0, theta, lr)
        yaw += theta
        t0, d0, s0 = t, d1, s1
        j = ROW_HEAD + 4 * k
        out[j], out[j + 1], out[j + 2], out[j + 3] = x, y, yaw, elapsed + t


@njit(cache=True)
def predictor_start(start, rate_pipe, accel_pipe, dt, delay, ego, fractions, now_row, pipe):
    """What every candidate of a cycle shares (see :class:`~.tubes.EgoPredictor`).

    Args:
        start: The pose now (:data:`START_FIELDS`: x, y, yaw, speed >= 0, delivered
            acceleration, steering angle).
        rate_pipe: Steering rate command in the pipe [rad/s].
        accel_pipe: Acceleration command in the pipe [m/s^2].
        dt: Control cycle [s].
        delay: Actuation delay [s].
        ego: Ego constants.
        fractions: Knot fractions of the look-ahead.
        now_row: Output, the current row (the pipe command for the delay).
        pipe: Output (7,), the pose after the pipe command's cycle and its travel.
    """
    x, y, yaw = start[_START_X], start[_START_Y], start[_START_YAW]
    v, a, steer = start[_START_SPEED], start[_START_ACCEL], start[_START_STEER]
    x1, y1, yaw1, v1, a1, s1, d1 = segment(
        x, y, yaw, v, a, steer, rate_pipe, accel_pipe, delay, ego
    )
    x2, y2, yaw2, v2, a2, s2, d2 = segment(x1, y1, yaw1, v1, a1, s1, 0.0, accel_pipe, 0.0, ego)
    backup_row(x2, y2, yaw2, v2, a2, s2, delay + 0.0, d1 + d2, ego, fractions, now_row)
    p = segment(x, y, yaw, v, a, steer, rate_pipe, accel_pipe, dt, ego)
    for k in range(7):
        pipe[k] = p[k]


@njit(cache=True)
def predict(now_row, pipe, candidate_start, delay, candidates, with_now, ego, fractions, out):
    """Prediction rows: the current one (if ``with_now``), then one per candidate."""
    first = 0
    if with_now:
        out[0, :] = now_row
        first = 1
    for i in range(candidates.shape[0]):
        x, y, yaw, v, a, steer, dist = segment(
            pipe[0], pipe[1], pipe[2], pipe[3], pipe[4], pipe[5],
            candidates[i, 0], candidates[i, 1], delay, ego,
        )  # fmt: skip
        backup_row(
            x, y, yaw, v, a, steer, candidate_start, pipe[6] + dist, ego, fractions, out[first + i]
        )


@njit(cache=True)
def knot_arrays(rows, x, y, cos_yaw, sin_yaw, t) -> None:
    """Unpack prediction rows into (B, K) knot arrays, with cos and sin of the heading."""
    for b in range(rows.shape[0]):
        for k in range(x.shape[1]):
            j = ROW_HEAD + 4 * k
            x[b, k] = rows[b, j]
            y[b, k] = rows[b, j + 1]
            cos_yaw[b, k] = math.cos(rows[b, j + 2])
            sin_yaw[b, k] = math.sin(rows[b, j + 2])
            t[b, k] = rows[b, j + 3]


# -- tracks, margins, prefilter -------------------------------------------------------------


@njit(cache=True)
def _largest_sigma(a: float, b: float, c: float) -> float:
    """Square root of the largest eigenvalue of [[a, b], [b, c]], at least 0."""
    return math.sqrt(max(0.5 * (a + c) + math.sqrt(0.25 * (a - c) ** 2 + b * b), 0.0))


@njit(cache=True)
def track_columns(columns, covariance, still_speed, out) -> None:
    """Derived track arrays (:meth:`~.tubes.TrackArrays.from_tracks`).

    Args:
        columns: (N, 9) (:data:`TRACK_INPUT_FIELDS`): x, y, vx, vy, yaw, length, width,
            existence, missed frames.
        covariance: (N, 4, 4) covariances of (x, y, vx, vy).
        still_speed: Below this speed a track moves along its heading [m/s], at its
            velocity's component along the heading (never backwards).
        out: (13, N) packed tracks (:data:`TRACK_FIELDS`).
    """
    for n in range(columns.shape[0]):
        x, y, vx, vy = columns[n, _IN_X], columns[n, _IN_Y], columns[n, _IN_VX], columns[n, _IN_VY]
        yaw = columns[n, _IN_YAW]
        speed = math.hypot(vx, vy)
        if speed < still_speed:  # along the heading, forwards (the velocity is mostly noise)
            ux, uy = math.cos(yaw), math.sin(yaw)
            speed = max(vx * ux + vy * uy, 0.0)
            vx, vy = speed * ux, speed * uy
        else:
            ux, uy = vx / max(speed, 1e-9), vy / max(speed, 1e-9)
        cov = covariance[n]
        out[_X, n], out[_Y, n], out[_VX, n], out[_VY, n], out[_SPEED, n] = x, y, vx, vy, speed
        out[_UX, n], out[_UY, n] = ux, uy
        out[_HALF_LENGTH, n] = 0.5 * columns[n, _IN_LENGTH]
        out[_HALF_WIDTH, n] = 0.5 * columns[n, _IN_WIDTH]
        out[_SIGMA_POS, n] = _largest_sigma(cov[0, 0], cov[0, 1], cov[1, 1])
        out[_SIGMA_VEL, n] = _largest_sigma(cov[2, 2], cov[2, 3], cov[3, 3])
        out[_MISSED, n], out[_EXISTENCE, n] = columns[n, _IN_MISSED], columns[n, _IN_EXISTENCE]


@njit(cache=True)
def margin_update(previous, old, tracks, time_s, rule, state, multiplier) -> None:
    """Fold in one cycle's estimates (the rule of :class:`~.tubes.MarginAdapter`).

    Args:
        previous: Row of each track in ``old``, or -1 for a new track, (N,).
        old: Previous state, (M, 8) (:data:`MARGIN_STATE_FIELDS`).
        tracks: This cycle's packed tracks, (13, N) (:data:`TRACK_FIELDS`).
        time_s: Time of the estimates [s].
        rule: The rule's constants (:data:`RULE_FIELDS`).
        state: Output, (N, 8) (:data:`MARGIN_STATE_FIELDS`).
        multiplier: Output, (N,).
    """
    spike_sigmas, high, low = rule[_RULE_SPIKE], rule[_RULE_MAX], rule[_RULE_MIN]
    shrink_by, needed = rule[_RULE_SHRINK], rule[_RULE_NEEDED]
    for n in range(tracks.shape[1]):
        x, y, sigma_pos = tracks[_X, n], tracks[_Y, n], tracks[_SIGMA_POS, n]
        k = previous[n]
        reset = k < 0 or tracks[_MISSED, n] > 0
        count, value = 0.0, high
        if k >= 0:
            elapsed = max(time_s - old[k, _M_TIME], 0.0)
            ex = x - (old[k, _M_X] + old[k, _M_VX] * elapsed)
            ey = y - (old[k, _M_Y] + old[k, _M_VY] * elapsed)
            spread = math.sqrt(
                old[k, _M_SIGMA] ** 2 + sigma_pos**2 + (tracks[_SIGMA_VEL, n] * elapsed) ** 2
            )
            if math.hypot(ex, ey) > spike_sigmas * max(spread, 1e-3):
                reset = True
            if not reset:
                count, value = old[k, _M_COUNT] + 1.0, old[k, _M_MULTIPLIER]
                if count >= needed:
                    value, count = max(low, value * shrink_by), 0.0
        state[n, _M_X], state[n, _M_Y] = x, y
        state[n, _M_VX], state[n, _M_VY] = tracks[_VX, n], tracks[_VY, n]
        state[n, _M_SIGMA], state[n, _M_TIME] = sigma_pos, time_s
        state[n, _M_MULTIPLIER], state[n, _M_COUNT] = value, count
        multiplier[n] = value


@njit(cache=True)
def prefilter(tracks, multiplier, setup, out) -> int:
    """Indices of the tracks that can come near the ego (:func:`~.barriers.interacting`).

    Args:
        tracks: Packed tracks, (13, N) (:data:`TRACK_FIELDS`).
        multiplier: Uncertainty multiplier per track, (N,).
        setup: Setup scalars (:data:`SETUP_FIELDS`; the ego pose and reach, the horizon,
            the ego's rear and the inflation constants are used).
        out: Output, (N,) integers; the first (returned count) entries are the indices.
    """
    ego_x, ego_y, ego_yaw = setup[_SET_EGO_X], setup[_SET_EGO_Y], setup[_SET_EGO_YAW]
    ego_reach, t_max, rear = setup[_SET_EGO_REACH], setup[_SET_T_MAX], setup[_SET_REAR]
    accel, pos_sigmas = setup[_SET_AGENT_ACCEL], setup[_SET_POS_SIGMAS]
    vel_sigmas, vel_cap = setup[_SET_VEL_SIGMAS], setup[_SET_VEL_CAP]
    lateral_cap, margin = setup[_SET_LATERAL_CAP], setup[_SET_MARGIN]
    min_existence = setup[_SET_MIN_EXISTENCE]
    c, s = math.cos(ego_yaw), math.sin(ego_yaw)
    count = 0
    for n in range(tracks.shape[1]):
        half_length = tracks[_HALF_LENGTH, n]
        agent_reach = (
            tracks[_SPEED, n] * t_max
            + 0.5 * accel * t_max * t_max
            + math.hypot(half_length, tracks[_HALF_WIDTH, n])
            + multiplier[n]
            * (
                pos_sigmas * tracks[_SIGMA_POS, n]
                + vel_sigmas * min(tracks[_SIGMA_VEL, n], vel_cap) * t_max
            )
            + lateral_cap
            + margin
            + 1.0
        )
        dx, dy = tracks[_X, n] - ego_x, tracks[_Y, n] - ego_y
        near = dx * dx + dy * dy <= (ego_reach + agent_reach) ** 2
        along = dx * c + dy * s
        same_way = tracks[_UX, n] * c + tracks[_UY, n] * s > 0.5
        behind = same_way and along + half_length < rear
        if near and not behind and tracks[_EXISTENCE, n] >= min_existence:
            out[count] = n
            count += 1
    return count


@njit(cache=True)
def tube_rows(tracks, multiplier, index, setup, out) -> None:
    """Per-track tube constants of the tracks at ``index`` (:class:`~.tubes.TubeSet`).

    Args:
        tracks: Packed tracks, (13, N) (:data:`TRACK_FIELDS`).
        multiplier: Uncertainty multiplier per track, (N,).
        index: The tracks to keep, (M,).
        setup: Setup scalars (:data:`SETUP_FIELDS`; the inflation constants, the local
            origin, the agents' braking and the still speed are used).
        out: Output, (>= M, 12) tube rows (:data:`TUBE_FIELDS`).
    """
    pos_sigmas, vel_sigmas, vel_cap = (
        setup[_SET_POS_SIGMAS], setup[_SET_VEL_SIGMAS], setup[_SET_VEL_CAP],
    )  # fmt: skip
    origin_x, origin_y = setup[_SET_ORIGIN_X], setup[_SET_ORIGIN_Y]
    agent_brake = setup[_SET_AGENT_BRAKE]
    for m in range(len(index)):
        n = index[m]
        speed = tracks[_SPEED, n]
        out[m, _TX], out[m, _TY] = tracks[_X, n] - origin_x, tracks[_Y, n] - origin_y
        out[m, _TVX], out[m, _TVY] = tracks[_VX, n], tracks[_VY, n]
        out[m, _TUX], out[m, _TUY] = tracks[_UX, n], tracks[_UY, n]
        out[m, _TV], out[m, _THL] = speed, tracks[_HALF_LENGTH, n]
        out[m, _TSPREAD] = vel_sigmas * min(tracks[_SIGMA_VEL, n], vel_cap) * multiplier[n]
        # A slow track moves along its heading: its velocity's noise does not move it
        # sideways (a car does not slide; its heading rate still does).
        out[m, _TSIDE] = 0.0 if speed < setup[_SET_STILL_SPEED] else out[m, _TSPREAD]
        out[m, _TRADIUS] = (
            tracks[_HALF_WIDTH, n] + pos_sigmas * tracks[_SIGMA_POS, n] * (multiplier[n])
        )
        out[m, _TSTOP] = speed / agent_brake


@njit(cache=True)
def cycle_tracks(tracks, multiplier, setup, index, tubes) -> int:
    """The prefilter and the tube rows of the tracks it keeps, in one call.

    Returns:
        The number of tracks kept: the first entries of ``index`` and rows of ``tubes``.
    """
    count = prefilter(tracks, multiplier, setup, index)
    tube_rows(tracks, multiplier, index[:count], setup, tubes)
    return count


# -- barriers ---------------------------------------------------------------------------


@njit(cache=True)
def lane_window(lane_x, lane_y, x, y, reach):
    """First and last point of the polyline window the footprint can reach.

    The points within ``reach`` of (x, y), widened by one point on each side; the whole
    polyline if none (or only one point) is.
    """
    last = len(lane_x) - 1
    lo, hi, found = 0, last, False
    for i in range(len(lane_x)):
        if math.hypot(lane_x[i] - x, lane_y[i] - y) <= reach:
            if not found:
                lo, found = i, True
            hi = i
    if found:
        lo, hi = max(lo - 1, 0), min(hi + 1, last)
    if hi <= lo:
        lo, hi = 0, last
    return lo, hi


@njit(cache=True)
def row_times(rows, delay, decel, lead, rest) -> None:
    """When each row's tubes start growing and when its ego comes to rest [s].

    ``lead``: the row's start minus the actuation delay, at least 0: 0 for the current
    row, one cycle for a candidate's, whose tubes then grow from the next measurement (the
    one that cycle will see), so that h(f(s, a)) predicts the next h(s) rather than a
    value one cycle more uncertain. ``rest``: when the row's speed falls below
    :data:`REST_SPEED_MPS` (the delivered acceleration for the dead time, then braking at
    ``decel``); its start if it is slower already.
    """
    for b in range(rows.shape[0]):
        start = rows[b, ROW_HEAD + 3]
        lead[b] = max(start - delay, 0.0)
        v, a, dead = rows[b, _ROW_SPEED], rows[b, _ROW_ACCEL], rows[b, _ROW_DEAD]
        if v <= REST_SPEED_MPS:
            rest[b] = start
        elif v + a * dead <= REST_SPEED_MPS:  # only when a < 0
            rest[b] = start + (v - REST_SPEED_MPS) / max(-a, 1e-9)
        else:
            rest[b] = start + dead + (v + a * dead - REST_SPEED_MPS) / decel


@njit(cache=True)
def separation(
    x, y, cos_yaw, sin_yaw, t, lead, rest, origin_x, origin_y, tubes, offsets, circle_radius,
    consts, shift, out, column,
) -> None:  # fmt: skip
    """Smallest signed distance between the ego circles and each tube over all knots.

    The capsule of a track at time t has its axis u through c(t) = p + v t; a circle
    centre P has the along-axis coordinate (P - c(t)) . u and the across-axis one
    (P - c(t)) x u, and its distance to the capsule's segment [-back, forward] on the axis
    combines the along coordinate's distance to that interval with the across one
    (:class:`~.tubes.TubeSet`). The extents grow with the time since the row's ``lead``;
    from the row's ``rest`` on, the ego stands, and the tube is that at ``rest`` with its
    forward reach extended by the track's own braking distance from the highest speed it
    can have then (a vehicle that drives into a standing ego is responsible for it, as in
    RSS; the shield cannot move a standing car out of the way).

    Args:
        x: Ego easting at each knot, (B, K) [m].
        y: Ego northing at each knot, (B, K) [m].
        cos_yaw: cos(heading) at each knot, (B, K).
        sin_yaw: sin(heading) at each knot, (B, K).
        t: Time of each knot, (B, K) [s].
        lead: Time from which each row's tubes grow, (B,) [s] (:func:`row_times`).
        rest: Time from which each row's ego stands, (B,) [s] (inf: never).
        origin_x: Local origin of the tube positions, east [m].
        origin_y: Local origin of the tube positions, north [m].
        tubes: (M, 12) tube rows.
        offsets: Circle centres ahead of the centre of gravity, (C,) [m].
        circle_radius: Circle radius [m].
        consts: Tube constants (:data:`TUBE_CONST_FIELDS`): agent_brake, agent_max_accel,
            half the heading-rate bound, lateral cap.
        shift: Added to every separation (minus the collision margin, or 0).
        out: Output (B, >= column + M): separations in columns column..column + M - 1.
        column: First output column.
    """
    agent_brake, accel = consts[_C_AGENT_BRAKE], consts[_C_AGENT_ACCEL]
    turn_half, cap = consts[_C_TURN_HALF], consts[_C_LATERAL_CAP]
    rows, knots = x.shape
    for m in range(tubes.shape[0]):
        tx, ty, vx, vy = tubes[m, _TX], tubes[m, _TY], tubes[m, _TVX], tubes[m, _TVY]
        ux, uy, v, half_length = tubes[m, _TUX], tubes[m, _TUY], tubes[m, _TV], tubes[m, _THL]
        spread, radius_now, stop = tubes[m, _TSPREAD], tubes[m, _TRADIUS], tubes[m, _TSTOP]
        side = tubes[m, _TSIDE]
        for b in range(rows):
            best = math.inf
            for k in range(knots):
                tc = t[b, k]  # the nominal centre's time
                ahead = 0.0  # the track's braking distance once the ego stands
                if tc > rest[b]:
                    tc = rest[b]
                tk = max(tc - lead[b], 0.0)  # the extents' growth time
                if t[b, k] > rest[b]:
                    top = v + accel * tk + spread
                    ahead = top * top / (2.0 * agent_brake)
                if tk < stop:  # the segment's start while the track brakes, once stopped
                    rear = -0.5 * agent_brake * tk * tk - spread * tk - half_length
                else:
                    rear = -(v + spread) * tk + v * v / (2.0 * agent_brake) - half_length
                forward = 0.5 * accel * tk * tk + spread * tk + half_length + ahead
                lateral = turn_half * accel * tk * tk * tk + turn_half * v * tk * tk + side * tk
                radius = radius_now + min(lateral, cap)
                cx = x[b, k] - origin_x - (tx + vx * tc)
                cy = y[b, k] - origin_y - (ty + vy * tc)
                nearest = math.inf
                for j in range(len(offsets)):
                    px = cx + cos_yaw[b, k] * offsets[j]
                    py = cy + sin_yaw[b, k] * offsets[j]
                    along = px * ux + py * uy
                    across = py * ux - px * uy
                    beyond = along - min(max(along, rear), forward)
                    nearest = min(nearest, beyond * beyond + across * across)
                best = min(best, math.sqrt(nearest) - radius)
            out[b, column + m] = best - circle_radius + shift


@njit(cache=True)
def lane_barriers(
    x, y, cos_yaw, sin_yaw, lane_x, lane_y, edge, edge_right, along, across, out, column
) -> None:  # fmt: skip
    """Left and right lane-edge barriers on each row (:class:`~.barriers.LaneBarrier`).

    Each corner is assigned the polyline segment nearest to it (the first of exactly tied
    ones) and its signed offset from that segment's line, positive left, is held against
    the segment's edge. The arithmetic is that of the numpy formulation, operation by
    operation, so the two agree to the last bit (which matters for a corner beyond a
    vertex, equally near to the segments on both sides).

    Args:
        x: Ego easting at each knot, (B, K) [m].
        y: Ego northing at each knot, (B, K) [m].
        cos_yaw: cos(heading) at each knot, (B, K).
        sin_yaw: sin(heading) at each knot, (B, K).
        lane_x: Polyline eastings, (S + 1,) [m].
        lane_y: Polyline northings, (S + 1,) [m].
        edge: The road's extent left of the centre plus the allowance, per segment (S,) [m].
        edge_right: The same to the right, (S,) [m].
        along: Corner offsets ahead of the centre of gravity, (P,) [m].
        across: Corner offsets to the left, (P,) [m].
        out: Output (B, >= column + 2): left and right in columns column, column + 1.
        column: First output column.
    """
    segments = len(lane_x) - 1
    # Midpoint and half length of each segment: a segment whose midpoint is farther from a
    # corner than the best distance so far plus its half length cannot be nearer (nor tie;
    # a relative margin of 1e-9 covers the rounding), so its projection is skipped. The
    # scan starts from the previous corner's segment, which is usually the nearest one.
    mid_x, mid_y, half = np.empty(segments), np.empty(segments), np.empty(segments)
    for i in range(segments):
        dx, dy = lane_x[i + 1] - lane_x[i], lane_y[i + 1] - lane_y[i]
        mid_x[i], mid_y[i] = lane_x[i] + 0.5 * dx, lane_y[i] + 0.5 * dy
        half[i] = 0.5 * math.sqrt(dx * dx + dy * dy)
    guess = 0
    for b in range(x.shape[0]):
        left, right = math.inf, math.inf
        for k in range(x.shape[1]):
            c, s = cos_yaw[b, k], sin_yaw[b, k]
            for p in range(len(along)):
                px = x[b, k] + c * along[p] - s * across[p]
                py = y[b, k] + s * along[p] + c * across[p]
                best, nearest = _segment_distance(px, py, lane_x, lane_y, guess), guess
                reach = math.sqrt(best) * (1.0 + 1e-9) + 1e-9
                for i in range(segments):
                    if i == guess:
                        continue
                    mx, my, bound = px - mid_x[i], py - mid_y[i], reach + half[i]
                    if mx * mx + my * my > bound * bound:
                        continue
                    d = _segment_distance(px, py, lane_x, lane_y, i)
                    if d < best or (d == best and i < nearest):  # the first of exact ties
                        best, nearest = d, i
                        reach = math.sqrt(best) * (1.0 + 1e-9) + 1e-9
                guess = i = nearest
                dx, dy = lane_x[i + 1] - lane_x[i], lane_y[i + 1] - lane_y[i]
                length = math.sqrt(max(dx * dx + dy * dy, 1e-12))
                lateral = (dx * (py - lane_y[i]) - dy * (px - lane_x[i])) / length
                left = min(left, edge[i] - lateral)
                right = min(right, edge_right[i] + lateral)
        out[b, column] = left
        out[b, column + 1] = right


@njit(cache=True)
def lane_frame(lane_x, lane_y, x, y, yaw):
    """Lateral offset (left positive), heading error and curvature of a polyline at (x, y).

    From the nearest segment (the first of ties); the curvature is the heading change to
    the next segment over the mean of the two lengths (at least 0.5 m), 0 on the last.
    """
    best, k = math.inf, 0
    for i in range(len(lane_x) - 1):
        dx, dy = lane_x[i + 1] - lane_x[i], lane_y[i + 1] - lane_y[i]
        norm = max(dx * dx + dy * dy, 1e-12)
        u = min(max(((x - lane_x[i]) * dx + (y - lane_y[i]) * dy) / norm, 0.0), 1.0)
        ex, ey = lane_x[i] + u * dx - x, lane_y[i] + u * dy - y
        d = ex * ex + ey * ey
        if d < best:
            best, k = d, i
    dx, dy = lane_x[k + 1] - lane_x[k], lane_y[k + 1] - lane_y[k]
    length = math.sqrt(max(dx * dx + dy * dy, 1e-12))
    lateral = (dx * (y - lane_y[k]) - dy * (x - lane_x[k])) / length
    heading = math.atan2(dy, dx)
    curvature = 0.0
    if k + 2 < len(lane_x):
        nx, ny = lane_x[k + 2] - lane_x[k + 1], lane_y[k + 2] - lane_y[k + 1]
        turn = _remainder(math.atan2(ny, nx) - heading)
        following = math.sqrt(max(nx * nx + ny * ny, 1e-12))
        curvature = turn / max(0.5 * (length + following), 0.5)
    return lateral, _remainder(yaw - heading), curvature


@njit(cache=True)
def _remainder(angle: float) -> float:
    """The angle wrapped to [-pi, pi] (as math.remainder(angle, 2 pi))."""
    return angle - 2.0 * math.pi * round(angle / (2.0 * math.pi))


@njit(cache=True)
def _segment_distance(px, py, lane_x, lane_y, i) -> float:
    """Squared distance of (px, py) to polyline segment i (its clipped projection)."""
    dx, dy = lane_x[i + 1] - lane_x[i], lane_y[i + 1] - lane_y[i]
    rx, ry = px - lane_x[i], py - lane_y[i]
    u = (rx * dx + ry * dy) / max(dx * dx + dy * dy, 1e-12)
    u = min(max(u, 0.0), 1.0)
    ex, ey = rx - u * dx, ry - u * dy
    return ex * ex + ey * ey


@njit(cache=True)
def signal_values(rows, stop_distance, margin, decel, out, column) -> None:
    """Stop-line barrier on each row: distance left minus the backup stopping distance."""
    for b in range(rows.shape[0]):
        d1, v1 = travel(rows[b, _ROW_SPEED], rows[b, _ROW_ACCEL], rows[b, _ROW_DEAD])
        travelled = rows[b, _ROW_TRAVEL]
        out[b, column] = stop_distance - travelled - margin - (d1 + v1 * v1 / (2.0 * decel))


@njit(cache=True)
def barrier_batch(
    now_row, pipe, candidate_start, delay, candidates, with_now, ego, fractions,
    origin_x, origin_y, tubes, offsets, circle_radius, tube_consts, shift,
    lane_x, lane_y, edge, edge_right, along, across, signal_column, stop, signal_margin, table,
    h,
) -> None:  # fmt: skip
    """One batch of a cycle in one call: the prediction rows and every barrier column.

    :func:`predict` into ``table``, then :func:`separation` (columns 0..M - 1, M tubes,
    with the rows' :func:`row_times`),
    :func:`lane_barriers` (the next two, when the lane has points) and
    :func:`signal_values` (column ``signal_column``, when >= 0) into ``h``.
    """
    predict(now_row, pipe, candidate_start, delay, candidates, with_now, ego, fractions, table)
    rows, knots = table.shape[0], len(fractions)
    x, y = np.empty((rows, knots)), np.empty((rows, knots))
    cos_yaw, sin_yaw, t = np.empty((rows, knots)), np.empty((rows, knots)), np.empty((rows, knots))
    knot_arrays(table, x, y, cos_yaw, sin_yaw, t)
    m = tubes.shape[0]
    if m:
        lead, rest = np.empty(rows), np.empty(rows)
        row_times(table, delay, ego[_BACKUP], lead, rest)
        separation(
            x, y, cos_yaw, sin_yaw, t, lead, rest, origin_x, origin_y, tubes, offsets,
            circle_radius, tube_consts, shift, h, 0,
        )  # fmt: skip
    if len(lane_x) >= 2:
        lane_barriers(
            x, y, cos_yaw, sin_yaw, lane_x, lane_y, edge, edge_right, along, across, h, m
        )  # fmt: skip
    if signal_column >= 0:
        signal_values(table, stop, signal_margin, ego[_BACKUP], h, signal_column)


@njit(cache=True)
def linearised_batch(
    rate, accel, also, with_now, scalars, now_row, pipe, ego, fractions, tubes, offsets,
    tube_consts, lane_x, lane_y, edge, edge_right, along, across, steps, h_now, table, h, rows,
) -> None:  # fmt: skip
    """A linearisation in one call: the batch at (rate, accel), its barriers and rows.

    The candidates are ``also``, then (barriers.candidates_for) the point, one
    finite-difference step in each component and full braking; :func:`barrier_batch`
    evaluates them (after the current row if ``with_now``, which then gives h(s) in
    ``h[0]``; otherwise ``h_now`` is h(s)) and :func:`linearise` writes the rows.

    Args:
        rate: Steering rate of the linearisation point [rad/s].
        accel: Acceleration of the linearisation point [m/s^2].
        also: Further candidates, (E, 2).
        with_now: Put the current row first.
        scalars: Per-cycle scalars (:data:`SCALARS`).
        now_row: The predictor's current row (:func:`predict`).
        pipe: The predictor's pose after the pipe command (:func:`predict`).
        ego: Ego constants.
        fractions: Knot fractions.
        tubes: Tube rows (:func:`separation`).
        offsets: Circle offsets (:func:`separation`).
        tube_consts: Tube constants (:func:`separation`).
        lane_x: Lane polyline eastings (:func:`lane_barriers`), empty without a lane.
        lane_y: Lane polyline northings, empty without a lane.
        edge: Lane segment edges to the left, empty without a lane.
        edge_right: Lane segment edges to the right, empty without a lane.
        along: Corner offsets ahead of the centre of gravity.
        across: Corner offsets to the left.
        steps: Finite-difference steps.
        h_now: h(s) when not ``with_now`` (ignored otherwise).
        table: Output, the prediction rows.
        h: Output, the barrier values (rows of ``table``).
        rows: Output (n, 4), the linearised rows (gradient, rhs, violation).
    """
    extra = also.shape[0]
    candidates = np.empty((extra + 4, 2))
    candidates[:extra] = also
    full_brake, alpha_h, cap = (
        scalars[_SC_FULL_BRAKE],
        scalars[_SC_ALPHA_H],
        scalars[_SC_BARRIER_CAP],
    )
    candidates[extra, 0], candidates[extra, 1] = rate, accel
    candidates[extra + 1, 0], candidates[extra + 1, 1] = rate + steps[0], accel
    candidates[extra + 2, 0], candidates[extra + 2, 1] = rate, accel + steps[1]
    candidates[extra + 3, 0], candidates[extra + 3, 1] = rate, full_brake
    barrier_batch(
        now_row, pipe, scalars[_SC_CANDIDATE_START], scalars[_SC_DELAY], candidates, with_now,
        ego, fractions, scalars[_SC_ORIGIN_X], scalars[_SC_ORIGIN_Y], tubes, offsets,
        scalars[_SC_CIRCLE_RADIUS], tube_consts, scalars[_SC_SHIFT], lane_x, lane_y, edge,
        edge_right, along, across, int(scalars[_SC_SIGNAL_COLUMN]), scalars[_SC_STOP],
        scalars[_SC_SIGNAL_MARGIN], table, h,
    )  # fmt: skip
    standing = scalars[_SC_STANDING] > 0.0
    if with_now:
        linearise(h[0], h, extra + 1, rate, accel, steps, alpha_h, cap, standing, full_brake, rows)
    else:
        linearise(h_now, h, extra, rate, accel, steps, alpha_h, cap, standing, full_brake, rows)


@njit(cache=True)
def linearise(
    h_now, h_after, first, a0_rate, a0_accel, steps, alpha_h, cap, standing, full_brake, rows
):  # fmt: skip
    """Barrier rows from the batch of candidates_for (:func:`~.barriers.linearise_rows`).

    Args:
        h_now: h(s), (n,).
        h_after: Barrier values after candidates; rows first..first + 3 are the batch.
        first: First batch row of ``h_after``.
        a0_rate: Steering rate of the linearisation point [rad/s].
        a0_accel: Acceleration of the linearisation point [m/s^2].
        steps: Finite-difference steps (steering rate, acceleration).
        alpha_h: Barrier rate.
        cap: The decay condition asks h(f(s, a)) >= (1 - alpha_h) min(h(s), cap).
        standing: The ego stands: the condition asks no more than a0 at full braking
            achieves where that is less and not below h(f(s, a0))
            (:func:`~.barriers.violation_of`).
        full_brake: Full-braking acceleration of the last batch row.
        rows: Output (n, 4): gradient (2 columns), rhs, violation.
    """
    span = full_brake - a0_accel
    for j in range(len(h_now)):
        h_prop = h_after[first, j]
        g_rate = (h_after[first + 1, j] - h_prop) / steps[0]
        g_accel = (h_after[first + 2, j] - h_prop) / steps[1]
        if span < -1e-6:
            secant = (h_after[first + 3, j] - h_prop) / span
            if h_prop < 0.0 and secant < g_accel:
                g_accel = secant
        # Eq. 13, capped; standing, never asking more than staying put achieves.
        required = (1.0 - alpha_h) * min(h_now[j], cap)
        h_brake = h_after[first + 3, j]
        if standing and h_prop <= h_brake < required:
            required = h_brake
        violation = required - h_prop
        rows[j, 0], rows[j, 1] = g_rate, g_accel
        rows[j, 2] = violation + (g_rate * a0_rate + g_accel * a0_accel)
        rows[j, 3] = violation


@njit(cache=True)
def qp_rows(
    gradient, rhs, violation, tracks, fixed_slots, max_rows, pad_rhs, g_out, r_out, keys, slots
) -> int:
    """Padded QP data: the most violated collision rows, then the lane and signal rows.

    Args:
        gradient: Linearised gradients, (n, 2), tracks first.
        rhs: Linearised right-hand sides, (n,).
        violation: Violations at the linearisation point, (n,).
        tracks: Number of collision rows.
        fixed_slots: QP row of each barrier after the collision ones, (n - tracks,).
        max_rows: Most collision rows kept.
        pad_rhs: Padded rows read 0 a + xi >= -pad_rhs.
        g_out: Output, the padded G (rows, 2).
        r_out: Output, the padded r (rows,).
        keys: Output, the barrier index of each kept barrier.
        slots: Output, the QP row of each kept barrier.

    Returns:
        The number of kept barriers (entries of ``keys`` and ``slots``).
    """
    g_out[:, :] = 0.0
    r_out[:] = -pad_rhs
    # Stable order of decreasing violation (numpy.argsort(-violation, kind="stable"),
    # NaN last), by insertion: a few dozen tracks.
    order = np.empty(tracks, dtype=np.int64)
    for i in range(tracks):
        v = violation[i]
        key = -v if v == v else math.inf
        j = i
        while j > 0:
            w = violation[order[j - 1]]
            if (-w if w == w else math.inf) <= key:
                break
            order[j] = order[j - 1]
            j -= 1
        order[j] = i
    count = 0
    for i in range(min(tracks, max_rows)):
        keys[count], slots[count] = order[i], i
        count += 1
    for i in range(len(fixed_slots)):
        keys[count], slots[count] = tracks + i, fixed_slots[i]
        count += 1
    for i in range(count):
        g_out[slots[i], 0] = gradient[keys[i], 0]
        g_out[slots[i], 1] = gradient[keys[i], 1]
        r_out[slots[i]] = rhs[keys[i]]
    return count


@njit(cache=True)
def excess_violation(violation, slack, keys, slots) -> float:
    """Largest barrier violation beyond its QP slack, at least 0 (NaN if any is NaN).

    Args:
        violation: Violation of each barrier condition, (n,).
        slack: QP slacks, (rows,).
        keys: Barrier index of each kept barrier (the others have no slack).
        slots: QP row of each kept barrier.
    """
    given = np.zeros(len(violation))
    for i in range(len(keys)):
        given[keys[i]] = slack[slots[i]]
    worst = 0.0
    for j in range(len(violation)):
        excess = violation[j] - given[j]
        if excess != excess:
            return math.nan
        worst = max(worst, excess)
    return worst


@njit(cache=True)
def binding_barriers(gradient, rhs, slack, a_rate, a_accel, keys, slots, violated, tol, out) -> int:
    """Barriers binding at a QP solution or violated by the proposal, in index order.

    A kept barrier binds when its row G a + xi - r is within ``tol`` of 0 or its slack
    exceeds ``tol``.

    Args:
        gradient: The QP's G, (rows, 2).
        rhs: The QP's r, (rows,).
        slack: The solution's slacks, (rows,).
        a_rate: The solution's steering rate [rad/s].
        a_accel: The solution's acceleration [m/s^2].
        keys: Barrier index of each kept barrier.
        slots: QP row of each kept barrier.
        violated: Whether the proposal violates each barrier, (n,).
        tol: Binding tolerance.
        out: Output, (n,); the first (returned count) entries are the indices.
    """
    mark = violated.copy()
    for i in range(len(keys)):
        r = slots[i]
        residual = gradient[r, 0] * a_rate + gradient[r, 1] * a_accel + slack[r] - rhs[r]
        if abs(residual) <= tol or slack[r] > tol:
            mark[keys[i]] = True
    count = 0
    for j in range(len(mark)):
        if mark[j]:
            out[count] = j
            count += 1
    return count


@njit(cache=True)
def _minimum(values, lo, hi) -> float:
    """Smallest of values[lo:hi], inf if empty, NaN if any is NaN (as numpy's min)."""
    best = math.inf
    for j in range(lo, hi):
        v = values[j]
        if v != v:
            return v
        best = min(best, v)
    return best


@njit(cache=True)
def barrier_minima(h_now, tracks, has_lane):
    """Smallest collision barrier and smallest lane barrier (inf where there is none).

    Args:
        h_now: h(s), collision columns first, then the two lane edges (if ``has_lane``).
        tracks: Number of collision columns.
        has_lane: Whether the lane columns are present.
    """
    lane = _minimum(h_now, tracks, tracks + 2) if has_lane else math.inf
    return _minimum(h_now, 0, tracks), lane


@njit(cache=True)
def fill_qp(proposal, gradient, rhs, lower, upper, minus_weights, nnz_action, a, q, b) -> None:
    """Write the fast path's Clarabel data in place (:class:`~.qp.ClarabelProjection`).

    Args:
        proposal: The QP's a_t, (2,).
        gradient: G, (rows, 2).
        rhs: r, (rows,).
        lower: lo, (2,).
        upper: hi, (2,).
        minus_weights: -diag(W).
        nnz_action: Entries of A per action column (column 1 starts there).
        a: Values of A: -G in each action column's first ``rows`` entries.
        q: Linear cost: -W a_t in its first two entries.
        b: Right-hand side: -r in the first ``rows`` entries, then hi and -lo after the
            slack rows.
    """
    m = len(rhs)
    for i in range(m):
        a[i], a[nnz_action + i], b[i] = -gradient[i, 0], -gradient[i, 1], -rhs[i]
    for j in range(2):
        q[j], b[2 * m + j], b[2 * m + 2 + j] = minus_weights[j] * proposal[j], upper[j], -lower[j]


def warm_up() -> None:
    """Run every kernel once on tiny inputs: compiled (or loaded from the cache) now."""
    ego = pack(
        EGO_FIELDS,
        {"wheelbase": 2.7, "understeer": 0.002, "max_steer": 0.6, "lag_fast": 0.15,
         "lag_drive": 0.4, "horizon": 1.5, "b": 7.0, "cg_to_rear": 1.6,
         "keep_steer": 0.0, "unwind_rate": 0.3},
    )  # fmt: skip
    fractions = np.linspace(0.0, 1.0, 3)
    width = ROW_HEAD + 4 * len(fractions)
    now_row, pipe = np.empty(width), np.empty(7)
    start = pack(START_FIELDS, {**dict.fromkeys(START_FIELDS, 0.0), "speed": 10.0})
    predictor_start(start, 0.0, 0.0, 0.05, 0.35, ego, fractions, now_row, pipe)
    table = np.empty((5, width))
    candidates = np.zeros((4, 2))
    predict(now_row, pipe, 0.4, 0.35, candidates, True, ego, fractions, table)
    shape = (5, len(fractions))
    x, y, c, s, t = (np.empty(shape) for _ in range(5))
    knot_arrays(table, x, y, c, s, t)
    columns = np.zeros((1, len(TRACK_INPUT_FIELDS)))
    columns[0, _IN_LENGTH], columns[0, _IN_WIDTH], columns[0, _IN_EXISTENCE] = 4.5, 1.8, 1.0
    arrays = np.empty((len(TRACK_FIELDS), 1))
    track_columns(columns, np.eye(4)[None], 0.5, arrays)
    state, multiplier = np.empty((1, len(MARGIN_STATE_FIELDS))), np.empty(1)
    previous = np.zeros(1, dtype=np.int64)
    rule = pack(
        RULE_FIELDS,
        {"residual_spike_sigmas": 3.0, "margin_max": 2.0, "margin_min": 1.0,
         "margin_shrink": 0.8, "consistent_needed": 10.0},
    )  # fmt: skip
    margin_update(previous, np.zeros_like(state), arrays, 0.0, rule, state, multiplier)
    index = np.empty(1, dtype=np.int64)
    setup = np.ones(len(SETUP_FIELDS))
    tubes = np.empty((1, len(TUBE_FIELDS)))
    cycle_tracks(arrays, multiplier, setup, index, tubes)
    h = np.empty((5, 4))
    consts = np.ones(len(TUBE_CONST_FIELDS))
    lead, rest = np.empty(5), np.empty(5)
    row_times(table, 0.35, 7.0, lead, rest)
    separation(x, y, c, s, t, lead, rest, 0.0, 0.0, tubes, np.zeros(2), 1.0, consts, 0.0, h, 0)
    lane = np.array([0.0, 1.0, 2.0])
    lane_window(lane, lane, 0.0, 0.0, 5.0)
    lane_frame(lane, lane, 0.5, 0.0, 0.0)
    lane_barriers(x, y, c, s, lane, lane, np.ones(2), np.ones(2), np.zeros(4), np.zeros(4), h, 1)
    signal_values(table, 50.0, 1.0, 7.0, h, 3)
    rows = np.empty((4, 4))
    linearise(h[0], h, 1, 0.0, 0.0, np.array([0.05, 0.5]), 0.2, 1.0, False, -9.0, rows)
    gradient, rhs = np.empty((6, 2)), np.empty(6)
    keys, slots = np.empty(6, dtype=np.int64), np.empty(6, dtype=np.int64)
    kept = qp_rows(rows[:, :2], rows[:, 2], rows[:, 3], 1, np.array([3, 4, 5]), 3, 1e3, gradient,
                   rhs, keys, slots)  # fmt: skip
    excess_violation(rows[:, 3], rhs, keys[:kept], slots[:kept])
    barrier_minima(rows[:, 3].copy(), 2, True)
    fill_qp(np.zeros(2), gradient, rhs, np.zeros(2), np.ones(2), -np.ones(2), 8, np.zeros(16),
            np.zeros(8), np.zeros(16))  # fmt: skip
    binding_barriers(gradient, rhs, rhs, 0.0, 0.0, keys[:kept], slots[:kept], rows[:, 3] > 0.0,
                     1e-5, np.empty(4, dtype=np.int64))  # fmt: skip
