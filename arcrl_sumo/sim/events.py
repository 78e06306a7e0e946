"""Per-step events and the geometry the platform owns itself for them.

Each step's :class:`~arcrl_sumo.sim.world.StepEvents` (collision, road departure, red light,
completion, stuck) are detected here by :class:`EventDetector`, which owns the episode's
stuck clock.

SUMO flags collisions of a remote-controlled ego only with ``--collision.action warn`` and
misses sideways overlaps into the next lane entirely, so contact is also checked here with
oriented boxes (separating-axis test). SUMO also places the ego on one lane only: the
vehicles of a lane it straddles into do not see it, so the gap from such a follower to the
part of the ego inside its lane is measured too (:func:`~arcrl_sumo.sim.kernels.follower_gap`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from arcrl_sumo.sim.kernels import overlapping
from arcrl_sumo.sim.roadmap import (
    DrivableArea,
    PathProjection,
    ReferencePath,
    StopPoint,
    field_names,
    new_frozen,
)
from arcrl_sumo.sim.world import EGO_ID, Agent, StepEvents
from arcrl_sumo.vehicle import VehicleParams, VehicleState

DEPARTURE_TOLERANCE_M = 0.5
"""How far a corner may stick out beyond the road edge before it is a departure [m]."""

SEAM_TOLERANCE_M = 0.05
"""Adjacent lane rectangles leave slivers of a few mm between them (their shapes are not
exactly parallel): the centre counts as off the road only beyond this [m]."""

STUCK_AFTER_S = 120.0
"""No progress (1 m along the route) for this long truncates the episode as stuck [s]."""

STUCK_WAITING_S = 140.0
"""SUMO's waiting clock of the ego (time below 0.1 m/s) that also counts as stuck [s]; below
SUMO's teleport threshold (session.py), so SUMO never teleports the ego."""

_EVENT_FIELDS = field_names(StepEvents)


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


def sumo_pose_to_centre(
    x_front: float, y_front: float, angle_deg: float, length: float
) -> tuple[float, float, float]:
    """SUMO's front-bumper position and angle (deg clockwise from north) to centre and yaw."""
    yaw = math.radians(90.0 - angle_deg)
    return x_front - 0.5 * length * math.cos(yaw), y_front - 0.5 * length * math.sin(yaw), yaw


def ego_box(params: VehicleParams, state: VehicleState) -> Box:
    """The ego's footprint (centred between its bumpers) in ``state``."""
    reach = params.cg_ahead_of_centre_m
    return Box(
        state.x_m + reach * math.cos(state.yaw_rad),
        state.y_m + reach * math.sin(state.yaw_rad),
        state.yaw_rad,
        params.length_m,
        params.width_m,
    )


def sumo_collisions(api) -> set[str]:
    """The vehicles SUMO reports in contact with the ego this step."""
    hits = set()
    for collision in api.simulation.getCollisions():
        if collision.collider == EGO_ID:
            hits.add(collision.victim)
        elif collision.victim == EGO_ID:
            hits.add(collision.collider)
    return hits


class EventDetector:
    """The events of one episode's steps; owns its stuck clock (the last progress)."""

    def __init__(
        self,
        api,
        params: VehicleParams,
        path: ReferencePath,
        area: DrivableArea,
        t0: float,
    ) -> None:
        """Detection for the episode SUMO (``api``) runs now, the ego entered at ``t0`` [s]."""
        self.api = api
        self.params = params
        self.path = path
        self.area = area
        self._progress_t, self._progress_s = t0, -math.inf

    def detect(
        self,
        state: VehicleState,
        projection: PathProjection,
        agents: tuple[Agent, ...],
        table: np.ndarray,
        previous_front: float,
        sumo_hits: set[str],
        now: float,
    ) -> StepEvents:
        """This step's events of the ego in ``state`` (its front's ``projection``).

        Args:
            state: The ego's state.
            projection: Its front bumper's projection on the route.
            agents: The agents within the context radius.
            table: Their (x, y, yaw, speed, length, width) rows.
            previous_front: The front's arc length at the last step [m].
            sumo_hits: The vehicles SUMO reports in contact with the ego.
            now: SUMO's time [s].
        """
        box = ego_box(self.params, state)
        contacts = set(sumo_hits)
        # Contact with every agent, compiled (tests/reference/sim.py: boxes_overlap).
        ego_x, ego_y = box.x, box.y
        hits = np.empty(len(agents), dtype=np.int64)
        count = overlapping(
            table, ego_x, ego_y, state.yaw_rad, self.params.length_m, self.params.width_m, hits
        )
        for k in hits[:count].tolist():
            contacts.add(agents[k].vehicle_id)
        outside = self.area.outside_m
        worst = max([outside(x, y) for x, y in box.corners()])
        centre_out = outside(ego_x, ego_y)
        departure = centre_out > SEAM_TOLERANCE_M or worst > DEPARTURE_TOLERANCE_M
        # Stop lines the front crossed this step (the stops are sorted along the path).
        red = False
        crossed = self.path.next_stop(previous_front + 1e-9)
        while crossed is not None and crossed.s_m <= projection.s_m:
            red |= self._link_state(crossed) in ("r", "u")
            crossed = self.path.next_stop(crossed.s_m + 1e-9)
        # Stuck: no progress for a long time (queues at an overloaded signal move a little
        # every cycle), or SUMO's waiting clock close to its teleport threshold.
        if projection.s_m > self._progress_s + 1.0:
            self._progress_s, self._progress_t = projection.s_m, now
        stalled = now - self._progress_t
        waiting = self.api.vehicle.getWaitingTime(EGO_ID)
        completed = projection.s_m >= self.path.length_m - 2.0 and abs(projection.lateral_m) < 3.0
        return new_frozen(
            StepEvents,
            _EVENT_FIELDS,
            (
                tuple(sorted(contacts)),
                worst,
                departure,
                red,
                completed,
                stalled >= STUCK_AFTER_S or waiting >= STUCK_WAITING_S,
                "",
            ),
        )

    def _link_state(self, stop: StopPoint) -> str:
        """Current signal state of the route's link at a stop ("" if unsignalised or gone)."""
        if not stop.tls_id:
            return ""
        try:
            return self.api.trafficlight.getRedYellowGreenState(stop.tls_id)[stop.link_index]
        except Exception:  # SUMO gone after an error: no signal information
            return ""
