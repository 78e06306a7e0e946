"""The crash-safe results store: keys, duplicates, torn lines, a real kill -9, exports."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from arcrl_sumo.env import EpisodeMetrics
from arcrl_sumo.results.store import (
    EPISODES_FILE,
    KEY_FIELDS,
    EpisodeKey,
    ResultsStore,
    StoreCorruptError,
    StoreError,
    StoreLockedError,
    episode_key,
    evaluation_row,
)

REPO = Path(__file__).resolve().parents[1]


def row(route_seed: int, method: str = "sac", train_seed: int | None = 0, **extra) -> dict:
    values = {
        "method": method,
        "train_seed": train_seed,
        "family": "nominal-urban",
        "network": "grid_regular",
        "route_seed": route_seed,
        "shift": "nominal",
        "intensity": 0.0,
        "controller": "policy",
        "steps": 100,
        "completed": True,
        "distance_km": 2.5,
        "collisions": 0,
        "min_ttc_s": None,
    }
    values.update(extra)
    return values


def test_add_is_keyed_and_survives_reopening(tmp_path):
    with ResultsStore(tmp_path) as store:
        assert store.add(row(1))
        assert store.add(row(2))
        assert store.add(row(1, method="arcrl"))
        assert store.add(row(1, method="expert", train_seed=None))
        assert not store.add(row(1, completed=False))  # same key: refused, first row wins
        assert len(store) == 4
        assert store.has(row(2))
        assert store.has(("sac", 0, "nominal-urban", "grid_regular", 2, "nominal", 0.0))
        assert ("sac", 0, "nominal-urban", "grid_regular", 3, "nominal", 0.0) not in store
    lines = (tmp_path / EPISODES_FILE).read_text().splitlines()
    assert len(lines) == 4  # the duplicate never reached the file
    with ResultsStore(tmp_path) as store:
        assert len(store) == 4
        assert not store.add(row(2))
        assert store.rows()[0]["completed"] is True
        assert EpisodeKey("expert", None, "nominal-urban", "grid_regular", 1, "nominal", 0.0) in (
            store.done_keys()
        )


def test_keys_are_validated_and_values_must_be_finite(tmp_path):
    with ResultsStore(tmp_path) as store:
        broken = row(1)
        del broken["route_seed"]
        with pytest.raises(ValueError, match="route_seed"):
            store.add(broken)
        with pytest.raises(ValueError, match="train_seed"):
            store.add(row(1, train_seed=1.5))
        with pytest.raises(ValueError, match="min_ttc_s"):
            store.add(row(1, min_ttc_s=math.inf))
        # numpy scalars are fine and normalise to the same key as Python numbers
        assert store.add(row(np.int64(7), train_seed=np.int32(0), distance_km=np.float64(1.0)))
        assert not store.add(row(7))
        assert len(store) == 1


def test_evaluation_row_from_episode_metrics(tmp_path):
    metrics = EpisodeMetrics(
        completed=True, distance_km=3.0, network="grid_regular", family="nominal-urban", seed=42
    )
    built = evaluation_row(
        metrics,
        method="expert",
        train_seed=None,
        shift="weather",
        intensity=0.5,
        controller="expert",
        steps=1234,
    )
    assert list(built)[: len(KEY_FIELDS)] == list(KEY_FIELDS)
    assert episode_key(built) == EpisodeKey(
        "expert", None, "nominal-urban", "grid_regular", 42, "weather", 0.5
    )
    assert built["min_ttc_s"] is None and "seed" not in built
    with ResultsStore(tmp_path) as store:
        assert store.add(built)
        frame = store.to_frame()
    assert frame["min_ttc_s"].iloc[0] == math.inf  # None means "never a finite TTC"


def test_torn_last_line_is_dropped_on_open(tmp_path):
    with ResultsStore(tmp_path) as store:
        for seed in range(3):
            store.add(row(seed))
    path = tmp_path / EPISODES_FILE
    good = path.stat().st_size
    with path.open("ab") as handle:  # what a kill during write() can leave behind
        handle.write(json.dumps(row(3)).encode()[:25])
    reader = ResultsStore(tmp_path, readonly=True)  # a reader ignores it, changes nothing
    assert len(reader) == 3 and reader.recovered_bytes == 25
    assert path.stat().st_size == good + 25
    with pytest.raises(StoreError, match="read-only"):
        reader.add(row(9))
    with ResultsStore(tmp_path) as store:  # the writer truncates it away
        assert store.recovered_bytes == 25 and len(store) == 3
        assert path.stat().st_size == good
        assert store.add(row(3))  # the torn episode is simply redone
    assert [r["route_seed"] for r in ResultsStore(tmp_path, readonly=True).rows()] == [0, 1, 2, 3]


def test_complete_garbage_line_is_corruption(tmp_path):
    with ResultsStore(tmp_path) as store:
        store.add(row(0))
    with (tmp_path / EPISODES_FILE).open("a") as handle:
        handle.write("{not json}\n")
    with pytest.raises(StoreCorruptError, match=":2:"):
        ResultsStore(tmp_path)


def test_single_writer_is_enforced(tmp_path):
    with ResultsStore(tmp_path) as store:
        store.add(row(0))
        with pytest.raises(StoreLockedError):
            ResultsStore(tmp_path)
        assert len(ResultsStore(tmp_path, readonly=True)) == 1  # readers are always welcome
    with ResultsStore(tmp_path) as store:  # closing released the lock
        assert store.add(row(1))
    with pytest.raises(FileNotFoundError):
        ResultsStore(tmp_path / "missing", readonly=True)


def test_frame_and_atomic_exports(tmp_path):
    with ResultsStore(tmp_path) as store:
        store.add(row(0, min_ttc_s=1.25, shield={"accepted": 90, "projected": 10}))
        store.add(row(1, method="expert", train_seed=None))
        frame = store.to_frame()
        parquet, csv = store.export()
    assert list(frame.columns[: len(KEY_FIELDS)]) == list(KEY_FIELDS)
    assert str(frame["train_seed"].dtype) == "Int64" and frame["train_seed"].isna().tolist() == [
        False,
        True,
    ]
    assert frame["min_ttc_s"].tolist() == [1.25, math.inf]
    assert frame["shield.accepted"].iloc[0] == 90  # nested dicts flattened
    back = pd.read_parquet(parquet)
    pd.testing.assert_frame_equal(back, frame, check_dtype=False)
    assert len(pd.read_csv(csv)) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "episodes.csv",
        "episodes.jsonl",
        "episodes.parquet",
    ]  # no temporary file left behind


CHILD = textwrap.dedent(
    """
    import sys
    from arcrl_sumo.results.store import ResultsStore

    store = ResultsStore(sys.argv[1])
    for seed in range(int(sys.argv[2])):
        row = {"method": "sac", "train_seed": seed % 3, "family": "nominal-urban",
               "network": "grid_regular", "route_seed": seed, "shift": "nominal",
               "intensity": 0.0, "completed": seed % 2 == 0, "distance_km": 1.0 + seed,
               "padding": "x" * (seed % 700)}
        if store.has(row):
            continue
        if store.add(row):
            print(seed, flush=True)  # acknowledged: on disk
    """
)


def test_kill_minus_9_mid_run_then_resume(tmp_path):
    total = 100_000
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(tmp_path), str(total)],
        cwd=REPO,
        stdout=subprocess.PIPE,
        text=True,
    )
    acknowledged = []
    try:
        for line in child.stdout:  # kill it mid-way, while it is adding
            acknowledged.append(int(line))
            if len(acknowledged) == 300:
                break
    finally:
        os.kill(child.pid, signal.SIGKILL)
        acknowledged += [int(line) for line in child.stdout]  # printed before the kill
        child.stdout.close()
        child.wait()
    assert child.returncode == -signal.SIGKILL and len(acknowledged) >= 300

    with ResultsStore(tmp_path) as store:
        rows = store.rows()
        seeds = [r["route_seed"] for r in rows]
        assert len(seeds) == len(set(seeds)), "duplicates"
        assert set(acknowledged) <= set(seeds), "an acknowledged row is missing"
        # at most one row was written but not yet acknowledged when the kill came
        assert len(acknowledged) <= len(rows) <= len(acknowledged) + 1
        assert seeds == list(range(len(seeds)))  # in order, nothing torn in between
        assert all(r["distance_km"] == 1.0 + r["route_seed"] for r in rows)
        stored = len(store)

    # resume: a fresh process skips what is stored and adds only the missing episodes
    target = stored + 100
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(tmp_path), str(target)],
        cwd=REPO,
        capture_output=True,
        text=True,
        check=True,
    )
    assert [int(s) for s in done.stdout.split()] == list(range(stored, target))
    final = ResultsStore(tmp_path, readonly=True)
    assert len(final) == target and final.recovered_bytes == 0
    assert [r["route_seed"] for r in final.rows()] == list(range(target))
