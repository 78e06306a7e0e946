"""Evaluation throughput: episodes per minute with 1 and 2 local workers, and the results
store's cost per episode.

The expert drives evaluation episodes of nominal-urban on one intersection (short routes, so
the benchmark stays short) through ``arcrl_sumo.experiment.evaluate`` (process pool, one SUMO
per worker). The store overhead is the time of one fsynced ``ResultsStore.add`` of a real
row, next to the mean episode time measured in the same run.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from arcrl_sumo.experiment.evaluate import Task, _results
from arcrl_sumo.results.store import ResultsStore

NETWORK_FAMILY = "nominal-urban"
EPISODES = 6


def _tasks() -> list[Task]:
    return [
        Task("expert", None, None, NETWORK_FAMILY, "nominal", 0.0, 100 + k) for k in range(EPISODES)
    ]


def _per_minute(workers: int) -> tuple[float, list[dict]]:
    started = time.perf_counter()
    rows = list(_results(_tasks(), workers, "local", None))
    return EPISODES / ((time.perf_counter() - started) / 60.0), rows


def run() -> dict:
    one, rows = _per_minute(1)
    two, _ = _per_minute(2)
    with tempfile.TemporaryDirectory() as folder, ResultsStore(Path(folder)) as store:
        times = []
        for k, row in enumerate(rows * 20):
            row = dict(row, route_seed=k)
            start = time.perf_counter()
            store.add(row)
            times.append(time.perf_counter() - start)
    add_ms = 1e3 * statistics.median(times)
    episode_ms = 60_000.0 / one
    return {
        "name": "eval",
        "notes": f"expert on {EPISODES} nominal-urban evaluation episodes on intersections, "
        "local process pool; store add = one fsynced JSON line",
        "rows": [
            {"workers": 1, "episodes_per_min": round(one, 2), "scaling": 1.0},
            {"workers": 2, "episodes_per_min": round(two, 2), "scaling": round(two / one, 2)},
        ],
        "store": {
            "add_ms": round(add_ms, 3),
            "episode_ms": round(episode_ms, 1),
            "overhead_per_episode": f"{add_ms / episode_ms:.2e}",
        },
    }
