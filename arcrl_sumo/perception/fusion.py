"""Fusion: object tracks, lane and traffic-light estimates from the sensor reports.

The fusion consumes only what the sensor front-ends report (``sensors.py``): detections with
their covariances, a lane measurement with its reported std and quality, the classifier's
likelihood of a signal reading. It never reads the :class:`SensorSettings`; its
confidences respond to corruption only through those reports (fewer detections, larger
noise, lost frames, flatter likelihoods).

* **Tracks**: per object a constant-velocity Kalman filter on (x, y, vx, vy)
  (``TRACK_STATE``), white-noise acceleration of :data:`ACCEL_NOISE_STD_MPS2`; lidar then
  camera detections update it in turn (sequential fusion of independent measurements). A
  new track starts at its first detection with zero velocity and a broad velocity std
  (:data:`BIRTH_VELOCITY_STD_MPS`). A frame without a detection coasts the track (predict
  only: its covariance grows) and counts a miss; a confirmed track (:data:`CONFIRM_HITS`
  detected frames) is dropped at :data:`DROP_AFTER_MISSES` consecutive misses (0.5 s at
  20 Hz), a tentative one at :data:`TENTATIVE_DROP_AFTER_MISSES`, which is what removes rain
  ghosts. Existence: a Bayes update per frame, with a detection likelihood ratio
  :data:`EXISTENCE_HIT_RATIO` and an assumed detection probability
  :data:`EXISTENCE_ASSUMED_PD` on a miss (fixed: the stack does not know the corruption).
  Heading from the velocity estimate when it is clearly moving, else the smoothed measured
  box orientation.
* **Lane**: the latest measurement while frames arrive; on a lost frame or failed detection
  the previous estimate is held with confidence decaying by :data:`LANE_HOLD_DECAY` and std
  growing by :data:`LANE_HOLD_STD_GROWTH_M` per frame.
* **Signal**: a discrete Bayes (HMM) filter over red / amber / green. Prediction mixes the
  belief with the uniform by :data:`SIGNAL_FLATTEN` per frame (lights change, readings age);
  a reading multiplies in the classifier's likelihood. A jump of the distance (the ego
  passed the stop line: a new light) restarts from the uniform belief.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import fields

import numpy as np

from arcrl_sumo.contract.control import CONTROL_PERIOD_S
from arcrl_sumo.contract.packs import pack
from arcrl_sumo.perception import kernels
from arcrl_sumo.perception.sensors import (
    MODEL_PACK,
    NOMINAL,
    Detections,
    LaneMeasurement,
    SensorFrame,
    SensorSettings,
    SensorSuite,
)
from arcrl_sumo.perception.types import (
    NO_SIGNAL,
    FusedPerception,
    LaneEstimate,
    Perception,
    SignalEstimate,
    Track,
    new_record,
)

ACCEL_NOISE_STD_MPS2 = 3.0
"""Std of the white-noise acceleration of the motion model [m/s^2] (urban braking, turns)."""
BIRTH_VELOCITY_STD_MPS = 10.0
"""Velocity std of a new track [m/s]: nothing is known of its motion yet."""
CONFIRM_HITS = 3
"""Detected frames after which a track is confirmed [-]."""
DROP_AFTER_MISSES = 10
"""Consecutive misses that drop a confirmed track [frames] (0.5 s at 20 Hz)."""
TENTATIVE_DROP_AFTER_MISSES = 3
"""Consecutive misses that drop a tentative track [frames]."""
RANGE_MARGIN_M = 10.0
"""A track further than the detection range plus this is dropped [m]: it cannot be seen."""
EXISTENCE_PRIOR = 0.2
"""Existence before the first detection [-] (0.5 after it)."""
EXISTENCE_HIT_RATIO = 4.0
"""Likelihood ratio of a detection, object versus clutter [-]."""
EXISTENCE_ASSUMED_PD = 0.6
"""Detection probability assumed on a miss [-]: 0.999 falls to 0.91 in 5 misses, 0.21 in 9."""
EXISTENCE_BOUNDS = (0.01, 0.999)
"""Existence is kept within these [-]."""
YAW_SMOOTHING = 0.3
"""Weight of a new orientation measurement [-]."""
SIZE_SMOOTHING = 0.2
"""Weight of a new size measurement [-]."""
HEADING_MIN_SPEED_MPS = 1.0
"""Below this estimated speed the heading is the measured orientation [m/s]."""

LANE_HOLD_DECAY = 0.85
"""Lane confidence factor per frame held [-]."""
LANE_HOLD_STD_GROWTH_M = 0.05
"""Lane std added per frame held [m] (the ego moves laterally)."""
LANE_PRIOR = LaneEstimate(left_m=1.75, right_m=1.75, confidence=0.0, std_m=1.0)
"""Lane estimate before any measurement: a centred 3.5 m lane, no confidence."""

SIGNAL_FLATTEN = 0.03
"""Weight of the uniform distribution mixed into the signal belief per frame [-]."""
SIGNAL_NEW_LIGHT_JUMP_M = 5.0
"""Increase of the signal distance that means a new light [m]."""


FILTER = pack(
    kernels.FILTER_FIELDS,
    {
        "birth_velocity_std_mps": BIRTH_VELOCITY_STD_MPS,
        "existence_prior": EXISTENCE_PRIOR,
        "existence_hit_ratio": EXISTENCE_HIT_RATIO,
        "existence_assumed_pd": EXISTENCE_ASSUMED_PD,
        "existence_min": EXISTENCE_BOUNDS[0],
        "existence_max": EXISTENCE_BOUNDS[1],
        "confirm_hits": float(CONFIRM_HITS),
        "drop_after_misses": float(DROP_AFTER_MISSES),
        "tentative_drop_after_misses": float(TENTATIVE_DROP_AFTER_MISSES),
        "yaw_smoothing": YAW_SMOOTHING,
        "size_smoothing": SIZE_SMOOTHING,
        "heading_min_speed_mps": HEADING_MIN_SPEED_MPS,
    },
)
"""The track filter's constants the kernels take (:data:`~.kernels.FILTER_FIELDS`)."""

TrackReport = tuple[tuple[str, ...], np.ndarray, np.ndarray, np.ndarray]
"""What :meth:`Tracker.advance` reports, nearest first: the ids, the ``(n, 9)`` rows
(:data:`~.kernels.REPORT_FIELDS`), the read-only ``(n, 4, 4)`` covariances and the missed
frames (int64)."""


_warm = False


def warm_up() -> None:
    """Compile (or load from the cache) the sensor and track kernels now, not in a cycle.

    :class:`FusionStack` calls it on construction; only the first call in a process works.
    """
    global _warm
    if not _warm:
        kernels.warm_up(MODEL_PACK, FILTER)
        _warm = True


def _process_noise(dt: float) -> np.ndarray:
    q = ACCEL_NOISE_STD_MPS2**2
    a, b, c = q * dt**3 / 3.0, q * dt**2 / 2.0, q * dt
    return np.array([[a, 0, b, 0], [0, a, 0, b], [b, 0, c, 0], [0, b, 0, c]], dtype=float)


class Tracker:
    """Constant-velocity Kalman tracks of the detected objects (compiled over the tracks).

    The filter state lives in one array of track rows (:data:`~.kernels.TRACK_FIELDS`);
    :func:`~.kernels.track_cycle` runs a whole cycle on it. Association is by id, here.
    """

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        """Drop every track."""
        self._state = np.zeros((16, len(kernels.TRACK_FIELDS)))
        self._ids: list[str] = []
        self._index: dict[str, int] = {}
        self._dt = -1.0
        self._q = np.zeros((4, 4))

    def __len__(self) -> int:
        return len(self._ids)

    def step(
        self,
        dt: float,
        detections: Sequence[Detections],
        ego_x: float,
        ego_y: float,
        max_range_m: float,
    ) -> tuple[Track, ...]:
        """Predict, update with each sensor's detections in turn, manage the tracks.

        Args:
            dt: Time since the last step [s].
            detections: Detections per sensor, in fusion order.
            ego_x: Sensor easting [m] (for ranges).
            ego_y: Sensor northing [m].
            max_range_m: Tracks beyond this plus :data:`RANGE_MARGIN_M` are dropped [m].

        Returns:
            The tracks, nearest first.
        """
        report = self.advance(dt, detections, ego_x, ego_y, max_range_m)
        return FusedPerception.of(report, LANE_PRIOR, NO_SIGNAL, 0.0, False).tracks

    def advance(
        self,
        dt: float,
        detections: Sequence[Detections],
        ego_x: float,
        ego_y: float,
        max_range_m: float,
    ) -> TrackReport:
        """:meth:`step`, reporting the tracks as arrays (:data:`TrackReport`)."""
        if dt != self._dt:
            self._dt = dt
            self._q = _process_noise(dt)
        index, ids = self._index, self._ids
        count = len(ids)
        slots = []
        for det in detections:
            for tid in det.ids:
                i = index.get(tid)
                if i is None:  # a birth: the next free row
                    i = index[tid] = len(ids)
                    ids.append(tid)
                slots.append(i)
        if len(ids) > len(self._state):
            grown = np.zeros((2 * len(ids), len(kernels.TRACK_FIELDS)))
            grown[:count] = self._state[:count]
            self._state = grown
        rows = [det.rows for det in detections if len(det)]
        kept, keep, report, covariance, counts = kernels.track_cycle(
            self._state,
            count,
            dt,
            self._q,
            np.array(slots, dtype=np.int64),
            rows[0] if len(rows) == 1 else _EMPTY_ROWS if not rows else np.concatenate(rows),
            ego_x,
            ego_y,
            max_range_m + RANGE_MARGIN_M,
            FILTER,
        )
        if kept != len(ids):
            ids = self._ids = [tid for tid, k in zip(ids, keep.tolist(), strict=True) if k]
            self._index = {tid: i for i, tid in enumerate(ids)}
        covariance.flags.writeable = False
        return tuple([ids[i] for i in counts[1].tolist()]), report, covariance, counts[0]


_EMPTY_ROWS = np.zeros((0, len(kernels.DETECTION_FIELDS)))


_LANE_FIELDS = tuple(f.name for f in fields(LaneEstimate))
_SIGNAL_FIELDS = tuple(f.name for f in fields(SignalEstimate))


class LaneFilter:
    """Latest lane measurement, held with decaying confidence when none arrives."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        """Forget the estimate."""
        self.estimate = LANE_PRIOR

    def step(self, measurement: LaneMeasurement | None) -> LaneEstimate:
        """Take a measurement (None: lost frame or no markings found)."""
        if measurement is not None:
            m = measurement
            values = (m.left_m, m.right_m, m.quality, m.std_m)
        else:
            e = self.estimate
            held = (e.confidence * LANE_HOLD_DECAY, e.std_m + LANE_HOLD_STD_GROWTH_M)
            values = (e.left_m, e.right_m, *held)
        self.estimate = new_record(LaneEstimate, _LANE_FIELDS, values)
        return self.estimate


class SignalFilter:
    """Discrete Bayes filter of the next traffic light's state."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        """Forget the belief."""
        self._belief = (1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0)
        self._distance = math.inf

    def step(
        self,
        present: bool,
        distance_m: float,
        likelihood: tuple[float, float, float] | None,
    ) -> SignalEstimate:
        """Predict and, with a reading, update the belief.

        Args:
            present: A signal is ahead.
            distance_m: Distance to it [m].
            likelihood: The classifier's likelihood of its reading under red, amber, green;
                None without a reading this cycle.
        """
        if not present:
            self.clear()
            return NO_SIGNAL
        if distance_m > self._distance + SIGNAL_NEW_LIGHT_JUMP_M:
            self._belief = (1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0)
        self._distance = distance_m
        w = SIGNAL_FLATTEN / 3.0
        b = [(1.0 - SIGNAL_FLATTEN) * p + w for p in self._belief]
        if likelihood is not None:
            b = [p * q for p, q in zip(b, likelihood, strict=True)]
            total = b[0] + b[1] + b[2]
            b = [p / total for p in b] if total > 0 else [1.0 / 3.0] * 3
        self._belief = (b[0], b[1], b[2])
        values = (b[0], b[1], b[2], max(b), likelihood is not None)
        return new_record(SignalEstimate, _SIGNAL_FIELDS, values)


class FusionStack:
    """The onboard perception: sensor models and fusion, one instance per episode stream.

    Args:
        settings: Sensor settings at the start.
        seed: Seed of the random streams (see :meth:`reset`).
    """

    def __init__(self, settings: SensorSettings = NOMINAL, seed: int = 0) -> None:
        if not isinstance(settings, SensorSettings):
            raise TypeError(f"settings must be SensorSettings, not {type(settings).__name__}")
        warm_up()
        self._settings = settings
        self.sensors = SensorSuite(seed)
        self.tracker = Tracker()
        self.lane = LaneFilter()
        self.signal = SignalFilter()
        self.last_frame: SensorFrame | None = None
        self.reset(seed)

    @property
    def settings(self) -> SensorSettings:
        """The settings the next :meth:`update` uses."""
        return self._settings

    def reset(self, seed: int) -> None:
        """Start a new episode: re-seed, drop all tracks and estimates (settings stay)."""
        self.sensors.reset(seed)
        self.tracker.clear()
        self.lane.clear()
        self.signal.clear()
        self.last_frame = None

    def set_settings(self, settings: SensorSettings) -> None:
        """Change the sensor conditions from the next :meth:`update` on.

        Unannounced: the tracks and estimates carry on, only the sensor models see the
        change.
        """
        if not isinstance(settings, SensorSettings):
            raise TypeError(f"settings must be SensorSettings, not {type(settings).__name__}")
        self._settings = settings

    def update(
        self,
        agents: Sequence,
        ego_x: float,
        ego_y: float,
        ego_yaw: float,
        lane_truth: tuple[float, float, float],
        signal_truth: tuple[str, float] | None,
        dt: float = CONTROL_PERIOD_S,
        *,
        boxes: np.ndarray | None = None,
    ) -> Perception:
        """One control cycle: sense the ground truth, fuse, report.

        Args:
            agents: Objects with the ``Agent`` attributes vehicle_id, x, y (centre), yaw,
                length, width (ground truth).
            ego_x: Sensor position (the ego's reference point), east [m].
            ego_y: Sensor position, north [m].
            ego_yaw: Ego heading [rad].
            lane_truth: True (left boundary offset [m], right offset [m], path curvature
                [1/m]).
            signal_truth: True (SUMO link-state char, distance [m]) of the next signal, or
                None where there is none.
            dt: Time since the last update [s].
            boxes: The agents' ``(n, 5)`` float64 (x, y, yaw, length, width), C-contiguous,
                where the caller has them (else built from ``agents``).

        Returns:
            A :class:`~.types.FusedPerception` (its Track objects built on first use).

        Raises:
            ValueError: for an unknown signal state, a non-positive dt, or boxes of
                another shape than (len(agents), 5).
        """
        if not dt > 0:
            raise ValueError(f"dt must be positive, not {dt!r}")
        ids = [a.vehicle_id for a in agents]
        if boxes is None:
            boxes = np.array([(a.x, a.y, a.yaw, a.length, a.width) for a in agents], dtype=float)
            boxes = boxes.reshape(len(ids), 5)
        elif boxes.shape != (len(ids), 5):
            raise ValueError(f"boxes must have the shape {(len(ids), 5)}, not {boxes.shape}")
        else:  # the kernels are compiled for C-contiguous float64 (a no-op for such boxes)
            boxes = np.ascontiguousarray(boxes, dtype=np.float64)
        frame = self.sensors.observe(
            ids, boxes, ego_x, ego_y, ego_yaw, lane_truth, signal_truth, self._settings
        )
        self.last_frame = frame
        report = self.tracker.advance(
            dt, (frame.lidar, frame.camera), ego_x, ego_y, frame.detection_range_m
        )
        signal = self.signal.step(
            frame.signal_present, frame.signal_distance_m, frame.signal_likelihood
        )
        lane = self.lane.step(frame.lane)
        return FusedPerception.of(
            report, lane, signal, frame.detection_range_m, frame.camera_frame_lost
        )
