"""Statistics of evaluation episodes: endpoints, bootstrap CIs, paired and seed-wise tests.

Endpoints (:data:`ENDPOINTS`) are all **ratios of sums over episodes**, ``scale *
sum(numerator) / sum(denominator)``, so every bootstrap resamples an episode's numerator
and denominator together and a cluster bootstrap only needs per-cluster sums:

============================  ===========================================================
completion_rate               share of episodes with ``completed`` (the route finished
                              without a critical violation, as ``EpisodeMetrics`` sets it;
                              episodes ending in a SUMO error count as not completed)
collisions_per_1000km         sum collisions / sum distance_km * 1000 (not a mean of
                              per-episode rates, which short crashed episodes would inflate)
signal_violations_per_1000km  the same for red lights run
road_departures_per_1000km    the same for road departures
travel_time_s                 mean travel time of the **completed** episodes (over all
                              episodes, crashing early would look fast)
energy_kwh_per_km             sum kWh / sum km (distance-weighted; kWh = energy_kwh_per_km
                              * distance_km of each episode)
lateral_jerk_p95              mean of the episodes' 95th-percentile |lateral jerk|
longitudinal_jerk_p95         mean of the episodes' 95th-percentile |longitudinal jerk|
min_ttc_s                     mean of the finite episode minima of TTC (episodes that never
                              had a closing leader, ``None``/inf, are left out)
ttc_exposure_s                mean time per episode with TTC below the exposure threshold
============================  ===========================================================

Intervals are percentile bootstraps (default 10,000 resamples, 95%), drawn from a seeded
``numpy.random.Generator`` and vectorised: resample counts times the episode matrix, in
chunks of bounded memory. A resample whose denominator is zero (e.g. no completed episode)
gives NaN and is left out of the percentiles.

Comparisons between methods are paired on the scenario instance (:data:`PAIR_KEY`: family,
network, route seed, shift, intensity; evaluation route seeds are shared across methods).
Each method's episodes of one instance (one per training seed) are summed first; the
bootstrap resamples the shared instances. For a mean endpoint with the same replication on
every instance this is exactly the mean of the paired differences.
"""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pandas as pd

from arcrl_sumo.results.store import rows_to_frame

DEFAULT_RESAMPLES = 10_000
"""Bootstrap resamples (the paper's 10,000)."""

DEFAULT_LEVEL = 0.95
"""Confidence level of every interval."""

PAIR_KEY = ("family", "network", "route_seed", "shift", "intensity")
"""Columns that identify the scenario instance two methods are paired on."""

SCENARIO_CLUSTER = ("family", "network")
"""Default resampling unit of the cluster bootstrap: a network within a family."""

_CELLS_PER_CHUNK = 2_000_000
"""Resamples x units drawn at once (bounds the memory of one bootstrap chunk)."""

Seed = int | np.random.Generator | None
Rows = pd.DataFrame | Iterable[Mapping[str, object]]


class Interval(NamedTuple):
    """A point estimate with its confidence interval.

    Attributes:
        estimate: The statistic on the data.
        low: Lower bound.
        high: Upper bound.
        level: Confidence level (0.95).
    """

    estimate: float
    low: float
    high: float
    level: float = DEFAULT_LEVEL

    def excludes_zero(self) -> bool:
        """Whether the interval lies entirely above or below zero."""
        return self.low > 0.0 or self.high < 0.0

    def format(self, digits: int = 2, signed: bool = False) -> str:
        """``"0.93 [0.90, 0.96]"`` (``"n/a"`` when the estimate is not a number).

        Args:
            digits: Decimals.
            signed: Show a ``+`` on positive estimates (for differences).
        """
        if not math.isfinite(self.estimate):
            return "n/a"

        def number(value: float, sign: str = "") -> str:
            if not math.isfinite(value):
                return "n/a"
            return f"{round(value, digits) + 0.0:{sign}.{digits}f}"  # + 0.0: no "-0.00"

        estimate = number(self.estimate, "+" if signed else "")
        return f"{estimate} [{number(self.low)}, {number(self.high)}]"


Terms = tuple[np.ndarray, np.ndarray]


@dataclass(frozen=True)
class Endpoint:
    """An endpoint as a ratio of sums over episodes.

    Attributes:
        name: Identifier (a column of summaries).
        label: Human-readable name with unit.
        terms: Per-episode (numerator, denominator) arrays of a results frame.
        scale: Factor on the ratio (1000 for per-1,000-km rates).
        higher_is_better: Direction of improvement.
        safety: A safety endpoint (may not get significantly worse for superiority).
        digits: Decimals in the report.
    """

    name: str
    label: str
    terms: Callable[[pd.DataFrame], Terms]
    scale: float = 1.0
    higher_is_better: bool = False
    safety: bool = False
    digits: int = 2


def _values(frame: pd.DataFrame, column: str) -> np.ndarray:
    if column not in frame:
        raise KeyError(f"results have no column {column!r}")
    series = pd.to_numeric(frame[column], errors="coerce")
    return series.to_numpy(dtype=float, na_value=np.nan)


def _completion(frame: pd.DataFrame) -> Terms:
    completed = np.nan_to_num(_values(frame, "completed"), nan=0.0)
    return completed, np.ones(len(frame))


def _per_1000km(column: str) -> Callable[[pd.DataFrame], Terms]:
    def terms(frame: pd.DataFrame) -> Terms:
        return np.nan_to_num(_values(frame, column), nan=0.0), _values(frame, "distance_km")

    return terms


def _mean_of(column: str, only_completed: bool = False) -> Callable[[pd.DataFrame], Terms]:
    def terms(frame: pd.DataFrame) -> Terms:
        values = _values(frame, column)
        counted = np.isfinite(values)  # also drops min_ttc_s None/inf (no finite minimum)
        if only_completed:
            counted &= _values(frame, "completed") == 1.0
        return np.where(counted, values, 0.0), counted.astype(float)

    return terms


def _energy(frame: pd.DataFrame) -> Terms:
    per_km, km = _values(frame, "energy_kwh_per_km"), _values(frame, "distance_km")
    counted = np.isfinite(per_km) & np.isfinite(km) & (km > 0.0)
    return np.where(counted, per_km * km, 0.0), np.where(counted, km, 0.0)


ENDPOINTS: dict[str, Endpoint] = {
    e.name: e
    for e in (
        Endpoint("completion_rate", "completion", _completion, higher_is_better=True, digits=3),
        Endpoint(
            "collisions_per_1000km",
            "collisions /1,000 km",
            _per_1000km("collisions"),
            scale=1000.0,
            safety=True,
        ),
        Endpoint(
            "signal_violations_per_1000km",
            "red lights /1,000 km",
            _per_1000km("signal_violations"),
            scale=1000.0,
            safety=True,
        ),
        Endpoint(
            "road_departures_per_1000km",
            "road departures /1,000 km",
            _per_1000km("road_departures"),
            scale=1000.0,
            safety=True,
        ),
        Endpoint(
            "travel_time_s",
            "travel time [s]",
            _mean_of("travel_time_s", only_completed=True),
            digits=1,
        ),
        Endpoint("energy_kwh_per_km", "energy [kWh/km]", _energy, digits=3),
        Endpoint("lateral_jerk_p95", "lat. jerk p95 [m/s³]", _mean_of("lateral_jerk_p95")),
        Endpoint(
            "longitudinal_jerk_p95", "lon. jerk p95 [m/s³]", _mean_of("longitudinal_jerk_p95")
        ),
        Endpoint(
            "min_ttc_s", "min TTC [s]", _mean_of("min_ttc_s"), higher_is_better=True, safety=True
        ),
        Endpoint("ttc_exposure_s", "TTC exposure [s]", _mean_of("ttc_exposure_s"), safety=True),
    )
}
"""Every endpoint, by name (definitions in the module docstring)."""

ENDPOINT_NAMES = tuple(ENDPOINTS)
"""Endpoint names in report order."""

SAFETY_ENDPOINTS = tuple(name for name, e in ENDPOINTS.items() if e.safety)
"""Endpoints that may not get significantly worse for operational superiority."""


def as_frame(rows: Rows) -> pd.DataFrame:
    """Results as a DataFrame.

    A frame is returned as it is; rows go through the store's
    :func:`~arcrl_sumo.results.store.rows_to_frame`.

    Args:
        rows: A results frame or evaluation rows.
    """
    if isinstance(rows, pd.DataFrame):
        return rows
    return rows_to_frame(rows)


def endpoint(name: str | Endpoint) -> Endpoint:
    """The endpoint of a name; a column that is no endpoint is the mean of its finite values.

    Args:
        name: An endpoint name, a results column, or an :class:`Endpoint`.
    """
    if isinstance(name, Endpoint):
        return name
    if name in ENDPOINTS:
        return ENDPOINTS[name]
    return Endpoint(name, name, _mean_of(name))


def _rng(seed: Seed) -> np.random.Generator:
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def _resample_indices(n: int, n_resamples: int, rng: np.random.Generator) -> Iterable[np.ndarray]:
    """Chunks of bootstrap index rows, each row n draws with replacement from range(n)."""
    chunk = max(1, _CELLS_PER_CHUNK // max(n, 1))
    for start in range(0, n_resamples, chunk):
        yield rng.integers(0, n, size=(min(chunk, n_resamples - start), n))


def resampled_sums(columns: np.ndarray, n_resamples: int, seed: Seed = 0) -> np.ndarray:
    """Column sums of bootstrap resamples of the rows (units) of a matrix.

    Rows are resampled jointly (all columns of a drawn unit together), vectorised as
    resample counts times the matrix.

    Args:
        columns: (units, k) values.
        n_resamples: Resamples.
        seed: Seed or generator of the draws.

    Returns:
        (n_resamples, k) sums, one row per resample.
    """
    columns = np.asarray(columns, dtype=float)
    n = columns.shape[0]
    if n == 0:
        return np.full((n_resamples, columns.shape[1]), np.nan)
    rng, parts = _rng(seed), []
    for idx in _resample_indices(n, n_resamples, rng):
        rows = len(idx)
        idx += np.arange(rows)[:, None] * n  # row r's draws count into bins r*n .. r*n+n-1
        counts = np.bincount(idx.ravel(), minlength=rows * n).reshape(rows, n)
        parts.append(counts.astype(float) @ columns)
    return np.concatenate(parts)


def _percentiles(samples: np.ndarray, level: float) -> tuple[np.ndarray, np.ndarray]:
    """Percentile interval per column of (resamples, k), ignoring NaN resamples."""
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level}")
    alpha = 1.0 - level
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN column: NaN bounds
        low, high = np.nanquantile(samples, [alpha / 2.0, 1.0 - alpha / 2.0], axis=0)
    return low, high


def _ratio(numerator: np.ndarray, denominator: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(denominator != 0.0, numerator / denominator, np.nan)


def ratio_of_sums(numerator: np.ndarray, denominator: np.ndarray, axis: int = -1) -> np.ndarray:
    """``sum(numerator) / sum(denominator)`` along an axis (NaN where the denominator is 0).

    A statistic for :func:`bootstrap_ci` with ``values=(numerator, denominator)``.
    """
    return _ratio(np.sum(numerator, axis=axis), np.sum(denominator, axis=axis))


def bootstrap_ci(
    values: np.ndarray | Sequence[float] | tuple[np.ndarray, ...],
    statistic: Callable[..., np.ndarray] = np.mean,
    n_resamples: int = DEFAULT_RESAMPLES,
    level: float = DEFAULT_LEVEL,
    seed: Seed = 0,
) -> Interval:
    """Percentile bootstrap interval of a statistic.

    Args:
        values: One array of per-unit values, or a **tuple** of equally long arrays that are
            resampled jointly (unit i of every array together), e.g. ``(collisions, km)``.
        statistic: Vectorised statistic called as ``statistic(*samples, axis=-1)`` on
            samples of shape (resamples, units), e.g. ``np.mean`` or :func:`ratio_of_sums`.
        n_resamples: Resamples.
        level: Confidence level.
        seed: Seed or generator of the draws.

    Returns:
        The statistic on the data and its percentile interval.
    """
    arrays = (
        tuple(np.asarray(v, dtype=float) for v in values)
        if isinstance(values, tuple)
        else (np.asarray(values, dtype=float),)
    )
    if any(a.ndim != 1 or len(a) != len(arrays[0]) for a in arrays):
        raise ValueError("values must be 1-D arrays of equal length")
    n = len(arrays[0])
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, level)
    estimate = float(statistic(*arrays, axis=-1))
    samples = np.concatenate(
        [
            np.asarray(statistic(*(a[idx] for a in arrays), axis=-1), dtype=float)
            for idx in _resample_indices(n, n_resamples, _rng(seed))
        ]
    )
    low, high = _percentiles(samples[:, None], level)
    return Interval(estimate, float(low[0]), float(high[0]), level)


def endpoint_terms(rows: Rows, name: str | Endpoint) -> Terms:
    """Per-episode (numerator, denominator) of an endpoint.

    Args:
        rows: Results.
        name: Endpoint (see :func:`endpoint`).
    """
    return endpoint(name).terms(as_frame(rows))


def endpoint_value(rows: Rows, name: str | Endpoint) -> float:
    """An endpoint on a set of episodes (NaN when its denominator is zero).

    Args:
        rows: Results.
        name: Endpoint (see :func:`endpoint`).
    """
    spec = endpoint(name)
    numerator, denominator = spec.terms(as_frame(rows))
    return float(spec.scale * _ratio(np.sum(numerator), np.sum(denominator)))


def _term_matrix(frame: pd.DataFrame, specs: Sequence[Endpoint]) -> np.ndarray:
    """(episodes, 2k) matrix: the numerators of the endpoints, then their denominators."""
    terms = [spec.terms(frame) for spec in specs]
    return np.column_stack([t[0] for t in terms] + [t[1] for t in terms])


def _cluster_sums(frame: pd.DataFrame, matrix: np.ndarray, cluster: str | Sequence[str]):
    columns = [cluster] if isinstance(cluster, str) else list(cluster)
    labels = frame[columns].astype(str).agg("\x1f".join, axis=1).to_numpy()
    _, inverse = np.unique(labels, return_inverse=True)
    sums = np.zeros((inverse.max() + 1 if len(inverse) else 0, matrix.shape[1]))
    np.add.at(sums, inverse, matrix)
    return sums


def _intervals(
    matrix: np.ndarray,
    specs: Sequence[Endpoint],
    n_resamples: int,
    level: float,
    seed: Seed,
) -> list[Interval]:
    """Intervals of ratio-of-sums endpoints from a unit matrix of (numerators, denominators)."""
    k = len(specs)
    scale = np.array([spec.scale for spec in specs])
    totals = matrix.sum(axis=0)
    estimates = scale * _ratio(totals[:k], totals[k:])
    sums = resampled_sums(matrix, n_resamples, seed)
    low, high = _percentiles(scale * _ratio(sums[:, :k], sums[:, k:]), level)
    return [
        Interval(float(e), float(lo), float(hi), level)
        for e, lo, hi in zip(estimates, low, high, strict=True)
    ]


def endpoint_ci(
    rows: Rows,
    name: str | Endpoint,
    *,
    cluster: str | Sequence[str] | None = None,
    n_resamples: int = DEFAULT_RESAMPLES,
    level: float = DEFAULT_LEVEL,
    seed: Seed = 0,
) -> Interval:
    """Bootstrap interval of an endpoint; episodes (or clusters) resampled with both terms.

    Args:
        rows: Results.
        name: Endpoint (see :func:`endpoint`).
        cluster: Column(s) whose distinct values are the resampling unit; None: episodes.
        n_resamples: Resamples.
        level: Confidence level.
        seed: Seed or generator of the draws.
    """
    frame, spec = as_frame(rows), endpoint(name)
    matrix = _term_matrix(frame, [spec])
    if cluster is not None:
        matrix = _cluster_sums(frame, matrix, cluster)
    return _intervals(matrix, [spec], n_resamples, level, seed)[0]


def cluster_bootstrap_ci(
    rows: Rows,
    name: str | Endpoint,
    cluster: str | Sequence[str] = SCENARIO_CLUSTER,
    *,
    n_resamples: int = DEFAULT_RESAMPLES,
    level: float = DEFAULT_LEVEL,
    seed: Seed = 0,
) -> Interval:
    """Cluster bootstrap interval: whole scenarios are resampled, not episodes.

    Each cluster's numerator and denominator sums are resampled together, which for a
    ratio of sums is the same as resampling its episodes as one block. Episodes of one
    scenario are correlated (same network, similar routes), so this interval is the honest
    one when the claim is about scenarios; it is wider than the episode bootstrap when the
    scenarios differ.

    Args:
        rows: Results.
        name: Endpoint (see :func:`endpoint`).
        cluster: Column(s) that define a scenario (default family and network).
        n_resamples: Resamples.
        level: Confidence level.
        seed: Seed or generator of the draws.
    """
    return endpoint_ci(rows, name, cluster=cluster, n_resamples=n_resamples, level=level, seed=seed)


def summarize(
    rows: Rows,
    by: str | Sequence[str] = ("method", "family"),
    endpoints: Sequence[str | Endpoint] = ENDPOINT_NAMES,
    *,
    cluster: str | Sequence[str] | None = None,
    n_resamples: int = DEFAULT_RESAMPLES,
    level: float = DEFAULT_LEVEL,
    seed: Seed = 0,
) -> pd.DataFrame:
    """Endpoints with bootstrap intervals per group, one row per (group, endpoint).

    Within a group all endpoints share the same resamples (drawn from ``seed``), so a
    group's numbers equal :func:`endpoint_ci` of the group with the same seed.

    Args:
        rows: Results.
        by: Grouping column(s); an empty sequence summarises everything as one group.
        endpoints: Endpoints to summarise.
        cluster: Resampling unit column(s) (see :func:`endpoint_ci`); None: episodes.
        n_resamples: Resamples.
        level: Confidence level.
        seed: Seed (each group's resamples start from it).

    Returns:
        Columns ``*by, endpoint, estimate, low, high, level, n_episodes``.
    """
    frame = as_frame(rows)
    by = [by] if isinstance(by, str) else list(by)
    specs = [endpoint(name) for name in endpoints]
    groups = frame.groupby(by, sort=True, dropna=False) if by else [((), frame)]
    records = []
    for group, part in groups:
        values = group if isinstance(group, tuple) else (group,)
        matrix = _term_matrix(part, specs)
        if cluster is not None:
            matrix = _cluster_sums(part, matrix, cluster)
        intervals = _intervals(matrix, specs, n_resamples, level, seed)
        for spec, interval in zip(specs, intervals, strict=True):
            records.append(
                {
                    **dict(zip(by, values, strict=True)),
                    "endpoint": spec.name,
                    "estimate": interval.estimate,
                    "low": interval.low,
                    "high": interval.high,
                    "level": level,
                    "n_episodes": len(part),
                }
            )
    columns = [*by, "endpoint", "estimate", "low", "high", "level", "n_episodes"]
    return pd.DataFrame.from_records(records, columns=columns)


@dataclass(frozen=True)
class PairedDifference:
    """A paired comparison of two methods on one endpoint (a minus b).

    Attributes:
        metric: Endpoint name.
        difference: a - b on the shared instances, with its bootstrap interval.
        a_value: The endpoint of a on the shared instances.
        b_value: The endpoint of b on the shared instances.
        n_pairs: Shared scenario instances.
    """

    metric: str
    difference: Interval
    a_value: float
    b_value: float
    n_pairs: int


def _instance_sums(frame: pd.DataFrame, specs: Sequence[Endpoint], key: list[str]):
    matrix = _term_matrix(frame, specs)
    index = pd.MultiIndex.from_frame(frame[key].astype(object))
    return pd.DataFrame(matrix, index=index).groupby(level=list(range(len(key)))).sum()


def paired_differences(
    a_rows: Rows,
    b_rows: Rows,
    metrics: Sequence[str | Endpoint] = ENDPOINT_NAMES,
    key: str | Sequence[str] = PAIR_KEY,
    *,
    n_resamples: int = DEFAULT_RESAMPLES,
    level: float = DEFAULT_LEVEL,
    seed: Seed = 0,
) -> dict[str, PairedDifference]:
    """Paired differences a - b of several endpoints on the shared scenario instances.

    Instances present in only one of a and b are left out. The episodes of one instance
    (e.g. one per training seed) are summed per method; the bootstrap resamples shared
    instances, the same ones for every metric.

    Args:
        a_rows: Results of method a (the candidate).
        b_rows: Results of method b (the baseline).
        metrics: Endpoints (see :func:`endpoint`).
        key: Column(s) that identify an instance; e.g. ``"route_seed"`` within one family.
        n_resamples: Resamples.
        level: Confidence level.
        seed: Seed or generator of the draws.

    Returns:
        Metric name -> :class:`PairedDifference`.
    """
    key = [key] if isinstance(key, str) else list(key)
    specs = [endpoint(name) for name in metrics]
    k = len(specs)
    a = _instance_sums(as_frame(a_rows), specs, key)
    b = _instance_sums(as_frame(b_rows), specs, key)
    joined = a.add_prefix("a").join(b.add_prefix("b"), how="inner")
    matrix = joined.to_numpy(dtype=float)  # [num a, den a, num b, den b], k columns each
    scale = np.array([spec.scale for spec in specs])

    def value(sums: np.ndarray, offset: int) -> np.ndarray:
        return scale * _ratio(
            sums[..., offset : offset + k], sums[..., offset + k : offset + 2 * k]
        )

    totals = matrix.sum(axis=0)
    a_value, b_value = value(totals, 0), value(totals, 2 * k)
    sums = resampled_sums(matrix, n_resamples, seed)
    low, high = _percentiles(value(sums, 0) - value(sums, 2 * k), level)
    return {
        spec.name: PairedDifference(
            spec.name,
            Interval(float(a_value[i] - b_value[i]), float(low[i]), float(high[i]), level),
            float(a_value[i]),
            float(b_value[i]),
            len(joined),
        )
        for i, spec in enumerate(specs)
    }


def paired_difference(
    a_rows: Rows,
    b_rows: Rows,
    metric: str | Endpoint,
    key: str | Sequence[str] = PAIR_KEY,
    *,
    n_resamples: int = DEFAULT_RESAMPLES,
    level: float = DEFAULT_LEVEL,
    seed: Seed = 0,
) -> PairedDifference:
    """Paired difference a - b of one endpoint (see :func:`paired_differences`).

    Args:
        a_rows: Results of method a (the candidate).
        b_rows: Results of method b (the baseline).
        metric: Endpoint (see :func:`endpoint`).
        key: Column(s) that identify an instance.
        n_resamples: Resamples.
        level: Confidence level.
        seed: Seed or generator of the draws.
    """
    result = paired_differences(
        a_rows, b_rows, [metric], key, n_resamples=n_resamples, level=level, seed=seed
    )
    return next(iter(result.values()))


def seed_summaries(
    rows: Rows, name: str | Endpoint, by: str | Sequence[str] = "train_seed"
) -> pd.Series:
    """An endpoint per training seed (the unit of the seed-wise permutation test).

    Args:
        rows: Results of one method.
        name: Endpoint (see :func:`endpoint`).
        by: Column(s) of the seed; rows without a seed (references) are left out.

    Returns:
        Endpoint value indexed by seed.
    """
    groups = as_frame(rows).groupby(by, sort=True)
    values = {seed: endpoint_value(part, name) for seed, part in groups}
    return pd.Series(values, name=endpoint(name).name, dtype=float)


def permutation_test(
    a_by_seed: Sequence[float] | np.ndarray,
    b_by_seed: Sequence[float] | np.ndarray,
    n_permutations: int = DEFAULT_RESAMPLES,
    seed: Seed = 0,
) -> float:
    """Two-sided permutation test of equal means between two methods' per-seed summaries.

    The statistic is |mean(a) - mean(b)| over the seeds' summaries (e.g. completion per
    training seed). When the distinct splits of the pooled seeds into groups of the two
    sizes number at most ``n_permutations`` (5 + 5 seeds: 252), all are enumerated and the
    p-value is exact: the share of splits at least as extreme as the observed one. Otherwise
    ``n_permutations`` random splits give ``(1 + extreme) / (1 + n_permutations)``.

    Args:
        a_by_seed: Summary per training seed of method a.
        b_by_seed: Summary per training seed of method b.
        n_permutations: Random splits (and the largest number enumerated exactly).
        seed: Seed or generator of the random splits.

    Returns:
        The p-value in (0, 1].
    """
    a, b = np.asarray(a_by_seed, dtype=float), np.asarray(b_by_seed, dtype=float)
    if len(a) < 1 or len(b) < 1:
        raise ValueError("each method needs at least one seed")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise ValueError("per-seed summaries must be finite")
    pooled, na, nb = np.concatenate([a, b]), len(a), len(b)
    total = pooled.sum()
    observed = abs(a.mean() - b.mean())
    threshold = observed - 1e-12 * max(1.0, observed)  # ties count as extreme

    def statistic(sum_a: np.ndarray) -> np.ndarray:
        return np.abs(sum_a / na - (total - sum_a) / nb)

    if math.comb(na + nb, na) <= n_permutations:
        splits = np.array(list(itertools.combinations(range(na + nb), na)))
        return float(np.mean(statistic(pooled[splits].sum(axis=1)) >= threshold))
    rng, extreme = _rng(seed), 0
    chunk = max(1, _CELLS_PER_CHUNK // (na + nb))
    for start in range(0, n_permutations, chunk):
        rows = min(chunk, n_permutations - start)
        order = np.argsort(rng.random((rows, na + nb)), axis=1)[:, :na]
        extreme += int(np.sum(statistic(pooled[order].sum(axis=1)) >= threshold))
    return (1.0 + extreme) / (1.0 + n_permutations)


@dataclass(frozen=True)
class SuperiorityVerdict:
    """Whether a candidate is operationally superior to a baseline, and why.

    Attributes:
        superior: Completion gain significant and no safety endpoint significantly worse.
        completion: Paired completion difference (candidate - baseline).
        safety: Paired differences of the safety endpoints.
        worse: Safety endpoints that are significantly worse for the candidate.
        reasons: One sentence per criterion.
    """

    superior: bool
    completion: PairedDifference
    safety: Mapping[str, PairedDifference]
    worse: tuple[str, ...]
    reasons: tuple[str, ...]

    def __bool__(self) -> bool:
        return self.superior


def superiority_verdict(
    differences: Mapping[str, PairedDifference],
    safety_endpoints: Sequence[str] = SAFETY_ENDPOINTS,
) -> SuperiorityVerdict:
    """The operational-superiority verdict from paired differences (candidate - baseline).

    Args:
        differences: Paired differences holding ``completion_rate`` and every safety
            endpoint (e.g. from :func:`paired_differences`).
        safety_endpoints: Endpoints that may not get significantly worse.
    """
    completion = differences["completion_rate"]
    interval = completion.difference
    gain = interval.low > 0.0
    pct = f"{round(100 * interval.level)}%"
    reasons = [
        f"completion {interval.format(3, signed=True)} over {completion.n_pairs} paired "
        "instances: "
        + ("significant gain" if gain else f"no significant gain (the {pct} CI reaches 0)")
    ]
    worse = []
    safety = {name: differences[name] for name in safety_endpoints}
    for name, diff in safety.items():
        higher_is_better = ENDPOINTS[name].higher_is_better if name in ENDPOINTS else False
        bounds = diff.difference
        if (bounds.high < 0.0) if higher_is_better else (bounds.low > 0.0):
            worse.append(name)
            reasons.append(f"{name} significantly worse: {bounds.format(3, signed=True)}")
    if not worse:
        reasons.append("no safety endpoint significantly worse")
    return SuperiorityVerdict(
        superior=gain and not worse and completion.n_pairs > 0,
        completion=completion,
        safety=safety,
        worse=tuple(worse),
        reasons=tuple(reasons),
    )


def operationally_superior(
    candidate_rows: Rows,
    baseline_rows: Rows,
    *,
    safety_endpoints: Sequence[str] = SAFETY_ENDPOINTS,
    key: str | Sequence[str] = PAIR_KEY,
    n_resamples: int = DEFAULT_RESAMPLES,
    level: float = DEFAULT_LEVEL,
    seed: Seed = 0,
) -> SuperiorityVerdict:
    """The paper's joint criterion: a significant completion gain and no safety cost.

    Superior only if the paired interval of the completion difference lies entirely above
    zero AND no safety endpoint is significantly worse: its paired interval lies entirely
    on the worse side of zero (higher collisions, red lights, road departures per 1,000 km
    or TTC exposure; lower min TTC). Faster but riskier is no gain. Intervals are not
    adjusted for multiplicity, which makes the safety check the stricter one.

    Args:
        candidate_rows: Results of the candidate method.
        baseline_rows: Results of the baseline, on the same scenario instances.
        safety_endpoints: Endpoints that may not get worse.
        key: Column(s) that identify a paired instance.
        n_resamples: Resamples.
        level: Confidence level.
        seed: Seed of the draws (shared by every metric).
    """
    differences = paired_differences(
        candidate_rows,
        baseline_rows,
        ["completion_rate", *safety_endpoints],
        key,
        n_resamples=n_resamples,
        level=level,
        seed=seed,
    )
    return superiority_verdict(differences, safety_endpoints)
