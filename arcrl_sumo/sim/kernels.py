"""Compiled (numba) kernels of the per-step geometry and the observation vector.

Path search and projection, agents' Frenet rows, contact boxes, the ego in the way of
followers that SUMO does not show it to, the leader's time to collision, and the
observation's assembly. The tests check each bitwise against an independent plain-Python
reference (``tests/reference/sim.py`` for the path search and projection, the Frenet rows
the contact test and the follower gap; ``np.interp``). numba
compiles without fast-math, so the operations run in the references' order with the same C
library functions; ``math.remainder``, which numba lacks, is re-implemented exactly
(:func:`remainder`), and ``math.hypot`` is CPython's algorithm
(:func:`arcrl_sumo.vehicle.kernels.hypot`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from arcrl_sumo.vehicle.kernels import hypot


@njit(cache=True)
def remainder(x: float, y: float) -> float:
    """IEEE 754 remainder of x by y (finite, y != 0), equal to ``math.remainder``.

    The IEEE remainder is exactly representable, so computing it through ``fmod`` (also
    exact) gives the one correct answer, the one CPython returns.
    """
    absx, absy = abs(x), abs(y)
    m = np.fmod(absx, absy)
    c = absy - m
    if m < c:
        r = m
    elif m > c:
        r = -c
    else:  # halfway: round the quotient to even
        r = m - 2.0 * np.fmod(0.5 * (absx - m), absy)
    return math.copysign(1.0, x) * r


@njit(cache=True)
def search(
    xs: np.ndarray, ys: np.ndarray, x: float, y: float, start: int, stop: int
) -> tuple[float, int, float]:
    """Closest point to (x, y) on segments ``start`` to ``stop - 1`` of a polyline.

    Returns:
        (distance [m], segment, parameter along it in [0, 1]).
    """
    best_d2, best_k, best_t = math.inf, start, 0.0
    for k in range(start, stop):
        x0, y0 = xs[k], ys[k]
        dx, dy = xs[k + 1] - x0, ys[k + 1] - y0
        norm = dx * dx + dy * dy
        t = ((x - x0) * dx + (y - y0) * dy) / norm if norm > 0.0 else 0.0
        if t < 0.0:
            t = 0.0
        elif t > 1.0:
            t = 1.0
        px, py = x0 + t * dx - x, y0 + t * dy - y
        d2 = px * px + py * py
        if d2 < best_d2:
            best_d2, best_k, best_t = d2, k, t
    return math.sqrt(best_d2), best_k, best_t


@njit(cache=True)
def search_window(s: np.ndarray, origin_s: float, reach_m: float) -> tuple[int, int]:
    """The polyline's segments within ``reach_m`` of arc length ``origin_s`` [m].

    Returns (start, stop): segments ``start`` to ``stop - 1`` (``s``: the vertices' arc
    lengths [m]), at least one.
    """
    start = max(int(np.searchsorted(s, origin_s - reach_m)) - 1, 0)
    stop = min(int(np.searchsorted(s, origin_s + reach_m, side="right")), s.shape[0] - 1)
    return start, max(stop, start + 1)


@njit(cache=True)
def _along(xs: np.ndarray, ys: np.ndarray, k: int, x: float, y: float) -> float:
    """Parameter of (x, y) projected onto segment ``k``'s line, unclamped (0 to 1 on it)."""
    dx, dy = xs[k + 1] - xs[k], ys[k + 1] - ys[k]
    norm = dx * dx + dy * dy
    return ((x - xs[k]) * dx + (y - ys[k]) * dy) / norm if norm > 0.0 else 0.0


@njit(cache=True)
def project(
    xs: np.ndarray,
    ys: np.ndarray,
    s: np.ndarray,
    heading: np.ndarray,
    vertex_turn: np.ndarray,
    x: float,
    y: float,
    yaw: float,
    hint: int,
    window: int,
    search_all: bool,
    blend_m: float,
) -> tuple[float, float, float, int]:
    """The numbers of :meth:`~arcrl_sumo.sim.roadmap.ReferencePath.project`.

    Returns:
        (arc length [m], lateral offset [m], heading error [rad], segment).
    """
    count = xs.shape[0] - 1
    distance, segment, t = search(xs, ys, x, y, max(0, hint - 2), min(count, hint + window))
    if search_all and distance > 25.0:  # lost the path: search everywhere
        distance, segment, t = search(xs, ys, x, y, 0, count)
    h = heading[segment]
    dx, dy = x - xs[segment], y - ys[segment]
    lateral = -math.sin(h) * dx + math.cos(h) * dy
    arc = s[segment] + t * (s[segment + 1] - s[segment])
    # The smooth heading: the vertex turns blended over blend_m on each side.
    length = s[segment + 1] - s[segment]
    blend = min(blend_m, 0.5 * length)
    smooth = h
    if blend > 0.0:
        from_start, to_end = t * length, (1.0 - t) * length
        if from_start < blend:
            smooth -= 0.5 * vertex_turn[segment] * (1.0 - from_start / blend)
        if to_end < blend:
            smooth += 0.5 * vertex_turn[segment + 1] * (1.0 - to_end / blend)
    return arc, lateral, remainder(yaw - smooth, 2.0 * math.pi), segment


@njit(cache=True, inline="always")
def _corners(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    """:meth:`~arcrl_sumo.sim.events.Box.corners` as a (4, 2) array, same arithmetic."""
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = 0.5 * length, 0.5 * width
    out = np.empty((4, 2))
    out[0, 0], out[0, 1] = x + c * hl - s * hw, y + s * hl + c * hw
    out[1, 0], out[1, 1] = x - c * hl - s * hw, y - s * hl + c * hw
    out[2, 0], out[2, 1] = x - c * hl + s * hw, y - s * hl - c * hw
    out[3, 0], out[3, 1] = x + c * hl + s * hw, y + s * hl - c * hw
    return out


@njit(cache=True)
def overlapping(
    objects: np.ndarray,
    x: float,
    y: float,
    yaw: float,
    length: float,
    width: float,
    out: np.ndarray,
) -> int:
    """The objects whose boxes touch the box (x, y, yaw, length, width).

    Bounding circles, then the separating-axis test on the four box axes (touching counts
    as overlap).

    Args:
        objects: Rows of (x, y, yaw, speed, length, width).
        x: Box centre easting [m].
        y: Box centre northing [m].
        yaw: Box heading [rad].
        length: Box length [m].
        width: Box width [m].
        out: int64 array of at least ``len(objects)``; receives the touching rows' indices.

    Returns:
        How many objects touch (their indices are ``out[:count]``).
    """
    count = 0
    own = _corners(x, y, yaw, length, width)
    diagonal = hypot(length, width)
    half_pi = 0.5 * math.pi
    axes = np.empty(4)
    for i in range(objects.shape[0]):
        reach = 0.5 * (diagonal + hypot(objects[i, 4], objects[i, 5]))
        dx, dy = objects[i, 0] - x, objects[i, 1] - y
        if dx * dx + dy * dy > reach * reach:
            continue
        other = _corners(objects[i, 0], objects[i, 1], objects[i, 2], objects[i, 4], objects[i, 5])
        axes[0], axes[1] = yaw, yaw + half_pi
        axes[2], axes[3] = objects[i, 2], objects[i, 2] + half_pi
        touching = True
        for a in range(4):
            ux, uy = math.cos(axes[a]), math.sin(axes[a])
            own_lo = own_hi = own[0, 0] * ux + own[0, 1] * uy
            other_lo = other_hi = other[0, 0] * ux + other[0, 1] * uy
            for c in range(1, 4):
                p = own[c, 0] * ux + own[c, 1] * uy
                own_lo, own_hi = min(own_lo, p), max(own_hi, p)
                q = other[c, 0] * ux + other[c, 1] * uy
                other_lo, other_hi = min(other_lo, q), max(other_hi, q)
            if own_hi < other_lo or other_hi < own_lo:
                touching = False
                break
        if touching:
            out[count] = i
            count += 1
    return count


@njit(cache=True)
def _band_gap(
    corners: np.ndarray, ox: float, oy: float, ux: float, uy: float, length: float, band: float
) -> float:
    """Gap from a vehicle's front bumper to the part of a box inside its lane band.

    The vehicle: centre ox, oy, heading unit vector ux, uy, ``length``; the box: its
    ``corners``. Inf, or not above 0, when no part of the box in the band lies ahead.
    """
    nearest = math.inf
    for k in range(4):
        j = (k + 1) % 4
        a0 = (corners[k, 0] - ox) * ux + (corners[k, 1] - oy) * uy
        l0 = (corners[k, 1] - oy) * ux - (corners[k, 0] - ox) * uy
        a1 = (corners[j, 0] - ox) * ux + (corners[j, 1] - oy) * uy
        l1 = (corners[j, 1] - oy) * ux - (corners[j, 0] - ox) * uy
        t0, t1 = 0.0, 1.0  # the part of the side within -band <= lateral <= band
        dl = l1 - l0
        if dl == 0.0:
            if abs(l0) > band:
                continue
        else:
            lo, hi = (-band - l0) / dl, (band - l0) / dl
            if lo > hi:
                lo, hi = hi, lo
            t0, t1 = max(t0, lo), min(t1, hi)
            if t0 > t1:
                continue
        nearest = min(nearest, a0 + t0 * (a1 - a0), a0 + t1 * (a1 - a0))
    return nearest - 0.5 * length


@njit(cache=True)
def follower_gap(
    x: float,
    y: float,
    yaw: float,
    length: float,
    width: float,
    ox: float,
    oy: float,
    oyaw: float,
    olength: float,
    band: float,
) -> float:
    """Gap from a vehicle's front bumper to the part of a box ahead of it in its lane.

    The box is (centre x, y, heading yaw, length, width); the vehicle (centre ox, oy,
    heading oyaw, length olength) drives along a band ``band`` to either side of its centre
    line; each side of the box is clipped to the band and the nearest clipped point ahead
    of the front bumper gives the gap.

    Returns:
        The gap [m]; inf when no part of the box inside the band lies ahead of the front.
    """
    corners = _corners(x, y, yaw, length, width)
    gap = _band_gap(corners, ox, oy, math.cos(oyaw), math.sin(oyaw), olength, band)
    return gap if gap > 0.0 else math.inf


@njit(cache=True)
def follower_gaps(
    objects: np.ndarray,
    x: float,
    y: float,
    yaw: float,
    length: float,
    width: float,
    margin: float,
    max_heading: float,
    same_lane: float,
    out: np.ndarray,
    gaps: np.ndarray,
) -> int:
    """The objects that have the box (x, y, yaw, length, width) ahead in their lane.

    :func:`follower_gap` over the objects heading within
    ``max_heading`` of the box whose centre lines pass farther than ``same_lane`` from
    the box centre, with their lane band half their width plus ``margin``; same
    arithmetic.

    Args:
        objects: Rows of (x, y, yaw, speed, length, width).
        x: Box centre easting [m].
        y: Box centre northing [m].
        yaw: Box heading [rad].
        length: Box length [m].
        width: Box width [m].
        margin: Added to each object's half width [m].
        max_heading: Largest heading difference of a follower [rad].
        same_lane: Objects whose centre line passes nearer the box centre are skipped [m].
        out: int64 array of at least ``len(objects)``; receives the followers' indices.
        gaps: float array of at least ``len(objects)``; receives their gaps [m].

    Returns:
        How many objects have the box ahead (``out[:count]``, ``gaps[:count]``).
    """
    count = 0
    corners = _corners(x, y, yaw, length, width)
    for i in range(objects.shape[0]):
        if abs(remainder(objects[i, 2] - yaw, 2.0 * math.pi)) > max_heading:
            continue
        ox, oy = objects[i, 0], objects[i, 1]
        ux, uy = math.cos(objects[i, 2]), math.sin(objects[i, 2])
        if abs((y - oy) * ux - (x - ox) * uy) < same_lane:
            continue
        band = 0.5 * objects[i, 5] + margin
        gap = _band_gap(corners, ox, oy, ux, uy, objects[i, 4], band)
        if gap > 0.0 and gap < math.inf:
            out[count] = i
            gaps[count] = gap
            count += 1
    return count


LANE_BAND_M = 1.6
"""Objects within this of the ego's lateral position are in its lane band (half a lane) [m]."""


@njit(cache=True)
def frenet_rows(
    xs: np.ndarray,
    ys: np.ndarray,
    s: np.ndarray,
    heading: np.ndarray,
    objects: np.ndarray,
    polar: bool,
    reach_m: float,
    origin_s: float,
    origin_lateral: float,
    ego_yaw: float,
    out: np.ndarray,
) -> None:
    """Objects relative to the ego in the path's Frenet frame, nearest first.

    Args:
        xs: Path vertex eastings [m].
        ys: Path vertex northings [m].
        s: Arc length of the vertices [m].
        heading: Heading of each path segment [rad].
        objects: One row per object. ``polar``: (x, y, yaw, speed, length, width), the
            velocity is speed along yaw; otherwise (x, y, vx, vy, yaw, length, width,
            position std, existence).
        polar: The layout of ``objects`` (ground-truth agents or fused tracks).
        reach_m: The path is searched this far along on both sides of ``origin_s``; an
            object beyond either end of that stretch is placed along the end segment's
            line (as ``ReferencePath.locate``) [m].
        origin_s: Arc length of the ego's reference point [m].
        origin_lateral: Lateral offset of the ego [m].
        ego_yaw: Ego heading [rad].
        out: (n, 9) output, filled with rows (s, d, v_s, v_d, heading, length, width,
            position std, existence) sorted by s**2 + d**2 (stable, as ``list.sort``),
            except that the nearest object ahead in the ego's lane band (|d| below
            :data:`LANE_BAND_M`) comes first and the nearest behind in it second: a
            queue alongside never crowds the leader out of a fixed number of slots. The
            caller allocates it: a kernel returning a new array costs a few us more.
    """
    n = objects.shape[0]
    rows = np.empty((n, 9))
    keys = np.empty(n)
    two_pi = 2.0 * math.pi
    start, stop = search_window(s, origin_s, reach_m)
    for i in range(n):
        x, y = objects[i, 0], objects[i, 1]
        if polar:
            yaw, speed = objects[i, 2], objects[i, 3]
            vx, vy = speed * math.cos(yaw), speed * math.sin(yaw)
            length, width, std, existence = objects[i, 4], objects[i, 5], 0.0, 1.0
        else:
            vx, vy, yaw = objects[i, 2], objects[i, 3], objects[i, 4]
            length, width = objects[i, 5], objects[i, 6]
            std, existence = objects[i, 7], objects[i, 8]
        _, segment, t = search(xs, ys, x, y, start, stop)
        if (segment == start and t == 0.0) or (segment == stop - 1 and t == 1.0):
            t = _along(xs, ys, segment, x, y)  # beyond the stretch: along the end's line
        h = heading[segment]
        lateral = -math.sin(h) * (x - xs[segment]) + math.cos(h) * (y - ys[segment])
        arc = s[segment] + t * (s[segment + 1] - s[segment])
        cos_h, sin_h = math.cos(h), math.sin(h)
        row_s = arc - origin_s
        row_d = lateral - origin_lateral
        rows[i, 0] = row_s
        rows[i, 1] = row_d
        rows[i, 2] = cos_h * vx + sin_h * vy
        rows[i, 3] = -sin_h * vx + cos_h * vy
        rows[i, 4] = remainder(yaw - ego_yaw, two_pi)
        rows[i, 5] = length
        rows[i, 6] = width
        rows[i, 7] = std
        rows[i, 8] = existence
        keys[i] = row_s * row_s + row_d * row_d
    lead, follow = -1, -1
    for i in range(n):
        if abs(rows[i, 1]) < LANE_BAND_M:
            if rows[i, 0] > 0.0:
                if lead < 0 or rows[i, 0] < rows[lead, 0]:
                    lead = i
            elif follow < 0 or rows[i, 0] > rows[follow, 0]:
                follow = i
    if lead >= 0:
        keys[lead] = -2.0
    if follow >= 0:
        keys[follow] = -1.0
    # Stable insertion sort (a handful of rows): equal keys keep their input order.
    order = np.arange(n)
    for i in range(1, n):
        k = order[i]
        j = i - 1
        while j >= 0 and keys[order[j]] > keys[k]:
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = k
    for i in range(n):
        out[i, :] = rows[order[i], :]


@njit(cache=True)
def leader_ttc(rows: np.ndarray, ego_speed: float, ego_length: float, ego_width: float) -> float:
    """Smallest time to collision with an object ahead in the ego's corridor [s] (inf: none).

    ``rows`` are :func:`frenet_rows` output (s, d, v_s, ..., length, width in columns 0, 1,
    2, 5, 6).
    """
    best = math.inf
    for i in range(rows.shape[0]):
        s, d, v_s = rows[i, 0], rows[i, 1], rows[i, 2]
        length, width = rows[i, 5], rows[i, 6]
        if s <= 0.0 or abs(d) > 0.5 * (ego_width + width):
            continue
        gap = s - 0.5 * (ego_length + length)
        closing = ego_speed - v_s
        if closing > 1e-6:
            best = min(best, max(gap, 0.0) / closing)
    return best


@njit(cache=True)
def interp(x: float, xp: np.ndarray, fp: np.ndarray) -> float:
    """``np.interp(x, xp, fp)`` for one point and strictly increasing ``xp``, bitwise.

    The same cases and formula as numpy's C implementation: clamped outside, exact at the
    vertices, ``slope * (x - xp[j]) + fp[j]`` inside.
    """
    last = xp.shape[0] - 1
    if math.isnan(x):
        return x
    if x < xp[0]:
        return fp[0]
    if x > xp[last]:
        return fp[last]
    if x == xp[last]:
        return fp[last]
    lo, hi = 0, last  # invariant: xp[lo] <= x < xp[hi]
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if xp[mid] <= x:
            lo = mid
        else:
            hi = mid
    j = lo
    if xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    value = slope * (x - xp[j]) + fp[j]
    if math.isnan(value):  # numpy's fallback from the other end of the segment
        value = slope * (x - xp[j + 1]) + fp[j + 1]
        if math.isnan(value) and fp[j] == fp[j + 1]:
            value = fp[j]
    return value


@njit(cache=True)
def fill_observation(
    obs: np.ndarray,
    values: np.ndarray,
    head: int,
    preview_m: np.ndarray,
    path_s: np.ndarray,
    path_x: np.ndarray,
    path_y: np.ndarray,
    front_s: float,
    ego_x: float,
    ego_y: float,
    cos_y: float,
    sin_y: float,
    rows: np.ndarray,
    agents_start: int,
    agent_fields: int,
    max_agents: int,
) -> None:
    """Write the observation vector (float32) in one pass.

    Layout: ``values[:head]`` (ego state and path offsets), then the preview points as
    (x, y) pairs in the ego frame, then ``values[head:]`` (lane to perception), then up to
    ``max_agents`` Frenet ``rows`` with a mask of 1 (the rest stays as ``obs`` was, zero).
    Each float64 is rounded to float32 on the store, as numpy's assignment does.
    """
    for i in range(head):
        obs[i] = values[i]
    preview = preview_m.shape[0]
    for k in range(preview):
        s = front_s + preview_m[k]
        dx = interp(s, path_s, path_x) - ego_x
        dy = interp(s, path_s, path_y) - ego_y
        obs[head + 2 * k] = cos_y * dx + sin_y * dy
        obs[head + 2 * k + 1] = -sin_y * dx + cos_y * dy
    tail = head + 2 * preview
    for i in range(head, values.shape[0]):
        obs[tail + i - head] = values[i]
    count = min(rows.shape[0], max_agents)
    for k in range(count):
        base = agents_start + k * agent_fields
        for f in range(rows.shape[1]):
            obs[base + f] = rows[k, f]
        obs[base + agent_fields - 1] = 1.0


def warm_up() -> None:
    """Compile (or load from numba's disk cache) every kernel now, not in the first step.

    Called when a :class:`~arcrl_sumo.sim.cosim.CoSimulation` is built; a no-op cost after
    the first call in a process.
    """
    xs = np.array([0.0, 10.0, 20.0])
    ys = np.zeros(3)
    s = np.array([0.0, 10.0, 20.0])
    heading, turn = np.zeros(2), np.zeros(3)
    search(xs, ys, 1.0, 1.0, 0, 2)
    project(xs, ys, s, heading, turn, 1.0, 1.0, 0.0, 0, 2, True, 1.5)
    agents = np.array([[5.0, 1.0, 0.0, 3.0, 4.5, 1.8]])
    overlapping(agents, 4.0, 0.0, 0.0, 4.8, 1.85, np.empty(1, dtype=np.int64))
    follower_gaps(
        agents, 4.0, 0.0, 0.0, 4.8, 1.85, 0.3, 0.6, 1.0, np.empty(1, dtype=np.int64), np.empty(1)
    )
    rows = np.empty((1, 9))
    frenet_rows(xs, ys, s, heading, agents, True, 90.0, 0.0, 0.0, 0.0, rows)
    tracks = np.array([[5.0, 1.0, 3.0, 0.0, 0.0, 4.5, 1.8, 0.1, 0.9]])
    frenet_rows(xs, ys, s, heading, tracks, False, 90.0, 0.0, 0.0, 0.0, rows)
    leader_ttc(rows, 5.0, 4.8, 1.85)
    observation = np.zeros(16, dtype=np.float32)
    fill_observation(
        observation, np.zeros(4), 2, np.array([0.0, 5.0]), s, xs, ys, 0.0, 0.0, 0.0, 1.0, 0.0,
        rows, 6, 10, 1,
    )  # fmt: skip
