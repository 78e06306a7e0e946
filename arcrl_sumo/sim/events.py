"""Per-step safety events the platform detects itself: contact, road departure.

SUMO flags collisions of a remote-controlled ego only with ``--collision.action warn`` and
misses sideways overlaps into the next lane entirely, so contact is also checked here with
oriented boxes (separating-axis test).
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


def sumo_pose_to_centre(
    x_front: float, y_front: float, angle_deg: float, length: float
) -> tuple[float, float, float]:
    """SUMO's front-bumper position and angle (deg clockwise from north) to centre and yaw."""
    yaw = math.radians(90.0 - angle_deg)
    return x_front - 0.5 * length * math.cos(yaw), y_front - 0.5 * length * math.sin(yaw), yaw
