"""The controller plugin interface and its registry.

A controller turns an observation (and the cycle's typed
:class:`~arcrl_sumo.contract.StepContext`) into an action each 50 ms cycle. Every method of the
platform (the expert, baselines, ARCRL) is a controller, run by the same simulate and
evaluation pipeline. Third-party controllers register through the entry-point group
``arcrl_sumo.controllers`` (``name = "package.module:ControllerClass"``) and are then found
by name like the built-in ones.

A plugin named like a built-in controller does not replace it: the built-in is used and a
:class:`ControllerPluginWarning` says so; a plugin that cannot be imported is a
:class:`ControllerError` naming its entry point, asked for by name only (the built-ins and the
other plugins work on). :func:`listing` reports every controller and plugin, with the
problems of each, for ``arcrl simulate --list-controllers``.

Every action a controller returns is checked by :func:`check_action` (two finite numbers).
"""

from __future__ import annotations

import contextlib
import importlib
import warnings
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import EntryPoint, distributions, entry_points

import numpy as np

from arcrl_sumo.contract import StepContext

ENTRY_POINT_GROUP = "arcrl_sumo.controllers"

_REGISTRY: dict[str, Callable[..., Controller]] = {}


class ControllerError(RuntimeError):
    """A controller failed (the message names it and what went wrong).

    Its plugin cannot be loaded or created, its ``act`` or ``reset`` raised, or it returned
    no valid action.
    """


class ActionError(ValueError):
    """A controller's action is not two finite numbers (see :func:`check_action`)."""


class ControllerPluginWarning(UserWarning):
    """A controller plugin is shadowed by a built-in or by another plugin of its name."""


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
    names |= {ep.name for ep in _plugins()}
    return sorted(names)


def _plugins() -> list[EntryPoint]:
    """The entry points of :data:`ENTRY_POINT_GROUP` (not loaded).

    An installed distribution whose ``entry_points.txt`` cannot be read (any package's: one
    bad file breaks ``importlib.metadata.entry_points``) is left out with a
    :class:`ControllerPluginWarning` naming it; the others are read one by one.
    """
    try:
        return list(entry_points(group=ENTRY_POINT_GROUP))
    except Exception:
        pass
    found, seen = [], set()
    for dist in distributions():
        name = str(dist.metadata["Name"] or "?")
        key = name.lower().replace("_", "-")
        if key in seen:  # the first of a name on the path, as entry_points() takes
            continue
        seen.add(key)
        try:
            found += [ep for ep in dist.entry_points if ep.group == ENTRY_POINT_GROUP]
        except Exception as error:
            detail = " ".join(f"{type(error).__name__}: {error}".split())
            warnings.warn(
                f"the entry points of {name} {dist.version} cannot be read ({detail}): "
                "its controller plugins, if any, are left out",
                ControllerPluginWarning,
                stacklevel=3,
            )
    return found


def _builtin(name: str) -> bool:
    """``name`` is one of this package's controllers (not a plugin's, not a test's)."""
    if name in _LAZY:
        return True
    module = getattr(_REGISTRY.get(name), "__module__", None) or ""
    return module.startswith("arcrl_sumo.")


def plugin_label(ep: EntryPoint) -> str:
    """``name = module:Object`` and the distribution that declares it, for messages."""
    dist = getattr(ep, "dist", None)
    where = f" of {dist.metadata['Name']} {dist.version}" if dist is not None else ""
    return f"entry point '{ep.name} = {ep.value}'{where}"


def _load(ep: EntryPoint) -> Callable[..., Controller]:
    """The factory behind a plugin's entry point (a ControllerError when it cannot load)."""
    try:
        factory = ep.load()
    except Exception as error:  # an import error, a syntax error, whatever its import raised
        detail = " ".join(f"{type(error).__name__}: {error}".split())
        raise ControllerError(
            f"controller plugin {ep.name!r} ({plugin_label(ep)}) cannot be loaded: {detail}"
        ) from error
    if not callable(factory):
        raise ControllerError(
            f"controller plugin {ep.name!r} ({plugin_label(ep)}) is a "
            f"{type(factory).__name__}, not a controller class or factory"
        )
    return factory


def _shadowed(name: str, plugins: list[EntryPoint]) -> None:
    """Warn that plugins named ``name`` lose to the built-in (or to the first plugin)."""
    if _builtin(name):
        for ep in plugins:
            warnings.warn(
                f"controller plugin {ep.name!r} ({plugin_label(ep)}) is named like the "
                f"built-in controller {name!r}: the built-in is used",
                ControllerPluginWarning,
                stacklevel=3,
            )
    elif len(plugins) > 1:
        others = "; ".join(plugin_label(ep) for ep in plugins[1:])
        warnings.warn(
            f"controller plugin {name!r} is declared {len(plugins)} times: "
            f"{plugin_label(plugins[0])} is used, not {others}",
            ControllerPluginWarning,
            stacklevel=3,
        )


def make(name: str, **kwargs) -> Controller:
    """Instantiate a controller by name.

    A built-in controller wins over a plugin of its name (a
    :class:`ControllerPluginWarning` names the plugin).

    Raises:
        KeyError: naming the available controllers when ``name`` is unknown.
        ControllerError: the plugin ``name`` cannot be loaded or created, or what it makes
            has no ``act`` method.
    """
    plugins = [ep for ep in _plugins() if ep.name == name]
    if plugins:
        _shadowed(name, plugins)
    if _builtin(name) or (name in _REGISTRY and not plugins):
        if name not in _REGISTRY:
            importlib.import_module(_LAZY[name])
        return _REGISTRY[name](**kwargs)
    if not plugins:
        raise KeyError(f"unknown controller {name!r}; available: {', '.join(available())}")
    ep = plugins[0]
    factory = _load(ep)
    if name in _REGISTRY:  # the plugin's module registered itself under its name
        factory = _REGISTRY[name]
    try:
        controller = factory(**kwargs)
    except Exception as error:
        detail = " ".join(f"{type(error).__name__}: {error}".split())
        raise ControllerError(
            f"controller plugin {name!r} ({plugin_label(ep)}) cannot be created: {detail}"
        ) from error
    if not callable(getattr(controller, "act", None)):
        raise ControllerError(
            f"controller plugin {name!r} ({plugin_label(ep)}) made a "
            f"{type(controller).__name__}, which has no act(observation, context) method"
        )
    if getattr(controller, "name", Controller.name) == Controller.name:
        with contextlib.suppress(AttributeError, TypeError):
            controller.name = name  # messages and rows name it by its entry point
    return controller


def describe(controller) -> str:
    """A controller's name for messages (``inner (shielded)`` for a shield around one)."""
    inner = getattr(controller, "inner", None)
    if inner is not None and inner is not controller:
        return f"{describe(inner)} (shielded)"
    name = getattr(controller, "name", None)
    return name if isinstance(name, str) and name else type(controller).__name__


def check_action(action, controller: str = "controller", finite: bool = True) -> np.ndarray:
    """``action`` as a float64 array of shape (2,), checked: two finite numbers.

    Args:
        action: What a controller's ``act`` returned.
        controller: The controller's name, for the message.
        finite: Also require finite values (False: a NaN passes, for the shield, which
            replaces a non-finite proposal by its emergency action).

    Raises:
        ActionError: ``action`` is None, not numeric, not of shape (2,) or not finite; the
            message names the controller and says what is wrong.
    """
    expected = "expected (steering rate [rad/s], acceleration [m/s^2])"
    if action is None:
        raise ActionError(f"controller {controller!r} returned None, {expected}")
    try:
        raw = np.asarray(action)
        if raw.dtype.kind == "O":  # e.g. [None, 1.0]: each element must be a real number
            values = np.array([_real(v) for v in raw.ravel()]).reshape(raw.shape)
        elif raw.dtype.kind in "biuf":
            values = raw.astype(np.float64)
        else:
            raise TypeError(raw.dtype)
    except (TypeError, ValueError):
        shown = " ".join(repr(action).split())
        shown = shown if len(shown) <= 60 else shown[:57] + "..."
        raise ActionError(
            f"controller {controller!r} returned a {type(action).__name__} that is not "
            f"numeric ({shown}), {expected}"
        ) from None
    if values.shape != (2,):
        what = "a scalar" if values.ndim == 0 else f"an action of shape {values.shape}"
        raise ActionError(f"controller {controller!r} returned {what}, {expected}")
    if finite and not (np.isfinite(values[0]) and np.isfinite(values[1])):
        raise ActionError(
            f"controller {controller!r} returned a non-finite action "
            f"[{values[0]:g}, {values[1]:g}], {expected}"
        )
    return values


def _real(value) -> float:
    """``value`` as a float if it is a real number (None, text and the like raise)."""
    if value is None or isinstance(value, (str, bytes, complex)):
        raise TypeError(type(value).__name__)
    return float(value)


@dataclass(frozen=True)
class Listed:
    """One line of :func:`listing`.

    Attributes:
        name: The controller's name.
        source: ``built-in``, ``plugin``, or ``registered`` (by :func:`register` outside this
            package and its plugins' entry points, e.g. in a test).
        target: A plugin's entry point (``module:Object`` and its distribution); "" for a
            built-in.
        problem: Why a plugin is not used ("" when it is): it cannot be loaded, or a built-in
            or another plugin of its name wins.
    """

    name: str
    source: str
    target: str = ""
    problem: str = ""

    def as_dict(self) -> dict[str, str]:
        """JSON-ready form."""
        return {"name": self.name, "source": self.source, "target": self.target,
                "problem": self.problem}  # fmt: skip


def listing() -> list[Listed]:
    """Every built-in controller and every plugin, each plugin loaded to find its problems."""
    plugins = sorted(_plugins(), key=lambda ep: ep.name)
    names = sorted(set(_REGISTRY) | set(_LAZY))
    rows = [Listed(name, "built-in") for name in names if _builtin(name)]
    rows += [
        Listed(name, "registered")
        for name in names
        if not _builtin(name) and name not in {ep.name for ep in plugins}
    ]
    seen: set[str] = set()
    for ep in plugins:
        dist = getattr(ep, "dist", None)
        target = ep.value + (f" ({dist.metadata['Name']} {dist.version})" if dist else "")
        if _builtin(ep.name):
            problem = f"not used: the built-in {ep.name!r} wins"
        elif ep.name in seen:
            problem = f"not used: another plugin named {ep.name!r} comes first"
        else:
            problem = ""
            try:
                _load(ep)
            except ControllerError as error:
                problem = str(error).split(" cannot be loaded: ", 1)[-1]
                problem = f"cannot be loaded: {problem}"
        seen.add(ep.name)
        rows.append(Listed(ep.name, "plugin", target, problem))
    return rows
