"""Contracts shared by every floor: observation layout, channels, control period, actions.

Nothing here imports another part of the platform (numpy only), so the environment that
writes these contracts and the controllers and agents that read them all sit above it.
"""

from arcrl_sumo.contract.channels import COST_CHANNELS, REWARD_TERMS
from arcrl_sumo.contract.control import ACTION_FIELDS, CONTROL_PERIOD_S, action_bounds
from arcrl_sumo.contract.observation import (
    AGENT_FIELDS,
    MAX_AGENTS,
    OBSERVATION_LAYOUT,
    OBSERVATION_SIZE,
    PREVIEW_M,
    STOP_HORIZON_M,
    decode,
)
from arcrl_sumo.contract.step import StepContext

__all__ = [
    "ACTION_FIELDS",
    "AGENT_FIELDS",
    "CONTROL_PERIOD_S",
    "COST_CHANNELS",
    "MAX_AGENTS",
    "OBSERVATION_LAYOUT",
    "OBSERVATION_SIZE",
    "PREVIEW_M",
    "REWARD_TERMS",
    "STOP_HORIZON_M",
    "StepContext",
    "action_bounds",
    "decode",
]
