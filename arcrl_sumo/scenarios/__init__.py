"""Scenario families: typed YAML configs, behaviour profiles and seeded episode sampling.

``load_family("nominal-urban")`` reads and validates ``scenarios/nominal-urban.yaml``;
``sample_episode(family, "eval", 17)`` turns it into one reproducible :class:`EpisodeSpec`.
"""

from arcrl_sumo.scenarios.behaviour import (
    VEHICLE_CLASSES,
    BehaviourProfile,
    VehicleClass,
    load_behaviours,
    profile_shares,
    vtype_attributes,
)
from arcrl_sumo.scenarios.config import FamilyConfig, ScenarioConfigError, Uniform
from arcrl_sumo.scenarios.sampler import (
    EpisodeSpec,
    episode_seed,
    list_families,
    load_family,
    sample_episode,
)

__all__ = [
    "VEHICLE_CLASSES",
    "BehaviourProfile",
    "EpisodeSpec",
    "FamilyConfig",
    "ScenarioConfigError",
    "Uniform",
    "VehicleClass",
    "episode_seed",
    "list_families",
    "load_behaviours",
    "load_family",
    "profile_shares",
    "sample_episode",
    "vtype_attributes",
]
