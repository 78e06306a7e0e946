"""The training metrics log: a CSV file and TensorBoard event files, both resumable.

One row per update phase, keyed by the environment step count. On resume from a checkpoint
taken at step N, rows logged after N (by the killed run) are dropped from the CSV and
TensorBoard is told to purge events after N, so no step is logged twice or lost.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Mapping
from pathlib import Path

CSV_NAME = "metrics.csv"
TB_DIR = "tensorboard"


class MetricsLog:
    """Append-only metrics of one run directory."""

    def __init__(self, run_dir: Path, resume_step: int | None = None) -> None:
        """Open the log; ``resume_step`` drops what was logged after that step.

        Args:
            run_dir: The run directory.
            resume_step: Environment step of the checkpoint resumed from, or None for a
                fresh run (an existing log is then replaced).
        """
        self.path = Path(run_dir) / CSV_NAME
        self._columns: list[str] | None = None
        rows: list[dict[str, str]] = []
        if resume_step is not None and self.path.exists():
            with self.path.open(newline="", encoding="utf-8") as handle:
                reader = csv.DictReader(handle)
                self._columns = list(reader.fieldnames or [])
                rows = [r for r in reader if _step(r) is not None and _step(r) <= resume_step]
        self._rewrite(rows)
        self._writer = None
        try:
            from torch.utils.tensorboard import SummaryWriter

            self._writer = SummaryWriter(
                str(Path(run_dir) / TB_DIR),
                purge_step=None if resume_step is None else resume_step + 1,
            )
        except ImportError:  # tensorboard missing: the CSV still has everything
            self._writer = None

    def _rewrite(self, rows: list[dict[str, str]]) -> None:
        tmp = self.path.with_suffix(".csv.tmp")
        with tmp.open("w", newline="", encoding="utf-8") as handle:
            if self._columns:
                writer = csv.DictWriter(handle, self._columns)
                writer.writeheader()
                writer.writerows(rows)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, self.path)

    def log(self, step: int, values: Mapping[str, float]) -> None:
        """Append one row at environment step ``step`` (flushed to disk)."""
        row = {"env_steps": step, **values}
        if self._columns is None:
            self._columns = list(row)
            self._rewrite([])
        extra = [k for k in row if k not in self._columns]
        if extra:  # a new metric appears: rewrite the file with the wider header
            with self.path.open(newline="", encoding="utf-8") as handle:
                old = list(csv.DictReader(handle))
            self._columns += extra
            self._rewrite(old)
        with self.path.open("a", newline="", encoding="utf-8") as handle:
            csv.DictWriter(handle, self._columns).writerow({k: _cell(row.get(k)) for k in row})
            handle.flush()
            os.fsync(handle.fileno())
        if self._writer is not None:
            for key, value in values.items():
                if isinstance(value, (int, float)) and math.isfinite(value):
                    self._writer.add_scalar(key, value, step)
            self._writer.flush()

    def close(self) -> None:
        """Close the TensorBoard writer."""
        if self._writer is not None:
            self._writer.close()


def read_metrics(run_dir: Path) -> list[dict[str, str]]:
    """The rows of a run's CSV log."""
    path = Path(run_dir) / CSV_NAME
    if not path.exists():
        return []
    with path.open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def _step(row: Mapping[str, str]) -> int | None:
    try:
        return int(row["env_steps"])
    except (KeyError, TypeError, ValueError):
        return None


def _cell(value: object) -> object:
    if isinstance(value, float):
        return f"{value:.6g}"
    return value
