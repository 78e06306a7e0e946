"""Evaluation under shift: the runner behind ``arcrl eval-shift --shift combined``.

Every trained checkpoint found under the runs directory (every method, every training seed)
plus the reference controllers (the expert driver by default) drives the same evaluation
episodes: for each scenario family with the named shift applied
(:func:`~arcrl_sumo.scenarios.shifts.apply_shift`), evaluation indices 0..N-1, whose seeds
(10**9 + index) never occur in training. A given (family, index) is the same route, the same
traffic seed and the same shift draw for every method, so results are paired across methods.

Episodes run in parallel (a local process pool by default, Ray actors with ``--backend
ray``), one SUMO per worker process. Each finished episode is appended to the crash-safe
results store (:class:`~arcrl_sumo.results.store.ResultsStore`) by this process alone;
a rerun after ``kill -9`` skips the episodes already stored and redoes none of them.
Finally the store is exported (Parquet, CSV); the report is the analysis layer's
(:func:`~arcrl_sumo.analysis.report.report_results`, also ``arcrl report DIR``).

Everything that can be checked is checked before the results folder is made and before any
episode runs (:func:`check_request`): the shift, its intensity, the families, the reference
controllers, the backend and every checkpoint. An episode's instance is its network and
route (each row stores the route's fingerprint, ``route_id``); a resumed run checks that the
stored instances are the ones it would draw now and refuses a store made with another
network set (:class:`InstanceMismatchError`), since paired comparisons need the same
instances for every method.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import sys
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from arcrl_sumo.results.store import ResultsStore, episode_key, evaluation_row

FAMILIES = ("nominal-urban", "dense-highway", "adverse-weather", "combined-shift")
REFERENCES = ("expert", "base")
CHECKPOINT = "checkpoint.pt"
RUNTIME_METHOD = "arcrl"
"""The method whose checkpoints run the runtime controller (``--controller arcrl``); every
other method's run the checkpoint's deterministic policy (``--controller policy``)."""


@dataclass(frozen=True)
class Task:
    """One evaluation episode (picklable).

    Attributes:
        method: Method name (a reference's controller name for references).
        train_seed: Training seed of the checkpoint; None for references.
        checkpoint: Checkpoint path; None for references.
        family: Scenario family.
        shift: Named shift applied to the family.
        intensity: Shift intensity.
        index: Evaluation episode index.
        shield: Wrap the policy in the safety shield.
        adapt: An arcrl checkpoint adapts online (the runtime controller's adaptation).
    """

    method: str
    train_seed: int | None
    checkpoint: str | None
    family: str
    shift: str
    intensity: float
    index: int
    shield: bool = False
    adapt: bool = True
    networks: tuple[str, ...] = ()


@dataclass(frozen=True)
class EvalRequest:
    """An ``eval-shift`` run.

    Attributes:
        shift: Named shift (``scenarios/shifts/<shift>.yaml``).
        intensity: Shift intensity (None: the shift's default).
        runs_dir: Where the training runs are.
        methods: Trained methods to evaluate (None: every one found).
        references: Reference controllers evaluated next to them.
        families: Scenario families.
        episodes: Episodes per family (None: the profile's).
        profile: Size profile (``smoke``, ``small``, ``paper``).
        workers: Parallel episodes (None: the profile's workers).
        backend: ``local`` or ``ray``.
        address: Ray cluster address.
        shield: Wrap every policy in the shield.
        adapt: arcrl checkpoints run the runtime controller with online adaptation on
            (off: the same controller, the checkpoint's adapters throughout; the method is
            then labelled ``arcrl-frozen``).
        out_dir: Results directory (None: ``results/eval-<shift>``).
        progress: Show a progress bar.
        networks: Evaluate only on these networks (each family on those of its
            categories); empty: the families' own networks.
    """

    shift: str = "combined"
    intensity: float | None = None
    runs_dir: Path = Path("runs")
    methods: tuple[str, ...] | None = None
    references: tuple[str, ...] = REFERENCES
    families: tuple[str, ...] = FAMILIES
    episodes: int | None = None
    profile: str = "small"
    workers: int | None = None
    backend: str = "local"
    address: str | None = None
    shield: bool = False
    adapt: bool = True
    out_dir: Path | None = None
    progress: bool = True
    networks: tuple[str, ...] = ()


def find_checkpoints(runs_dir: Path, methods: Sequence[str] | None = None):
    """(method, town, seed, path) of every checkpoint ``<runs>/<method>/<town>/seed<k>/``."""
    found = []
    for path in sorted(Path(runs_dir).glob(f"*/*/seed*/{CHECKPOINT}")):
        method, town, seed_dir = path.parts[-4], path.parts[-3], path.parts[-2]
        if methods is not None and method not in methods:
            continue
        try:
            seed = int(seed_dir.removeprefix("seed"))
        except ValueError:
            continue
        found.append((method, town, seed, path))
    return found


def plan(request: EvalRequest, episodes: int) -> list[Task]:
    """Every episode of the evaluation, references first, in a fixed order."""
    from arcrl_sumo.scenarios.shifts import load_shift

    definition = load_shift(request.shift)
    intensity = definition.intensity if request.intensity is None else float(request.intensity)
    policies: list[tuple[str, int | None, str | None]] = [
        (name, None, None) for name in request.references
    ]
    for method, town, seed, path in find_checkpoints(request.runs_dir, request.methods):
        if method == RUNTIME_METHOD and not request.adapt:
            method = f"{RUNTIME_METHOD}-frozen"
        label = method if town == "all" else f"{method}@{town}"
        policies.append((label, seed, str(path)))
    return [
        Task(
            method,
            seed,
            path,
            family,
            request.shift,
            intensity,
            index,
            shield=request.shield,
            adapt=request.adapt,
            networks=tuple(request.networks),
        )
        for method, seed, path in policies
        for family in request.families
        for index in range(episodes)
    ]


def describe(task: Task) -> str:
    """A task in words (errors of a worker that died running it)."""
    return f"{task.method} on {task.family} evaluation episode {task.index}"


def route_id(edges: Iterable[str]) -> str:
    """A short fingerprint of a route (its edge ids in order), stored in every row."""
    return hashlib.sha1("\n".join(edges).encode()).hexdigest()[:16]


def task_key(task: Task, network: str) -> tuple:
    """The store key of a task's row (the network comes from the sampled episode)."""
    return episode_key(
        {
            "method": task.method,
            "train_seed": task.train_seed,
            "family": task.family,
            "network": network,
            "route_seed": 10**9 + task.index,
            "shift": task.shift,
            "intensity": float(task.intensity),
        }
    )


# -- the worker ---------------------------------------------------------------------------


class EvalWorker:
    """Runs evaluation episodes in one process with one environment (one SUMO)."""

    def __init__(self) -> None:
        """Create the environment (SUMO starts at the first episode)."""
        from arcrl_sumo.env import DriveEnv

        self._source = None
        self._families: dict[tuple, object] = {}
        self._policies: dict[tuple, object] = {}
        self.env = DriveEnv(episode_source=self._dispatch, split="eval")

    def _dispatch(self, split: str, index: int):
        return self._source(split, index)

    def _family_source(self, task: Task):
        key = (task.family, task.shift, task.intensity, task.networks)
        if key not in self._families:
            from arcrl_sumo.env.episode import episode_source
            from arcrl_sumo.scenarios.sampler import load_family
            from arcrl_sumo.scenarios.shifts import apply_shift

            config = load_family(task.family)
            if task.shift != "nominal":
                config = apply_shift(config, task.shift, task.intensity)
            self._families[key] = episode_source(on_networks(config, task.networks))
        return self._families[key]

    def _controller(self, task: Task):
        from arcrl_sumo.control.base import make

        key = (task.method, task.checkpoint, task.shield)
        if key not in self._policies:
            runtime = task.method.split("@")[0] in (RUNTIME_METHOD, f"{RUNTIME_METHOD}-frozen")
            if task.checkpoint is None:
                controller = make(task.method)
            elif runtime:  # the runtime controller runs the shield itself
                controller = make(RUNTIME_METHOD, checkpoint=task.checkpoint,
                                  shield=task.shield, adapt=task.adapt)  # fmt: skip
            else:
                controller = make("policy", checkpoint=task.checkpoint)
            if task.shield and not (task.checkpoint is not None and runtime):
                from arcrl_sumo.control.shielded import ShieldedController

                controller = ShieldedController(controller)
            self._policies[key] = controller
        return self._policies[key]

    def run(self, task: Task) -> dict:
        """One episode; returns its store row (errors of SUMO end up in the row)."""
        from arcrl_sumo.experiment.episode import run_episode

        self._source = self._family_source(task)
        controller = self._controller(task)
        result = run_episode(self.env, controller, task.index)
        extra = {"shield": dict(controller.counts)} if task.shield and result.started else {}
        spec = getattr(self.env.episode, "spec", None)
        if spec is not None:  # the instance's route, checked when a store is resumed
            extra["route_id"] = route_id(spec.route_edges)
        if result.started and controller.summary():
            extra["policy"] = controller.summary()
        policy = getattr(controller, "inner", controller)
        interface = getattr(policy, "interface", None)
        if interface is not None:  # a checkpoint: its action interface, its teacher
            extra["action"] = interface.kind
            extra["demonstrations"] = bool(policy.demonstrations)
        controller_name = task.method if task.checkpoint is None else "policy"
        if getattr(controller, "decisions", None) is not None:
            controller_name = RUNTIME_METHOD
        return evaluation_row(
            result.metrics,
            method=task.method,
            train_seed=task.train_seed,
            shift=task.shift,
            intensity=task.intensity,
            controller=controller_name,
            steps=result.steps,
            **extra,
        )

    def close(self) -> None:
        """Stop SUMO and the controllers' threads."""
        self.env.close()
        for controller in self._policies.values():
            close = getattr(controller, "close", None)
            if close is not None:
                close()


BACKENDS = ("local", "ray")


def _results(tasks: list[Task], workers: int, backend: str, address: str | None) -> Iterator:
    """Rows of ``tasks`` as they finish (any order).

    A worker's error ends the run with that error; so does a worker that dies (see
    :class:`~arcrl_sumo.experiment.pool.TaskPool`); closing the iterator early stops the
    workers at once.
    """
    if backend == "local":
        from arcrl_sumo.experiment.pool import TaskPool

        with TaskPool(EvalWorker, workers, "evaluation worker") as pool:
            for _, row in pool.imap_unordered(tasks, describe):
                yield row
        return
    if backend not in BACKENDS:
        raise ValueError(f"backend must be 'local' or 'ray', got {backend!r}")
    from arcrl_sumo.experiment.pool import ray_error

    ray = _import_ray()
    started = not ray.is_initialized()
    if started:
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    try:
        actor = ray.remote(num_cpus=1)(EvalWorker)
        actors = [actor.remote() for _ in range(workers)]
        pending, queue = {}, list(tasks)
        for handle in actors:
            if queue:
                pending[handle.run.remote(queue.pop(0))] = handle
        while pending:
            (done,), _ = ray.wait(list(pending), num_returns=1)
            handle = pending.pop(done)
            if queue:
                pending[handle.run.remote(queue.pop(0))] = handle
            try:
                row = ray.get(done)
            except ray.exceptions.RayError as error:
                raise ray_error(error, "an evaluation actor") from error
            yield row
    finally:
        if started:
            ray.shutdown()


def _import_ray():
    try:
        import ray
    except ImportError as error:
        raise RuntimeError("the Ray backend needs: pip install 'arcrl_sumo[ray]'") from error
    return ray


# -- checks before anything runs ------------------------------------------------------------


class InstanceMismatchError(ValueError):
    """A store's episodes ran on other instances than the current network set draws.

    Resuming it would pair nothing: the stored rows of an instance (family, evaluation
    episode, shift) are on another network or route than the one sampled now.
    """


def check_request(request: EvalRequest) -> dict[str, object]:
    """Check everything about ``request`` that can go wrong before an episode runs.

    Returns:
        Each requested family's loaded config under the request's shift (keyed by the name
        as requested), as the workers will build it.

    Raises:
        ValueError: (or a :class:`~arcrl_sumo.scenarios.config.ScenarioConfigError`)
            naming the shift, the intensity, the family file and field, the controller,
            the backend or the checkpoint at fault.
    """
    from arcrl_sumo.control.base import available
    from arcrl_sumo.scenarios.config import ScenarioConfigError
    from arcrl_sumo.scenarios.sampler import load_family
    from arcrl_sumo.scenarios.shifts import apply_shift, check_intensity, load_shift

    if request.backend not in BACKENDS:
        raise ValueError(f"--backend must be local or ray, got {request.backend!r}")
    if request.backend == "ray":
        _import_ray()
    definition = load_shift(request.shift)
    intensity = definition.intensity if request.intensity is None else request.intensity
    try:
        intensity = check_intensity(intensity)
    except ValueError as error:
        raise ValueError(f"--intensity {request.intensity}: {error}") from None
    if not request.families:
        raise ValueError("--families: no family given")
    configs: dict[str, object] = {}
    for name in request.families:
        try:
            config = load_family(name)
        except ScenarioConfigError as error:
            if error.source != name or error.field:  # the family file's own error
                raise
            raise ScenarioConfigError(f"--families {name}", "", error.problem) from None
        if request.shift != "nominal":
            config = apply_shift(config, request.shift, intensity)
        configs[name] = on_networks(config, request.networks)
    known = available()
    for name in request.references:
        if name in ("policy", RUNTIME_METHOD):
            raise ValueError(
                f"--references {name}: drives a training checkpoint; the checkpoints under "
                f"--runs are evaluated with their method's name"
            )
        if name not in known:
            raise ValueError(
                f"--references: unknown controller {name!r}; available: {', '.join(known)}"
            )
    for _, _, _, path in find_checkpoints(request.runs_dir, request.methods):
        check_checkpoint(path)
    return configs


def on_networks(config, networks: Sequence[str]):
    """A family config restricted to those of ``networks`` in its categories (``--networks``).

    Raises:
        ValueError: naming the networks and the family when a name is unknown or unusable,
            or when none of them is of the family's categories.
    """
    if not networks:
        return config
    from arcrl_sumo.networks.registry import find
    from arcrl_sumo.networks.validation import entry_verdict

    fitting = []
    for name in networks:
        try:
            entry = find(name)
        except KeyError as error:
            raise ValueError(f"--networks: {error.args[0]}") from None
        verdict = entry_verdict(entry)
        if verdict is not None and not verdict.ok:
            raise ValueError(f"--networks: {name} is unusable: {verdict.line()}")
        if entry.category in config.categories:
            fitting.append(entry.name)
    if not fitting:
        raise ValueError(
            f"--networks {','.join(networks)}: family {config.family} draws "
            f"{', '.join(config.categories)} networks and none of these is one; name "
            f"families that fit with --families"
        )
    return dataclasses.replace(config, networks=tuple(dict.fromkeys(fitting)))


def check_checkpoint(path: Path) -> None:
    """A clear error naming ``path`` unless it reads as a training checkpoint.

    Cheap: the zip archive's checksums and the checkpoint's structure are read, its tensors
    memory-mapped (see :func:`~arcrl_sumo.experiment.train.load_checkpoint`).
    """
    from arcrl_sumo.control.interface import ActionInterface
    from arcrl_sumo.control.policy import AGENTS
    from arcrl_sumo.experiment.train import load_checkpoint

    hint = "retrain it, or move its run folder out of --runs"
    saved = load_checkpoint(path, mmap=True, hint=hint)
    if saved["method"] not in AGENTS:
        raise ValueError(
            f"{path}: unknown method {saved['method']!r} (known: {', '.join(sorted(AGENTS))}); "
            f"{hint}"
        )
    try:
        ActionInterface.from_dict(saved.get("action"))
    except (TypeError, ValueError) as error:
        raise ValueError(f"{path}: bad action interface ({error}); {hint}") from None


def _instances(store: ResultsStore) -> dict[tuple, list[dict]]:
    """The store's rows by instance key (family, route seed, shift, intensity)."""
    instances: dict[tuple, list[dict]] = {}
    for row in store.iter_rows():
        key = (row["family"], row["route_seed"], row["shift"], float(row["intensity"]))
        instances.setdefault(key, []).append(row)
    return instances


def _todo(tasks: list[Task], store: ResultsStore, configs: dict[str, object]) -> list[Task]:
    """The tasks whose row is not stored yet, keyed by instance (network included).

    A task whose instance has stored rows is sampled here (as its worker would sample it);
    every stored row of that instance must be on the same network and route.

    Raises:
        InstanceMismatchError: stored rows on another network or route, naming the store.
    """
    from arcrl_sumo.scenarios.sampler import sample_episode

    stored = _instances(store)
    done = store.done_keys()
    drawn: dict[tuple, object] = {}
    todo, mismatched = [], []
    for task in tasks:
        config = configs[task.family]
        instance = (config.family, 10**9 + task.index, task.shift, float(task.intensity))
        rows = stored.get(instance)
        if not rows:
            todo.append(task)
            continue
        if instance not in drawn:
            spec = drawn[instance] = sample_episode(config, "eval", task.index)
            route = route_id(spec.route_edges)
            for row in rows:
                if row["network"] != spec.network or row.get("route_id", route) != route:
                    mismatched.append((task, row, spec))
                    break
        spec = drawn[instance]
        key = (task.method, task.train_seed, config.family, spec.network, 10**9 + task.index,
               task.shift, float(task.intensity))  # fmt: skip
        if key not in done:
            todo.append(task)
    if mismatched:
        task, row, spec = mismatched[0]
        what = "route" if row["network"] == spec.network else "network"
        raise InstanceMismatchError(
            f"{store.path}: the network set changed since these episodes were stored: "
            f"{len(mismatched)} of the {len(drawn)} stored instances resumed here differ, "
            f"e.g. {row['family']} evaluation episode {task.index} is stored on "
            f"{row['network']} and is drawn now on {spec.network} (another {what}); "
            f"methods evaluated on different instances cannot be paired: evaluate into a new "
            f"--out folder (or restore the networks the store was made with)"
        )
    return todo


# -- the run ------------------------------------------------------------------------------


def evaluate(request: EvalRequest) -> Path:
    """Run (or resume) an evaluation, then export the store.

    The CLI then writes the report (:func:`arcrl_sumo.analysis.report.report_results`).

    Returns:
        The results directory.
    """
    from tqdm import tqdm

    from arcrl_sumo.experiment.profiles import load_profile

    profile = load_profile(request.profile)
    episodes = request.episodes or profile.eval_episodes_per_family
    workers = request.workers or profile.workers
    out = Path(request.out_dir or Path("results") / f"eval-{request.shift}")
    configs = check_request(request)  # before the results folder is made
    tasks = plan(request, episodes)
    with ResultsStore(out) as store:
        todo = _todo(tasks, store, configs)
        if not find_checkpoints(request.runs_dir, request.methods):
            print(
                f"eval-shift: no checkpoint under {request.runs_dir} yet "
                f"(train one with `make train`); evaluating the references only: "
                f"{', '.join(request.references)}",
                file=sys.stderr,
            )
        bar = tqdm(
            total=len(tasks),
            initial=len(tasks) - len(todo),
            unit="episode",
            desc=f"eval-shift {request.shift}",
            disable=not request.progress,
            dynamic_ncols=True,
        )
        try:
            if todo:
                rows = _results(todo, min(workers, len(todo)), request.backend, request.address)
                with contextlib.closing(rows):  # an error here stops the workers at once
                    for row in rows:
                        store.add(row)
                        bar.update(1)
        finally:
            bar.close()
        store.export(out / "episodes.parquet", out / "episodes.csv")
    return out


__all__ = [
    "FAMILIES",
    "EvalRequest",
    "EvalWorker",
    "InstanceMismatchError",
    "Task",
    "check_checkpoint",
    "check_request",
    "evaluate",
    "find_checkpoints",
    "plan",
]
