"""Plain-Python references of the per-step geometry kernels (:mod:`arcrl_sumo.sim.kernels`).

Path search and projection on a :class:`~arcrl_sumo.sim.roadmap.ReferencePath`, the Frenet
rows of tracks relative to the ego, and the separating-axis contact test of two boxes. The
compiled kernels must give bitwise the same numbers (tests/test_sim.py).
"""

from __future__ import annotations

import bisect
import math

from arcrl_sumo.sim.events import Box
from arcrl_sumo.sim.kernels import LANE_BAND_M
from arcrl_sumo.sim.roadmap import HEADING_BLEND_M, PathProjection


def search_reference(path, x: float, y: float, start: int, stop: int) -> tuple[float, int, float]:
    """:func:`arcrl_sumo.sim.kernels.search` on the path's vertex lists.

    Returns:
        (distance [m], segment, parameter along it) of the closest point of segments
        ``start`` to ``stop - 1``.
    """
    best_d2, best_k, best_t = math.inf, start, 0.0
    xs, ys = path.x, path.y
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


def smooth_heading(path, segment: int, t: float) -> float:
    """Heading at parameter ``t`` of a segment, the vertex turns blended over HEADING_BLEND_M."""
    length = path.s[segment + 1] - path.s[segment]
    blend = min(HEADING_BLEND_M, 0.5 * length)
    heading = path.heading[segment]
    if blend <= 0.0:
        return heading
    from_start, to_end = t * length, (1.0 - t) * length
    if from_start < blend:  # half of the turn at the start vertex still to come
        heading -= 0.5 * path.vertex_turn[segment] * (1.0 - from_start / blend)
    if to_end < blend:  # half of the turn at the end vertex already begun
        heading += 0.5 * path.vertex_turn[segment + 1] * (1.0 - to_end / blend)
    return heading


def project_reference(
    path,
    x: float,
    y: float,
    yaw: float,
    hint: int = 0,
    window: int = 40,
    search_all: bool = True,
) -> PathProjection:
    """:meth:`~arcrl_sumo.sim.roadmap.ReferencePath.project` in plain Python."""
    count = len(path.x) - 1
    best = search_reference(path, x, y, max(0, hint - 2), min(count, hint + window))
    if search_all and best[0] > 25.0:
        best = search_reference(path, x, y, 0, count)
    _, segment, t = best
    x0, y0 = path.x[segment], path.y[segment]
    heading = path.heading[segment]
    dx, dy = x - x0, y - y0
    lateral = -math.sin(heading) * dx + math.cos(heading) * dy
    s = path.s[segment] + t * (path.s[segment + 1] - path.s[segment])
    error = math.remainder(yaw - smooth_heading(path, segment, t), 2.0 * math.pi)
    return PathProjection(s, lateral, error, segment, path.lane_ids[segment + 1])


def locate_reference(
    path, x: float, y: float, origin_s: float, reach_m: float
) -> tuple[float, float, int]:
    """:meth:`~arcrl_sumo.sim.roadmap.ReferencePath.locate` in plain Python.

    The segments within ``reach_m`` of arc length ``origin_s`` (at least one) are searched;
    a point beyond either end of that stretch is placed along the end segment's line.
    """
    s = path.s
    start = max(bisect.bisect_left(s, origin_s - reach_m) - 1, 0)
    stop = min(bisect.bisect_right(s, origin_s + reach_m), len(s) - 1)
    stop = max(stop, start + 1)
    _, segment, t = search_reference(path, x, y, start, stop)
    x0, y0 = path.x[segment], path.y[segment]
    dx, dy = path.x[segment + 1] - x0, path.y[segment + 1] - y0
    if ((segment == start and t == 0.0) or (segment == stop - 1 and t == 1.0)) and (dx or dy):
        t = ((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy)
    heading = path.heading[segment]
    lateral = -math.sin(heading) * (x - x0) + math.cos(heading) * (y - y0)
    return s[segment] + t * (s[segment + 1] - s[segment]), lateral, segment


def frenet_reference(path, world, tracks, params, reach_m: float | None = None) -> list[tuple]:
    """The Frenet rows of ``tracks`` relative to the ego, in the kernel's order.

    What :func:`arcrl_sumo.sim.kernels.frenet_rows` gives for tracks (``polar=False``) as
    the environment calls it: the origin is the ego's centre, ``params.length_m / 2``
    behind its front bumper (``world.front_s_m``), laterally at ``world.projection``.

    Args:
        path: The ego's :class:`~arcrl_sumo.sim.roadmap.ReferencePath`.
        world: What the step saw (``front_s_m``, ``projection.lateral_m``, ``ego.yaw_rad``).
        tracks: :class:`~arcrl_sumo.perception.Track` objects.
        params: The ego's :class:`~arcrl_sumo.vehicle.VehicleParams`.
        reach_m: Path searched on each side of the origin [m] (default: the
            environment's ``FRENET_REACH_M``).

    Returns:
        Rows (s, d, v_s, v_d, heading, length, width, position std, existence), sorted
        by s**2 + d**2 (stable) except that the nearest object ahead in the lane band
        comes first and the nearest behind in it second.
    """
    if reach_m is None:
        from arcrl_sumo.env import FRENET_REACH_M

        reach_m = FRENET_REACH_M
    proj, ego = world.projection, world.ego
    rows = []
    origin_s = world.front_s_m - 0.5 * params.length_m
    two_pi = 2.0 * math.pi
    for track in tracks:
        s, lateral, segment = locate_reference(path, track.x_m, track.y_m, origin_s, reach_m)
        heading = path.heading[segment]
        cos_h, sin_h = math.cos(heading), math.sin(heading)
        rows.append(
            (
                s - origin_s,
                lateral - proj.lateral_m,
                cos_h * track.vx_mps + sin_h * track.vy_mps,
                -sin_h * track.vx_mps + cos_h * track.vy_mps,
                math.remainder(track.yaw_rad - ego.yaw_rad, two_pi),
                track.length_m,
                track.width_m,
                track.position_std_m,
                track.existence,
            )
        )
    in_lane = [r for r in rows if abs(r[1]) < LANE_BAND_M]
    lead = min((r for r in in_lane if r[0] > 0.0), key=lambda r: r[0], default=None)
    follow = max((r for r in in_lane if r[0] <= 0.0), key=lambda r: r[0], default=None)
    first = {id(lead): -2.0, id(follow): -1.0}
    rows.sort(key=lambda r: first.get(id(r), r[0] * r[0] + r[1] * r[1]))
    return rows


def boxes_overlap(a: Box, b: Box) -> bool:
    """Separating-axis test of two oriented rectangles (touching counts as overlap)."""
    reach = 0.5 * (math.hypot(a.length, a.width) + math.hypot(b.length, b.width))
    dx, dy = b.x - a.x, b.y - a.y
    if dx * dx + dy * dy > reach * reach:
        return False
    corners_a, corners_b = a.corners(), b.corners()
    for yaw in (a.yaw, a.yaw + 0.5 * math.pi, b.yaw, b.yaw + 0.5 * math.pi):
        ux, uy = math.cos(yaw), math.sin(yaw)
        pa = [x * ux + y * uy for x, y in corners_a]
        pb = [x * ux + y * uy for x, y in corners_b]
        if max(pa) < min(pb) or max(pb) < min(pa):
            return False
    return True


def follower_gap(box, x: float, y: float, yaw: float, length: float, band: float) -> float:
    """Gap from a vehicle's front bumper to the part of ``box`` ahead of it in its lane.

    The vehicle (centre x, y, heading yaw, length) drives along a band ``band`` to either
    side of its centre line; each side of ``box`` is clipped to the band and the nearest
    clipped point ahead of the front bumper gives the gap.

    Returns:
        The gap [m]; inf when no part of the box inside the band lies ahead of the front.
    """
    ux, uy = math.cos(yaw), math.sin(yaw)
    local = [
        ((cx - x) * ux + (cy - y) * uy, (cy - y) * ux - (cx - x) * uy) for cx, cy in box.corners()
    ]
    nearest = math.inf
    for k in range(4):
        a0, l0 = local[k]
        a1, l1 = local[(k + 1) % 4]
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
    gap = nearest - 0.5 * length
    return gap if gap > 0.0 else math.inf
