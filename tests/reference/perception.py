"""Plain numpy references of the fusion stack's kernels (:mod:`arcrl_sumo.perception.kernels`).

The sensor models and the track filter as they were written before the kernels: numpy over
the objects of a frame (occlusion by broadcasting over object pairs, the Kalman predict and
update batched over tracks), unchanged in substance. :class:`ReferenceSensorSuite` and
:class:`ReferenceTracker` stand in for :class:`~arcrl_sumo.perception.SensorSuite` and
:class:`~arcrl_sumo.perception.Tracker` (:func:`reference_stack`);
tests/test_perception_kernels.py pins the compiled stack to them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from arcrl_sumo.perception.fusion import (
    ACCEL_NOISE_STD_MPS2,
    BIRTH_VELOCITY_STD_MPS,
    CONFIRM_HITS,
    DROP_AFTER_MISSES,
    EXISTENCE_ASSUMED_PD,
    EXISTENCE_BOUNDS,
    EXISTENCE_HIT_RATIO,
    EXISTENCE_PRIOR,
    HEADING_MIN_SPEED_MPS,
    RANGE_MARGIN_M,
    SIZE_SMOOTHING,
    TENTATIVE_DROP_AFTER_MISSES,
    YAW_SMOOTHING,
    FusionStack,
)
from arcrl_sumo.perception.sensors import (
    BLUR_MAX_HALF_WIDTH_RAD,
    BLUR_NOISE_GAIN,
    CAMERA_HALF_FOV_RAD,
    CAMERA_LUMINANCE_NOISE_GAIN,
    CAMERA_RANGE_STD_M,
    CAMERA_SIZE_STD_M,
    CAMERA_TANGENTIAL_STD_M,
    CAMERA_YAW_STD_RAD,
    EMPTY_DETECTIONS,
    GHOST_LATERAL_STD_M,
    GHOST_MAX_PROBABILITY,
    GHOST_OFFSET_M,
    GHOST_RAIN_THRESHOLD,
    LANE_FAIL_MAX,
    LANE_NOISE_GAIN,
    LANE_REGION_HALF_ANGLE_RAD,
    LANE_STD_NOMINAL_M,
    LIDAR_RAIN_NOISE_GAIN,
    LIDAR_RANGE_STD_M,
    LIDAR_SIZE_STD_M,
    LIDAR_TANGENTIAL_STD_M,
    LIDAR_YAW_STD_RAD,
    OCCLUSION_NOISE_GAIN,
    OCCLUSION_RAYS,
    SIGNAL_BEARING_RAD,
    Detections,
    Geometry,
    LaneMeasurement,
    SensorFrame,
    SensorSettings,
    SensorSuite,
    _camera_probability,
    _wrap,
    effective_detection_range,
    lane_degradation,
    lidar_dropout_probability,
    occlusion_factor,
    signal_class,
    signal_confusion,
    signal_error_probability,
)
from arcrl_sumo.perception.types import Track, new_track

_RAY_OFFSETS = (np.arange(OCCLUSION_RAYS) + 0.5) / OCCLUSION_RAYS
_CORNER_L = 0.5 * np.array([1.0, 1.0, -1.0, -1.0])
_CORNER_W = 0.5j * np.array([1.0, -1.0, 1.0, -1.0])
_TANGENT_SIGNS = np.array([-1.0, 1.0])
_SHAPE_FLOOR = np.array([-np.inf, 0.5, 0.3])


def _detections(ids, xy, covariance, shape) -> Detections:
    """Detections from the arrays the reference computes (one row per detection)."""
    rows = np.column_stack((xy, covariance.reshape(-1, 4), shape))
    return Detections(tuple(ids), rows)


_COFACTOR_SIGNS = np.array([[1.0, -1.0], [-1.0, 1.0]])
_SHAPE_SMOOTHING = np.array([YAW_SMOOTHING, SIZE_SMOOTHING, SIZE_SMOOTHING])


def geometry_reference(boxes: np.ndarray, ego_x: float, ego_y: float, ego_yaw: float) -> Geometry:
    """Ranges, bearings and visible fractions of oriented boxes seen from the ego sensor.

    Occlusion: :data:`OCCLUSION_RAYS` rays are cast at evenly spaced bearings across the
    angular extent of each box (its corners' bearings); a ray is blocked by another box
    whose centre is nearer and whose angular extent covers the ray's bearing. For convex
    boxes that do not overlap this is the 2-D line-of-sight test.

    Args:
        boxes: ``(n, 5)`` array of centre x, centre y, yaw, length, width.
        ego_x: Sensor easting [m].
        ego_y: Sensor northing [m].
        ego_yaw: Ego heading [rad].
    """
    dx = boxes[:, 0] - ego_x
    dy = boxes[:, 1] - ego_y
    z = dx + 1j * dy  # positions as complex numbers: rotations are products
    r = np.abs(z)
    if r.min(initial=1.0) < 0.1:  # an object on the sensor: keep its bearing defined
        z = np.where(r < 0.1, 0.1 + 0j, z)
        r = np.maximum(r, 0.1)
    bearing = np.angle(z)
    if len(r) < 2:
        visible = np.ones(len(r))
    else:
        heading = np.exp(1j * boxes[:, 2])[:, None]
        corners = heading * (boxes[:, 3:4] * _CORNER_L + boxes[:, 4:5] * _CORNER_W)
        rel = np.angle(1.0 + corners / z[:, None])  # corner bearings from the centre's
        lo, hi = rel.min(axis=1), rel.max(axis=1)
        rays = lo[:, None] + (hi - lo)[:, None] * _RAY_OFFSETS  # (n, k), rel. to own centre
        delta = _wrap(bearing[None, :] - bearing[:, None])  # [i, j]: j's centre from i's
        nearer = (r[None, :] < r[:, None])[:, None, :]  # [i, j]: j is nearer than i
        ray = rays[:, :, None]
        blocked = (ray >= (delta + lo)[:, None, :]) & (ray <= (delta + hi)[:, None, :])
        visible = 1.0 - (blocked & nearer).any(axis=2).mean(axis=1)
    return Geometry(dx, dy, r, bearing, _wrap(bearing - ego_yaw), visible)


class ReferenceSensorSuite(SensorSuite):
    """The sensor front-ends with their random streams.

    Args:
        seed: Seed of the random streams.
    """

    def __init__(self, seed: int = 0) -> None:
        self.reset(seed)

    def reset(self, seed: int) -> None:
        """Re-seed the streams and restart the ghost numbering."""
        streams = np.random.SeedSequence(seed).spawn(5)
        self._lidar, self._camera, self._ghost, self._lane, self._signal = (
            np.random.Generator(np.random.PCG64(s)) for s in streams
        )
        self._ghosts = 0

    def observe(
        self,
        ids: Sequence[str],
        boxes: np.ndarray,
        ego_x: float,
        ego_y: float,
        ego_yaw: float,
        lane_truth: tuple[float, float, float],
        signal_truth: tuple[str, float] | None,
        settings: SensorSettings,
    ) -> SensorFrame:
        """:meth:`arcrl_sumo.perception.sensors.SensorSuite.observe`, in numpy."""
        det_range = effective_detection_range(settings)
        geo = geometry_reference(boxes, ego_x, ego_y, ego_yaw)
        r, vis = geo.range_m, geo.visible_fraction
        in_range = r <= det_range
        occ = occlusion_factor(vis)
        occ_noise = 1.0 + OCCLUSION_NOISE_GAIN * (1.0 - vis)
        radial = np.column_stack((geo.dx / r, geo.dy / r))
        axes = _Axes(radial)
        lidar, hit = self._detect_lidar(ids, boxes, r, in_range, occ, occ_noise, axes, settings)
        camera, lost, blur_centre, blur_half = self._detect_camera(
            ids, boxes, geo, in_range, occ, occ_noise, axes, settings
        )
        lidar = self._add_ghosts(lidar, hit, boxes, radial, ego_x, ego_y, settings)
        lane = self._measure_lane(lane_truth, lost, blur_centre, blur_half, settings)
        likelihood, present, distance = self._read_signal(
            signal_truth, lost, det_range, blur_centre, blur_half, settings
        )
        return SensorFrame(det_range, lidar, camera, lost, vis, lane, likelihood, present, distance)

    def _detect_lidar(
        self, ids, boxes, r, in_range, occ, occ_noise, axes: _Axes, settings: SensorSettings
    ) -> tuple[Detections, np.ndarray]:
        """Lidar detections and the hit mask (before ghosts)."""
        n = len(ids)
        rain = settings.rain_intensity

        # lidar
        u_lidar = self._lidar.random(n)
        z_lidar = self._lidar.standard_normal((n, 5))
        p_lidar = (1.0 - lidar_dropout_probability(r, settings)) * occ
        hit = in_range & (u_lidar < p_lidar)
        noise = (1.0 + LIDAR_RAIN_NOISE_GAIN * rain) * occ_noise
        lidar = axes.detections(
            ids,
            boxes,
            hit,
            (LIDAR_RANGE_STD_M[0] + LIDAR_RANGE_STD_M[1] * r) * noise,
            (LIDAR_TANGENTIAL_STD_M[0] + LIDAR_TANGENTIAL_STD_M[1] * r) * noise,
            z_lidar,
            _LIDAR_SHAPE_STD,
        )
        return lidar, hit

    def _detect_camera(
        self,
        ids,
        boxes,
        geo: Geometry,
        in_range,
        occ,
        occ_noise,
        axes: _Axes,
        settings: SensorSettings,
    ) -> tuple[Detections, bool, float, float]:
        """Camera detections, whether the frame was lost, the blurred sector's centre, half."""
        n = len(ids)
        r = geo.range_m

        # camera: frame loss, blurred sector, detections
        u_cam = self._camera.random(n + 2)
        z_cam = self._camera.standard_normal((n, 5))
        lost = bool(u_cam[0] < settings.camera_dropout)
        blur_centre = float(2.0 * u_cam[1] - 1.0) * CAMERA_HALF_FOV_RAD
        blur_half = BLUR_MAX_HALF_WIDTH_RAD * settings.camera_blur
        if lost or n == 0:
            camera = EMPTY_DETECTIONS
        else:
            rel = geo.relative_bearing_rad
            in_blur = np.abs(rel - blur_centre) <= blur_half
            in_fov = np.abs(rel) <= CAMERA_HALF_FOV_RAD
            p_cam = _camera_probability(r, settings, in_blur, occ)
            seen = in_range & in_fov & (u_cam[2:] < p_cam)
            noise = (
                (1.0 + CAMERA_LUMINANCE_NOISE_GAIN * (1.0 - settings.camera_luminance))
                * np.where(in_blur, 1.0 + BLUR_NOISE_GAIN * settings.camera_blur, 1.0)
                * occ_noise
            )
            camera = axes.detections(
                ids,
                boxes,
                seen,
                (CAMERA_RANGE_STD_M[0] + CAMERA_RANGE_STD_M[1] * r) * noise,
                (CAMERA_TANGENTIAL_STD_M[0] + CAMERA_TANGENTIAL_STD_M[1] * r) * noise,
                z_cam,
                _CAMERA_SHAPE_STD,
            )
        return camera, lost, blur_centre, blur_half

    def _add_ghosts(self, lidar, hit, boxes, radial, ego_x, ego_y, settings) -> Detections:
        u = self._ghost.random(len(hit))
        rain = settings.rain_intensity
        if rain <= GHOST_RAIN_THRESHOLD:
            return lidar
        p = GHOST_MAX_PROBABILITY * (rain - GHOST_RAIN_THRESHOLD) / (1.0 - GHOST_RAIN_THRESHOLD)
        source = np.flatnonzero(hit & (u < p))
        g = len(source)
        if g == 0:
            return lidar
        offset = self._ghost.uniform(*GHOST_OFFSET_M, size=g)
        lateral = GHOST_LATERAL_STD_M * self._ghost.standard_normal(g)
        shrink = self._ghost.uniform(0.5, 1.0, size=(g, 2))
        axes = _Axes(radial[source])
        xy = boxes[source, :2] + offset[:, None] * axes.radial + lateral[:, None] * axes.tangential
        rg = np.hypot(xy[:, 0] - ego_x, xy[:, 1] - ego_y)
        noise = 1.0 + LIDAR_RAIN_NOISE_GAIN * rain
        sr = (LIDAR_RANGE_STD_M[0] + LIDAR_RANGE_STD_M[1] * rg) * noise
        st = (LIDAR_TANGENTIAL_STD_M[0] + LIDAR_TANGENTIAL_STD_M[1] * rg) * noise
        shape = boxes[source, 2:5].copy()
        shape[:, 1:] *= shrink
        ids = tuple(f"ghost{self._ghosts + k}" for k in range(g))
        self._ghosts += g
        return _detections(
            lidar.ids + ids,
            np.concatenate((lidar.xy, xy)),
            np.concatenate((lidar.covariance, axes.covariance(sr, st))),
            np.concatenate((lidar.shape, shape)),
        )

    def _measure_lane(
        self, truth, lost: bool, blur_centre: float, blur_half: float, settings
    ) -> LaneMeasurement | None:
        u = self._lane.random()
        z = self._lane.standard_normal(2)
        if lost:
            return None
        left, right, curvature = truth
        a = LANE_REGION_HALF_ANGLE_RAD
        overlap = max(0.0, min(a, blur_centre + blur_half) - max(-a, blur_centre - blur_half))
        d = lane_degradation(settings, curvature, overlap / (2.0 * a))
        quality = math.exp(-d)
        if u < LANE_FAIL_MAX * (1.0 - quality):
            return None
        std = LANE_STD_NOMINAL_M * (1.0 + LANE_NOISE_GAIN * d)
        return LaneMeasurement(
            max(0.0, left + std * float(z[0])), max(0.0, right + std * float(z[1])), std, quality
        )

    def _read_signal(self, truth, lost, det_range, blur_centre, blur_half, settings):
        u = self._signal.random()
        if truth is None:
            return None, False, math.inf
        state, distance = truth
        true_class = signal_class(state)
        if true_class is None:
            return None, False, math.inf
        distance = max(0.0, float(distance))
        if lost or distance > det_range:
            return None, True, distance
        in_blur = abs(SIGNAL_BEARING_RAD - blur_centre) <= blur_half
        confusion = signal_confusion(signal_error_probability(distance, settings, in_blur))
        # inverse CDF with the true class first: a larger error only turns right into wrong
        order = (true_class, *(k for k in range(3) if k != true_class))
        cumulative = 0.0
        label = order[-1]
        for k in order:
            cumulative += confusion[true_class, k]
            if u < cumulative:
                label = k
                break
        column = confusion[:, label]
        return (float(column[0]), float(column[1]), float(column[2])), True, distance


_LIDAR_SHAPE_STD = np.array([LIDAR_YAW_STD_RAD, LIDAR_SIZE_STD_M, LIDAR_SIZE_STD_M])
_CAMERA_SHAPE_STD = np.array([CAMERA_YAW_STD_RAD, CAMERA_SIZE_STD_M, CAMERA_SIZE_STD_M])


class _Axes:
    """Radial and tangential unit vectors of objects seen from the sensor.

    With their outer products, which turn radial / tangential stds into world covariances.
    """

    def __init__(self, radial: np.ndarray) -> None:
        self.radial = radial
        self.tangential = radial[:, ::-1] * _TANGENT_SIGNS
        self._rr = radial[:, :, None] * radial[:, None, :]
        self._tt = self.tangential[:, :, None] * self.tangential[:, None, :]

    def covariance(self, sr: np.ndarray, st: np.ndarray) -> np.ndarray:
        """``(n, 2, 2)`` covariances of radial std ``sr`` and tangential std ``st``."""
        return (sr * sr)[:, None, None] * self._rr + (st * st)[:, None, None] * self._tt

    def detections(self, ids, boxes, mask, sr, st, z, shape_std) -> Detections:
        """Noisy detections of the objects in ``mask`` (standard normals ``z``, (n, 5))."""
        idx = np.flatnonzero(mask)
        if len(idx) == 0:
            return EMPTY_DETECTIONS
        xy = boxes[:, :2] + (z[:, 0] * sr)[:, None] * self.radial
        xy += (z[:, 1] * st)[:, None] * self.tangential
        shape = np.maximum(boxes[:, 2:5] + z[:, 2:5] * shape_std, _SHAPE_FLOOR)
        return _detections(
            tuple(ids[k] for k in idx.tolist()),
            xy[idx],
            self.covariance(sr, st)[idx],
            shape[idx],
        )


def _process_noise(dt: float) -> np.ndarray:
    q = ACCEL_NOISE_STD_MPS2**2
    a, b, c = q * dt**3 / 3.0, q * dt**2 / 2.0, q * dt
    return np.array([[a, 0, b, 0], [0, a, 0, b], [b, 0, c, 0], [0, b, 0, c]], dtype=float)


def _transition(dt: float) -> np.ndarray:
    return np.array([[1, 0, dt, 0], [0, 1, 0, dt], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float)


class ReferenceTracker:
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
        """:meth:`arcrl_sumo.perception.fusion.Tracker.step`, in numpy."""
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

    def advance(self, dt, detections, ego_x, ego_y, max_range_m):
        """:meth:`step` as a :data:`arcrl_sumo.perception.fusion.TrackReport`."""
        tracks = self.step(dt, detections, ego_x, ego_y, max_range_m)
        rows = np.array(
            [
                (t.x_m, t.y_m, t.vx_mps, t.vy_mps, t.yaw_rad, t.length_m, t.width_m,
                 t.position_std_m, t.existence)
                for t in tracks
            ],
            dtype=np.float64,
        ).reshape(len(tracks), 9)  # fmt: skip
        covariance = np.array([t.covariance for t in tracks]).reshape(len(tracks), 4, 4)
        covariance.flags.writeable = False
        missed = np.array([t.missed_frames for t in tracks], dtype=np.int64)
        return tuple(t.track_id for t in tracks), rows, covariance, missed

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


def reference_stack(settings: SensorSettings, seed: int) -> FusionStack:
    """A :class:`FusionStack` with the reference sensors and tracker in place of the kernels."""
    stack = FusionStack(settings, seed)
    stack.sensors = ReferenceSensorSuite(seed)
    stack.tracker = ReferenceTracker()
    stack.reset(seed)
    return stack
