"""What the onboard fusion stack reports: the only view of the world a policy gets.

These types are the contract between perception (which produces them), the environment
(which turns them into the observation) and the safety shield (which builds reachable tubes
from the tracks). Everything is in the world frame (east, north; yaw counter-clockwise from
east); the environment converts to the ego-centred Frenet frame.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from functools import cached_property

import numpy as np

TRACK_STATE = ("x_m", "y_m", "vx_mps", "vy_mps")
"""Order of the track state and of its covariance rows and columns."""


@dataclass(frozen=True)
class Track:
    """A fused object track.

    Attributes:
        track_id: Stable id while the track lives (the SUMO id of the object it follows;
            spurious tracks get ids starting with ``"ghost"``).
        x_m: Estimated centre easting [m].
        y_m: Estimated centre northing [m].
        vx_mps: Estimated velocity, east [m/s].
        vy_mps: Estimated velocity, north [m/s].
        yaw_rad: Estimated heading [rad].
        length_m: Estimated length [m].
        width_m: Estimated width [m].
        covariance: 4x4 covariance of (x, y, vx, vy) [m^2, m^2/s, m^2/s^2].
        existence: Probability that the object exists [0, 1].
        missed_frames: Consecutive frames without a detection (0: detected this frame;
            > 0: coasting on the motion model).
    """

    track_id: str
    x_m: float
    y_m: float
    vx_mps: float
    vy_mps: float
    yaw_rad: float
    length_m: float
    width_m: float
    covariance: np.ndarray = field(default_factory=lambda: np.eye(4), compare=False)
    existence: float = 1.0
    missed_frames: int = 0

    @property
    def speed_mps(self) -> float:
        """Estimated speed [m/s]."""
        return float(np.hypot(self.vx_mps, self.vy_mps))

    @property
    def position_std_m(self) -> float:
        """Largest standard deviation of the position estimate [m]."""
        # Largest eigenvalue of the symmetric 2x2 block, in closed form (called per track
        # per step: numpy's eigvalsh costs ~10 us here).
        a, b = float(self.covariance[0, 0]), float(self.covariance[0, 1])
        c = float(self.covariance[1, 1])
        half = 0.5 * (a - c)
        return math.sqrt(max(0.5 * (a + c) + math.sqrt(half * half + b * b), 0.0))


_TRACK_FIELDS = tuple(f.name for f in fields(Track))


def new_track(values: tuple) -> Track:
    """A Track from all its field values in declaration order (``Track(*values)``).

    Ground-truth perception builds a dozen tracks per control cycle; this skips the frozen
    dataclass's per-field ``object.__setattr__`` (Track has no post-init step), a few
    microseconds each.
    """
    track = object.__new__(Track)
    track.__dict__.update(zip(_TRACK_FIELDS, values, strict=True))
    return track


def new_record(cls: type, names: tuple[str, ...], values: tuple):
    """``cls(*values)`` for a frozen dataclass without post-init (``names``: its fields).

    The per-cycle records (lane and signal estimates, sensor frames) are built every control
    cycle; this fills the instance dictionary at once instead of the per-field setattr.
    """
    record = object.__new__(cls)
    record.__dict__.update(zip(names, values, strict=True))
    return record


@dataclass(frozen=True)
class LaneEstimate:
    """Camera lane-boundary estimate around the ego.

    Attributes:
        left_m: Distance from the ego front bumper to the left boundary, positive [m].
        right_m: Distance from the ego front bumper to the right boundary, positive [m].
        confidence: Confidence of the estimate [0, 1].
        std_m: Standard deviation of each boundary offset [m].
    """

    left_m: float
    right_m: float
    confidence: float
    std_m: float


@dataclass(frozen=True)
class SignalEstimate:
    """Traffic-light state estimate of the next signal on the route.

    Attributes:
        p_red: Probability of red [0, 1].
        p_amber: Probability of amber [0, 1].
        p_green: Probability of green [0, 1] (the three sum to 1).
        confidence: Largest of the three, or 1.0 where there is no signal.
        observed: A camera frame contributed this cycle (False: held or prior).
    """

    p_red: float
    p_amber: float
    p_green: float
    confidence: float
    observed: bool


NO_SIGNAL = SignalEstimate(0.0, 0.0, 0.0, 1.0, False)
"""What perception reports where the route has no signal ahead."""


@dataclass(frozen=True)
class Perception:
    """Everything the fusion stack reports in one cycle.

    Attributes:
        tracks: Fused object tracks within range, nearest first.
        lane: Lane-boundary estimate.
        signal: Traffic-light estimate of the next signal.
        detection_range_m: Effective detection range this cycle (visibility-limited) [m].
        camera_frame_lost: The camera frame was lost this cycle.
    """

    tracks: tuple[Track, ...]
    lane: LaneEstimate
    signal: SignalEstimate
    detection_range_m: float
    camera_frame_lost: bool = False


def truth_tracks(agents: Sequence) -> tuple[Track, ...]:
    """Ground-truth agents (``arcrl_sumo.sim.world.Agent``) as tracks without uncertainty."""
    zero = np.zeros((4, 4))
    return tuple(
        new_track(
            (
                a.vehicle_id,
                a.x,
                a.y,
                a.speed * math.cos(a.yaw),
                a.speed * math.sin(a.yaw),
                a.yaw,
                a.length,
                a.width,
                zero,
                1.0,
                0,
            )
        )
        for a in agents
    )


class TruthPerception(Perception):
    """Ground truth through the :class:`Perception` interface, its tracks built on first use.

    A policy sees the truth through the observation, which the environment computes from
    the agents directly; the dozen Track objects per control cycle are only built when
    someone reads ``tracks`` (a controller, the shield, the step log). Otherwise it is a
    Perception: same fields, repr and ``dataclasses`` behaviour.
    """

    @cached_property
    def tracks(self) -> tuple[Track, ...]:  # type: ignore[override]
        """The agents as tracks (see :func:`truth_tracks`)."""
        return truth_tracks(self.__dict__["_agents"])

    @classmethod
    def of(
        cls,
        agents: Sequence,
        lane: LaneEstimate,
        signal: SignalEstimate,
        detection_range_m: float,
    ) -> TruthPerception:
        """The ground-truth perception of ``agents`` (tracks deferred)."""
        perception = object.__new__(cls)
        perception.__dict__.update(
            lane=lane,
            signal=signal,
            detection_range_m=detection_range_m,
            camera_frame_lost=False,
            _agents=agents,
        )
        return perception


class FusedPerception(Perception):
    """The fusion stack's report, its Track objects built on first use.

    The tracker reports its tracks as arrays (:meth:`~arcrl_sumo.perception.Tracker.
    advance`); the observation reads them as such (:attr:`track_rows`), and the Track
    objects are only built when someone reads ``tracks`` (a controller, the shield, the
    step log), as :class:`TruthPerception` does. Otherwise it is a Perception: same fields,
    repr and ``dataclasses`` behaviour.
    """

    @cached_property
    def tracks(self) -> tuple[Track, ...]:  # type: ignore[override]
        """The fused tracks, nearest first."""
        ids, rows, covariance, missed = self.__dict__["_report"]
        return tuple(
            new_track((tid, x, y, vx, vy, yaw, length, width, cov, existence, m))
            for tid, (x, y, vx, vy, yaw, length, width, _, existence), cov, m in zip(
                ids, rows.tolist(), covariance, missed.tolist(), strict=True
            )
        )

    @property
    def track_rows(self) -> np.ndarray:
        """The tracks as ``(n, 9)`` rows, nearest first.

        Columns: x, y [m], vx, vy [m/s], yaw [rad], length, width, position std [m],
        existence [-] (:data:`~.kernels.REPORT_FIELDS`).
        """
        report = self.__dict__.get("_report")
        if report is not None:
            return report[1]
        fields_ = ("x_m", "y_m", "vx_mps", "vy_mps", "yaw_rad", "length_m", "width_m")
        rows = [
            (*(getattr(t, f) for f in fields_), t.position_std_m, t.existence) for t in self.tracks
        ]
        return np.array(rows, dtype=np.float64).reshape(len(rows), 9)

    @classmethod
    def of(
        cls,
        report: tuple[tuple[str, ...], np.ndarray, np.ndarray, np.ndarray],
        lane: LaneEstimate,
        signal: SignalEstimate,
        detection_range_m: float,
        camera_frame_lost: bool,
    ) -> FusedPerception:
        """The perception of a tracker report (ids, rows, read-only covariances, missed)."""
        perception = object.__new__(cls)
        perception.__dict__.update(
            lane=lane,
            signal=signal,
            detection_range_m=detection_range_m,
            camera_frame_lost=camera_frame_lost,
            _report=report,
        )
        return perception
