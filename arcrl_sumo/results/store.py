"""Crash-safe, resumable store of evaluation episodes: one JSON line per episode.

Layout of a results directory::

    <directory>/episodes.jsonl    the store: one JSON object per line, append-only
    <directory>/episodes.parquet  exports, written atomically by :meth:`ResultsStore.export`
    <directory>/episodes.csv

Durability. :meth:`ResultsStore.add` encodes the row, appends it with a single ``write`` of
the line and its newline to a file opened ``O_APPEND``, then ``os.fsync``; only then does it
return ``True``. A row whose ``add`` returned is on disk. A process killed during ``add``
(``kill -9``, power loss) leaves at most one torn last line, without its newline: opening the
store for writing truncates it away (opening read-only ignores it), so the row is simply not
there and a resumed run redoes that episode. A newline-terminated line that is not a valid
row cannot come from a crash and raises :class:`StoreCorruptError`.

Identity. Each row is keyed by :data:`KEY_FIELDS`: (method, train_seed, family, network,
route_seed, shift, intensity). A key is stored at most once: ``add`` of an existing key
returns ``False`` and writes nothing (the first row wins), so a resumed run can skip
:meth:`ResultsStore.done_keys` and re-adding is harmless.

Concurrency. One writer process per directory: the runner's parent process collects rows
from its workers and is the only one that calls ``add``. The writer holds an exclusive
``flock`` on ``episodes.jsonl`` for as long as the store is open, so a second writer fails
at once with :class:`StoreLockedError` (the kernel drops the lock when the writer dies, even
by ``kill -9``). Any number of read-only stores (``readonly=True``, e.g. the report) may open
the directory at any time; they see the complete lines present when they were opened.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import math
import os
from collections.abc import Callable, Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pandas as pd

EPISODES_FILE = "episodes.jsonl"
"""Name of the append-only store inside a results directory."""

PARQUET_FILE = "episodes.parquet"
"""Default Parquet export inside a results directory."""

CSV_FILE = "episodes.csv"
"""Default CSV export inside a results directory."""

KEY_FIELDS = ("method", "train_seed", "family", "network", "route_seed", "shift", "intensity")
"""The columns that identify an evaluation episode (the store's key)."""

INFINITE_IF_NONE = ("min_ttc_s",)
"""Columns stored as JSON ``null`` when infinite; :meth:`ResultsStore.to_frame` restores inf."""


class EpisodeKey(NamedTuple):
    """Identity of one evaluation episode.

    Attributes:
        method: Method name (``sac``, ``arcrl``, ``expert``, ...).
        train_seed: Training seed of the evaluated policy; None for references (the expert).
        family: Scenario family.
        network: Network name.
        route_seed: Episode (route) seed, paired across methods.
        shift: Named distribution shift (``nominal`` when none).
        intensity: Shift intensity in [0, 1].
    """

    method: str
    train_seed: int | None
    family: str
    network: str
    route_seed: int
    shift: str
    intensity: float


class StoreError(RuntimeError):
    """Base class of the results store's errors (each message names the folder or file)."""


class StoreCorruptError(StoreError):
    """The store holds a complete line that is not a valid row (not explainable by a crash)."""


class StoreLockedError(StoreError):
    """Another process (or another open store) is already the writer of this directory."""


def _integer(value: object, field: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{field} must be an integer, got {value!r}")
    return int(value)


def _text(value: object, field: str) -> str:
    if not isinstance(value, str) or not value:
        raise ValueError(f"{field} must be a non-empty string, got {value!r}")
    return value


def episode_key(row: Mapping[str, object]) -> EpisodeKey:
    """The key of a row, with its fields checked and normalised.

    Args:
        row: An evaluation row holding every field of :data:`KEY_FIELDS`.

    Returns:
        The row's :class:`EpisodeKey` (``intensity`` as float, seeds as int).

    Raises:
        ValueError: A key field is missing or has the wrong type.
    """
    missing = [name for name in KEY_FIELDS if name not in row]
    if missing:
        raise ValueError(f"row lacks key field(s) {', '.join(missing)}")
    train_seed = row["train_seed"]
    intensity = row["intensity"]
    if isinstance(intensity, bool) or not isinstance(intensity, (int, float, np.number)):
        raise ValueError(f"intensity must be a number, got {intensity!r}")
    if not math.isfinite(float(intensity)):
        raise ValueError(f"intensity must be finite, got {intensity!r}")
    return EpisodeKey(
        method=_text(row["method"], "method"),
        train_seed=None if train_seed is None else _integer(train_seed, "train_seed"),
        family=_text(row["family"], "family"),
        network=_text(row["network"], "network"),
        route_seed=_integer(row["route_seed"], "route_seed"),
        shift=_text(row["shift"], "shift"),
        intensity=float(intensity),
    )


def evaluation_row(
    metrics: object,
    *,
    method: str,
    train_seed: int | None,
    shift: str,
    intensity: float,
    controller: str,
    steps: int,
    **extra: object,
) -> dict[str, object]:
    """Build a store row from an episode's metrics and the evaluation context.

    Args:
        metrics: An :class:`~arcrl_sumo.env.EpisodeMetrics` or its ``as_dict()``; its
            ``seed`` becomes the row's ``route_seed``, its family and network are kept.
        method: Method name.
        train_seed: Training seed of the policy; None for references such as the expert.
        shift: Named shift (``nominal`` when none).
        intensity: Shift intensity in [0, 1].
        controller: Controller plugin that drove the episode.
        steps: Control steps of the episode.
        **extra: Further JSON-ready columns (e.g. shield counts).

    Returns:
        The row: the key fields first, then controller, steps, the metrics and ``extra``.
    """
    values = dict(metrics.as_dict() if hasattr(metrics, "as_dict") else metrics)  # type: ignore[union-attr]
    route_seed = values.pop("seed")
    row: dict[str, object] = {
        "method": method,
        "train_seed": train_seed,
        "family": values.pop("family"),
        "network": values.pop("network"),
        "route_seed": route_seed,
        "shift": shift,
        "intensity": float(intensity),
        "controller": controller,
        "steps": steps,
    }
    row.update(values)
    row.update(extra)
    episode_key(row)
    return row


def _json_default(value: object) -> object:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def _encode(row: Mapping[str, object]) -> bytes:
    try:
        text = json.dumps(dict(row), allow_nan=False, separators=(",", ":"), default=_json_default)
    except ValueError as error:  # NaN or inf: not valid JSON
        bad = [k for k, v in row.items() if isinstance(v, float) and not math.isfinite(v)]
        raise ValueError(
            f"row has non-finite value(s) in {', '.join(bad) or 'a nested field'}; "
            "store None for an infinite minimum (as EpisodeMetrics.as_dict does)"
        ) from error
    return text.encode() + b"\n"


def _fsync_directory(directory: Path) -> None:
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def atomic_write(path: Path, write: Callable[[Path], None]) -> Path:
    """Write a file atomically: ``write`` fills a temporary sibling, which then replaces it.

    The temporary file is fsynced before ``os.replace`` and the directory after it, so a
    reader (or a crash) sees either the old file or the complete new one, never a part.

    Args:
        path: The file to write.
        write: Called with the temporary path; writes the whole content there.

    Returns:
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        write(tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
    _fsync_directory(path.parent)
    return path


class _Scan(NamedTuple):
    keys: dict[EpisodeKey, None]  # insertion-ordered set
    valid_bytes: int
    torn_bytes: int


def _check_writable(directory: Path) -> None:
    """Create and remove a file in ``directory`` (OSError if it cannot be written).

    A writable ``episodes.jsonl`` in a read-only folder would take rows and then fail at the
    export, after the whole run: this finds out first.
    """
    probe = directory / f".{EPISODES_FILE}.probe-{os.getpid()}"
    fd = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    os.close(fd)
    probe.unlink()


def _reason(error: OSError) -> str:
    """An OS error's reason in words (``permission denied``), without the path."""
    return (error.strerror or str(error)).lower()


def _scan(path: Path, limit: int | None = None) -> _Scan:
    try:
        data = path.read_bytes() if path.exists() else b""
    except OSError as error:
        raise StoreError(f"cannot read results from {path}: {_reason(error)}") from error
    if limit is not None:
        data = data[:limit]
    end = data.rfind(b"\n") + 1  # bytes after the last newline are a torn line
    keys: dict[EpisodeKey, None] = {}
    for number, line in enumerate(data[:end].splitlines(), start=1):
        try:
            keys.setdefault(episode_key(json.loads(line)), None)
        except (ValueError, TypeError, AttributeError) as error:
            raise StoreCorruptError(f"{path}:{number}: not a valid row ({error})") from error
    return _Scan(keys, end, len(data) - end)


class ResultsStore:
    """Append-only, crash-safe store of evaluation rows in ``<directory>/episodes.jsonl``.

    Use as a context manager (or call :meth:`close`) so the writer lock is released.

    Attributes:
        directory: The results directory.
        path: The JSONL file.
        readonly: Opened for reading only (no lock, no recovery, no ``add``).
        recovered_bytes: Bytes of a torn last line found on opening (truncated when writing).
    """

    def __init__(self, directory: str | os.PathLike[str], readonly: bool = False) -> None:
        """Open (for writing: create) the store of a results directory.

        Args:
            directory: The results directory (created when writing).
            readonly: Open for reading only; the file must exist.

        Raises:
            FileNotFoundError: ``readonly`` and there is no store in ``directory``.
            StoreLockedError: Another writer holds the directory.
            StoreCorruptError: A complete line is not a valid row.
            StoreError: The directory or its store cannot be written (``cannot write
                results to DIR: permission denied``) or read.
        """
        self.directory = Path(directory)
        self.path = self.directory / EPISODES_FILE
        self.readonly = readonly
        self._fd: int | None = None
        if readonly:
            if not self.path.exists():
                raise FileNotFoundError(f"no results store at {self.path}")
            scan = _scan(self.path)
        else:
            try:
                self.directory.mkdir(parents=True, exist_ok=True)
                _check_writable(self.directory)  # the exports' temporary files go there
                created = not self.path.exists()
                self._fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
            except OSError as error:
                reason = _reason(error)
                if self.directory.exists() and not self.directory.is_dir():
                    reason = "it is a file, not a folder"
                raise StoreError(f"cannot write results to {self.directory}: {reason}") from error
            try:
                fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError as error:
                os.close(self._fd)
                self._fd = None
                raise StoreLockedError(
                    f"{self.path} already has a writer (another run is writing these "
                    "results: let it finish, or write to another folder)"
                ) from error
            if created:
                _fsync_directory(self.directory)
            try:
                scan = _scan(self.path)
            except StoreCorruptError:
                self.close()
                raise
            if scan.torn_bytes:  # a crash during add: drop the torn line for good
                os.ftruncate(self._fd, scan.valid_bytes)
                os.fsync(self._fd)
        self._keys = scan.keys
        self._size = scan.valid_bytes
        self.recovered_bytes = scan.torn_bytes

    def __enter__(self) -> ResultsStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Release the writer lock and the file (idempotent)."""
        if self._fd is not None:
            os.close(self._fd)  # closing the descriptor drops the flock
            self._fd = None

    def __len__(self) -> int:
        return len(self._keys)

    def __contains__(self, key: object) -> bool:
        return isinstance(key, tuple) and self.has(key)  # type: ignore[arg-type]

    def has(self, key: EpisodeKey | tuple | Mapping[str, object]) -> bool:
        """Whether an episode is stored.

        Args:
            key: An :class:`EpisodeKey`, a tuple in :data:`KEY_FIELDS` order, or a row.
        """
        if isinstance(key, Mapping):
            return episode_key(key) in self._keys
        return episode_key(dict(zip(KEY_FIELDS, key, strict=True))) in self._keys

    def done_keys(self) -> frozenset[EpisodeKey]:
        """Keys of every stored episode (what a resumed run skips)."""
        return frozenset(self._keys)

    def add(self, row: Mapping[str, object]) -> bool:
        """Append a row durably, unless its key is already stored.

        Args:
            row: A JSON-ready row with the fields of :data:`KEY_FIELDS` (numpy scalars are
                converted; infinite values must be None).

        Returns:
            True once the row is on disk (written and fsynced); False if its key was
            already stored (nothing is written).

        Raises:
            ValueError: A key field is missing or invalid, or a value is not finite.
            StoreError: The store is read-only or closed.
        """
        if self._fd is None:
            raise StoreError(f"{self.path} is {'read-only' if self.readonly else 'closed'}")
        key = episode_key(row)
        if key in self._keys:
            return False
        data = _encode(row)
        try:
            written = 0
            while written < len(data):  # one write() in practice; loop on a short write
                written += os.write(self._fd, data[written:])
            os.fsync(self._fd)
        except BaseException:
            # e.g. disk full: leave no partial line behind for the next add to extend.
            os.ftruncate(self._fd, self._size)
            raise
        self._size += len(data)
        self._keys[key] = None
        return True

    def iter_rows(self) -> Iterator[dict[str, Any]]:
        """Yield the stored rows in the order they were added."""
        data = self.path.read_bytes()[: self._size]
        seen: set[EpisodeKey] = set()
        for line in data.splitlines():
            row = json.loads(line)
            key = episode_key(row)
            if key not in seen:  # only the first row of a key counts
                seen.add(key)
                yield row

    def rows(self) -> list[dict[str, Any]]:
        """All stored rows, in the order they were added."""
        return list(self.iter_rows())

    def to_frame(self) -> pd.DataFrame:
        """The stored rows as a DataFrame (see :func:`rows_to_frame`)."""
        return rows_to_frame(self.iter_rows())

    def export(
        self,
        parquet_path: str | os.PathLike[str] | None = None,
        csv_path: str | os.PathLike[str] | None = None,
    ) -> tuple[Path, Path]:
        """Write the rows as Parquet and CSV, each atomically (temporary file + replace).

        Args:
            parquet_path: Parquet file; default ``<directory>/episodes.parquet``.
            csv_path: CSV file; default ``<directory>/episodes.csv``.

        Returns:
            The Parquet and CSV paths.
        """
        frame = self.to_frame()
        parquet = Path(parquet_path) if parquet_path else self.directory / PARQUET_FILE
        csv = Path(csv_path) if csv_path else self.directory / CSV_FILE
        atomic_write(parquet, lambda tmp: frame.to_parquet(tmp, index=False))
        atomic_write(csv, lambda tmp: frame.to_csv(tmp, index=False))
        return parquet, csv


def rows_to_frame(rows: Iterable[Mapping[str, object]]) -> pd.DataFrame:
    """Rows as a DataFrame: key columns first, nested dicts flattened (``shield.accepted``).

    ``train_seed`` is a nullable integer column (``<NA>`` for references), and the columns of
    :data:`INFINITE_IF_NONE` turn JSON ``null`` back into ``inf``.

    Args:
        rows: Evaluation rows.

    Returns:
        One DataFrame row per input row.
    """
    rows = list(rows)
    if not rows:
        return pd.DataFrame({name: pd.Series(dtype=object) for name in KEY_FIELDS})
    frame = pd.json_normalize(rows, sep=".")
    ordered = [c for c in KEY_FIELDS if c in frame] + [c for c in frame if c not in KEY_FIELDS]
    frame = frame[ordered]
    if "train_seed" in frame:
        frame["train_seed"] = frame["train_seed"].astype("Int64")
    for column in INFINITE_IF_NONE:
        if column in frame:
            frame[column] = pd.to_numeric(frame[column]).astype(float).fillna(math.inf)
    return frame
