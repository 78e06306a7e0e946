"""Plain numpy references of the shield's compiled kernels (:mod:`arcrl_sumo.shield.kernels`).

The shield's barriers were first written as straightforward numpy over the whole batch;
these are those formulations (unchanged in substance): the ego prediction, the collision
and lane barriers, the track arrays, the margin update and the prefilter. The fast path
computes the same quantities in compiled scalar loops (math instead of numpy ufuncs:
last-bit differences) with per-cycle constants; tests/test_shield.py pins it to these on
random scenes, to 1e-9 m where the operations differ and exactly where they do not.
"""

from __future__ import annotations

import math

import numpy as np


def arc(s, theta):
    """Along and across offsets of an arc of length s turning by theta (kernels._sinc form)."""
    return s * np.sinc(theta / np.pi), s * np.sin(0.5 * theta) * np.sinc(theta / (2.0 * np.pi))


def travel(v, a, t):
    """kernels.travel: distance and final speed under constant a, stopping at 0."""
    v_end = v + a * t
    stopped = v_end < 0.0
    a_safe = np.where(stopped, a, 1.0)
    dist = np.where(stopped, v * v / (-2.0 * a_safe), v * t + 0.5 * a * t * t)
    return np.maximum(dist, 0.0), np.maximum(v_end, 0.0)


def lag(params, target, current):
    """kernels.lag: time constant of the delivered acceleration towards a command [s]."""
    fast = 1.5 * params.brake_time_constant_s
    engaged = np.clip(np.asarray(current) / 2.0, 0.0, 1.0)
    slow = fast + (params.drive_time_constant_s - fast) * engaged
    return np.where(np.asarray(target) < np.asarray(current), slow, fast)


def lagged(v, a, target, lag, duration):
    """The first-order lag of kernels.segment in closed form: (v_end, a_end, distance)."""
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


def advance(x, y, yaw, dist, theta, lr):
    """kernels.advance: the rear axle on the arc, the centre of gravity lr ahead of it."""
    along, across = arc(dist, theta)
    c, s = np.cos(yaw), np.sin(yaw)
    rear_x = x - lr * c + c * along - s * across
    rear_y = y - lr * s + s * along + c * across
    return rear_x + lr * np.cos(yaw + theta), rear_y + lr * np.sin(yaw + theta)


def segment(x, y, yaw, v, a, steer, rate, target, duration, params, understeer):
    """kernels.segment: a command held for ``duration`` from a pose."""
    steer_end = np.clip(steer + rate * duration, -params.max_steer_rad, params.max_steer_rad)
    v_end, a_end, dist = lagged(v, a, target, lag(params, target, a), duration)
    v_mid = 0.5 * (v + v_end)
    kappa = np.tan(0.5 * (steer + steer_end)) / (params.wheelbase_m + understeer * v_mid**2)
    theta = kappa * dist
    x_end, y_end = advance(x, y, yaw, dist, theta, params.cg_to_rear_m)
    return x_end, y_end, yaw + theta, v_end, a_end, steer_end, dist


def backup_knots(x, y, yaw, v, a, steer, dead, span, b, keep, rate, params, understeer, knots):
    """kernels.backup_row's knots for one row, in plain Python: (x, y, yaw) at each knot.

    The wheel turns from ``steer`` to ``keep`` at ``rate`` (0: held); between knots (and
    at the moment the wheel reaches ``keep``) the motion is an arc at the mean angle.
    """
    (d_dead,), (v_dead,) = travel(np.array([v]), np.array([a]), np.array([dead]))

    def distance(t):
        if t > dead:
            (d,), _ = travel(np.array([v_dead]), np.array([-b]), np.array([t - dead]))
            return d + d_dead
        (d,), _ = travel(np.array([v]), np.array([a]), np.array([t]))
        return d

    def angle(t):
        if rate <= 0.0 or abs(keep - steer) <= rate * t:
            return keep if rate > 0.0 else steer
        return steer + math.copysign(rate * t, keep - steer)

    unwound = abs(keep - steer) / rate if rate > 0.0 else math.inf
    times = [span * f for f in np.linspace(0.0, 1.0, knots)]
    out = [(x, y, yaw)]
    t0 = 0.0
    for t in times[1:]:
        stops = [unwound, t] if t0 < unwound < t else [t]
        for stop in stops:
            d = distance(stop) - distance(t0)
            theta = (
                math.tan(0.5 * (angle(t0) + angle(stop)))
                / (params.wheelbase_m + understeer * v * v)
                * d
            )
            (x,), (y,) = advance(
                np.array([x]), np.array([y]), np.array([yaw]), d, theta, params.cg_to_rear_m
            )
            yaw += theta
            t0 = stop
        out.append((x, y, yaw))
    return np.array(out)


def predict_ego(state, params, config, candidates, dt, b, keep_steer=None):
    """tubes.predict_ego (kernels.predict) as a dict of arrays.

    Rows: x, y, yaw, time (B, K) and speed, travel, accel, steer, dead (B,).
    """
    understeer = params.understeer_gradient()
    tau = config.delay_s
    if state.pending:
        _, rate_pipe, accel_pipe = state.pending[-1]
    else:
        rate_pipe, accel_pipe = state.steer_rate_cmd, state.accel_cmd
    cand = np.asarray(candidates, dtype=float).reshape(-1, 2)
    count = cand.shape[0] + 1
    first = np.full(count, dt)
    first[0] = tau
    x, y, yaw, v, a, steer, dist1 = segment(
        state.x_m, state.y_m, state.yaw_rad, max(state.vx_mps, 0.0), state.ax_mps2,
        state.steer_rad, rate_pipe, np.full(count, accel_pipe), first, params, understeer,
    )  # fmt: skip
    second = np.full(count, tau)
    second[0] = 0.0
    rate = np.concatenate(([0.0], cand[:, 0]))
    accel = np.concatenate(([accel_pipe], cand[:, 1]))
    x, y, yaw, v, a, steer, dist2 = segment(
        x, y, yaw, v, a, steer, rate, accel, second, params, understeer
    )
    dead = lag(params, -1.0, a)
    v_dead = np.maximum(v + a * dead, 0.0)
    span = np.maximum(config.horizon_s, dead + v_dead / b)
    dt_k = span[:, None] * np.linspace(0.0, 1.0, config.knots)[None, :]
    d1, v1 = travel(v[:, None], a[:, None], np.minimum(dt_k, dead[:, None]))
    d2, _ = travel(v1, -b, np.maximum(dt_k - dead[:, None], 0.0))
    d1 + d2
    keep = 0.0 if keep_steer is None else keep_steer
    rate = 0.0 if keep_steer is None else config.backup_steer_rate_rps
    poses = np.array([
        backup_knots(x[r], y[r], yaw[r], v[r], a[r], steer[r], dead[r], span[r], b, keep, rate,
                     params, understeer, config.knots)
        for r in range(count)
    ])  # fmt: skip
    return {
        "x": poses[..., 0],
        "y": poses[..., 1],
        "yaw": poses[..., 2],
        "time_s": (first + second)[:, None] + dt_k,
        "speed": v,
        "travel_m": dist1 + dist2,
        "accel": a,
        "steer": steer,
        "dead_s": dead,
    }


REST_SPEED_MPS = 0.3  # kernels.REST_SPEED_MPS


def row_times(prediction, delay):
    """kernels.row_times: when each row's tubes start growing and its ego stands, (B,)."""
    start = prediction.time_s[:, 0]
    v, a, dead = prediction.speed, prediction.accel, prediction.dead_s
    b = prediction.backup_decel
    v_dead = v + a * dead
    braking = start + (v - REST_SPEED_MPS) / np.maximum(-a, 1e-9)
    later = start + dead + (v_dead - REST_SPEED_MPS) / b
    rest = np.where(v <= REST_SPEED_MPS, start, np.where(v_dead <= REST_SPEED_MPS, braking, later))
    return np.maximum(start - delay, 0.0), rest


def collision_barriers(prediction, tracks, multiplier, params, config, agent_brake):
    """Circles against capsules given by their end points, (B, N).

    The extents grow from each row's lead; from its rest time on, the tube is that at the
    rest time, reaching ahead by the track's braking distance from its top speed then.
    """
    n = config.ego_circles
    length, width = params.length_m, params.width_m
    centre = params.cg_to_front_m + params.front_overhang_m - 0.5 * length
    offsets = centre + length * ((np.arange(n) + 0.5) / n - 0.5)
    circle = math.hypot(0.5 * length / n, 0.5 * width)
    c, s = np.cos(prediction.yaw)[..., None], np.sin(prediction.yaw)[..., None]
    px = (prediction.x[..., None] + c * offsets)[:, :, None, :]  # (B, K, 1, C)
    py = (prediction.y[..., None] + s * offsets)[:, :, None, :]
    lead, rest = row_times(prediction, config.delay_s)
    standing = (prediction.time_s > rest[:, None])[..., None]
    centre_time = np.minimum(prediction.time_s, rest[:, None])[..., None]
    t = np.maximum(centre_time - lead[:, None, None], 0.0)  # the growth time
    v = tracks.speed
    braking = np.where(
        t < v / agent_brake, v * t - 0.5 * agent_brake * t * t, v * v / (2.0 * agent_brake)
    )
    rate = config.velocity_sigmas * np.minimum(tracks.sigma_vel, 0.5) * multiplier
    spread = rate * t
    top = v + config.agent_max_accel_mps2 * t + rate
    ahead = np.where(standing, top * top / (2.0 * agent_brake), 0.0)
    back = v * t - braking + spread + tracks.half_length
    forward = 0.5 * config.agent_max_accel_mps2 * t * t + spread + tracks.half_length + ahead
    side = np.where(tracks.speed < 2.0, 0.0, spread)  # a slow track does not slide
    lateral = np.minimum(
        0.5 * (v + config.agent_max_accel_mps2 * t) * config.agent_heading_rate_rps * t * t + side,
        config.agent_lateral_cap_m,
    )
    radius = tracks.half_width + config.position_sigmas * tracks.sigma_pos * multiplier + lateral
    cx, cy = tracks.x + tracks.vx * centre_time, tracks.y + tracks.vy * centre_time
    ax, ay = (cx - back * tracks.ux)[..., None], (cy - back * tracks.uy)[..., None]
    dx = (cx + forward * tracks.ux)[..., None] - ax
    dy = (cy + forward * tracks.uy)[..., None] - ay
    u = np.clip(((px - ax) * dx + (py - ay) * dy) / np.maximum(dx * dx + dy * dy, 1e-12), 0, 1)
    distance = np.hypot(ax + u * dx - px, ay + u * dy - py).min(axis=-1)
    return (distance - radius - circle).min(axis=1) - config.collision_margin_m


def lane_barriers(prediction, lane, params, config):
    """The nearest segment of each corner by brute force, (B, 2)."""
    length, width = params.length_m, params.width_m
    centre = params.cg_to_front_m + params.front_overhang_m - 0.5 * length
    along = centre + 0.5 * length * np.array([1.0, 1.0, -1.0, -1.0])
    across = 0.5 * width * np.array([1.0, -1.0, -1.0, 1.0])
    c, s = np.cos(prediction.yaw)[..., None], np.sin(prediction.yaw)[..., None]
    px = (prediction.x[..., None] + c * along - s * across).reshape(-1)
    py = (prediction.y[..., None] + s * along + c * across).reshape(-1)
    x0, y0 = lane.x[:-1], lane.y[:-1]
    dx, dy = lane.x[1:] - x0, lane.y[1:] - y0
    norm = np.maximum(dx * dx + dy * dy, 1e-12)
    rx, ry = px[:, None] - x0, py[:, None] - y0
    u = np.clip((rx * dx + ry * dy) / norm, 0.0, 1.0)
    ex, ey = rx - u * dx, ry - u * dy
    k = np.argmin(ex * ex + ey * ey, axis=1)
    rows = np.arange(len(px))
    lateral = (dx[k] * ry[rows, k] - dy[k] * rx[rows, k]) / np.sqrt(norm[k])
    edge_left = lane.left[k] + config.lane_allowance_m
    edge_right = lane.right[k] + config.lane_allowance_m
    batch = prediction.x.shape[0]
    left = (edge_left - lateral).reshape(batch, -1).min(axis=1)
    right = (edge_right + lateral).reshape(batch, -1).min(axis=1)
    return np.stack([left, right], axis=1)


def track_arrays(tracks):
    """TrackArrays.from_tracks (kernels.track_columns) as a dict of arrays."""
    columns = np.array(
        [(t.x_m, t.y_m, t.vx_mps, t.vy_mps, t.yaw_rad, t.length_m, t.width_m) for t in tracks]
    ).T
    cov = np.array([t.covariance for t in tracks], dtype=float)
    x, y, vx, vy, yaw, length, width = columns
    speed = np.hypot(vx, vy)
    still = speed < 2.0  # tubes.STILL_SPEED_MPS: along the heading, forwards
    ux = np.where(still, np.cos(yaw), vx / np.maximum(speed, 1e-9))
    uy = np.where(still, np.sin(yaw), vy / np.maximum(speed, 1e-9))
    speed = np.where(still, np.maximum(vx * ux + vy * uy, 0.0), speed)
    vx, vy = np.where(still, speed * ux, vx), np.where(still, speed * uy, vy)

    def sigma(a, b, c):
        return np.sqrt(np.maximum(0.5 * (a + c) + np.sqrt(0.25 * (a - c) ** 2 + b * b), 0.0))

    return {
        "x": x,
        "y": y,
        "vx": vx,
        "vy": vy,
        "speed": speed,
        "ux": ux,
        "uy": uy,
        "half_length": 0.5 * length,
        "half_width": 0.5 * width,
        "sigma_pos": sigma(cov[:, 0, 0], cov[:, 0, 1], cov[:, 1, 1]),
        "sigma_vel": sigma(cov[:, 2, 2], cov[:, 2, 3], cov[:, 3, 3]),
        "missed": np.array([t.missed_frames for t in tracks]),
        "existence": np.array([t.existence for t in tracks]),
    }


def margin_update(old, previous, tracks, time_s, config):
    """One MarginAdapter.update (kernels.margin_update): (new state, multiplier)."""
    n, known = len(tracks), previous >= 0
    old = old[np.where(known, previous, 0)].T if len(old) else np.zeros((8, n))
    elapsed = np.maximum(time_s - old[5], 0.0)
    ex = tracks.x - (old[0] + old[2] * elapsed)
    ey = tracks.y - (old[1] + old[3] * elapsed)
    spread = np.sqrt(old[4] ** 2 + tracks.sigma_pos**2 + (tracks.sigma_vel * elapsed) ** 2)
    spike = np.hypot(ex, ey) > config.residual_spike_sigmas * np.maximum(spread, 1e-3)
    reset = ~known | spike | (tracks.missed > 0)
    count = np.where(reset, 0, old[7] + 1)
    multiplier = np.where(reset, config.margin_max, old[6])
    shrink = ~reset & (count >= config.consistent_needed)
    multiplier = np.where(
        shrink, np.maximum(config.margin_min, multiplier * config.margin_shrink), multiplier
    )
    count = np.where(shrink, 0, count)
    state = np.column_stack(
        (tracks.x, tracks.y, tracks.vx, tracks.vy, tracks.sigma_pos, np.full(n, time_s))
    )
    return np.column_stack((state, multiplier, count)), multiplier


def interacting(tracks, ego, speed_bound, backup, multiplier, params, config, dt):
    """barriers.interacting (kernels.prefilter): indices of the tracks that can come near."""
    lead = dt + config.delay_s
    t_max = lead + max(config.horizon_s, speed_bound / backup)
    ego_reach = speed_bound * t_max + 0.5 * math.hypot(params.length_m, params.width_m)
    agent_reach = (
        tracks.speed * t_max
        + 0.5 * config.agent_max_accel_mps2 * t_max * t_max
        + np.hypot(tracks.half_length, tracks.half_width)
        + multiplier
        * (
            config.position_sigmas * tracks.sigma_pos
            + config.velocity_sigmas
            * np.minimum(tracks.sigma_vel, config.velocity_sigma_cap_mps)
            * t_max
        )
        + config.agent_lateral_cap_m
        + config.collision_margin_m
        + 1.0
    )
    dx, dy = tracks.x - ego.x_m, tracks.y - ego.y_m
    near = dx * dx + dy * dy <= (ego_reach + agent_reach) ** 2
    c, s = math.cos(ego.yaw_rad), math.sin(ego.yaw_rad)
    rear = params.cg_to_front_m + params.front_overhang_m - params.length_m
    same_way = tracks.ux * c + tracks.uy * s > 0.5
    behind = same_way & (dx * c + dy * s + tracks.half_length < rear)
    return np.flatnonzero(near & ~behind & (tracks.existence >= config.min_existence))


def lane_frame(lane_x, lane_y, x, y, yaw):
    """kernels.lane_frame: (lateral, heading error, curvature) of a polyline at (x, y)."""
    x0, y0 = lane_x[:-1], lane_y[:-1]
    dx, dy = lane_x[1:] - x0, lane_y[1:] - y0
    norm = np.maximum(dx * dx + dy * dy, 1e-12)
    u = np.clip(((x - x0) * dx + (y - y0) * dy) / norm, 0.0, 1.0)
    ex, ey = x0 + u * dx - x, y0 + u * dy - y
    k = int(np.argmin(ex * ex + ey * ey))
    length = math.sqrt(norm[k])
    lateral = (dx[k] * (y - y0[k]) - dy[k] * (x - x0[k])) / length
    heading = math.atan2(dy[k], dx[k])
    curvature = 0.0
    if k + 1 < len(dx):
        turn = math.remainder(math.atan2(dy[k + 1], dx[k + 1]) - heading, 2.0 * math.pi)
        curvature = turn / max(0.5 * (length + math.sqrt(norm[k + 1])), 0.5)
    return lateral, math.remainder(yaw - heading, 2.0 * math.pi), curvature
