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
"""

from __future__ import annotations

import multiprocessing as mp
import sys
from collections.abc import Iterator, Sequence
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
        )
        for method, seed, path in policies
        for family in request.families
        for index in range(episodes)
    ]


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
        key = (task.family, task.shift, task.intensity)
        if key not in self._families:
            from arcrl_sumo.env.episode import episode_source
            from arcrl_sumo.scenarios.sampler import load_family
            from arcrl_sumo.scenarios.shifts import apply_shift

            config = load_family(task.family)
            if task.shift != "nominal":
                config = apply_shift(config, task.shift, task.intensity)
            self._families[key] = episode_source(config)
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


_WORKER: EvalWorker | None = None


def _init_worker() -> None:
    global _WORKER
    import torch

    torch.set_num_threads(1)
    _WORKER = EvalWorker()


def _run_task(task: Task) -> dict:
    return _WORKER.run(task)


def _results(tasks: list[Task], workers: int, backend: str, address: str | None) -> Iterator:
    """Rows of ``tasks`` as they finish (any order)."""
    if backend == "local":
        context = mp.get_context("spawn")
        with context.Pool(workers, initializer=_init_worker) as pool:
            yield from pool.imap_unordered(_run_task, tasks)
        return
    if backend != "ray":
        raise ValueError(f"backend must be 'local' or 'ray', got {backend!r}")
    try:
        import ray
    except ImportError as error:
        raise RuntimeError("the Ray backend needs: pip install 'arcrl_sumo[ray]'") from error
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
            yield ray.get(done)
    finally:
        if started:
            ray.shutdown()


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
    tasks = plan(request, episodes)
    if not find_checkpoints(request.runs_dir, request.methods):
        print(
            f"eval-shift: no checkpoint under {request.runs_dir} yet "
            f"(train one with `make train`); evaluating the references only: "
            f"{', '.join(request.references)}",
            file=sys.stderr,
        )
    with ResultsStore(out) as store:
        done = {
            (k.method, k.train_seed, k.family, k.route_seed, k.shift, k.intensity)
            for k in store.done_keys()
        }
        todo = [
            t
            for t in tasks
            if (t.method, t.train_seed, t.family, 10**9 + t.index, t.shift, t.intensity) not in done
        ]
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
                for row in _results(todo, min(workers, len(todo)), request.backend,
                                    request.address):  # fmt: skip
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
    "Task",
    "evaluate",
    "find_checkpoints",
    "plan",
]
