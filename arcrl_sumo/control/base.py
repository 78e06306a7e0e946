"""The controller plugin interface and its registry.

A controller turns an observation (and the cycle's typed
:class:`~arcrl_sumo.contract.StepContext`) into an action each 50 ms cycle. Every method of the
platform (the expert, baselines, ARCRL) is a controller, run by the same simulate and
evaluation pipeline. Third-party controllers register through the entry-point group
``arcrl_sumo.controllers`` (``name = "package.module:ControllerClass"``) and are then found
by name like the built-in ones.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from collections.abc import Callable
from importlib.metadata import entry_points

import numpy as np

from arcrl_sumo.contract import StepContext

ENTRY_POINT_GROUP = "arcrl_sumo.controllers"

_REGISTRY: dict[str, Callable[..., Controller]] = {}


class Controller(ABC):
    """Per-step controller: ``reset(episode)``, ``act(obs, context)``, ``diagnostics()``.

    Trained policies are controllers too (:mod:`arcrl_sumo.experiment.policies`): one
    interface for everything the episode loop runs. A controller whose draws are random
    may define ``bind(worker)`` to seed them per rollout worker.
    """

    name = "controller"

    def reset(self, episode) -> None:  # noqa: B027 - optional hook
        """Called at the start of every episode with its episode info.

        The info has the episode's ``setup``, ``network``, ``family``, ``split``, ``seed``
        and scenario ``spec``.
        """

    @abstractmethod
    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """The action (steering rate [rad/s], acceleration [m/s^2]) for this cycle.

        ``context`` is the environment's ``info["context"]``; None where a caller has
        no environment (a policy needs only the observation).
        """

    def diagnostics(self) -> dict[str, float]:
        """Per-step quantities worth logging (empty by default)."""
        return {}

    def summary(self) -> dict[str, float]:
        """The episode so far in a few numbers, for its results row (empty by default)."""
        return {}


def register(name: str) -> Callable[[type[Controller]], type[Controller]]:
    """Class decorator: make a controller available by ``name``."""

    def decorate(cls: type[Controller]) -> type[Controller]:
        if name in _REGISTRY:
            raise ValueError(f"controller {name!r} is already registered")
        cls.name = name
        _REGISTRY[name] = cls
        return cls

    return decorate


_LAZY = {
    "constant": "arcrl_sumo.control.builtin",
    "random": "arcrl_sumo.control.builtin",
    "base": "arcrl_sumo.control.base_driver",
    "expert": "arcrl_sumo.control.expert",
    "policy": "arcrl_sumo.control.policy",
    "shielded": "arcrl_sumo.control.shielded",
    "arcrl": "arcrl_sumo.control.runtime",
}
"""Built-in controllers by the module that registers them, imported on first use (the
registry imports none of them: no import circle, and the shield's cvxpy loads only when
asked for, torch only for a trained policy)."""


def available() -> list[str]:
    """Names of every built-in and entry-point controller."""
    names = set(_REGISTRY) | set(_LAZY)
    names |= {ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)}
    return sorted(names)


def make(name: str, **kwargs) -> Controller:
    """Instantiate a controller by name.

    Raises:
        KeyError: naming the available controllers when ``name`` is unknown.
    """
    if name in _LAZY and name not in _REGISTRY:
        importlib.import_module(_LAZY[name])
    factory = _REGISTRY.get(name)
    if factory is None:
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            if ep.name == name:
                factory = ep.load()
                break
    if factory is None:
        raise KeyError(f"unknown controller {name!r}; available: {', '.join(available())}")
    return factory(**kwargs)
