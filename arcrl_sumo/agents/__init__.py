"""Learning algorithms: SAC, constrained SAC, behavioural cloning and ARCRL, and their parts.

Agents never import SUMO, the environment or the controllers (the invariant the package
layout keeps): they see flat observation vectors, actions in the environment's bounds and
costs as named channels. The pieces (networks, replay buffer, normaliser, configs) are
shared with the ARCRL agent.
"""

from arcrl_sumo.agents.arcrl import ARCRL, ContextTracker, LatentContextSAC
from arcrl_sumo.agents.bc import BehaviourCloning, Dataset
from arcrl_sumo.agents.common import (
    ActionScaler,
    ARCRLConfig,
    BCConfig,
    CSACConfig,
    LatentConfig,
    RunningNormalizer,
    SACConfig,
    seed_everything,
)
from arcrl_sumo.agents.context import ChangeDetector, ContextEstimator
from arcrl_sumo.agents.csac import CSAC, pessimistic_value, upper_confidence
from arcrl_sumo.agents.experts import MixtureActor
from arcrl_sumo.agents.networks import (
    CostCriticEnsemble,
    CostCriticHeads,
    EnsembleLinear,
    QEnsemble,
    TanhGaussianActor,
    mlp,
)
from arcrl_sumo.agents.replay import Batch, DemonstrationSampler, EpisodeReplay, ReplayBuffer
from arcrl_sumo.agents.sac import SAC

__all__ = [
    "ARCRL",
    "CSAC",
    "SAC",
    "ARCRLConfig",
    "ActionScaler",
    "BCConfig",
    "Batch",
    "BehaviourCloning",
    "CSACConfig",
    "ChangeDetector",
    "ContextEstimator",
    "ContextTracker",
    "CostCriticEnsemble",
    "CostCriticHeads",
    "Dataset",
    "DemonstrationSampler",
    "EnsembleLinear",
    "EpisodeReplay",
    "LatentConfig",
    "LatentContextSAC",
    "MixtureActor",
    "QEnsemble",
    "ReplayBuffer",
    "RunningNormalizer",
    "SACConfig",
    "TanhGaussianActor",
    "mlp",
    "pessimistic_value",
    "seed_everything",
    "upper_confidence",
]
