"""Picklable rollout policies: a trained actor, uniform random actions, a controller.

A policy travels to the rollout workers with every collection call. Before a call the worker
binds it to its index (:meth:`bind`), so stochastic policies draw from a generator seeded by
(seed, worker): runs are reproducible for a fixed worker count.
"""

from __future__ import annotations

import copy

import numpy as np
import torch

from arcrl_sumo.agents.common import policy_action


def _seed(seed: int, worker: int) -> int:
    return (int(seed) * 1_000_003 + int(worker) * 7919 + 17) % (2**63 - 1)


class ActorPolicy:
    """An agent's actor, observation normaliser and action scaler, detached for rollouts."""

    def __init__(self, agent, deterministic: bool = False, seed: int = 0) -> None:
        """Snapshot ``agent``'s acting parts (copies: later updates do not leak in)."""
        self.actor = copy.deepcopy(agent.actor).cpu().eval()
        self.normalizer = copy.deepcopy(agent.obs_normalizer).cpu()
        self.scaler = agent.scaler
        self.deterministic = deterministic
        self.seed = seed
        self._generator: torch.Generator | None = None

    def bind(self, worker: int) -> None:
        """Seed the exploration noise for worker ``worker``."""
        if not self.deterministic:
            self._generator = torch.Generator().manual_seed(_seed(self.seed, worker))

    def reset(self, episode) -> None:
        """Nothing to reset (the actor is memoryless)."""

    def __call__(self, observation: np.ndarray, info: dict) -> np.ndarray:
        """The actor's action for one observation."""
        if not self.deterministic and self._generator is None:
            self.bind(0)
        generator = None if self.deterministic else self._generator
        return policy_action(self.actor, self.normalizer, self.scaler, observation, generator)


class RandomPolicy:
    """Uniform random actions within the bounds (the SAC family's warm-up)."""

    def __init__(self, low, high, seed: int = 0) -> None:
        """Actions uniform in [low, high]."""
        self.low = np.asarray(low, dtype=np.float32)
        self.high = np.asarray(high, dtype=np.float32)
        self.seed = seed
        self._rng = np.random.default_rng(_seed(seed, 0))

    def bind(self, worker: int) -> None:
        """Seed the draws for worker ``worker``."""
        self._rng = np.random.default_rng(_seed(self.seed, worker))

    def reset(self, episode) -> None:
        """Nothing to reset."""

    def __call__(self, observation: np.ndarray, info: dict) -> np.ndarray:
        """One uniform draw."""
        return self._rng.uniform(self.low, self.high).astype(np.float32)
