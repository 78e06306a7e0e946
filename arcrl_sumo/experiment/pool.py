"""The studies' process pool (probe, recovery, deployment: one worker, one SUMO) and output.

:func:`run_tasks` starts ``workers`` spawned processes; each builds one worker object by
calling ``factory()`` (an importable class: it has a ``run(task) -> dict`` method and keeps
its own environment, so its libsumo simulation) and runs its share of the tasks, results
in task order, with a progress bar. A worker whose factory raises does not start SUMO
again and again: its first task fails with the reason, and so does the run.
"""

from __future__ import annotations

import multiprocessing as mp
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

_WORKER = None
_START_ERROR = ""


def _init_worker(factory: Callable[[], object]) -> None:
    global _WORKER, _START_ERROR
    import torch

    torch.set_num_threads(1)
    try:
        _WORKER = factory()
    except Exception as error:  # reported with the first task (a pool would restart it forever)
        _WORKER, _START_ERROR = None, f"{type(error).__name__}: {error}"


def _run(task) -> dict:
    if _WORKER is None:
        raise RuntimeError(f"a worker could not start ({_START_ERROR})")
    return _WORKER.run(task)


def run_tasks(
    factory: Callable[[], object], tasks: Sequence, workers: int, desc: str, progress: bool = True
) -> list[dict]:
    """``factory().run(task)`` of every task, in task order, from ``workers`` processes."""
    from tqdm import tqdm

    context = mp.get_context("spawn")
    results: list[dict] = []
    with context.Pool(max(1, workers), initializer=_init_worker, initargs=(factory,)) as pool:
        bar = tqdm(total=len(tasks), desc=desc, unit="ep", file=sys.stderr, disable=not progress)
        for result in pool.imap(_run, tasks):
            results.append(result)
            bar.update(1)
        bar.close()
    return results


def save(path: str | Path, result: Mapping, traces: Sequence[Mapping]) -> Path:
    """Write a study's report and its traces (or rows) as one JSON file, atomically."""
    import json

    from arcrl_sumo.results.store import atomic_write

    def write(tmp: Path) -> None:
        tmp.write_text(json.dumps({"report": result, "traces": list(traces)}), encoding="utf-8")

    return atomic_write(Path(path), write)
