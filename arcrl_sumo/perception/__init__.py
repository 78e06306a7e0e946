"""Simulated onboard perception: sensor models and a fixed fusion stack.

The policy never sees ground truth: :class:`FusionStack` turns the co-simulation's agents,
lane boundaries and signal into a :class:`Perception` every control cycle.
"""

from arcrl_sumo.perception.fusion import (
    CONFIRM_HITS,
    DROP_AFTER_MISSES,
    TENTATIVE_DROP_AFTER_MISSES,
    FusionStack,
    LaneFilter,
    SignalFilter,
    Tracker,
)
from arcrl_sumo.perception.sensors import (
    GHOST_RAIN_THRESHOLD,
    MAX_RANGE_M,
    NOMINAL,
    Detections,
    LaneMeasurement,
    SensorFrame,
    SensorSettings,
    SensorSuite,
    camera_detection_probability,
    effective_detection_range,
    geometry,
    lane_degradation,
    lidar_dropout_probability,
    signal_class,
    signal_error_probability,
)
from arcrl_sumo.perception.types import (
    NO_SIGNAL,
    TRACK_STATE,
    LaneEstimate,
    Perception,
    SignalEstimate,
    Track,
)

__all__ = [
    "CONFIRM_HITS",
    "DROP_AFTER_MISSES",
    "GHOST_RAIN_THRESHOLD",
    "MAX_RANGE_M",
    "NOMINAL",
    "NO_SIGNAL",
    "TENTATIVE_DROP_AFTER_MISSES",
    "TRACK_STATE",
    "Detections",
    "FusionStack",
    "LaneEstimate",
    "LaneFilter",
    "LaneMeasurement",
    "Perception",
    "SensorFrame",
    "SensorSettings",
    "SensorSuite",
    "SignalEstimate",
    "SignalFilter",
    "Track",
    "Tracker",
    "camera_detection_probability",
    "effective_detection_range",
    "geometry",
    "lane_degradation",
    "lidar_dropout_probability",
    "signal_class",
    "signal_error_probability",
]
