"""Rollout workers: one SUMO per worker process, on a local process pool or on Ray.

libsumo runs one simulation per process, so every worker is a process that owns one
:class:`~arcrl_sumo.env.DriveEnv` for its whole life; episodes continue across collection
calls. Collection is synchronous: :meth:`WorkerPool.collect` sends the current policy to
every worker, each steps its environment ``steps`` times, and the results come back in worker
order, so a run with a fixed seed and worker count is reproducible.

Episode indices: worker ``w`` of training seed ``s`` draws the training episodes
``s * 10**7 + w * 10**6 + k`` (k = 0, 1, ...), disjoint across workers and seeds and, like
every training index, disjoint from the evaluation seeds (:func:`~arcrl_sumo.scenarios.
sampler.episode_seed`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import multiprocessing as mp
import os
import random
import time
import traceback
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from arcrl_sumo.agents.replay import CONTEXT_CATEGORIES
from arcrl_sumo.control.base import Controller
from arcrl_sumo.control.interface import ActionInterface, ComposedController
from arcrl_sumo.experiment.pool import (
    RemoteTraceback,
    WorkerError,
    exit_description,
    portable,
    ray_error,
    worker_process_setup,
)

EPISODES_PER_WORKER = 10**6
"""Episode index stride between workers of one training seed."""

EPISODES_PER_SEED = 10**7
"""Episode index stride between training seeds."""

MAX_SKIPPED_RESETS = 20
"""Consecutive episodes that may fail to start before a worker gives up."""


@dataclass(frozen=True)
class EnvSpec:
    """What environment a worker builds (picklable).

    Attributes:
        families: Scenario family -> weight; each episode draws its family from these.
        networks: Networks to draw each episode's network from (uniformly), each used only
            with the families whose categories include it; empty: every network of the
            drawn family.
        split: ``train`` (or ``eval`` for evaluation runs).
        perception: ``fused`` or ``truth`` (see :data:`arcrl_sumo.env.PERCEPTION_MODES`).
        randomise: Context randomisation: each episode also draws a named shift and an
            intensity from ``experiments/domain-randomisation.yaml``, applied from the start
            (domain-randomised SAC at full range; the context methods under their outcome
            curriculum's level, :class:`~arcrl_sumo.experiment.curriculum.ContextLevels`).
        action: The action interface the collected policies act in: with ``residual``, a
            policy rate below 20 Hz or a filter, each worker composes the policy's action
            (:class:`~arcrl_sumo.control.interface.ComposedController`: added to its base
            driver's, held, filtered) and the transitions carry the policy's own action.
    """

    families: Mapping[str, float] = field(default_factory=lambda: {"nominal-urban": 1.0})
    networks: tuple[str, ...] = ()
    split: str = "train"
    perception: str = "fused"
    randomise: bool = False
    action: ActionInterface = field(default_factory=ActionInterface)


@dataclass
class Transition:
    """One control step of experience (numpy arrays; costs keyed by channel).

    ``action`` is the policy's own action: under the ``residual`` interface the correction,
    not the executed command; for a demonstrator, its label (``policy_action``).
    ``decision``: the policy chose ``action`` at this step (False while it holds an
    earlier one, a policy rate below 20 Hz). ``category``: the context the step was driven
    in, an index into :data:`~arcrl_sumo.agents.replay.CONTEXT_CATEGORIES`
    (:func:`context_category`); ``informative``: the step lies within
    :data:`SHIFT_WINDOW_STEPS` after an unannounced shift, or the policy's change detector
    fired on it.
    """

    obs: np.ndarray
    action: np.ndarray
    reward: float
    next_obs: np.ndarray
    terminated: bool
    truncated: bool
    costs: dict[str, float]
    decision: bool = True
    category: int = 0
    informative: bool = False


SHIFT_WINDOW_STEPS = 40
"""Steps (2 s) after an unannounced shift that count as informative transitions."""


def episode_shift(episode):
    """The :class:`~arcrl_sumo.scenarios.config.ShiftConfig` an episode runs under.

    ``episode`` is the environment's :class:`~arcrl_sumo.env.episode.EpisodeInfo` (the
    ``info["episode"]``); None for a hand-made setup without a sampled spec.
    """
    return getattr(getattr(episode, "spec", None), "shift", None)


def context_category(shift, step: int) -> int:
    """The context category of control step ``step`` of an episode under ``shift``.

    The shift's name (weather, behaviour, sensor) once it holds (from the start, or from
    its ``at_step``); nominal before, and for the nominal shift. The combined shift counts
    as weather, the condition its episodes share with the adverse-weather family.
    """
    if shift is None or shift.name == "nominal":
        return 0
    if shift.at_step is not None and step < shift.at_step:
        return 0
    name = "weather" if shift.name == "combined" else shift.name
    return CONTEXT_CATEGORIES.index(name)


@dataclass
class Collected:
    """What one worker returns from one collection call.

    Attributes:
        transitions: The steps, in order.
        episodes: Metrics rows (``EpisodeMetrics.as_dict()``) of the episodes that ended.
        worker: Worker index.
        next_index: Episode index the worker starts next (for resuming).
        skipped: Episodes that failed to start during this call, with the reason.
        cpu_s: CPU time the worker process spent in this call (SUMO included) [s].
    """

    transitions: list[Transition]
    episodes: list[dict]
    worker: int
    next_index: int = 0
    skipped: list[str] = field(default_factory=list)
    cpu_s: float = 0.0


def mixed_source(spec: EnvSpec) -> MixedSource:
    """An episode source over ``spec``'s families, networks and randomisation.

    Seeded by the episode index: the same index (and stage) gives the same episode.

    Raises:
        ValueError: if a listed network fits none of the families.
    """
    return MixedSource(spec)


class MixedSource:
    """``(split, index) -> EpisodeInfo`` over an :class:`EnvSpec`, optionally staged.

    ``stage`` (a :class:`~arcrl_sumo.experiment.curriculum.Stage` or None) restricts the
    draw from the next episode on: only the (family, network) pairs of the stage's
    categories, each family restricted to them and to the stage's route lengths.
    ``level`` (0-1) scales the randomised contexts (with ``spec.randomise``): the drawn
    intensity's range ends at ``level`` of the way from its low to its high end.
    """

    def __init__(self, spec: EnvSpec, stages: Sequence = ()) -> None:
        """Load the families; ``stages`` are checked to leave something to draw.

        Raises:
            ValueError: a listed network fits none of the families, or a stage shares no
                category with the families and networks.
        """
        from arcrl_sumo.networks.registry import find
        from arcrl_sumo.scenarios.sampler import load_family

        self.spec = spec
        self.configs = {n: load_family(n) for n in sorted(spec.families) if spec.families[n] > 0}
        self.pairs: list[tuple[str, str | None, str | None]] = []  # family, network, category
        for network in spec.networks:
            category = find(network).category
            fitting = [n for n, c in self.configs.items() if category in c.categories]
            if not fitting:
                raise ValueError(
                    f"network {network} ({category}) fits none of {sorted(self.configs)}"
                )
            self.pairs += [(n, network, category) for n in fitting]
        if not spec.networks:
            self.pairs = [(n, None, None) for n in self.configs]
        self.randomisation = None
        if spec.randomise:
            from arcrl_sumo.experiment.profiles import load_randomisation

            self.randomisation = load_randomisation()
        self.stage = None
        self.level = 1.0
        self._cache: dict[tuple, object] = {}
        for stage in stages:
            if not self._choices(stage):
                raise ValueError(
                    f"curriculum stage {stage.name}: none of the run's families "
                    f"({', '.join(self.configs)}) and networks is in its categories "
                    f"({', '.join(stage.categories)})"
                )

    def _choices(self, stage) -> list[tuple[str, str | None, float]]:
        """(family, network, weight) the stage may draw."""
        out = []
        for name, network, category in self.pairs:
            weight = float(self.spec.families[name])
            if stage is not None:
                if network is not None and category not in stage.categories:
                    continue
                if network is None and stage.family(self.configs[name]) is None:
                    continue
            out.append((name, network, weight))
        return out

    def _family_source(self, name: str, network: str | None, rng):
        from arcrl_sumo.env.episode import episode_source

        stage = self.stage
        key: tuple = (name, network, None if stage is None else stage.name)
        config = self.configs[name]
        if stage is not None:
            config = stage.family(config)
        if self.randomisation is not None:
            from arcrl_sumo.scenarios.shifts import apply_shift

            shift, intensity = self.randomisation.draw(rng, self.level)
            intensity = round(intensity, 1)  # a bounded set of families to cache
            key += (shift, intensity)
            if key not in self._cache:
                shifted = apply_shift(config, shift, intensity)
                # Randomised conditions hold for the whole episode (no mid-episode switch).
                config = dataclasses.replace(
                    shifted, shift=dataclasses.replace(shifted.shift, at_step=None)
                )
        if key not in self._cache:
            self._cache[key] = episode_source(config, network)
        return self._cache[key]

    def __call__(self, split: str, index: int):
        """The episode ``index`` of ``split`` (under the current stage)."""
        rng = random.Random(index * 2654435761 % 2**32)
        choices = self._choices(self.stage)
        name, network, _ = rng.choices(choices, [w for _, _, w in choices])[0]
        return self._family_source(name, network, rng)(split, index)


class _Runner:
    """The worker body: one environment, stepped under the policy it is sent."""

    def __init__(self, spec: EnvSpec, worker: int, seed: int, next_index: int | None) -> None:
        from arcrl_sumo.env import DriveEnv

        self.source = mixed_source(spec)
        self.env = DriveEnv(
            episode_source=self.source, split=spec.split, perception=spec.perception
        )
        self._episode_stage: str | None = None
        self.worker = worker
        first = seed * EPISODES_PER_SEED + worker * EPISODES_PER_WORKER
        self.next_index = first if next_index is None else next_index
        self.obs = None
        self.info = None
        self.skipped: list[str] = []
        # One composer for the worker's life: its filter and base driver run on across
        # collection rounds while the policy it wraps is replaced.
        self.composer = ComposedController(None, spec.action) if spec.action.composes else None

    def _reset(self, policy) -> None:
        """Start the next episode.

        An episode SUMO cannot start (e.g. the ego cannot be inserted on a jammed first
        edge) is skipped and counted, not fatal.
        """
        from arcrl_sumo.experiment.episode import EpisodeStartError, start

        for _ in range(MAX_SKIPPED_RESETS):
            index = self.next_index
            self.next_index += 1
            try:
                self.obs, self.info = start(self.env, policy, index)
                stage = self.source.stage
                self._episode_stage = None if stage is None else stage.name
                self._episode_level = self.source.level
                break
            except EpisodeStartError as error:
                self.skipped.append(str(error))
        else:
            raise WorkerError(
                f"{MAX_SKIPPED_RESETS} episodes in a row failed to start (the last: "
                f"{self.skipped[-1]})"
            )
        self._return = 0.0
        self._costs = dict.fromkeys(self.info.get("costs") or (), 0.0)
        self._step = 0

    def collect(
        self,
        policy: Controller,
        steps: int,
        restart: bool = False,
        stage=None,
        level: float = 1.0,
    ) -> Collected:
        from arcrl_sumo.experiment.episode import step

        transitions, episodes = [], []
        self.skipped = []
        self.source.stage = stage
        self.source.level = level
        cpu_started = time.process_time()
        if self.composer is not None:
            self.composer.policy = policy
            policy = self.composer
        bind = getattr(policy, "bind", None)
        if bind is not None:
            bind(self.worker)
        if self.obs is None or restart:
            self._reset(policy)
        for _ in range(steps):
            record = step(self.env, policy, self.obs, self.info)
            info = record.info
            # A controller acting for a learner (a composer, a demonstrator) says which
            # action the learner stores; otherwise it is the one executed.
            action = getattr(policy, "policy_action", None)
            action = record.action if action is None else action.copy()
            decision = bool(getattr(policy, "decision", True))
            shift = episode_shift(info.get("episode"))
            at = getattr(shift, "at_step", None)
            informative = at is not None and 0 <= self._step - at < SHIFT_WINDOW_STEPS
            if decision and not informative:
                fired = getattr(policy, "diagnostics", dict)().get("detector_fired", 0.0)
                informative = fired > 0.0
            transitions.append(
                Transition(
                    record.observation,
                    action,
                    record.reward,
                    record.next_observation,
                    record.terminated,
                    record.truncated,
                    dict(info["costs"]),
                    decision,
                    context_category(shift, self._step),
                    informative,
                )
            )
            self._step += 1
            self.obs, self.info = record.next_observation, info
            self._return += record.reward
            for name, value in info["costs"].items():
                self._costs[name] = self._costs.get(name, 0.0) + float(value)
            if record.done:
                row = info["metrics"].as_dict()
                row["return"] = self._return
                row.update({f"cost_{k}": v for k, v in self._costs.items()})
                if self._episode_stage is not None:
                    row["stage"] = self._episode_stage
                if self.source.randomisation is not None:
                    row["context_level"] = self._episode_level
                episodes.append(row)
                self._reset(policy)
        cpu_s = time.process_time() - cpu_started
        return Collected(transitions, episodes, self.worker, self.next_index, self.skipped, cpu_s)

    def close(self) -> None:
        self.env.close()


def _serve(
    connection,
    spec: EnvSpec,
    worker: int,
    seed: int,
    next_index: int | None,
    parent: int | None = None,
) -> None:
    """Process entry point of a local worker.

    ``parent``: the parent's pid; the worker exits soon after it dies
    (:func:`~arcrl_sumo.experiment.pool.exit_with_parent`). An error goes back as raised
    when it survives pickling (else as a :class:`WorkerError`), with its traceback.
    """
    if parent is not None:
        worker_process_setup(parent)
    runner = None
    try:
        runner = _Runner(spec, worker, seed, next_index)
        connection.send(("ready", None))
        while True:
            try:
                command, payload = connection.recv()
            except EOFError:  # the parent is gone
                break
            if command == "collect":
                connection.send(("ok", runner.collect(*payload)))
            elif command == "close":
                break
    except Exception as error:
        with contextlib.suppress(OSError):
            connection.send(("error", (portable(error), traceback.format_exc())))
    finally:
        if runner is not None:
            with contextlib.suppress(Exception):  # no traceback on the way out
                runner.close()
        connection.close()


class LocalPool:
    """Rollout workers as local processes (the default backend)."""

    def __init__(
        self, spec: EnvSpec, workers: int, seed: int, next_indices: Sequence[int] | None = None
    ) -> None:
        """Start ``workers`` processes, each with its own SUMO.

        ``next_indices`` continues each worker's episode sequence (resuming a run).
        """
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        context = mp.get_context("spawn")
        self._connections, self._processes = [], []
        for worker in range(workers):
            parent, child = context.Pipe()
            start = None if next_indices is None else next_indices[worker]
            process = context.Process(
                target=_serve, args=(child, spec, worker, seed, start, os.getpid()), daemon=True
            )
            process.start()
            child.close()
            self._connections.append(parent)
            self._processes.append(process)
        try:
            for k in range(workers):
                self._receive(k)
        except BaseException:
            self.close()
            raise

    def _receive(self, k: int):
        """Worker ``k``'s reply; its error is raised here (its traceback as the cause)."""
        try:
            status, payload = self._connections[k].recv()
        except (EOFError, OSError):
            process = self._processes[k]
            process.join(timeout=5)
            raise WorkerError(
                f"rollout worker {k} died ({exit_description(process.exitcode)})"
            ) from None
        except Exception as error:  # a reply that cannot be read back here
            reason = f"{type(error).__name__}: {error}"
            raise WorkerError(f"rollout worker {k}: its reply was unreadable ({reason})") from None
        if status == "error":
            error, text = payload
            raise error from RemoteTraceback(text)
        return payload

    @property
    def size(self) -> int:
        """Number of workers."""
        return len(self._connections)

    def collect(
        self,
        policy: Controller,
        steps: int,
        restart: bool = False,
        stage=None,
        level: float = 1.0,
    ) -> list[Collected]:
        """``steps`` environment steps on every worker under ``policy`` (worker order).

        ``restart`` abandons the workers' running episodes first (at checkpoints, so that a
        resumed run continues exactly like an uninterrupted one). ``stage`` (a curriculum
        :class:`~arcrl_sumo.experiment.curriculum.Stage`, or None) restricts the episodes
        the workers start from now on; running ones go on, and their rows say the stage
        they started in (``stage``). ``level`` scales the randomised contexts' intensity
        (:attr:`MixedSource.level`; rows: ``context_level``).
        """
        for k, connection in enumerate(self._connections):
            try:
                connection.send(("collect", (policy, steps, restart, stage, level)))
            except (BrokenPipeError, ConnectionError):
                self._receive(k)  # the worker is gone: its error, or how it died
        return [self._receive(k) for k in range(len(self._connections))]

    def close(self) -> None:
        """Stop the workers (and their SUMOs)."""
        for connection in self._connections:
            with contextlib.suppress(BrokenPipeError, OSError):
                connection.send(("close", None))
        for process in self._processes:
            process.join(timeout=10)
            if process.is_alive():
                process.kill()
        self._connections, self._processes = [], []


class RayPool:
    """Rollout workers as Ray actors (``pip install arcrl_sumo[ray]``), for clusters.

    Each actor is a separate worker process of its own with one SUMO, exactly like a local
    worker; ``address`` joins a running cluster (None starts a local Ray instance).
    """

    def __init__(
        self,
        spec: EnvSpec,
        workers: int,
        seed: int,
        address: str | None = None,
        next_indices: Sequence[int] | None = None,
    ) -> None:
        """Start ``workers`` actors (``next_indices`` as for :class:`LocalPool`)."""
        try:
            import ray
        except ImportError as error:
            raise RuntimeError(
                "the Ray backend needs the optional extra: pip install 'arcrl_sumo[ray]'"
            ) from error
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self._ray = ray
        self._started = not ray.is_initialized()
        if self._started:
            ray.init(
                address=address,
                num_cpus=None if address else max(workers, 1),
                include_dashboard=False,
                log_to_driver=False,
            )
        actor = ray.remote(num_cpus=1)(_Runner)
        self._actors = [
            actor.remote(spec, w, seed, None if next_indices is None else next_indices[w])
            for w in range(workers)
        ]

    @property
    def size(self) -> int:
        """Number of workers."""
        return len(self._actors)

    def collect(
        self,
        policy: Controller,
        steps: int,
        restart: bool = False,
        stage=None,
        level: float = 1.0,
    ) -> list[Collected]:
        """``steps`` environment steps on every worker under ``policy`` (worker order)."""
        ray = self._ray
        try:
            return ray.get(
                [a.collect.remote(policy, steps, restart, stage, level) for a in self._actors]
            )
        except ray.exceptions.RayError as error:
            raise ray_error(error, "a rollout worker") from error

    def close(self) -> None:
        """Stop the actors (and the local Ray instance if this pool started it)."""
        ray = self._ray
        for actor in self._actors:
            with contextlib.suppress(ray.exceptions.RayError):
                ray.get(actor.close.remote())
            ray.kill(actor)
        self._actors = []
        if self._started:
            ray.shutdown()


WorkerPool = LocalPool | RayPool


def make_pool(
    spec: EnvSpec,
    workers: int,
    seed: int,
    backend: str = "local",
    address: str | None = None,
    next_indices: Sequence[int] | None = None,
) -> WorkerPool:
    """A pool of ``workers`` on ``backend`` (``local`` or ``ray``)."""
    if next_indices is not None and len(next_indices) != workers:
        raise ValueError(f"{len(next_indices)} resume indices for {workers} workers")
    if backend == "local":
        if address:
            raise ValueError("--address is only for the ray backend")
        return LocalPool(spec, workers, seed, next_indices)
    if backend == "ray":
        return RayPool(spec, workers, seed, address, next_indices)
    raise ValueError(f"backend must be 'local' or 'ray', got {backend!r}")


def flatten(results: Sequence[Collected]) -> tuple[list[Transition], list[dict]]:
    """All transitions and finished episodes of one collection round, in worker order."""
    transitions, episodes = [], []
    for result in results:
        transitions.extend(result.transitions)
        episodes.extend(result.episodes)
    return transitions, episodes
