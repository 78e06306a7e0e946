"""Rollout policies as controllers: random actions, a registered controller, a demonstrator.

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

from arcrl_sumo.contract import StepContext, action_bounds
from arcrl_sumo.control.base import Controller, make
from arcrl_sumo.control.interface import ActionInterface
from arcrl_sumo.control.policy import worker_seed
from arcrl_sumo.vehicle import VehicleParams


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


class Demonstrator(Controller):
    """The expert as a teacher for behavioural cloning, with DART noise injection.

    Each cycle it executes the expert's action plus Gaussian noise (standard deviation
    ``noise_std`` per dimension, clipped to the ego's bounds) and labels the step with the
    expert's clean action (Laskey et al. 2017, "DART"): the demonstrations then visit the
    states a cloned policy's own errors lead to, and show how the expert corrects them.
    Under the ``residual`` interface the label is the correction the policy must learn,
    clip(expert - base, residual box), with the base driver run alongside on the same
    observations. :attr:`policy_action` is the label (what the rollout stores).
    """

    def __init__(self, interface=None, noise_std=(0.0, 0.0), seed: int = 0) -> None:
        """A demonstrator labelling for ``interface`` (None: ``raw``)."""
        self.interface = interface if interface is not None else ActionInterface()
        self._low, self._high = np.asarray(action_bounds(VehicleParams()), dtype=np.float64)
        self._label_low, self._label_high = self.interface.policy_bounds()
        self.noise_std = np.asarray(noise_std, dtype=np.float64)
        if self.noise_std.shape != (2,) or not np.all(self.noise_std >= 0.0):
            raise ValueError(f"noise_std: two standard deviations >= 0, got {noise_std!r}")
        self.seed = seed
        self._rng = np.random.default_rng(worker_seed(seed, 0))
        self._expert: Controller | None = None
        self._base: Controller | None = None
        self.policy_action = np.zeros(2, dtype=np.float32)

    def __getstate__(self) -> dict:
        return {"interface": self.interface, "noise_std": self.noise_std, "seed": self.seed}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["interface"], state["noise_std"], state["seed"])

    def _controllers(self) -> tuple[Controller, Controller | None]:
        if self._expert is None:
            self._expert = make("expert")
            self._base = make("base") if self.interface.kind == "residual" else None
        return self._expert, self._base

    def bind(self, worker: int) -> None:
        """Seed the noise for worker ``worker``."""
        self._rng = np.random.default_rng(worker_seed(self.seed, worker))

    def reset(self, episode) -> None:
        """Start an episode (the expert and the base driver)."""
        expert, base = self._controllers()
        expert.reset(episode)
        if base is not None:
            base.reset(episode)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """The executed (noisy) action; the clean label goes to :attr:`policy_action`."""
        expert, base = self._controllers()
        clean = np.asarray(expert.act(observation, context), dtype=np.float64)
        label = clean
        if base is not None:
            correction = clean - base.act(observation, None)
            label = np.clip(correction, self._label_low, self._label_high)
        self.policy_action = label.astype(np.float32)
        noisy = clean + self._rng.normal(0.0, 1.0, 2) * self.noise_std
        return np.clip(noisy, self._low, self._high).astype(np.float32)

    def diagnostics(self) -> dict[str, float]:
        """The expert's diagnostics."""
        return self._controllers()[0].diagnostics()
