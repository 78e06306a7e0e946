"""Compiled (numba) kernels of the sensor models and the track filter (cached on disk).

A control cycle of the fusion stack works on a dozen objects: with numpy each operation
costs about a microsecond of call overhead whatever its size, and a cycle made of a few
hundred of them spent most of its time there. These kernels do the same arithmetic in
compiled scalar loops, so a cycle makes two compiled calls (:func:`sense`, then
:func:`track_cycle`) around the random draws and the id bookkeeping, which stay in Python.
The models are those of :mod:`~.sensors` and :mod:`~.fusion`, whose docstrings describe
them; ``tests/test_perception_kernels.py`` pins the kernels to the plain numpy
formulation they replace (``tests/reference/perception.py``).

The operations run in the numpy formulation's order, without fast-math, on the same C
library functions (``hypot``, ``atan2``, ``exp``, ``cos``, ``sin``; numpy's complex
division is written out with its algorithm). What numpy computes through its SIMD loops
(the complex products of the corner bearings, the batched 4x4 products of the Kalman
predict and update) may use fused multiply-adds there, so the kernels agree with it to the
last bits, not bitwise (the tests' tolerance says how close).

Layouts shared with the Python side:

- sensor constants (:data:`SENSOR_FIELDS`): what the settings of a cycle fix;
- a geometry row (:data:`GEOMETRY_FIELDS`): one per object;
- a detection row (:data:`DETECTION_FIELDS`): measured centre, its 2x2 covariance (row
  major) and the measured orientation, length and width;
- a track row (:data:`TRACK_FIELDS`): the filter state, its 4x4 covariance (row major),
  the smoothed box, hit and miss counts, existence;
- a reported track row (:data:`REPORT_FIELDS`): what a :class:`~.types.Track` holds besides
  its id and covariance, and the position std the observation uses.

:func:`warm_up` runs each kernel once on tiny inputs, so compiling (or loading the cache)
does not land in the first control cycle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from arcrl_sumo.contract.packs import check_fields

SENSOR_FIELDS = (
    "detection_range_m", "lidar_gain", "rain_intensity", "camera_luminance", "camera_blur",
    "camera_dropout",
)  # fmt: skip
"""Entries of the sensor constants of :func:`sense`, in order (``lidar_gain``: the gain of
the lidar's range curve, see :func:`~.sensors.lidar_dropout_probability`)."""

GEOMETRY_FIELDS = (
    "dx_m", "dy_m", "range_m", "bearing_rad", "relative_bearing_rad", "visible_fraction",
    "radial_x", "radial_y",
)  # fmt: skip
"""Columns of a geometry row, in order (``radial_*``: the unit vector from the sensor)."""

DETECTION_FIELDS = ("x", "y", "c00", "c01", "c10", "c11", "yaw", "length", "width")
"""Columns of a detection row, in order [m, m^2, rad]."""

TRACK_FIELDS = (
    "x", "y", "vx", "vy",
    "p00", "p01", "p02", "p03", "p10", "p11", "p12", "p13",
    "p20", "p21", "p22", "p23", "p30", "p31", "p32", "p33",
    "yaw", "length", "width", "hits", "missed", "existence",
)  # fmt: skip
"""Columns of a track row, in order (the state, its covariance, the smoothed measured box,
the counts as floats, existence)."""

REPORT_FIELDS = (
    "x_m", "y_m", "vx_mps", "vy_mps", "yaw_rad", "length_m", "width_m", "position_std_m",
    "existence",
)  # fmt: skip
"""Columns of a reported track row, in order: the objects the observation's Frenet rows
are built from (``arcrl_sumo.env.observation``)."""

MODEL_FIELDS = (
    "max_range_m", "lidar_nominal_dropout", "lidar_max_dropout", "lidar_range_exponent",
    "lidar_range_std_m", "lidar_range_std_per_m", "lidar_tangential_std_m",
    "lidar_tangential_std_per_m", "lidar_rain_noise_gain", "lidar_yaw_std_rad",
    "lidar_size_std_m", "camera_half_fov_rad", "camera_range_m", "camera_near_detection",
    "camera_rain_loss", "camera_range_std_m", "camera_range_std_per_m",
    "camera_tangential_std_m", "camera_tangential_std_per_m", "camera_luminance_noise_gain",
    "camera_yaw_std_rad", "camera_size_std_m", "blur_max_half_width_rad",
    "blur_detection_loss", "blur_noise_gain", "occluded_detection_floor",
    "visible_fraction_full", "occlusion_noise_gain", "min_length_m", "min_width_m",
    "occlusion_rays",
)  # fmt: skip
"""Entries of the sensor model's constants (:mod:`~.sensors` builds the pack from its
module constants; a ``*_per_m`` entry is the slope ``b`` of a std ``a + b * r``)."""

FILTER_FIELDS = (
    "birth_velocity_std_mps", "existence_prior", "existence_hit_ratio",
    "existence_assumed_pd", "existence_min", "existence_max", "confirm_hits",
    "drop_after_misses", "tentative_drop_after_misses", "yaw_smoothing", "size_smoothing",
    "heading_min_speed_mps",
)  # fmt: skip
"""Entries of the track filter's constants (:mod:`~.fusion` builds the pack)."""

for _fields in (
    SENSOR_FIELDS, GEOMETRY_FIELDS, DETECTION_FIELDS, TRACK_FIELDS, REPORT_FIELDS,
    MODEL_FIELDS, FILTER_FIELDS,
):  # fmt: skip
    check_fields(_fields)

_DET_RANGE = SENSOR_FIELDS.index("detection_range_m")
_LIDAR_GAIN = SENSOR_FIELDS.index("lidar_gain")
_RAIN = SENSOR_FIELDS.index("rain_intensity")
_LUMINANCE = SENSOR_FIELDS.index("camera_luminance")
_BLUR = SENSOR_FIELDS.index("camera_blur")
_DROPOUT = SENSOR_FIELDS.index("camera_dropout")

_G_DX = GEOMETRY_FIELDS.index("dx_m")
_G_DY = GEOMETRY_FIELDS.index("dy_m")
_G_R = GEOMETRY_FIELDS.index("range_m")
_G_BEARING = GEOMETRY_FIELDS.index("bearing_rad")
_G_REL = GEOMETRY_FIELDS.index("relative_bearing_rad")
_G_VISIBLE = GEOMETRY_FIELDS.index("visible_fraction")
_G_RX = GEOMETRY_FIELDS.index("radial_x")
_G_RY = GEOMETRY_FIELDS.index("radial_y")

_D_X = DETECTION_FIELDS.index("x")
_D_C00 = DETECTION_FIELDS.index("c00")
_D_YAW = DETECTION_FIELDS.index("yaw")

_M_MAX_RANGE = MODEL_FIELDS.index("max_range_m")
_M_L_P0 = MODEL_FIELDS.index("lidar_nominal_dropout")
_M_L_PMAX = MODEL_FIELDS.index("lidar_max_dropout")
_M_L_EXPONENT = MODEL_FIELDS.index("lidar_range_exponent")
_M_L_SR_A = MODEL_FIELDS.index("lidar_range_std_m")
_M_L_SR_B = MODEL_FIELDS.index("lidar_range_std_per_m")
_M_L_ST_A = MODEL_FIELDS.index("lidar_tangential_std_m")
_M_L_ST_B = MODEL_FIELDS.index("lidar_tangential_std_per_m")
_M_L_RAIN_NOISE = MODEL_FIELDS.index("lidar_rain_noise_gain")
_M_L_YAW_STD = MODEL_FIELDS.index("lidar_yaw_std_rad")
_M_L_SIZE_STD = MODEL_FIELDS.index("lidar_size_std_m")
_M_C_HALF_FOV = MODEL_FIELDS.index("camera_half_fov_rad")
_M_C_RANGE = MODEL_FIELDS.index("camera_range_m")
_M_C_NEAR = MODEL_FIELDS.index("camera_near_detection")
_M_C_RAIN_LOSS = MODEL_FIELDS.index("camera_rain_loss")
_M_C_SR_A = MODEL_FIELDS.index("camera_range_std_m")
_M_C_SR_B = MODEL_FIELDS.index("camera_range_std_per_m")
_M_C_ST_A = MODEL_FIELDS.index("camera_tangential_std_m")
_M_C_ST_B = MODEL_FIELDS.index("camera_tangential_std_per_m")
_M_C_LUM_NOISE = MODEL_FIELDS.index("camera_luminance_noise_gain")
_M_C_YAW_STD = MODEL_FIELDS.index("camera_yaw_std_rad")
_M_C_SIZE_STD = MODEL_FIELDS.index("camera_size_std_m")
_M_BLUR_HALF = MODEL_FIELDS.index("blur_max_half_width_rad")
_M_BLUR_LOSS = MODEL_FIELDS.index("blur_detection_loss")
_M_BLUR_NOISE = MODEL_FIELDS.index("blur_noise_gain")
_M_OCC_FLOOR = MODEL_FIELDS.index("occluded_detection_floor")
_M_VISIBLE_FULL = MODEL_FIELDS.index("visible_fraction_full")
_M_OCC_NOISE = MODEL_FIELDS.index("occlusion_noise_gain")
_M_MIN_LENGTH = MODEL_FIELDS.index("min_length_m")
_M_MIN_WIDTH = MODEL_FIELDS.index("min_width_m")
_M_RAYS = MODEL_FIELDS.index("occlusion_rays")

_F_BIRTH_STD = FILTER_FIELDS.index("birth_velocity_std_mps")
_F_PRIOR = FILTER_FIELDS.index("existence_prior")
_F_HIT_RATIO = FILTER_FIELDS.index("existence_hit_ratio")
_F_PD = FILTER_FIELDS.index("existence_assumed_pd")
_F_E_MIN = FILTER_FIELDS.index("existence_min")
_F_E_MAX = FILTER_FIELDS.index("existence_max")
_F_CONFIRM = FILTER_FIELDS.index("confirm_hits")
_F_DROP = FILTER_FIELDS.index("drop_after_misses")
_F_TENTATIVE_DROP = FILTER_FIELDS.index("tentative_drop_after_misses")
_F_YAW_SMOOTHING = FILTER_FIELDS.index("yaw_smoothing")
_F_SIZE_SMOOTHING = FILTER_FIELDS.index("size_smoothing")
_F_HEADING_SPEED = FILTER_FIELDS.index("heading_min_speed_mps")

_T_X = TRACK_FIELDS.index("x")
_T_P = TRACK_FIELDS.index("p00")
_T_YAW = TRACK_FIELDS.index("yaw")
_T_HITS = TRACK_FIELDS.index("hits")
_T_MISSED = TRACK_FIELDS.index("missed")
_T_EXISTENCE = TRACK_FIELDS.index("existence")

_R_POSITION_STD = REPORT_FIELDS.index("position_std_m")
_R_EXISTENCE = REPORT_FIELDS.index("existence")


@njit(cache=True, inline="always")
def _wrap(angle: float) -> float:
    """``(angle + pi) % (2 pi) - pi``, Python's (and numpy's) float modulo."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True, inline="always")
def _corner_bearing(cr: float, ci: float, zr: float, zi: float) -> float:
    """Bearing of centre + corner seen from the centre's bearing: ``angle(1 + c / z)``.

    The complex quotient in numpy's algorithm (Smith's, with a reciprocal scale).
    """
    if abs(zr) >= abs(zi):
        rat = zi / zr
        scl = 1.0 / (zr + zi * rat)
        qr = (cr + ci * rat) * scl
        qi = (ci - cr * rat) * scl
    else:
        rat = zr / zi
        scl = 1.0 / (zi + zr * rat)
        qr = (cr * rat + ci) * scl
        qi = (ci * rat - cr) * scl
    return math.atan2(0.0 + qi, 1.0 + qr)


@njit(cache=True)
def geometry_rows(
    boxes: np.ndarray, ego_x: float, ego_y: float, ego_yaw: float, rays: int, geo: np.ndarray
) -> None:
    """Ranges, bearings, visible fractions and radial axes of boxes (``geo``: (n, 8) out).

    Args:
        boxes: ``(n, 5)`` centre x, centre y, yaw, length, width [m, rad].
        ego_x: Sensor easting [m].
        ego_y: Sensor northing [m].
        ego_yaw: Ego heading [rad].
        rays: Occlusion rays per object [-].
        geo: ``(n, len(GEOMETRY_FIELDS))`` output rows.
    """
    n = boxes.shape[0]
    zr = np.empty(n)
    zi = np.empty(n)
    for i in range(n):
        dx = boxes[i, 0] - ego_x
        dy = boxes[i, 1] - ego_y
        r = math.hypot(dx, dy)
        zr[i], zi[i] = dx, dy
        if r < 0.1:  # an object on the sensor: keep its bearing defined
            zr[i], zi[i], r = 0.1, 0.0, 0.1
        bearing = math.atan2(zi[i], zr[i])
        geo[i, _G_DX] = dx
        geo[i, _G_DY] = dy
        geo[i, _G_R] = r
        geo[i, _G_BEARING] = bearing
        geo[i, _G_REL] = _wrap(bearing - ego_yaw)
        geo[i, _G_RX] = dx / r
        geo[i, _G_RY] = dy / r
        geo[i, _G_VISIBLE] = 1.0
    if n < 2:
        return
    lo = np.empty(n)
    hi = np.empty(n)
    for i in range(n):
        c, s = math.cos(boxes[i, 2]), math.sin(boxes[i, 2])
        half_l, half_w = 0.5 * boxes[i, 3], 0.5 * boxes[i, 4]
        lowest, highest = math.inf, -math.inf
        for k in range(4):  # corners (+l, +w), (+l, -w), (-l, +w), (-l, -w) in the box frame
            a = half_l if k < 2 else -half_l
            b = half_w if k % 2 == 0 else -half_w
            angle = _corner_bearing(c * a - s * b, c * b + s * a, zr[i], zi[i])
            lowest = min(lowest, angle)
            highest = max(highest, angle)
        lo[i], hi[i] = lowest, highest
    low = np.empty(n)  # the nearer boxes' extents seen from box i's bearing
    high = np.empty(n)
    for i in range(n):
        r_i, bearing_i = geo[i, _G_R], geo[i, _G_BEARING]
        m = 0
        for j in range(n):
            if geo[j, _G_R] < r_i:  # j is nearer than i: it can block i's rays
                delta = _wrap(geo[j, _G_BEARING] - bearing_i)
                low[m], high[m] = delta + lo[j], delta + hi[j]
                m += 1
        blocked = 0
        for k in range(rays):
            ray = lo[i] + (hi[i] - lo[i]) * ((k + 0.5) / rays)
            for j in range(m):
                if ray >= low[j] and ray <= high[j]:
                    blocked += 1
                    break
        geo[i, _G_VISIBLE] = 1.0 - blocked / rays


@njit(cache=True, inline="always")
def _detection(
    rows: np.ndarray,
    row: int,
    boxes: np.ndarray,
    i: int,
    geo: np.ndarray,
    sr: float,
    st: float,
    z: np.ndarray,
    yaw_std: float,
    size_std: float,
    model: np.ndarray,
) -> None:
    """Detection row ``row`` of object ``i``: radial std ``sr``, tangential ``st`` [m]."""
    rx, ry = geo[i, _G_RX], geo[i, _G_RY]
    tx, ty = -ry, rx  # the tangential unit vector
    rows[row, _D_X] = boxes[i, 0] + (z[i, 0] * sr) * rx + (z[i, 1] * st) * tx
    rows[row, _D_X + 1] = boxes[i, 1] + (z[i, 0] * sr) * ry + (z[i, 1] * st) * ty
    rr, tt = sr * sr, st * st
    rows[row, _D_C00] = rr * (rx * rx) + tt * (tx * tx)
    rows[row, _D_C00 + 1] = rr * (rx * ry) + tt * (tx * ty)
    rows[row, _D_C00 + 2] = rr * (ry * rx) + tt * (ty * tx)
    rows[row, _D_C00 + 3] = rr * (ry * ry) + tt * (ty * ty)
    rows[row, _D_YAW] = boxes[i, 2] + z[i, 2] * yaw_std
    rows[row, _D_YAW + 1] = max(boxes[i, 3] + z[i, 3] * size_std, model[_M_MIN_LENGTH])
    rows[row, _D_YAW + 2] = max(boxes[i, 4] + z[i, 4] * size_std, model[_M_MIN_WIDTH])


@njit(cache=True)
def sense(
    boxes: np.ndarray,
    ego_x: float,
    ego_y: float,
    ego_yaw: float,
    sensor: np.ndarray,
    model: np.ndarray,
    u_lidar: np.ndarray,
    z_lidar: np.ndarray,
    u_camera: np.ndarray,
    z_camera: np.ndarray,
):
    """One frame of the lidar and the camera (before rain ghosts).

    Args:
        boxes: ``(n, 5)`` centre x, centre y, yaw, length, width of the objects [m, rad].
        ego_x: Sensor easting [m].
        ego_y: Sensor northing [m].
        ego_yaw: Ego heading [rad].
        sensor: The cycle's constants (:data:`SENSOR_FIELDS`).
        model: The model constants (:data:`MODEL_FIELDS`).
        u_lidar: ``(n,)`` uniforms of the lidar stream.
        z_lidar: ``(n, 5)`` standard normals of the lidar stream.
        u_camera: ``(n + 2,)`` uniforms of the camera stream (frame loss, blur centre, then
            one per object).
        z_camera: ``(n, 5)`` standard normals of the camera stream.

    Returns:
        (geometry rows ``(n, 8)``, the detected objects' indices, their detection rows (both
        lidar then camera), the number of lidar detections, frame lost, blur centre [rad],
        blur half-width [rad]).
    """
    n = boxes.shape[0]
    geo = np.empty((n, len(GEOMETRY_FIELDS)))
    geometry_rows(boxes, ego_x, ego_y, ego_yaw, int(model[_M_RAYS]), geo)
    det_range, rain = sensor[_DET_RANGE], sensor[_RAIN]
    luminance, blur = sensor[_LUMINANCE], sensor[_BLUR]
    floor, full = model[_M_OCC_FLOOR], model[_M_VISIBLE_FULL]
    max_range = model[_M_MAX_RANGE]
    p0, p_span = model[_M_L_P0], model[_M_L_PMAX] - model[_M_L_P0]
    lidar_noise = 1.0 + model[_M_L_RAIN_NOISE] * rain
    exponent = model[_M_L_EXPONENT]

    lost = u_camera[0] < sensor[_DROPOUT]
    half_fov = model[_M_C_HALF_FOV]
    blur_centre = (2.0 * u_camera[1] - 1.0) * half_fov
    blur_half = model[_M_BLUR_HALF] * blur
    r_eff = model[_M_C_RANGE] * math.sqrt(luminance)
    inv_r_eff = 1.0 / r_eff if r_eff > 0 else 0.0
    blur_factor = 1.0 - model[_M_BLUR_LOSS] * blur
    base = model[_M_C_NEAR] * (1.0 - model[_M_C_RAIN_LOSS] * rain)
    camera_noise = 1.0 + model[_M_C_LUM_NOISE] * (1.0 - luminance)
    blur_noise = 1.0 + model[_M_BLUR_NOISE] * blur

    rows = np.empty((2 * n, len(DETECTION_FIELDS)))
    detected = np.empty(2 * n, dtype=np.int64)
    camera_hit = np.zeros(n, dtype=np.bool_)
    n_lidar = 0
    for i in range(n):
        r, visible = geo[i, _G_R], geo[i, _G_VISIBLE]
        in_range = r <= det_range
        v = min(max(visible / full, 0.0), 1.0)
        occ = floor + (1.0 - floor) * v
        occ_noise = 1.0 + model[_M_OCC_NOISE] * (1.0 - visible)
        # lidar
        u = r / max_range
        # numpy squares for the exponent 2 (not pow): so does this
        power = u * u if exponent == 2.0 else u**exponent
        curve = min(1.0, sensor[_LIDAR_GAIN] * power)
        dropout = 1.0 if r > max_range else p0 + p_span * curve
        if in_range and u_lidar[i] < (1.0 - dropout) * occ:
            noise = lidar_noise * occ_noise
            sr = (model[_M_L_SR_A] + model[_M_L_SR_B] * r) * noise
            st = (model[_M_L_ST_A] + model[_M_L_ST_B] * r) * noise
            _detection(
                rows, n_lidar, boxes, i, geo, sr, st, z_lidar, model[_M_L_YAW_STD],
                model[_M_L_SIZE_STD], model,
            )  # fmt: skip
            detected[n_lidar] = i
            n_lidar += 1
        # camera (the rows follow once the lidar's are known)
        if not lost:
            rel = geo[i, _G_REL]
            in_blur = abs(rel - blur_centre) <= blur_half
            if r_eff > 0:
                u = r * inv_r_eff
                p = math.exp(-((u * u) * (u * u)))
            else:
                p = 0.0
            p_cam = base * p * (blur_factor if in_blur else 1.0) * occ
            if in_range and abs(rel) <= half_fov and u_camera[2 + i] < p_cam:
                camera_hit[i] = True
    n_camera = 0
    for i in range(n):
        if camera_hit[i]:
            r, visible = geo[i, _G_R], geo[i, _G_VISIBLE]
            in_blur = abs(geo[i, _G_REL] - blur_centre) <= blur_half
            occ_noise = 1.0 + model[_M_OCC_NOISE] * (1.0 - visible)
            noise = camera_noise * (blur_noise if in_blur else 1.0) * occ_noise
            sr = (model[_M_C_SR_A] + model[_M_C_SR_B] * r) * noise
            st = (model[_M_C_ST_A] + model[_M_C_ST_B] * r) * noise
            _detection(
                rows, n_lidar + n_camera, boxes, i, geo, sr, st, z_camera,
                model[_M_C_YAW_STD], model[_M_C_SIZE_STD], model,
            )  # fmt: skip
            detected[n_lidar + n_camera] = i
            n_camera += 1
    k = n_lidar + n_camera
    return geo, detected[:k], rows[:k], n_lidar, lost, blur_centre, blur_half


@njit(cache=True, inline="always")
def _predict(state: np.ndarray, count: int, dt: float, q: np.ndarray) -> None:
    """Constant-velocity predict of rows ``[0, count)``: ``x = F x``, ``P = F P F^T + Q``."""
    for t in range(count):
        state[t, _T_X] += dt * state[t, _T_X + 2]
        state[t, _T_X + 1] += dt * state[t, _T_X + 3]
        p = state[t, _T_P : _T_P + 16]
        # F P: rows 0 and 1 take dt times rows 2 and 3
        for j in range(4):
            p[j] += dt * p[8 + j]
            p[4 + j] += dt * p[12 + j]
        # (F P) F^T: columns 0 and 1 take dt times columns 2 and 3
        for i in range(4):
            p[4 * i] += dt * p[4 * i + 2]
            p[4 * i + 1] += dt * p[4 * i + 3]
        for i in range(4):
            for j in range(4):
                p[4 * i + j] += q[i, j]


@njit(cache=True, inline="always")
def _update(state: np.ndarray, t: int, rows: np.ndarray, d: int, filt: np.ndarray) -> None:
    """Kalman update of track ``t`` with detection row ``d``; the smoothed box follows."""
    p = state[t, _T_P : _T_P + 16]
    s00 = p[0] + rows[d, _D_C00]
    s01 = p[1] + rows[d, _D_C00 + 1]
    s10 = p[4] + rows[d, _D_C00 + 2]
    s11 = p[5] + rows[d, _D_C00 + 3]
    det_s = s00 * s11 - s01 * s10
    # 2x2 inverse: swap the diagonal, negate the off-diagonal, divide by det
    i00, i01, i10, i11 = s11 / det_s, -s10 / det_s, -s01 / det_s, s00 / det_s
    gain = np.empty((4, 2))
    for a in range(4):
        gain[a, 0] = p[4 * a] * i00 + p[4 * a + 1] * i10
        gain[a, 1] = p[4 * a] * i01 + p[4 * a + 1] * i11
    e0 = rows[d, _D_X] - state[t, _T_X]
    e1 = rows[d, _D_X + 1] - state[t, _T_X + 1]
    for a in range(4):
        state[t, _T_X + a] += gain[a, 0] * e0 + gain[a, 1] * e1
    updated = np.empty(16)
    for a in range(4):
        for b in range(4):
            updated[4 * a + b] = p[4 * a + b] - (gain[a, 0] * p[b] + gain[a, 1] * p[4 + b])
    for a in range(4):
        for b in range(4):
            p[4 * a + b] = 0.5 * (updated[4 * a + b] + updated[4 * b + a])
    err = _wrap(rows[d, _D_YAW] - state[t, _T_YAW])
    state[t, _T_YAW] += filt[_F_YAW_SMOOTHING] * err
    for k in (1, 2):
        err = rows[d, _D_YAW + k] - state[t, _T_YAW + k]
        state[t, _T_YAW + k] += filt[_F_SIZE_SMOOTHING] * err


@njit(cache=True, inline="always")
def _birth(state: np.ndarray, t: int, rows: np.ndarray, d: int, filt: np.ndarray) -> None:
    """A new track in row ``t`` at detection row ``d``: zero velocity, broad velocity std."""
    state[t, :] = 0.0
    state[t, _T_X] = rows[d, _D_X]
    state[t, _T_X + 1] = rows[d, _D_X + 1]
    state[t, _T_P] = rows[d, _D_C00]
    state[t, _T_P + 1] = rows[d, _D_C00 + 1]
    state[t, _T_P + 4] = rows[d, _D_C00 + 2]
    state[t, _T_P + 5] = rows[d, _D_C00 + 3]
    birth_var = filt[_F_BIRTH_STD] * filt[_F_BIRTH_STD]
    state[t, _T_P + 10] = birth_var
    state[t, _T_P + 15] = birth_var
    for k in range(3):
        state[t, _T_YAW + k] = rows[d, _D_YAW + k]
    state[t, _T_EXISTENCE] = filt[_F_PRIOR]


@njit(cache=True)
def track_cycle(
    state: np.ndarray,
    count: int,
    dt: float,
    q: np.ndarray,
    slots: np.ndarray,
    rows: np.ndarray,
    ego_x: float,
    ego_y: float,
    reach_m: float,
    filt: np.ndarray,
):
    """One cycle of the track filter: predict, sequential updates and births, management.

    Args:
        state: ``(capacity, len(TRACK_FIELDS))`` track rows, ``[0, count)`` live; updated
            in place, the kept tracks compacted to the front in their order. Capacity: at
            least ``count`` plus the births.
        count: Live tracks before the cycle.
        dt: Time since the last cycle [s].
        q: ``(4, 4)`` process noise over dt.
        slots: ``(k,)`` track row of each detection: below the current count an update,
            equal to it a birth (births are numbered in detection order).
        rows: ``(k, len(DETECTION_FIELDS))`` detection rows, in fusion order (each sensor's
            in turn).
        ego_x: Sensor easting [m].
        ego_y: Sensor northing [m].
        reach_m: Tracks further from the sensor are dropped [m].
        filt: The filter constants (:data:`FILTER_FIELDS`).

    Returns:
        (kept count, keep mask over the tracks before management, reported rows
        ``(m, len(REPORT_FIELDS))`` nearest first, their ``(m, 4, 4)`` covariances, and
        ``(2, m)`` their missed frames (row 0) and rows in ``state`` (row 1)).

    Raises:
        ValueError: for a slot past the next free row.
    """
    _predict(state, count, dt, q)
    total = count
    detected = np.zeros(state.shape[0], dtype=np.bool_)
    for d in range(slots.shape[0]):
        t = slots[d]
        if t < total:
            _update(state, t, rows, d, filt)
        elif t == total:
            _birth(state, t, rows, d, filt)
            total += 1
        else:
            raise ValueError("a detection's slot is past the next free track row")
        detected[t] = True
    ratio, pd = filt[_F_HIT_RATIO], filt[_F_PD]
    reach2 = reach_m * reach_m
    keep = np.empty(total, dtype=np.bool_)
    kept = 0
    for t in range(total):
        e = state[t, _T_EXISTENCE]
        if detected[t]:
            e = e * ratio / (e * ratio + 1.0 - e)
            state[t, _T_HITS] += 1.0
            state[t, _T_MISSED] = 0.0
        else:
            e = e * (1.0 - pd) / (1.0 - e * pd)
            state[t, _T_MISSED] += 1.0
        state[t, _T_EXISTENCE] = min(max(e, filt[_F_E_MIN]), filt[_F_E_MAX])
        confirmed = state[t, _T_HITS] >= filt[_F_CONFIRM]
        limit = filt[_F_DROP] if confirmed else filt[_F_TENTATIVE_DROP]
        dx, dy = state[t, _T_X] - ego_x, state[t, _T_X + 1] - ego_y
        keep[t] = state[t, _T_MISSED] < limit and dx * dx + dy * dy <= reach2
        if keep[t]:
            if kept != t:
                state[kept, :] = state[t, :]
            kept += 1
    distance2 = np.empty(kept)
    for t in range(kept):
        dx, dy = state[t, _T_X] - ego_x, state[t, _T_X + 1] - ego_y
        distance2[t] = dx * dx + dy * dy
    counts = np.empty((2, kept), dtype=np.int64)  # the missed frames, the rows in state
    counts[1] = np.argsort(distance2, kind="mergesort")  # stable: ties keep the track order
    report = np.empty((kept, len(REPORT_FIELDS)))
    covariance = np.empty((kept, 4, 4))
    for k in range(kept):
        t = counts[1, k]
        for a in range(4):
            report[k, a] = state[t, _T_X + a]
            for b in range(4):
                covariance[k, a, b] = state[t, _T_P + 4 * a + b]
        vx, vy = state[t, _T_X + 2], state[t, _T_X + 3]
        yaw = _wrap(state[t, _T_YAW])
        var_v = covariance[k, 2, 2] + covariance[k, 3, 3]
        if math.hypot(vx, vy) > max(filt[_F_HEADING_SPEED], 2.0 * math.sqrt(var_v)):
            yaw = math.atan2(vy, vx)
        report[k, 4] = yaw
        report[k, 5] = state[t, _T_YAW + 1]
        report[k, 6] = state[t, _T_YAW + 2]
        # Track.position_std_m: the largest eigenvalue of the position block, closed form
        a, b, c = covariance[k, 0, 0], covariance[k, 0, 1], covariance[k, 1, 1]
        half = 0.5 * (a - c)
        spread = 0.5 * (a + c) + math.sqrt(half * half + b * b)
        report[k, _R_POSITION_STD] = math.sqrt(max(spread, 0.0))
        report[k, _R_EXISTENCE] = state[t, _T_EXISTENCE]
        counts[0, k] = int(state[t, _T_MISSED])
    return kept, keep, report, covariance, counts


def warm_up(model: np.ndarray, filt: np.ndarray) -> None:
    """Run every kernel once on tiny inputs: compiled (or loaded from the cache) now.

    Args:
        model: The sensor model constants (:data:`MODEL_FIELDS`).
        filt: The filter constants (:data:`FILTER_FIELDS`).
    """
    boxes = np.array([[20.0, 0.0, 0.0, 4.5, 1.8], [40.0, 0.5, 0.1, 4.5, 1.8]])
    sensor = np.array([120.0, 0.05, 0.0, 1.0, 0.0, 0.0])
    half = np.full(2, 0.5)
    zeros = np.zeros((2, 5))
    _, _, rows, _, _, _, _ = sense(
        boxes, 0.0, 0.0, 0.0, sensor, model, half, zeros, np.full(4, 0.5), zeros
    )
    state = np.zeros((len(rows), len(TRACK_FIELDS)))
    slots = np.arange(len(rows), dtype=np.int64)
    track_cycle(state, 0, 0.05, np.eye(4), slots, rows, 0.0, 0.0, 130.0, filt)
