"""Experiment running: training and evaluation runners, backends, the results store."""

from arcrl_sumo.experiment.store import (
    CSV_FILE,
    EPISODES_FILE,
    KEY_FIELDS,
    PARQUET_FILE,
    EpisodeKey,
    ResultsStore,
    StoreCorruptError,
    StoreError,
    StoreLockedError,
    atomic_write,
    episode_key,
    evaluation_row,
    rows_to_frame,
)

__all__ = [
    "CSV_FILE",
    "EPISODES_FILE",
    "KEY_FIELDS",
    "PARQUET_FILE",
    "EpisodeKey",
    "ResultsStore",
    "StoreCorruptError",
    "StoreError",
    "StoreLockedError",
    "atomic_write",
    "episode_key",
    "evaluation_row",
    "rows_to_frame",
]
