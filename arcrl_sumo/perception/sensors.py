"""Sensor models of the simulated onboard perception: lidar, camera, occlusion, weather.

Each control cycle :class:`SensorSuite` turns ground truth (the agents around the ego, the
lane boundaries, the signal ahead) into what the sensor front-ends report: object
detections with the covariance the front-end attaches to them, a lane measurement and a
traffic-light classification. Only these reports reach the fusion (``fusion.py``); the
:class:`SensorSettings` act on the reports through the models below and are never passed on,
so downstream confidences respond to the corruption itself, not to a label of it.

Models (constants below, with their justification):

* **Range.** Both sensors see up to :data:`MAX_RANGE_M`; fog caps this at the meteorological
  visibility (:func:`effective_detection_range`). Visibility is where a dark object's contrast
  falls to 5 % (Koschmieder), the camera's limit; a lidar's two-way extinction at that range
  is about e^-6 (-26 dB), beyond a typical automotive link budget, so one cap serves both.
* **Lidar** (360 degrees): the probability of losing all returns of an object rises with
  range, ``p = p0 + (p_max - p0) * min(1, g * (r / R)^2)`` with gain
  ``g = g0 + (s + a * rain) * (1 + k * rain)`` (:func:`lidar_dropout_probability`): the
  returned power falls with range squared, and rain scatters and absorbs the beam (``a``: its
  own dropout; ``k``: it amplifies the configured scale ``s``). Position noise of the box
  centre grows with range (angular resolution, fewer points) and rain.
* **Camera** (front, +-60 degrees): a whole frame is lost with probability
  ``camera_dropout``. The detection probability is ``p_near * exp(-(r / R_eff)^4)`` with
  ``R_eff = CAMERA_RANGE_M * sqrt(luminance)``: the signal-to-noise ratio of an object goes
  with luminance over range squared, so the same SNR is reached at ``sqrt(luminance)`` of
  the range. Range noise is monocular (a fixed fraction of range), bearing noise is small;
  both grow as luminance falls. Rain on the windscreen costs a little detection probability.
* **Localised blur**: each frame a blurred angular sector of the image, centred uniformly in
  the field of view, of half-width ``camera_blur * BLUR_MAX_HALF_WIDTH_RAD`` (a smear or
  droplet region on the lens). Inside it, detection probability falls by
  ``BLUR_DETECTION_LOSS * blur``, noise grows, the lane markings in it and a traffic light
  in it are read worse.
* **Occlusion**: rays from the ego sensor across the angular extent of each object
  (:data:`OCCLUSION_RAYS` of them) are blocked by the oriented boxes of nearer objects that
  cover their bearing; the visible fraction scales the detection probability down to
  :data:`OCCLUDED_DETECTION_FLOOR` (fully hidden: returns through windows, multipath) and
  raises the noise (a partly seen box has a biased centre).
* **Rain ghosts**: above :data:`GHOST_RAIN_THRESHOLD` spray and wet-road multipath echo real
  objects: each lidar-detected object spawns, with a probability rising with rain, a ghost
  displaced behind it along the ray (a longer path reads further away). Ghost ids start with
  ``"ghost"``; each echo is new, so ghosts are never confirmed by the tracker.
* **Lane**: the camera measures the two boundary offsets with noise and reports a quality;
  both worsen with a degradation index from luminance, blur over the lane region, path
  curvature (markings leave the image, the fit bends), rain and visibility. The detector
  can fail to find the markings (then, as on a lost frame, nothing is reported).
* **Traffic light**: a classifier reads red / amber / green from a confusion matrix whose
  off-diagonal mass rises with low luminance, blur over the light, distance and fog; it
  reports the calibrated likelihood of its label under each true state.

The nominal stack (:data:`NOMINAL`) is not perfect: lidar loses an object's returns with
probability 1 % close by to 5.5 % at 120 m, the camera detects close objects with 97 %,
the traffic-light classifier misreads about 1.5 % of frames at 10 m and 6 % at 50 m.

Data association is by the ground-truth id of the detected object (ghosts carry their own
ids): perfect association, a deliberate simplification; what the policy sees still suffers
from missed detections, noise, coasting tracks and ghosts.

Randomness: five independent ``numpy.random.Generator`` streams (lidar, camera, ghosts,
lane, signal) spawned from one seed. Each draws the same numbers per frame whatever the
settings and outcomes (given the number of agents; only the ghost stream draws more per
ghost), so changing one setting does not move the draws of other models, and runs at
different corruption levels share their random numbers (a detection lost at one level is
lost at every worse level).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Protocol

import numpy as np

from arcrl_sumo.contract.packs import pack
from arcrl_sumo.perception import kernels
from arcrl_sumo.perception.types import new_record

# -- range --------------------------------------------------------------------------------

MAX_RANGE_M = 120.0
"""Range of both sensors in clear air [m] (automotive lidar / front camera class)."""
VISIBILITY_RANGE_FACTOR = 1.0
"""Detection range as a multiple of the meteorological visibility [-] (see module doc)."""

# -- lidar --------------------------------------------------------------------------------

LIDAR_NOMINAL_DROPOUT = 0.01
"""Probability of losing an object's returns at zero range, always [-] (segmentation)."""
LIDAR_NOMINAL_GAIN = 0.05
"""Gain of the range curve without corruption or rain [-]: 5.5 % dropout at 120 m."""
LIDAR_MAX_DROPOUT = 0.9
"""Dropout where the curve saturates [-]: a few returns always come back."""
LIDAR_RANGE_EXPONENT = 2.0
"""Exponent of the range curve [-]: returned power falls with range squared."""
LIDAR_RAIN_DROPOUT = 0.3
"""Rain's own contribution to the curve gain at rain 1 [-]: 0.3 -> 28 % dropout at 120 m."""
LIDAR_RAIN_GAIN = 1.0
"""``k`` in ``(1 + k * rain)``: heavy rain doubles the curve gain [-]."""
LIDAR_RANGE_STD_M = (0.05, 0.002)
"""Radial std of the box centre, ``a + b * r`` [m, m/m]."""
LIDAR_TANGENTIAL_STD_M = (0.05, 0.004)
"""Tangential std of the box centre, ``a + b * r`` [m, m/m] (about 0.2 degree resolution)."""
LIDAR_RAIN_NOISE_GAIN = 1.0
"""Noise multiplier ``1 + gain * rain`` of the lidar [-] (spurious returns in the cluster)."""
LIDAR_YAW_STD_RAD = 0.05
"""Std of the box orientation from a lidar fit [rad]."""
LIDAR_SIZE_STD_M = 0.1
"""Std of the measured length and width [m]."""

# -- camera -------------------------------------------------------------------------------

CAMERA_HALF_FOV_RAD = math.radians(60.0)
"""Half the horizontal field of view of the front camera [rad]."""
CAMERA_RANGE_M = 150.0
"""1/e range of the camera detection curve at full luminance [m] (82 % at 100 m)."""
CAMERA_NEAR_DETECTION = 0.97
"""Camera detection probability of a close, visible object [-]."""
CAMERA_RAIN_LOSS = 0.15
"""Detection probability lost at rain 1 (windscreen water, wipers) [-]."""
CAMERA_RANGE_STD_M = (0.3, 0.05)
"""Monocular range std ``a + b * r`` [m, m/m]: 5 % of range."""
CAMERA_TANGENTIAL_STD_M = (0.05, 0.002)
"""Tangential std ``a + b * r`` [m, m/m]: 2 mrad bearing, finer than the lidar's."""
CAMERA_LUMINANCE_NOISE_GAIN = 2.0
"""Noise multiplier ``1 + gain * (1 - luminance)`` of the camera [-] (sensor noise, gain)."""
CAMERA_YAW_STD_RAD = 0.1
"""Std of the orientation from a camera box [rad]."""
CAMERA_SIZE_STD_M = 0.25
"""Std of the camera's length and width [m]."""

BLUR_MAX_HALF_WIDTH_RAD = math.radians(30.0)
"""Half-width of the blurred sector at blur 1 [rad]: half the field of view."""
BLUR_DETECTION_LOSS = 0.8
"""Fraction of the camera detection probability lost inside the sector at blur 1 [-]."""
BLUR_NOISE_GAIN = 3.0
"""Camera noise multiplier ``1 + gain * blur`` inside the sector [-]."""

# -- occlusion ----------------------------------------------------------------------------

OCCLUSION_RAYS = 5
"""Rays cast across the angular extent of each object [-]."""
OCCLUDED_DETECTION_FLOOR = 0.02
"""Detection probability factor of a fully hidden object [-]."""
VISIBLE_FRACTION_FULL = 0.6
"""Visible fraction from which an object is detected as if unoccluded [-]."""
OCCLUSION_NOISE_GAIN = 2.0
"""Noise multiplier ``1 + gain * (1 - visible fraction)`` [-]."""

# -- rain ghosts --------------------------------------------------------------------------

GHOST_RAIN_THRESHOLD = 0.6
"""Rain intensity above which reflective ghosts appear [-]."""
GHOST_MAX_PROBABILITY = 0.2
"""Ghosts per lidar-detected object and frame at rain 1 [-] (linear from the threshold)."""
GHOST_OFFSET_M = (1.5, 6.0)
"""Range of the displacement of a ghost behind its object along the ray [m]."""
GHOST_LATERAL_STD_M = 0.5
"""Lateral std of a ghost about the ray [m]."""

# -- lane ---------------------------------------------------------------------------------

LANE_STD_NOMINAL_M = 0.05
"""Std of each boundary offset from a sharp, well-lit frame on a straight road [m]."""
LANE_NOISE_GAIN = 2.0
"""Lane std multiplier ``1 + gain * d`` with the degradation index ``d`` [-]."""
LANE_BASE_DEGRADATION = 0.02
"""Degradation index of a perfect frame [-] (worn markings): quality 0.98."""
LANE_LUMINANCE_DEGRADATION = 1.5
"""Degradation per unit of luminance lost [-]."""
LANE_BLUR_DEGRADATION = 1.5
"""Degradation at blur 1 over the whole lane region [-]."""
LANE_CURVATURE_DEGRADATION_M = 30.0
"""Degradation per unit of curvature [m]: radius 30 m -> 1 (quality e^-1)."""
LANE_RAIN_DEGRADATION = 0.3
"""Degradation at rain 1 [-] (glare on a wet road)."""
LANE_LOOKAHEAD_M = 30.0
"""Distance over which markings are fitted [m]; fog below it hides them."""
LANE_REGION_HALF_ANGLE_RAD = math.radians(25.0)
"""Half-width of the image sector holding the lane markings [rad]."""
LANE_FAIL_MAX = 0.5
"""Probability of finding no markings, ``LANE_FAIL_MAX * (1 - quality)`` [-]."""

# -- traffic light ------------------------------------------------------------------------

SIGNAL_STATES = ("red", "amber", "green")
"""Order of the signal classes."""
SIGNAL_CONFUSION_SHAPE = np.array([[0.0, 0.6, 0.4], [0.5, 0.0, 0.5], [0.4, 0.6, 0.0]])
"""Where a wrong reading goes: row true, column read [-]. Red and amber share a warm hue
(confused most in low light); a washed-out green reads amber more often than red."""
SIGNAL_ERROR_MAX = 0.6
"""Largest per-frame misreading probability [-]; below 2/3, so a reading stays informative."""
SIGNAL_BASE_ERROR = 0.02
"""Error index of a close light in a perfect frame [-]."""
SIGNAL_LUMINANCE_ERROR = 2.0
"""Error index per unit of luminance lost [-]."""
SIGNAL_BLUR_ERROR = 3.0
"""Error index at blur 1 with the light inside the blurred sector [-]."""
SIGNAL_DISTANCE_ERROR = 0.5
"""Error index at :data:`MAX_RANGE_M`, growing with distance squared [-] (fewer pixels)."""
SIGNAL_VISIBILITY_ERROR = 1.0
"""Error index per distance / visibility [-] (contrast loss in fog)."""
SIGNAL_BEARING_RAD = 0.0
"""Bearing of the next signal relative to the ego heading [rad]: ahead on the route."""

# Signal states in SUMO link-state characters; 's' (green turn that requires a stop) reads
# as red, since the vehicle must stop first. 'o', 'O' (off) and '' mean no signal.
_SIGNAL_CLASS = {"r": 0, "u": 0, "s": 0, "y": 1, "Y": 1, "G": 2, "g": 2}
_NO_SIGNAL_CHARS = ("", "o", "O")

_TANGENT_SIGNS = np.array([-1.0, 1.0])
_SHAPE_FLOOR_M = (0.5, 0.3)
"""Smallest measured length and width [m]."""


@dataclass(frozen=True)
class SensorSettings:
    """Sensor corruption and weather acting on the sensor models.

    Attributes:
        camera_dropout: Probability that a camera frame is lost [-], 0 to 1 (the scenarios
            use up to 0.35).
        camera_luminance: Luminance factor [-]; 1 = full, lower attenuates, 0 to 1.
        camera_blur: Strength of the localised blur [-]; 0 = sharp, 1 = strongest.
        lidar_dropout_scale: Scale of the range-dependent lidar dropout [-]; 0 = the nominal
            curve only, 1 = the full curve.
        rain_intensity: Rain intensity, 0 none to 1 torrential [-].
        visibility_m: Meteorological visibility [m], > 0 (may be ``inf``).
    """

    camera_dropout: float = 0.0
    camera_luminance: float = 1.0
    camera_blur: float = 0.0
    lidar_dropout_scale: float = 0.0
    rain_intensity: float = 0.0
    visibility_m: float = 10_000.0

    def __post_init__(self) -> None:
        """Check the ranges.

        Raises:
            ValueError: naming the field that is not a number or is out of range.
        """
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError(f"{f.name} must be a number, not {value!r}")
            number = float(value)
            if math.isnan(number):
                raise ValueError(f"{f.name} must be a number, not {value!r}")
            if f.name == "visibility_m":
                if not number > 0:
                    raise ValueError(f"visibility_m must be positive, not {value!r}")
            elif not 0.0 <= number <= 1.0:
                raise ValueError(f"{f.name} must be within [0, 1], not {value!r}")
            object.__setattr__(self, f.name, number)

    @classmethod
    def from_samples(cls, sensors: _SensorLike, weather: _WeatherLike) -> SensorSettings:
        """Settings from a sampled episode's sensor corruption and weather.

        Args:
            sensors: A ``SensorSample`` (or anything with its attributes).
            weather: A ``WeatherSample`` (its friction is not a sensor matter).

        Raises:
            ValueError: naming the field out of range.
        """
        return cls(
            camera_dropout=sensors.camera_dropout,
            camera_luminance=sensors.camera_luminance,
            camera_blur=sensors.camera_blur,
            lidar_dropout_scale=sensors.lidar_dropout_scale,
            rain_intensity=weather.rain_intensity,
            visibility_m=weather.visibility_m,
        )


class _SensorLike(Protocol):
    camera_dropout: float
    camera_luminance: float
    camera_blur: float
    lidar_dropout_scale: float


class _WeatherLike(Protocol):
    visibility_m: float
    rain_intensity: float


NOMINAL = SensorSettings()
"""Clean sensors, dry, 10 km visibility. The models keep their small nominal imperfections
(lidar dropout 1-5.5 %, camera detection 97 % close by, occasional signal misreads)."""


def effective_detection_range(settings: SensorSettings) -> float:
    """Detection range of both sensors under the settings' visibility [m]."""
    return min(MAX_RANGE_M, VISIBILITY_RANGE_FACTOR * settings.visibility_m)


def _lidar_gain(settings: SensorSettings) -> float:
    rain = settings.rain_intensity
    return LIDAR_NOMINAL_GAIN + (settings.lidar_dropout_scale + LIDAR_RAIN_DROPOUT * rain) * (
        1.0 + LIDAR_RAIN_GAIN * rain
    )


def lidar_dropout_probability(range_m, settings: SensorSettings):
    """Probability that the lidar loses all returns of a visible object at ``range_m``.

    ``p = p0 + (p_max - p0) * min(1, g * (r / MAX_RANGE_M)^2)``, with the gain
    ``g = g0 + (lidar_dropout_scale + a * rain) * (1 + k * rain)``; 1 beyond
    :data:`MAX_RANGE_M`. (Occlusion and the visibility cap act on top of this.)

    Args:
        range_m: Range from the sensor [m], a float or an array.
        settings: Sensor settings.

    Returns:
        The probability, a float for a float input, else an array.
    """
    r = np.asarray(range_m, dtype=float)
    u = np.clip(r / MAX_RANGE_M, 0.0, None)
    curve = np.minimum(1.0, _lidar_gain(settings) * u**LIDAR_RANGE_EXPONENT)
    p = LIDAR_NOMINAL_DROPOUT + (LIDAR_MAX_DROPOUT - LIDAR_NOMINAL_DROPOUT) * curve
    p = np.where(r > MAX_RANGE_M, 1.0, p)
    return float(p) if p.ndim == 0 else p


def camera_detection_probability(
    range_m, settings: SensorSettings, in_blur: bool = False, visible_fraction: float = 1.0
):
    """Camera detection probability of an object in the field of view of a received frame.

    ``p_near * exp(-(r / R_eff)^4) * (1 - CAMERA_RAIN_LOSS * rain)``, times
    ``1 - BLUR_DETECTION_LOSS * blur`` inside the blurred sector and the occlusion factor;
    ``R_eff = CAMERA_RANGE_M * sqrt(luminance)``; 0 beyond the detection range.

    Args:
        range_m: Range [m], a float or an array.
        settings: Sensor settings.
        in_blur: The object lies in the blurred sector (a bool or an array).
        visible_fraction: Unoccluded fraction of the object (a float or an array).
    """
    r = np.asarray(range_m, dtype=float)
    p = _camera_probability(r, settings, in_blur, occlusion_factor(visible_fraction))
    p = np.where(r > effective_detection_range(settings), 0.0, p)
    return float(p) if p.ndim == 0 else p


def _camera_probability(r, settings: SensorSettings, in_blur, occlusion):
    """:func:`camera_detection_probability` within range, from the occlusion factor."""
    r_eff = CAMERA_RANGE_M * math.sqrt(settings.camera_luminance)
    if r_eff > 0:
        u = r * (1.0 / r_eff)
        p = np.exp(-((u * u) ** 2))
    else:
        p = np.zeros_like(r)
    blur = np.where(in_blur, 1.0 - BLUR_DETECTION_LOSS * settings.camera_blur, 1.0)
    base = CAMERA_NEAR_DETECTION * (1.0 - CAMERA_RAIN_LOSS * settings.rain_intensity)
    return base * p * blur * occlusion


def occlusion_factor(visible_fraction):
    """Detection probability factor of an object with the given visible fraction [-]."""
    v = np.clip(np.asarray(visible_fraction, dtype=float) / VISIBLE_FRACTION_FULL, 0.0, 1.0)
    return OCCLUDED_DETECTION_FLOOR + (1.0 - OCCLUDED_DETECTION_FLOOR) * v


def _wrap(angle):
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


@dataclass(frozen=True)
class Geometry:
    """Where the objects are as seen from the ego sensor (arrays over objects).

    Attributes:
        dx: Easting relative to the sensor [m].
        dy: Northing relative to the sensor [m].
        range_m: Range to the centre [m].
        bearing_rad: World bearing of the centre [rad].
        relative_bearing_rad: Bearing relative to the ego heading [rad].
        visible_fraction: Fraction of the rays to the object not blocked [-].
    """

    dx: np.ndarray
    dy: np.ndarray
    range_m: np.ndarray
    bearing_rad: np.ndarray
    relative_bearing_rad: np.ndarray
    visible_fraction: np.ndarray


def geometry(boxes: np.ndarray, ego_x: float, ego_y: float, ego_yaw: float) -> Geometry:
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
    boxes = np.ascontiguousarray(boxes, dtype=np.float64).reshape(-1, 5)
    geo = np.empty((len(boxes), len(kernels.GEOMETRY_FIELDS)))
    kernels.geometry_rows(boxes, ego_x, ego_y, ego_yaw, OCCLUSION_RAYS, geo)
    return _geometry(geo)


def _geometry(geo: np.ndarray) -> Geometry:
    """The :class:`Geometry` of the kernels' geometry rows (columns, not copies)."""
    return Geometry(*(geo[:, k] for k in range(6)))


@dataclass(frozen=True)
class Detections:
    """Object detections of one sensor in one frame (arrays over detections).

    Attributes:
        ids: Id of each detected object (``ghost...`` for spurious ones).
        rows: ``(k, 9)`` one row per detection (:data:`~.kernels.DETECTION_FIELDS`): the
            measured centre [m], the covariance the front-end reports for it (row major)
            [m^2], the measured orientation [rad], length and width [m].
    """

    ids: tuple[str, ...]
    rows: np.ndarray

    def __len__(self) -> int:
        return len(self.ids)

    @property
    def xy(self) -> np.ndarray:
        """``(k, 2)`` measured centre positions [m] (a view of the rows)."""
        return self.rows[:, 0:2]

    @property
    def covariance(self) -> np.ndarray:
        """``(k, 2, 2)`` covariance the front-end reports for each position [m^2]."""
        return self.rows[:, 2:6].reshape(-1, 2, 2)

    @property
    def shape(self) -> np.ndarray:
        """``(k, 3)`` measured orientation [rad], length [m] and width [m]."""
        return self.rows[:, 6:9]


EMPTY_DETECTIONS = Detections((), np.zeros((0, len(kernels.DETECTION_FIELDS))))
_DETECTION_FIELDS = ("ids", "rows")


def _detections(ids: tuple[str, ...], rows: np.ndarray) -> Detections:
    """``Detections(ids, rows)`` without the frozen dataclass's per-field setattr."""
    detections = object.__new__(Detections)
    detections.__dict__.update(zip(_DETECTION_FIELDS, (ids, rows), strict=True))
    return detections


@dataclass(frozen=True)
class LaneMeasurement:
    """One camera lane measurement.

    Attributes:
        left_m: Measured left boundary offset [m].
        right_m: Measured right boundary offset [m].
        std_m: Std the detector reports for each offset [m].
        quality: Fit quality the detector reports [0, 1].
    """

    left_m: float
    right_m: float
    std_m: float
    quality: float


@dataclass(frozen=True)
class SensorFrame:
    """Everything the sensor front-ends report in one cycle.

    Attributes:
        detection_range_m: Effective detection range [m].
        lidar: Lidar detections, ghosts included.
        camera: Camera detections (empty on a lost frame).
        camera_frame_lost: The camera frame was lost.
        visible_fraction: Visible fraction of each input agent [-].
        lane: Lane measurement, None when the frame is lost or the markings not found.
        signal_likelihood: Likelihood of the classifier's reading under red, amber, green,
            None when no reading (no signal, frame lost, out of range).
        signal_present: A signal is ahead.
        signal_distance_m: Distance to it [m] (inf without one).
    """

    detection_range_m: float
    lidar: Detections
    camera: Detections
    camera_frame_lost: bool
    visible_fraction: np.ndarray
    lane: LaneMeasurement | None
    signal_likelihood: tuple[float, float, float] | None
    signal_present: bool
    signal_distance_m: float


def signal_class(state: str) -> int | None:
    """Class index (red 0, amber 1, green 2) of a SUMO link-state char; None: no signal.

    Raises:
        ValueError: for a character SUMO does not use.
    """
    if state in _NO_SIGNAL_CHARS:
        return None
    try:
        return _SIGNAL_CLASS[state]
    except KeyError:
        raise ValueError(f"unknown SUMO signal state {state!r}") from None


def signal_error_probability(
    distance_m: float, settings: SensorSettings, in_blur: bool = False
) -> float:
    """Per-frame probability that the classifier misreads the light [-].

    ``SIGNAL_ERROR_MAX * (1 - exp(-e))`` with the error index ``e`` summing the base,
    luminance lost, blur (if the light is in the blurred sector), distance squared and
    distance over visibility terms.
    """
    e = (
        SIGNAL_BASE_ERROR
        + SIGNAL_LUMINANCE_ERROR * (1.0 - settings.camera_luminance)
        + (SIGNAL_BLUR_ERROR * settings.camera_blur if in_blur else 0.0)
        + SIGNAL_DISTANCE_ERROR * (distance_m / MAX_RANGE_M) ** 2
        + SIGNAL_VISIBILITY_ERROR * distance_m / settings.visibility_m
    )
    return SIGNAL_ERROR_MAX * (1.0 - math.exp(-e))


def signal_confusion(error: float) -> np.ndarray:
    """Confusion matrix (row true, column read) for a misreading probability."""
    return (1.0 - error) * np.eye(3) + error * SIGNAL_CONFUSION_SHAPE


def lane_degradation(
    settings: SensorSettings, curvature_1pm: float, blur_overlap: float = 0.0
) -> float:
    """Degradation index of a lane measurement [-]; quality is ``exp(-index)``.

    Args:
        settings: Sensor settings.
        curvature_1pm: Path curvature [1/m].
        blur_overlap: Fraction of the lane region inside the blurred sector [-].
    """
    return (
        LANE_BASE_DEGRADATION
        + LANE_LUMINANCE_DEGRADATION * (1.0 - settings.camera_luminance)
        + LANE_BLUR_DEGRADATION * settings.camera_blur * blur_overlap
        + LANE_CURVATURE_DEGRADATION_M * abs(curvature_1pm)
        + LANE_RAIN_DEGRADATION * settings.rain_intensity
        + min(1.0, LANE_LOOKAHEAD_M / settings.visibility_m)
    )


class SensorSuite:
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
        self._settings: SensorSettings | None = None  # the settings self._sensor packs
        self._sensor = np.empty(0)
        self._range_m = 0.0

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
        """One cycle of all sensors.

        Args:
            ids: Object ids.
            boxes: ``(n, 5)`` array of centre x, centre y, yaw, length, width.
            ego_x: Sensor easting [m].
            ego_y: Sensor northing [m].
            ego_yaw: Ego heading [rad].
            lane_truth: True (left offset [m], right offset [m], curvature [1/m]).
            signal_truth: True (SUMO state char, distance [m]) of the next signal, or None.
            settings: Sensor settings of this cycle.
        """
        n = len(ids)
        if settings is not self._settings:
            self._settings, self._sensor = settings, _sensor_pack(settings)
            self._range_m = effective_detection_range(settings)
        # The draws of each stream, in the order and number of the models' definitions.
        u_lidar = self._lidar.random(n)
        z_lidar = self._lidar.standard_normal((n, 5))
        u_camera = self._camera.random(n + 2)
        z_camera = self._camera.standard_normal((n, 5))
        geo, detected, rows, n_lidar, lost, blur_centre, blur_half = kernels.sense(
            boxes, ego_x, ego_y, ego_yaw, self._sensor, MODEL_PACK, u_lidar, z_lidar, u_camera,
            z_camera,
        )  # fmt: skip
        names = [ids[k] for k in detected.tolist()]
        lidar = camera = EMPTY_DETECTIONS
        if n_lidar:
            lidar = _detections(tuple(names[:n_lidar]), rows[:n_lidar])
        if len(names) > n_lidar:
            camera = _detections(tuple(names[n_lidar:]), rows[n_lidar:])
        lidar = self._add_ghosts(lidar, detected[:n_lidar], boxes, geo, ego_x, ego_y, settings)
        lane = self._measure_lane(lane_truth, lost, blur_centre, blur_half, settings)
        det_range = self._range_m
        likelihood, present, distance = self._read_signal(
            signal_truth, lost, det_range, blur_centre, blur_half, settings
        )
        values = (det_range, lidar, camera, lost, geo[:, _VISIBLE], lane, likelihood, present)
        return new_record(SensorFrame, _FRAME_FIELDS, (*values, distance))

    def _add_ghosts(self, lidar, lidar_index, boxes, geo, ego_x, ego_y, settings) -> Detections:
        """The lidar detections with this frame's rain ghosts after them (see module doc)."""
        u = self._ghost.random(len(boxes))
        rain = settings.rain_intensity
        if rain <= GHOST_RAIN_THRESHOLD:
            return lidar
        p = GHOST_MAX_PROBABILITY * (rain - GHOST_RAIN_THRESHOLD) / (1.0 - GHOST_RAIN_THRESHOLD)
        hit = np.zeros(len(boxes), dtype=bool)
        hit[lidar_index] = True
        radial = geo[:, _RADIAL]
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
        ghosts = np.column_stack((xy, axes.covariance(sr, st).reshape(g, 4), shape))
        return _detections(lidar.ids + ids, np.concatenate((lidar.rows, ghosts)))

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
        values = (
            max(0.0, left + std * float(z[0])), max(0.0, right + std * float(z[1])), std, quality
        )  # fmt: skip
        return new_record(LaneMeasurement, _LANE_FIELDS, values)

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
        error = signal_error_probability(distance, settings, in_blur)
        # signal_confusion(error) in floats, the same numbers: (1 - e) on the diagonal (plus
        # e * 0), e * shape off it (plus (1 - e) * 0).
        right = 1.0 - error
        row = [right if k == true_class else error * s for k, s in enumerate(_SHAPE[true_class])]
        # inverse CDF with the true class first: a larger error only turns right into wrong
        order = _CDF_ORDER[true_class]
        cumulative = 0.0
        label = order[-1]
        for k in order:
            cumulative += row[k]
            if u < cumulative:
                label = k
                break
        column = tuple(right if t == label else error * _SHAPE[t][label] for t in range(3))
        return column, True, distance


MODEL_PACK = pack(
    kernels.MODEL_FIELDS,
    {
        "max_range_m": MAX_RANGE_M,
        "lidar_nominal_dropout": LIDAR_NOMINAL_DROPOUT,
        "lidar_max_dropout": LIDAR_MAX_DROPOUT,
        "lidar_range_exponent": LIDAR_RANGE_EXPONENT,
        "lidar_range_std_m": LIDAR_RANGE_STD_M[0],
        "lidar_range_std_per_m": LIDAR_RANGE_STD_M[1],
        "lidar_tangential_std_m": LIDAR_TANGENTIAL_STD_M[0],
        "lidar_tangential_std_per_m": LIDAR_TANGENTIAL_STD_M[1],
        "lidar_rain_noise_gain": LIDAR_RAIN_NOISE_GAIN,
        "lidar_yaw_std_rad": LIDAR_YAW_STD_RAD,
        "lidar_size_std_m": LIDAR_SIZE_STD_M,
        "camera_half_fov_rad": CAMERA_HALF_FOV_RAD,
        "camera_range_m": CAMERA_RANGE_M,
        "camera_near_detection": CAMERA_NEAR_DETECTION,
        "camera_rain_loss": CAMERA_RAIN_LOSS,
        "camera_range_std_m": CAMERA_RANGE_STD_M[0],
        "camera_range_std_per_m": CAMERA_RANGE_STD_M[1],
        "camera_tangential_std_m": CAMERA_TANGENTIAL_STD_M[0],
        "camera_tangential_std_per_m": CAMERA_TANGENTIAL_STD_M[1],
        "camera_luminance_noise_gain": CAMERA_LUMINANCE_NOISE_GAIN,
        "camera_yaw_std_rad": CAMERA_YAW_STD_RAD,
        "camera_size_std_m": CAMERA_SIZE_STD_M,
        "blur_max_half_width_rad": BLUR_MAX_HALF_WIDTH_RAD,
        "blur_detection_loss": BLUR_DETECTION_LOSS,
        "blur_noise_gain": BLUR_NOISE_GAIN,
        "occluded_detection_floor": OCCLUDED_DETECTION_FLOOR,
        "visible_fraction_full": VISIBLE_FRACTION_FULL,
        "occlusion_noise_gain": OCCLUSION_NOISE_GAIN,
        "min_length_m": _SHAPE_FLOOR_M[0],
        "min_width_m": _SHAPE_FLOOR_M[1],
        "occlusion_rays": float(OCCLUSION_RAYS),
    },
)
"""The model constants the kernels take (:data:`~.kernels.MODEL_FIELDS`)."""
_SHAPE = tuple(tuple(row) for row in SIGNAL_CONFUSION_SHAPE.tolist())
_CDF_ORDER = tuple((t, *(k for k in range(3) if k != t)) for t in range(3))
"""Per true class, the classes in the order of the classifier's inverse CDF."""
_FRAME_FIELDS = tuple(f.name for f in fields(SensorFrame))
_LANE_FIELDS = tuple(f.name for f in fields(LaneMeasurement))


_VISIBLE = kernels.GEOMETRY_FIELDS.index("visible_fraction")
_RADIAL_X = kernels.GEOMETRY_FIELDS.index("radial_x")
_RADIAL = slice(_RADIAL_X, _RADIAL_X + 2)  # radial_x, radial_y


def _sensor_pack(settings: SensorSettings) -> np.ndarray:
    """What ``settings`` fix for the kernels (:data:`~.kernels.SENSOR_FIELDS`)."""
    return pack(
        kernels.SENSOR_FIELDS,
        {
            "detection_range_m": effective_detection_range(settings),
            "lidar_gain": _lidar_gain(settings),
            "rain_intensity": settings.rain_intensity,
            "camera_luminance": settings.camera_luminance,
            "camera_blur": settings.camera_blur,
            "camera_dropout": settings.camera_dropout,
        },
    )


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
