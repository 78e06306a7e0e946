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
from arcrl_sumo.scenarios.shifts import (
    GridCell,
    IntensityGrid,
    ShiftDefinition,
    apply_cell,
    apply_shift,
    grid_cells,
    list_shifts,
    load_grid,
    load_shift,
)

__all__ = [
    "VEHICLE_CLASSES",
    "BehaviourProfile",
    "EpisodeSpec",
    "FamilyConfig",
    "GridCell",
    "IntensityGrid",
    "ScenarioConfigError",
    "ShiftDefinition",
    "Uniform",
    "VehicleClass",
    "apply_cell",
    "apply_shift",
    "episode_seed",
    "grid_cells",
    "list_families",
    "list_shifts",
    "load_behaviours",
    "load_family",
    "load_grid",
    "load_shift",
    "profile_shares",
    "sample_episode",
    "vtype_attributes",
]
