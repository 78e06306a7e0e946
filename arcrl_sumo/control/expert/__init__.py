"""The expert driver (:class:`ExpertController`), split by behaviour.

- :mod:`.controller`: the registered controller, composing the behaviours step by step
  (its module docstring describes the driver).
- :mod:`.longitudinal`: IDM, the desired speed, the leader, stop lines, the box.
- :mod:`.lateral`: path tracking (Stanley with curvature feed-forward, off-tracking, side
  clearance).
- :mod:`.gaps`: gap acceptance at junctions.
- :mod:`.lane_change`: the route's lane changes.
- :mod:`.state`: the per-episode state.
"""

from arcrl_sumo.control.expert.controller import ExpertController
from arcrl_sumo.control.expert.gaps import (
    AGENT_YIELD_DECEL_MPS2,
    CONFLICT_HOLD_M,
    HEAD_ON_RAD,
    HOLD_DECEL_MPS2,
    INSIDE_MIN_M,
    INSIDE_STOP_DECEL_MPS2,
    PARALLEL_RAD,
    PASSING_MARGIN_M,
    STANDING_HOLD_M,
    STANDING_MARGIN_M,
    TURNING_RAD_S,
    WAIT_INSIDE_M,
)
from arcrl_sumo.control.expert.lane_change import (
    LANE_CHANGE_ABORT,
    LANE_CHANGE_BRAKE_MPS2,
    LANE_CHANGE_GAP_S,
    LANE_CHANGE_MAX_M,
    LANE_CHANGE_MIN_M,
    LANE_CHANGE_SHORTEST_M,
    LANE_CHANGE_SLOW_MPS,
    LANE_CHANGE_TIME_S,
    LANE_CHANGE_WAIT_M,
    QUEUE_JOIN_DECEL_MPS2,
    QUEUE_SPEED_MPS,
)
from arcrl_sumo.control.expert.lateral import OFFTRACK_MAX_M, PREVIEW, SIDE_CLEARANCE_M
from arcrl_sumo.control.expert.longitudinal import ALIGNED_RAD, HURRY_ACCEL_MPS2

__all__ = [
    "AGENT_YIELD_DECEL_MPS2",
    "ALIGNED_RAD",
    "CONFLICT_HOLD_M",
    "HEAD_ON_RAD",
    "HOLD_DECEL_MPS2",
    "HURRY_ACCEL_MPS2",
    "INSIDE_MIN_M",
    "INSIDE_STOP_DECEL_MPS2",
    "LANE_CHANGE_ABORT",
    "LANE_CHANGE_BRAKE_MPS2",
    "LANE_CHANGE_GAP_S",
    "LANE_CHANGE_MAX_M",
    "LANE_CHANGE_MIN_M",
    "LANE_CHANGE_SHORTEST_M",
    "LANE_CHANGE_SLOW_MPS",
    "LANE_CHANGE_TIME_S",
    "LANE_CHANGE_WAIT_M",
    "OFFTRACK_MAX_M",
    "PARALLEL_RAD",
    "PASSING_MARGIN_M",
    "PREVIEW",
    "QUEUE_JOIN_DECEL_MPS2",
    "QUEUE_SPEED_MPS",
    "SIDE_CLEARANCE_M",
    "STANDING_HOLD_M",
    "STANDING_MARGIN_M",
    "TURNING_RAD_S",
    "WAIT_INSIDE_M",
    "ExpertController",
]
