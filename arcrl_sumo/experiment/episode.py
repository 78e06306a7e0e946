"""The one episode loop: an environment stepped under a controller.

`arcrl simulate`, evaluation and training rollouts all run episodes through these three
functions, so an episode starts, steps and ends the same way everywhere:

- :func:`start` resets the environment to an episode index and the controller to that
  episode; an episode SUMO cannot start raises :class:`EpisodeStartError`, which carries
  the metrics row of the failed start (outcome ``error``, the episode's network, family and
  seed), so every caller reports it the same way and goes on;
- :func:`step` runs one control cycle: the controller acts on the observation and the
  typed step context (``info["context"]``), its action is checked (two finite numbers), the
  environment steps; a controller that raises or returns no valid action raises
  :class:`~arcrl_sumo.control.base.ControllerError` naming the controller, the episode and
  the step;
- :func:`run_episode` is :func:`start` and :func:`step` until the episode ends; a
  controller's failure ends that episode with an ``error`` row (the caller goes on).

Controllers and trained policies share one interface
(:class:`~arcrl_sumo.control.base.Controller`: ``reset``, ``act``, ``diagnostics``);
nothing here imports the controllers, the runner only couples them to the environment.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from arcrl_sumo.control.base import ActionError, ControllerError, check_action, describe
from arcrl_sumo.env import EpisodeMetrics
from arcrl_sumo.sim.session import SumoError


class EpisodeStartError(RuntimeError):
    """SUMO could not start the episode (e.g. the ego cannot be inserted on a jammed edge).

    Attributes:
        index: The episode index.
        metrics: The episode's row: outcome ``error``, the error, network, family, seed.
    """

    def __init__(self, index: int, metrics: EpisodeMetrics) -> None:
        super().__init__(f"episode {index}: {metrics.error}")
        self.index = index
        self.metrics = metrics

    def __reduce__(self):
        # picklable with its arguments (a worker process's error reaches its pool)
        return type(self), (self.index, self.metrics)


@dataclass
class Step:
    """One control cycle: what the controller saw and did, and what the environment gave.

    Attributes:
        observation: The observation acted on.
        action: The controller's action (as float32).
        reward: The step's reward (the sum of ``info["reward_terms"]``).
        next_observation: The observation after the step.
        terminated: The episode ended (critical violation or completion).
        truncated: The episode was cut (time limit, stuck, SUMO error).
        info: The environment's info after the step (``context``, ``costs``, ``metrics``, ...).
    """

    observation: np.ndarray
    action: np.ndarray
    reward: float
    next_observation: np.ndarray
    terminated: bool
    truncated: bool
    info: dict

    @property
    def done(self) -> bool:
        """The episode is over."""
        return self.terminated or self.truncated


@dataclass(frozen=True)
class EpisodeResult:
    """How an episode ended.

    Attributes:
        metrics: Its endpoints (for an episode that could not start: outcome ``error``).
        steps: Control cycles run (0 when it could not start).
    """

    metrics: EpisodeMetrics
    steps: int

    @property
    def started(self) -> bool:
        """SUMO started the episode (a started episode runs at least one cycle)."""
        return self.steps > 0


def start(env, controller, index: int) -> tuple[np.ndarray, dict]:
    """Reset ``env`` to episode ``index`` and ``controller`` to that episode.

    Returns:
        The first observation and info.

    Raises:
        EpisodeStartError: SUMO could not start the episode (the next start works).
        ControllerError: the controller's ``reset`` raised (SUMO has started the episode).
    """
    try:
        observation, info = env.reset(options={"index": index})
    except SumoError as error:
        episode = env.episode
        metrics = EpisodeMetrics(
            outcome="error",
            error=str(error),
            network=episode.network,
            family=episode.family,
            seed=episode.seed,
        )
        raise EpisodeStartError(index, metrics) from error
    try:
        controller.reset(info["episode"])
    except Exception as error:
        detail = " ".join(f"{type(error).__name__}: {error}".split())
        raise ControllerError(
            f"episode {index}: controller {describe(controller)!r} failed in reset: {detail}"
        ) from error
    return observation, info


def step(
    env,
    controller,
    observation: np.ndarray,
    info: dict,
    index: int | None = None,
    cycle: int | None = None,
) -> Step:
    """One control cycle of ``controller`` on ``env`` from ``observation`` and ``info``.

    The controller's action is checked (:func:`~arcrl_sumo.control.base.check_action`:
    shape (2,), finite) and executed as it is; the step records it as float32 (the action
    space's type).

    Args:
        env: The environment.
        controller: The controller acting.
        observation: The observation it acts on.
        info: The environment's info with it (``info["context"]`` goes to the controller).
        index: The episode index, for messages (None: not named).
        cycle: The episode's control cycle this is (1 for the first), for messages.

    Raises:
        ControllerError: the controller's ``act`` raised, or returned None, a scalar, an
            action of another shape, a non-numeric or a non-finite one; the message names the
            controller, the episode and the step.
    """
    try:
        action = check_action(controller.act(observation, info["context"]), describe(controller))
    except Exception as error:
        where = ", ".join(
            part
            for part in (
                f"episode {index}" if index is not None else "",
                f"step {cycle}" if cycle is not None else "",
            )
            if part
        )
        where = f"{where}: " if where else ""
        if isinstance(error, ActionError):
            message = f"{where}{error}"
        else:
            detail = " ".join(f"{type(error).__name__}: {error}".split())
            message = f"{where}controller {describe(controller)!r} failed in act: {detail}"
        raise ControllerError(message) from error
    next_observation, reward, terminated, truncated, next_info = env.step(action)
    return Step(
        observation,
        np.asarray(action, dtype=np.float32),
        float(reward),
        next_observation,
        bool(terminated),
        bool(truncated),
        next_info,
    )


def run_episode(
    env,
    controller,
    index: int,
    on_step: Callable[[Step], None] | None = None,
    max_steps: int | None = None,
) -> EpisodeResult:
    """Run episode ``index`` of ``env`` under ``controller`` to its end.

    Args:
        env: A :class:`~arcrl_sumo.env.DriveEnv`.
        controller: A controller (``reset``, ``act``, ``diagnostics``).
        index: The episode index (its seed within the environment's split).
        on_step: Called after every control cycle (step logs, diagnostics).
        max_steps: End the episode after this many control cycles if it has not ended
            (its metrics are finished there, with the outcome ``step_limit``).

    Returns:
        The episode's metrics and step count; an episode SUMO could not start gives its
        ``error`` row with 0 steps, one whose controller failed (its ``reset`` or ``act``
        raised, or an action was not two finite numbers) its ``error`` row with the steps run
        until then and the failure in ``error`` (nothing raised: the next episode works).
    """
    try:
        observation, info = start(env, controller, index)
    except EpisodeStartError as error:
        return EpisodeResult(error.metrics, 0)
    except ControllerError as error:
        return EpisodeResult(_failed(env, error), 0)
    steps = 0
    while True:
        try:
            record = step(env, controller, observation, info, index, steps + 1)
        except ControllerError as error:
            return EpisodeResult(_failed(env, error), steps)
        steps += 1
        if on_step is not None:
            on_step(record)
        if record.done:
            return EpisodeResult(record.info["metrics"], steps)
        if max_steps is not None and steps >= max_steps:
            env.recorder.finish(env.world, critical=False)
            env.recorder.metrics.outcome = "step_limit"
            return EpisodeResult(env.recorder.metrics, steps)
        observation, info = record.next_observation, record.info


def _failed(env, error: ControllerError) -> EpisodeMetrics:
    """The metrics of an episode its controller failed in: finished there, outcome error."""
    env.recorder.finish(env.world, critical=False)
    metrics = env.recorder.metrics
    metrics.completed = False
    metrics.outcome = "error"
    metrics.error = str(error)
    return metrics
