"""The safety shield: reachable tubes, barrier functions, QP projection, emergency braking.

It has the final word over every action and knows nothing of the policy or the reward; its
constants (:class:`ShieldConfig`) are fixed before any test and never learned online.
"""

from arcrl_sumo.shield.config import ShieldConfig
from arcrl_sumo.shield.friction import FrictionEstimator
from arcrl_sumo.shield.inputs import (
    NOMINAL_COVARIANCE,
    LaneGeometry,
    ShieldInput,
    tracks_from_agents,
)
from arcrl_sumo.shield.qp import ClarabelProjection, CvxpyProjection, QPResult
from arcrl_sumo.shield.shield import (
    ACCEPTED,
    CAUSES,
    PROJECTED,
    REPLACED,
    ActiveConstraint,
    Shield,
    ShieldReport,
)
from arcrl_sumo.shield.tubes import MarginAdapter, TrackArrays

__all__ = [
    "ACCEPTED",
    "CAUSES",
    "NOMINAL_COVARIANCE",
    "PROJECTED",
    "REPLACED",
    "ActiveConstraint",
    "ClarabelProjection",
    "CvxpyProjection",
    "FrictionEstimator",
    "LaneGeometry",
    "MarginAdapter",
    "QPResult",
    "Shield",
    "ShieldConfig",
    "ShieldInput",
    "ShieldReport",
    "TrackArrays",
    "tracks_from_agents",
]
