"""Rollout policies as controllers: uniform random actions, a registered controller.

With :class:`~arcrl_sumo.control.policy.ActorPolicy` (a trained actor) these are what the
training runner sends to its workers. Each is a :class:`~arcrl_sumo.control.base.Controller`,
run by the episode loop like any other controller, and picklable: a policy travels to the
rollout workers with every collection call (a registered controller is built by name where
it first acts). Before a call the worker binds it to its index (``bind``), so stochastic
policies draw from a generator seeded by (seed, worker): runs are reproducible for a fixed
worker count.
"""

from __future__ import annotations

import numpy as np

from arcrl_sumo.contract import StepContext
from arcrl_sumo.control.base import Controller, make
from arcrl_sumo.control.policy import worker_seed


class RandomPolicy(Controller):
    """Uniform random actions within the bounds (the SAC family's warm-up)."""

    def __init__(self, low, high, seed: int = 0) -> None:
        """Actions uniform in [low, high]."""
        self.low = np.asarray(low, dtype=np.float32)
        self.high = np.asarray(high, dtype=np.float32)
        self.seed = seed
        self._rng = np.random.default_rng(worker_seed(seed, 0))

    def bind(self, worker: int) -> None:
        """Seed the draws for worker ``worker``."""
        self._rng = np.random.default_rng(worker_seed(self.seed, worker))

    def reset(self, episode) -> None:
        """Nothing to reset."""

    def act(self, observation: np.ndarray, context: StepContext | None = None) -> np.ndarray:
        """One uniform draw."""
        return self._rng.uniform(self.low, self.high).astype(np.float32)


class RegisteredController(Controller):
    """A registered controller (e.g. the expert), picklable by name.

    It is built, with ``kwargs``, in the process where it first acts (a rollout worker).
    """

    def __init__(self, name: str, **kwargs) -> None:
        """Use controller ``name`` built with ``kwargs``."""
        self.name, self.kwargs = name, kwargs
        self._controller: Controller | None = None

    def __getstate__(self) -> dict:
        return {"name": self.name, "kwargs": self.kwargs}

    def __setstate__(self, state: dict) -> None:
        self.name, self.kwargs, self._controller = state["name"], state["kwargs"], None

    def _get(self) -> Controller:
        if self._controller is None:
            self._controller = make(self.name, **self.kwargs)
        return self._controller

    def reset(self, episode) -> None:
        """Start an episode."""
        self._get().reset(episode)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """The controller's action."""
        return self._get().act(observation, context)

    def diagnostics(self) -> dict[str, float]:
        """The controller's diagnostics."""
        return self._get().diagnostics()
