"""Per-step geometry the platform owns itself: contact, and the ego in a follower's way.

SUMO flags collisions of a remote-controlled ego only with ``--collision.action warn`` and
misses sideways overlaps into the next lane entirely, so contact is also checked here with
oriented boxes (separating-axis test). SUMO also places the ego on one lane only: the
vehicles of a lane it straddles into do not see it, so the gap from such a follower to the
part of the ego inside its lane is measured here too (:func:`follower_gap`).
"""

from __future__ import annotations

import math
from typing import NamedTuple


class Box(NamedTuple):
    """An oriented rectangle: centre [m], heading [rad], length and width [m]."""

    x: float
    y: float
    yaw: float
    length: float
    width: float

    def corners(self) -> list[tuple[float, float]]:
        """The four corners, counter-clockwise from front-left."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hl, hw = 0.5 * self.length, 0.5 * self.width
        return [
            (self.x + c * hl - s * hw, self.y + s * hl + c * hw),
            (self.x - c * hl - s * hw, self.y - s * hl + c * hw),
            (self.x - c * hl + s * hw, self.y - s * hl - c * hw),
            (self.x + c * hl + s * hw, self.y + s * hl - c * hw),
        ]


def follower_gap(box: Box, x: float, y: float, yaw: float, length: float, band: float) -> float:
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


def sumo_pose_to_centre(
    x_front: float, y_front: float, angle_deg: float, length: float
) -> tuple[float, float, float]:
    """SUMO's front-bumper position and angle (deg clockwise from north) to centre and yaw."""
    yaw = math.radians(90.0 - angle_deg)
    return x_front - 0.5 * length * math.cos(yaw), y_front - 0.5 * length * math.sin(yaw), yaw
