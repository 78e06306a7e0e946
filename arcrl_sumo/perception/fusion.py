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

import numpy as np

from arcrl_sumo.contract.control import CONTROL_PERIOD_S
from arcrl_sumo.perception.sensors import (
    NOMINAL,
    Detections,
    LaneMeasurement,
    SensorFrame,
    SensorSettings,
    SensorSuite,
)
from arcrl_sumo.perception.types import (
    NO_SIGNAL,
    LaneEstimate,
    Perception,
    SignalEstimate,
    Track,
    new_track,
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


_COFACTOR_SIGNS = np.array([[1.0, -1.0], [-1.0, 1.0]])
_SHAPE_SMOOTHING = np.array([YAW_SMOOTHING, SIZE_SMOOTHING, SIZE_SMOOTHING])


def _process_noise(dt: float) -> np.ndarray:
    q = ACCEL_NOISE_STD_MPS2**2
    a, b, c = q * dt**3 / 3.0, q * dt**2 / 2.0, q * dt
    return np.array([[a, 0, b, 0], [0, a, 0, b], [b, 0, c, 0], [0, b, 0, c]], dtype=float)


def _transition(dt: float) -> np.ndarray:
    return np.array([[1, 0, dt, 0], [0, 1, 0, dt], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float)


class Tracker:
    """Constant-velocity Kalman tracks of the detected objects (batched over tracks)."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        """Drop every track."""
        self._x = np.zeros((0, 4))
        self._p = np.zeros((0, 4, 4))
        self._shape = np.zeros((0, 3))  # measured yaw, length, width (smoothed)
        self._hits = np.zeros(0, dtype=np.int64)
        self._missed = np.zeros(0, dtype=np.int64)
        self._existence = np.zeros(0)
        self._ids: list[str] = []
        self._index: dict[str, int] = {}
        self._dt = -1.0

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
        if dt != self._dt:
            self._dt = dt
            self._f = _transition(dt)
            self._q = _process_noise(dt)
        if self._ids:
            self._x[:, :2] += dt * self._x[:, 2:]
            self._p = self._f @ self._p @ self._f.T + self._q
        detected = np.zeros(len(self._ids), dtype=bool)
        for det in detections:
            if len(det):
                detected = self._update(det, detected)
        if self._ids:
            self._manage(detected, ego_x, ego_y, max_range_m)
        return self._tracks(ego_x, ego_y)

    def _update(self, det: Detections, detected: np.ndarray) -> np.ndarray:
        index = self._index
        rows, tracks, new = [], [], []
        for k, tid in enumerate(det.ids):
            i = index.get(tid)
            if i is None:
                new.append(k)
            else:
                rows.append(k)
                tracks.append(i)
        if rows:
            if new:
                cov, xy, measured = det.covariance[rows], det.xy[rows], det.shape[rows]
            else:
                cov, xy, measured = det.covariance, det.xy, det.shape
            # every track, in order (the common case): whole arrays, no gather / scatter
            idx = slice(None) if tracks == list(range(len(self._ids))) else np.array(tracks)
            p = self._p[idx]
            s = p[:, :2, :2] + cov
            det_s = s[:, 0, 0] * s[:, 1, 1] - s[:, 0, 1] * s[:, 1, 0]
            # 2x2 inverse: swap the diagonal, negate the off-diagonal, divide by det
            gain = p[:, :, :2] @ (s[:, ::-1, ::-1] * _COFACTOR_SIGNS / det_s[:, None, None])
            innovation = xy - self._x[idx, :2]
            self._x[idx] += (gain @ innovation[:, :, None])[:, :, 0]
            p = p - gain @ p[:, :2, :]
            self._p[idx] = 0.5 * (p + p.transpose(0, 2, 1))
            shape = self._shape[idx]
            err = measured - shape
            err[:, 0] = (err[:, 0] + np.pi) % (2.0 * np.pi) - np.pi
            self._shape[idx] = shape + _SHAPE_SMOOTHING * err
            detected[idx] = True
        if new:
            m = len(new)
            x = np.zeros((m, 4))
            x[:, :2] = det.xy[new]
            p = np.zeros((m, 4, 4))
            p[:, :2, :2] = det.covariance[new]
            p[:, 2, 2] = p[:, 3, 3] = BIRTH_VELOCITY_STD_MPS**2
            self._x = np.concatenate((self._x, x))
            self._p = np.concatenate((self._p, p))
            self._shape = np.concatenate((self._shape, det.shape[new]))
            self._hits = np.concatenate((self._hits, np.zeros(m, dtype=np.int64)))
            self._missed = np.concatenate((self._missed, np.zeros(m, dtype=np.int64)))
            self._existence = np.concatenate((self._existence, np.full(m, EXISTENCE_PRIOR)))
            for k in new:
                index[det.ids[k]] = len(self._ids)
                self._ids.append(det.ids[k])
            detected = np.concatenate((detected, np.ones(m, dtype=bool)))
        return detected

    def _manage(self, detected: np.ndarray, ego_x: float, ego_y: float, max_range: float):
        e = self._existence
        ratio, pd = EXISTENCE_HIT_RATIO, EXISTENCE_ASSUMED_PD
        e = np.where(detected, e * ratio / (e * ratio + 1.0 - e), e * (1.0 - pd) / (1.0 - e * pd))
        self._existence = np.clip(e, *EXISTENCE_BOUNDS)
        self._hits += detected
        self._missed = np.where(detected, 0, self._missed + 1)
        limit = np.where(self._hits >= CONFIRM_HITS, DROP_AFTER_MISSES, TENTATIVE_DROP_AFTER_MISSES)
        reach = max_range + RANGE_MARGIN_M
        near = (self._x[:, 0] - ego_x) ** 2 + (self._x[:, 1] - ego_y) ** 2 <= reach * reach
        keep = (self._missed < limit) & near
        if not keep.all():
            self._x = self._x[keep]
            self._p = self._p[keep]
            self._shape = self._shape[keep]
            self._hits = self._hits[keep]
            self._missed = self._missed[keep]
            self._existence = self._existence[keep]
            self._ids = [tid for tid, k in zip(self._ids, keep.tolist(), strict=True) if k]
            self._index = {tid: i for i, tid in enumerate(self._ids)}

    def _tracks(self, ego_x: float, ego_y: float) -> tuple[Track, ...]:
        if not self._ids:
            return ()
        cov = self._p.copy()
        cov.flags.writeable = False
        states = self._x.tolist()
        shapes = self._shape.tolist()
        existence = self._existence.tolist()
        missed = self._missed.tolist()
        var_v = (cov[:, 2, 2] + cov[:, 3, 3]).tolist()
        order = sorted(
            range(len(states)),
            key=lambda i: (states[i][0] - ego_x) ** 2 + (states[i][1] - ego_y) ** 2,
        )
        out = []
        for i in order:
            x, y, vx, vy = states[i]
            yaw, length, width = shapes[i]
            yaw = (yaw + math.pi) % (2.0 * math.pi) - math.pi
            speed = math.hypot(vx, vy)
            if speed > max(HEADING_MIN_SPEED_MPS, 2.0 * math.sqrt(var_v[i])):
                yaw = math.atan2(vy, vx)
            # new_track: Track(...) without the frozen dataclass's per-field setattr (a
            # few us per track, every cycle).
            out.append(
                new_track(
                    (
                        self._ids[i],
                        x,
                        y,
                        vx,
                        vy,
                        yaw,
                        length,
                        width,
                        cov[i],
                        existence[i],
                        missed[i],
                    )
                )
            )
        return tuple(out)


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
            self.estimate = LaneEstimate(
                measurement.left_m, measurement.right_m, measurement.quality, measurement.std_m
            )
        else:
            e = self.estimate
            self.estimate = LaneEstimate(
                e.left_m,
                e.right_m,
                e.confidence * LANE_HOLD_DECAY,
                e.std_m + LANE_HOLD_STD_GROWTH_M,
            )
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
        return SignalEstimate(b[0], b[1], b[2], max(b), likelihood is not None)


class FusionStack:
    """The onboard perception: sensor models and fusion, one instance per episode stream.

    Args:
        settings: Sensor settings at the start.
        seed: Seed of the random streams (see :meth:`reset`).
    """

    def __init__(self, settings: SensorSettings = NOMINAL, seed: int = 0) -> None:
        if not isinstance(settings, SensorSettings):
            raise TypeError(f"settings must be SensorSettings, not {type(settings).__name__}")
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

        Raises:
            ValueError: for an unknown signal state or a non-positive dt.
        """
        if not dt > 0:
            raise ValueError(f"dt must be positive, not {dt!r}")
        ids = [a.vehicle_id for a in agents]
        boxes = np.array([(a.x, a.y, a.yaw, a.length, a.width) for a in agents], dtype=float)
        boxes = boxes.reshape(len(ids), 5)
        frame = self.sensors.observe(
            ids, boxes, ego_x, ego_y, ego_yaw, lane_truth, signal_truth, self._settings
        )
        self.last_frame = frame
        tracks = self.tracker.step(
            dt, (frame.lidar, frame.camera), ego_x, ego_y, frame.detection_range_m
        )
        return Perception(
            tracks=tracks,
            lane=self.lane.step(frame.lane),
            signal=self.signal.step(
                frame.signal_present, frame.signal_distance_m, frame.signal_likelihood
            ),
            detection_range_m=frame.detection_range_m,
            camera_frame_lost=frame.camera_frame_lost,
        )
