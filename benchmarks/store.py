"""Results store throughput and bootstrap cost at the paper's scale.

Store: ``ResultsStore.add`` (JSON line + write + fsync per row) against the baseline of the
same lines appended without fsync, in the same run and directory. Statistics: ``summarize``
of every endpoint of one 12,000-episode group with 10,000 resamples (the paper's scale)
against the baseline of one plain mean bootstrapped by index gathering, same size.
"""

from __future__ import annotations

import json
import os
import tempfile
import time

import numpy as np
import pandas as pd

from arcrl_sumo.analysis.stats import ENDPOINT_NAMES, bootstrap_ci, summarize
from arcrl_sumo.results.store import ResultsStore

ROWS = 500
EPISODES = 12_000
RESAMPLES = 10_000


def _row(seed: int) -> dict:
    return {
        "method": "sac", "train_seed": seed % 5, "family": "nominal-urban",
        "network": "grid_regular", "route_seed": seed, "shift": "nominal", "intensity": 0.0,
        "controller": "policy", "steps": 1200, "completed": True, "distance_km": 3.2,
        "travel_time_s": 410.0, "collisions": 0, "road_departures": 0, "signal_violations": 0,
        "energy_kwh_per_km": 0.18, "lateral_jerk_p95": 1.2, "longitudinal_jerk_p95": 1.4,
        "min_ttc_s": None, "ttc_exposure_s": 0.0, "outcome": "completed", "error": "",
    }  # fmt: skip


def _episodes(n: int, rng: np.random.Generator) -> pd.DataFrame:
    km = rng.uniform(1.8, 7.4, n)
    return pd.DataFrame(
        {
            "method": "sac",
            "completed": rng.random(n) < 0.93,
            "distance_km": km,
            "travel_time_s": rng.normal(560, 60, n),
            "collisions": rng.poisson(0.002 * km),
            "road_departures": rng.poisson(0.001 * km),
            "signal_violations": rng.poisson(0.001 * km),
            "energy_kwh_per_km": rng.normal(0.18, 0.01, n),
            "lateral_jerk_p95": rng.gamma(4, 0.5, n),
            "longitudinal_jerk_p95": rng.gamma(4, 0.5, n),
            "min_ttc_s": np.where(rng.random(n) < 0.3, np.inf, rng.gamma(3, 1, n)),
            "ttc_exposure_s": rng.exponential(1.0, n),
        }
    )


def run() -> dict:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        with ResultsStore(os.path.join(tmp, "store")) as store:
            started = time.perf_counter()
            for seed in range(ROWS):
                store.add(_row(seed))
            store_s = time.perf_counter() - started
        plain = os.path.join(tmp, "plain.jsonl")
        started = time.perf_counter()
        with open(plain, "a") as handle:
            for seed in range(ROWS):
                handle.write(json.dumps(_row(seed)) + "\n")
                handle.flush()
        plain_s = time.perf_counter() - started
    rows.append(
        {
            "case": "ResultsStore.add (write + fsync)",
            "rows_per_s": round(ROWS / store_s),
            "seconds": round(store_s, 3),
            "over_baseline": round(store_s / plain_s, 1),
        }
    )
    rows.append(
        {
            "case": "baseline: append + flush, no fsync",
            "rows_per_s": round(ROWS / plain_s),
            "seconds": round(plain_s, 3),
            "over_baseline": 1.0,
        }
    )

    frame = _episodes(EPISODES, np.random.default_rng(0))
    started = time.perf_counter()
    summarize(frame, by="method", n_resamples=RESAMPLES, seed=0)
    summary_s = time.perf_counter() - started
    started = time.perf_counter()
    bootstrap_ci(frame["completed"].to_numpy(), np.mean, n_resamples=RESAMPLES, seed=0)
    mean_s = time.perf_counter() - started
    rows.append(
        {
            "case": f"summarize: {len(ENDPOINT_NAMES)} endpoints, {EPISODES} episodes",
            "rows_per_s": None,
            "seconds": round(summary_s, 2),
            "over_baseline": round(summary_s / mean_s, 1),
        }
    )
    rows.append(
        {
            "case": f"baseline: bootstrap of one mean, {EPISODES} episodes",
            "rows_per_s": None,
            "seconds": round(mean_s, 2),
            "over_baseline": 1.0,
        }
    )
    return {
        "name": "store",
        "rows": rows,
        "notes": f"{ROWS} rows added; bootstraps with {RESAMPLES:,} resamples on one process.",
    }
