"""What the shield sees in one cycle: the ego state, tracked objects, lane and stop line.

:class:`ShieldInput` is built from the cycle's :class:`~arcrl_sumo.contract.StepContext` by
:meth:`ShieldInput.from_context`: tracks come from ``context.perception`` when perception
runs, else from the ground-truth agents of ``context.world`` with a small nominal
covariance; the lane is a local window of the reference path (``context.path``) around the
ego; the stop line and the signal state come from the world (or from perception's signal
estimate); the friction is the shield's own bound (:mod:`arcrl_sumo.shield.friction`).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from arcrl_sumo.contract import CONTROL_PERIOD_S, StepContext
from arcrl_sumo.perception.types import Track
from arcrl_sumo.vehicle import VehicleParams, VehicleState

NOMINAL_COVARIANCE = np.diag([0.05, 0.05, 0.1, 0.1])
"""Covariance given to ground-truth agents when no perception runs [m^2, m^2/s^2]."""

RED_STATES = frozenset("ru")
"""SUMO link states that are red (red, red-amber)."""

AMBER_STATES = frozenset("yY")
"""SUMO link states that are amber."""

LANE_BEHIND_M = 15.0
"""The lane window starts this far behind the ego's front bumper [m]."""


@dataclass(frozen=True)
class LaneGeometry:
    """A local window of the ego's reference path (lane centre) with its half-widths.

    Attributes:
        x: Polyline eastings [m], at least two points.
        y: Polyline northings [m].
        half_width_m: Half lane width of each segment (len(x) - 1 entries) [m].
        left_m: How far the road the route may use reaches left of the centre on each
            segment (on an edge where the route changes lanes, every lane from the entry to
            the driven one; ``ReferencePath.road_left``) [m]; None: the half width.
        right_m: The same to the right [m]; None: the half width.
    """

    x: np.ndarray
    y: np.ndarray
    half_width_m: np.ndarray
    left_m: np.ndarray | None = None
    right_m: np.ndarray | None = None

    def __post_init__(self) -> None:
        if len(self.x) < 2 or len(self.x) != len(self.y):
            raise ValueError("LaneGeometry: need at least two points with x and y each")
        if len(self.half_width_m) != len(self.x) - 1:
            raise ValueError("LaneGeometry: one half-width per segment")
        for name in ("left_m", "right_m"):
            value = getattr(self, name)
            if value is not None and len(value) != len(self.x) - 1:
                raise ValueError(f"LaneGeometry: one {name} per segment")

    @property
    def left(self) -> np.ndarray:
        """The road's extent left of the centre per segment [m]."""
        return self.half_width_m if self.left_m is None else self.left_m

    @property
    def right(self) -> np.ndarray:
        """The road's extent right of the centre per segment [m]."""
        return self.half_width_m if self.right_m is None else self.right_m

    @classmethod
    def from_frenet(
        cls,
        ego: VehicleState,
        params: VehicleParams,
        lateral_m: float,
        heading_error_rad: float,
        half_width_m: float,
        curvature_1pm: float = 0.0,
        behind_m: float = LANE_BEHIND_M,
        ahead_m: float = 120.0,
        spacing_m: float = 2.0,
    ) -> LaneGeometry:
        """A lane of constant curvature described relative to the ego's front bumper.

        Args:
            ego: Ego state (centre of gravity pose).
            params: Ego parameters (axle distance to the front bumper).
            lateral_m: Front-bumper offset from the lane centre, positive left [m].
            heading_error_rad: Ego heading minus lane heading [rad].
            half_width_m: Half lane width [m].
            curvature_1pm: Lane curvature, positive turning left [1/m].
            behind_m: Polyline length behind the bumper's projection [m].
            ahead_m: Polyline length ahead of it [m].
            spacing_m: Distance between polyline points [m].
        """
        reach = params.cg_to_front_bumper_m
        fx = ego.x_m + reach * math.cos(ego.yaw_rad)
        fy = ego.y_m + reach * math.sin(ego.yaw_rad)
        heading = ego.yaw_rad - heading_error_rad
        # The lane point closest to the bumper: lateral_m to its right.
        px = fx + lateral_m * math.sin(heading)
        py = fy - lateral_m * math.cos(heading)
        s = np.arange(-behind_m, ahead_m + 1e-9, spacing_m)
        theta = curvature_1pm * s
        sx, cy = _arc(s, theta)
        c, n = math.cos(heading), math.sin(heading)
        x = px + c * sx - n * cy
        y = py + n * sx + c * cy
        return cls(x, y, np.full(len(s) - 1, half_width_m))

    @classmethod
    def from_path(cls, path, s_front_m: float, ahead_m: float) -> LaneGeometry:
        """The window of a :class:`~arcrl_sumo.sim.roadmap.ReferencePath` around the ego.

        Args:
            path: The reference path.
            s_front_m: Arc length of the ego's front bumper [m].
            ahead_m: Window length ahead of the bumper [m].
        """
        arrays = _path_arrays(path)
        s, x, y, half, left, right = arrays
        lo = max(bisect.bisect_right(path.s, s_front_m - LANE_BEHIND_M) - 1, 0)
        hi = min(bisect.bisect_left(path.s, s_front_m + ahead_m) + 1, len(s) - 1)
        if hi <= lo:
            hi = min(lo + 1, len(s) - 1)
            lo = hi - 1
        return cls(x[lo : hi + 1], y[lo : hi + 1], half[lo:hi], left[lo:hi], right[lo:hi])


def _arc(s: np.ndarray, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Along and across displacement of a constant-curvature arc of length s, turn theta."""
    along = s * np.sinc(theta / np.pi)
    across = s * np.sin(0.5 * theta) * np.sinc(theta / (2.0 * np.pi))
    return along, across


_PATH_CACHE: dict[int, tuple[object, tuple[np.ndarray, ...]]] = {}


def _path_arrays(path) -> tuple[np.ndarray, ...]:
    """(s, x, y, segment half-width, road left, road right) of a path, cached per path."""
    cached = _PATH_CACHE.get(id(path))
    if cached is not None and cached[0] is path:
        return cached[1]  # type: ignore[return-value]
    width = np.asarray(path.width, dtype=float)
    # Segment k belongs to the lane of point k + 1 (width_at).
    half = 0.5 * width[1:]
    left = getattr(path, "road_left", None)
    right = getattr(path, "road_right", None)
    arrays = (
        np.asarray(path.s, dtype=float),
        np.asarray(path.x, dtype=float),
        np.asarray(path.y, dtype=float),
        half,
        half if left is None else np.asarray(left, dtype=float)[1:],
        half if right is None else np.asarray(right, dtype=float)[1:],
    )
    if len(_PATH_CACHE) >= 8:
        _PATH_CACHE.clear()
    _PATH_CACHE[id(path)] = (path, arrays)
    return arrays


@dataclass(frozen=True)
class ShieldInput:
    """Everything the shield needs in one cycle.

    Attributes:
        ego: Ego vehicle state.
        friction: Tyre-road friction coefficient [-].
        grade_rad: Road slope along the heading, positive uphill [rad].
        tracks: Tracked objects (world frame).
        lane: Local lane geometry, or None (no lane barrier).
        stop_distance_m: Ego front bumper to the next stop line [m] (inf if none).
        p_red: Probability that the signal at that line shows red [0, 1].
        p_amber: Probability that it shows amber [0, 1].
        dt_s: Control cycle [s].
        time_s: Time of the estimate [s] (for track residuals).
    """

    ego: VehicleState
    friction: float = 1.0
    grade_rad: float = 0.0
    tracks: tuple[Track, ...] = ()
    lane: LaneGeometry | None = None
    stop_distance_m: float = math.inf
    p_red: float = 0.0
    p_amber: float = 0.0
    dt_s: float = CONTROL_PERIOD_S
    time_s: float = 0.0

    @classmethod
    def from_context(
        cls, context: StepContext, friction: float, params: VehicleParams | None = None
    ) -> ShieldInput:
        """Build the input from one cycle's :class:`~arcrl_sumo.contract.StepContext`.

        Uses ``context.perception`` (a :class:`~arcrl_sumo.perception.types.Perception`)
        for tracks and the signal estimate when present, else the ground truth of
        ``context.world`` (agents as tracks with :data:`NOMINAL_COVARIANCE`, the SUMO link
        state as a certain signal).

        Args:
            context: The step context.
            friction: The friction coefficient the shield plans with: never the true
                friction of a shifted road (see :mod:`arcrl_sumo.shield.friction`).
            params: The ego's parameters (default: the documented car).
        """
        params = params or VehicleParams()
        world = context.world
        ego = world.ego
        perception = context.perception
        signal = world.signal
        is_signal = signal.stop is not None and bool(signal.stop.tls_id)
        if perception is not None:
            tracks = tuple(perception.tracks)
            estimate = perception.signal
            p_red, p_amber = (
                (float(estimate.p_red), float(estimate.p_amber)) if is_signal else (0.0, 0.0)
            )
        else:
            tracks = tracks_from_agents(world.agents)
            state = signal.state
            p_red = 1.0 if is_signal and state in RED_STATES else 0.0
            p_amber = 1.0 if is_signal and state in AMBER_STATES else 0.0
        path = context.path
        lane = None
        if path is not None:
            v = max(ego.vx_mps, 0.0)
            ahead = 20.0 + 2.0 * v + v * v / 6.0
            lane = LaneGeometry.from_path(path, world.front_s_m, ahead)
        return cls(
            ego=ego,
            friction=float(friction),
            grade_rad=float(world.grade_rad),
            tracks=tracks,
            lane=lane,
            stop_distance_m=float(signal.distance_m),
            p_red=p_red,
            p_amber=p_amber,
            dt_s=CONTROL_PERIOD_S,
            time_s=float(world.time_s),
        )


def tracks_from_agents(agents) -> tuple[Track, ...]:
    """Ground-truth :class:`~arcrl_sumo.sim.world.Agent` objects as certain tracks."""
    return tuple(
        Track(
            track_id=a.vehicle_id,
            x_m=a.x,
            y_m=a.y,
            vx_mps=a.speed * math.cos(a.yaw),
            vy_mps=a.speed * math.sin(a.yaw),
            yaw_rad=a.yaw,
            length_m=a.length,
            width_m=a.width,
            covariance=NOMINAL_COVARIANCE,
        )
        for a in agents
    )
