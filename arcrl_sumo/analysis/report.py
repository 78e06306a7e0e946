"""The evaluation report: Markdown tables with bootstrap CIs and the paper's Figure 3.

:func:`write_report` reads a results directory (the :class:`~arcrl_sumo.results.store.
ResultsStore`), a Parquet/CSV export or a frame, and writes into ``out_dir``:

* ``report.md``: per scenario family (and per shift condition when the results hold more
  than one), a table of every endpoint per method with its 95% CI; when the reference method
  is present, the paired differences of every other method against it, seed-wise
  permutation p-values and the operational-superiority verdict; the same for all families
  pooled, with the completion CI also from the scenario-cluster bootstrap.
* the figures modelled on the paper's Figure 3: (a) completion by family per method, (b)
  collisions per 1,000 km by family, (c) travel time against energy per method (Pareto
  view), CIs as whiskers / error bars.

Every interval comes from :mod:`arcrl_sumo.analysis.stats` with a fixed seed, so the same
results give the same Markdown. Results with reference methods only (just ``expert``) give
the endpoint tables and figures without comparisons.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from arcrl_sumo.analysis.stats import (
    DEFAULT_LEVEL,
    DEFAULT_RESAMPLES,
    ENDPOINT_NAMES,
    ENDPOINTS,
    PAIR_KEY,
    SAFETY_ENDPOINTS,
    SCENARIO_CLUSTER,
    Interval,
    SuperiorityVerdict,
    as_frame,
    paired_differences,
    permutation_test,
    seed_summaries,
    summarize,
    superiority_verdict,
)
from arcrl_sumo.results.store import EPISODES_FILE, ResultsStore, atomic_write

DEFAULT_REFERENCE = "sac"
"""The baseline every method is compared with (the paper's non-adaptive SAC)."""

REPORT_FILE = "report.md"
"""Name of the Markdown report in the output folder."""

FIGURES = {
    "completion": "fig3a_completion.png",
    "collisions": "fig3b_collisions.png",
    "pareto": "fig3c_travel_time_energy.png",
}
"""Figure 3 panels and their file names in the output folder."""

SEED_TEST_ENDPOINTS = ("completion_rate", "collisions_per_1000km")
"""Endpoints with a seed-wise permutation test in the comparison tables."""

_CONDITION = "_condition"


@dataclass(frozen=True)
class Report:
    """What :func:`write_report` wrote.

    Attributes:
        markdown: The report file.
        figures: Figure name (see :data:`FIGURES`) -> PNG file.
        verdicts: (condition, method) -> operational-superiority verdict against the
            reference; condition ``"all"`` is the pooled one.
    """

    markdown: Path
    figures: dict[str, Path]
    verdicts: dict[tuple[str, str], SuperiorityVerdict]


def load_results(source: str | os.PathLike[str] | pd.DataFrame) -> pd.DataFrame:
    """Results as a frame from a results directory, a ``.parquet``/``.csv`` file or a frame.

    Args:
        source: Directory holding ``episodes.jsonl``, an export file, or a DataFrame.
    """
    if isinstance(source, pd.DataFrame):
        return source
    path = Path(source)
    if path.is_dir() or path.name == EPISODES_FILE:
        return ResultsStore(path if path.is_dir() else path.parent, readonly=True).to_frame()
    if path.suffix == ".parquet":
        return pd.read_parquet(path)
    if path.suffix == ".csv":
        return pd.read_csv(path)
    raise ValueError(f"{path}: expected a results directory, a .parquet or a .csv file")


def _with_conditions(frame: pd.DataFrame) -> pd.DataFrame:
    """Add the condition column: the family, plus shift and intensity if they vary."""
    frame = frame.copy()
    family = frame["family"].astype(str)
    shifted = [c for c in ("shift", "intensity") if c in frame]
    if shifted and len(frame[shifted].drop_duplicates()) > 1:
        label = frame["shift"].astype(str) + " " + frame["intensity"].map("{:g}".format)
        frame[_CONDITION] = family + " · " + label
    else:
        frame[_CONDITION] = family
    return frame


def _ordered_methods(frame: pd.DataFrame, reference: str | None) -> list[str]:
    methods = sorted(frame["method"].astype(str).unique())
    if reference in methods:
        methods.remove(reference)
        methods.insert(0, reference)
    return methods


def _cell(interval: Interval, name: str, signed: bool = False) -> str:
    spec = ENDPOINTS.get(name)
    return interval.format(spec.digits if spec else 2, signed=signed)


def _label(name: str) -> str:
    return ENDPOINTS[name].label if name in ENDPOINTS else name


def _table(header: Sequence[str], rows: Sequence[Sequence[str]], numeric_from: int) -> list[str]:
    align = ["---" if i < numeric_from else "---:" for i in range(len(header))]
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join(align) + " |"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return lines


def _seeds(part: pd.DataFrame) -> list:
    if "train_seed" not in part:
        return []
    return sorted(part["train_seed"].dropna().unique().tolist())


def _endpoint_table(
    frame: pd.DataFrame, summary: pd.DataFrame, methods: list[str], cluster_summary=None
) -> list[str]:
    header = ["method", "train seeds", "episodes", "errors", *map(_label, ENDPOINT_NAMES)]
    if cluster_summary is not None:
        header.append("completion, scenario-cluster CI")
    rows = []
    for method in methods:
        part = frame[frame["method"] == method]
        if part.empty:
            continue
        mine = summary[summary["method"] == method].set_index("endpoint")
        errors = int((part["outcome"] == "error").sum()) if "outcome" in part else 0
        seeds = _seeds(part)
        row = [f"`{method}`", str(len(seeds)) if seeds else "–", str(len(part)), str(errors)]
        for name in ENDPOINT_NAMES:
            record = mine.loc[name]
            interval = Interval(record.estimate, record.low, record.high, record.level)
            row.append(_cell(interval, name))
        if cluster_summary is not None:
            record = cluster_summary[cluster_summary["method"] == method].iloc[0]
            interval = Interval(record.estimate, record.low, record.high, record.level)
            row.append(_cell(interval, "completion_rate"))
        rows.append(row)
    return _table(header, rows, numeric_from=1)


def _p_value(candidate: pd.DataFrame, baseline: pd.DataFrame, name: str, seed: int) -> str:
    a, b = seed_summaries(candidate, name), seed_summaries(baseline, name)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if len(a) < 2 or len(b) < 2:
        return "–"
    return f"{permutation_test(a.to_numpy(), b.to_numpy(), seed=seed):.3f}"


def _verdict_cell(verdict: SuperiorityVerdict) -> str:
    if verdict.superior:
        return "**yes**"
    why = []
    if verdict.completion.n_pairs == 0:
        why.append("no shared instances")
    elif not verdict.completion.difference.low > 0.0:
        why.append("completion gain not significant")
    why += [f"worse {_label(name)}" for name in verdict.worse]
    return "no (" + "; ".join(why) + ")"


def _comparison_table(
    frame: pd.DataFrame,
    methods: list[str],
    reference: str,
    condition: str,
    verdicts: dict[tuple[str, str], SuperiorityVerdict],
    n_resamples: int,
    level: float,
    seed: int,
) -> list[str]:
    key = [c for c in PAIR_KEY if c in frame]
    baseline = frame[frame["method"] == reference]
    header = [
        "method",
        "pairs",
        *(f"Δ {_label(name)}" for name in ENDPOINT_NAMES),
        *(f"seed-wise p ({_label(name)})" for name in SEED_TEST_ENDPOINTS),
        "operationally superior",
    ]
    rows = []
    for method in methods:
        candidate = frame[frame["method"] == method]
        if method == reference or candidate.empty:
            continue
        diffs = paired_differences(
            candidate,
            baseline,
            ENDPOINT_NAMES,
            key,
            n_resamples=n_resamples,
            level=level,
            seed=seed,
        )
        verdict = superiority_verdict(diffs)
        verdicts[(condition, method)] = verdict
        row = [f"`{method}`", str(verdict.completion.n_pairs)]
        row += [_cell(diffs[name].difference, name, signed=True) for name in ENDPOINT_NAMES]
        row += [_p_value(candidate, baseline, name, seed) for name in SEED_TEST_ENDPOINTS]
        row.append(_verdict_cell(verdict))
        rows.append(row)
    if not rows:
        return []
    return [
        f"Paired differences (method − `{reference}`, on shared scenario instances):",
        "",
        *_table(header, rows, numeric_from=1),
    ]


def _bars(
    summary: pd.DataFrame,
    conditions: list[str],
    methods: list[str],
    name: str,
    path: Path,
    title: str,
) -> Path:
    figure = Figure(figsize=(max(6.0, 1.6 * len(conditions) + 2.0), 4.2))
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    width = 0.8 / max(len(methods), 1)
    positions = np.arange(len(conditions))
    for i, method in enumerate(methods):
        mine = summary[(summary["method"] == method) & (summary["endpoint"] == name)]
        mine = mine.set_index(_CONDITION).reindex(conditions)
        estimate = mine["estimate"].to_numpy(dtype=float)
        low, high = mine["low"].to_numpy(dtype=float), mine["high"].to_numpy(dtype=float)
        whiskers = np.nan_to_num(np.vstack([estimate - low, high - estimate]), nan=0.0)
        axes.bar(
            positions + (i - (len(methods) - 1) / 2) * width,
            np.nan_to_num(estimate, nan=0.0),
            width,
            yerr=np.clip(whiskers, 0.0, None),
            capsize=3,
            label=method,
        )
    axes.set_xticks(positions, conditions, rotation=15 if len(conditions) > 3 else 0)
    axes.set_ylabel(_label(name))
    axes.set_title(title)
    axes.legend(fontsize="small")
    axes.grid(axis="y", alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120, metadata={"Software": None})
    return path


def _pareto(pooled: pd.DataFrame, methods: list[str], path: Path) -> Path:
    figure = Figure(figsize=(6.0, 4.5))
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    points = []
    for method in methods:
        mine = pooled[pooled["method"] == method].set_index("endpoint")
        x, y = mine.loc["travel_time_s"], mine.loc["energy_kwh_per_km"]
        if not (math.isfinite(x.estimate) and math.isfinite(y.estimate)):
            continue
        xerr = np.nan_to_num([[x.estimate - x.low], [x.high - x.estimate]], nan=0.0)
        yerr = np.nan_to_num([[y.estimate - y.low], [y.high - y.estimate]], nan=0.0)
        axes.errorbar(
            x.estimate, y.estimate, xerr=xerr, yerr=yerr, fmt="o", capsize=3, label=method
        )
        axes.annotate(method, (x.estimate, y.estimate), textcoords="offset points", xytext=(5, 5))
        points.append((x.estimate, y.estimate))
    # Pareto frontier (both lower is better): points no other point beats on both axes.
    frontier = sorted(
        p for p in points if not any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in points)
    )
    if len(frontier) > 1:
        xs, ys = zip(*frontier, strict=True)
        axes.plot(xs, ys, "--", color="grey", linewidth=1, label="Pareto frontier")
    axes.set_xlabel(_label("travel_time_s"))
    axes.set_ylabel(_label("energy_kwh_per_km"))
    axes.set_title("(c) travel time vs energy, all families")
    if points:
        axes.legend(fontsize="small")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120, metadata={"Software": None})
    return path


def write_report(
    source: str | os.PathLike[str] | pd.DataFrame,
    out_dir: str | os.PathLike[str],
    *,
    reference: str | None = DEFAULT_REFERENCE,
    n_resamples: int = DEFAULT_RESAMPLES,
    level: float = DEFAULT_LEVEL,
    seed: int = 0,
) -> Report:
    """Write ``report.md`` and the Figure 3 PNGs for a set of results.

    Args:
        source: Results directory, ``.parquet``/``.csv`` export, or results frame.
        out_dir: Output folder (created).
        reference: Method the others are compared with; absent or None: no comparisons.
        n_resamples: Bootstrap resamples of every interval.
        level: Confidence level.
        seed: Seed of every bootstrap and permutation test (same results, same report).

    Returns:
        The written files and the superiority verdicts.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    frame = as_frame(load_results(source))
    if frame.empty:
        raise ValueError("no results to report")
    frame = _with_conditions(frame)
    frame["method"] = frame["method"].astype(str)
    methods = _ordered_methods(frame, reference)
    conditions = sorted(frame[_CONDITION].unique())
    has_reference = reference is not None and reference in methods
    options = {"n_resamples": n_resamples, "level": level, "seed": seed}
    by_condition = summarize(frame, by=(_CONDITION, "method"), **options)
    pooled = summarize(frame, by="method", **options)
    cluster = [c for c in SCENARIO_CLUSTER if c in frame]
    pooled_cluster = summarize(
        frame, by="method", endpoints=["completion_rate"], cluster=cluster, **options
    )
    verdicts: dict[tuple[str, str], SuperiorityVerdict] = {}

    lines = _preamble(frame, methods, reference, has_reference, n_resamples, level, seed)
    for condition in [*conditions, "all"]:
        pooled_view = condition == "all"
        part = frame if pooled_view else frame[frame[_CONDITION] == condition]
        summary = pooled if pooled_view else by_condition[by_condition[_CONDITION] == condition]
        present = [m for m in methods if (part["method"] == m).any()]
        lines += [f"## {'All families, pooled' if pooled_view else condition}", ""]
        lines += _endpoint_table(part, summary, present, pooled_cluster if pooled_view else None)
        lines.append("")
        if has_reference and reference in present:
            table = _comparison_table(
                part, present, reference, condition, verdicts, n_resamples, level, seed
            )
            if table:
                lines += [*table, ""]

    report_path = atomic_write(
        out / REPORT_FILE, lambda tmp: tmp.write_text("\n".join(lines).rstrip() + "\n")
    )
    figures = _figures(by_condition, pooled, conditions, methods, out)
    return Report(report_path, figures, verdicts)


def _preamble(
    frame: pd.DataFrame,
    methods: list[str],
    reference: str | None,
    has_reference: bool,
    n_resamples: int,
    level: float,
    seed: int,
) -> list[str]:
    """The report's head: counts, how every interval and endpoint is made, the figures."""
    pct = f"{round(100 * level)}%"
    lines = [
        "# Evaluation report",
        "",
        f"{len(frame)} episodes; methods: {', '.join(f'`{m}`' for m in methods)}; "
        f"families: {', '.join(sorted(frame['family'].astype(str).unique()))}.",
        "",
        f"Every value is followed by its {pct} percentile-bootstrap interval ({n_resamples:,} "
        f"resamples, seed {seed}; episodes resampled with numerator and denominator together). "
        "Endpoints are ratios of sums over episodes: completion = share completed without a "
        "critical violation; events per 1,000 km = sum of events / sum of km; travel time = "
        "mean over completed episodes; energy = sum of kWh / sum of km; jerk = mean of the "
        "episodes' 95th percentiles; min TTC = mean of the finite episode minima; errors = "
        "episodes ended by a SUMO error (counted as not completed).",
        "",
    ]
    lines += _provenance(frame, methods)
    if has_reference:
        lines += [
            f"Comparisons: method − `{reference}` paired on shared scenario instances "
            f"({', '.join(c for c in PAIR_KEY if c in frame)}), {pct} paired-bootstrap "
            "intervals; seed-wise p: two-sided permutation test on per-training-seed "
            "summaries (exact when there are few seeds). Operationally superior: the "
            "completion gain is significant and no safety endpoint "
            f"({', '.join(_label(n) for n in SAFETY_ENDPOINTS)}) is significantly worse.",
            "",
        ]
    else:
        lines += [f"No reference method `{reference}` in the results: no comparisons.", ""]
    names = {"completion": "(a) completion", "collisions": "(b) collisions", "pareto": "(c)"}
    lines += [f"![{names[k]}]({v})" for k, v in FIGURES.items()] + [""]
    return lines


def _provenance(frame: pd.DataFrame, methods: list[str]) -> list[str]:
    """One line on how each method acts and learnt.

    From the rows' ``action`` and ``demonstrations`` columns (written for checkpoints);
    nothing when the rows have neither.
    """
    if "action" not in frame and "demonstrations" not in frame:
        return []
    parts = []
    for method in methods:
        rows = frame[frame["method"] == method]
        actions = sorted(rows["action"].dropna().astype(str).unique()) if "action" in rows else []
        if not actions:
            parts.append(f"`{method}`: a reference driver")
            continue
        taught = rows["demonstrations"].dropna() if "demonstrations" in rows else pd.Series()
        if taught.empty:
            teacher = "demonstrations not recorded"
        elif taught.astype(bool).all():
            teacher = "expert demonstrations"
        else:
            teacher = "no demonstrations"
        parts.append(f"`{method}`: {'/'.join(actions)} actions, {teacher}")
    return ["How each method acts and learnt: " + "; ".join(parts) + ".", ""]


def _figures(by_condition, pooled, conditions, methods, out: Path) -> dict[str, Path]:
    """The Figure 3 analogues: completion and collisions by scenario, travel time vs energy."""
    return {
        "completion": _bars(
            by_condition,
            conditions,
            methods,
            "completion_rate",
            out / FIGURES["completion"],
            "(a) route completion by scenario",
        ),
        "collisions": _bars(
            by_condition,
            conditions,
            methods,
            "collisions_per_1000km",
            out / FIGURES["collisions"],
            "(b) collisions per 1,000 km by scenario",
        ),
        "pareto": _pareto(pooled, methods, out / FIGURES["pareto"]),
    }


def report_results(results_dir: str | os.PathLike[str], reference: str | None = None) -> Path:
    """(Re)write the report of a results directory from its stored rows only.

    Args:
        results_dir: A results directory (its ``episodes.jsonl`` store).
        reference: Method the others are compared with (default: csac, sac or expert,
            the first one present).

    Returns:
        The report's markdown file.

    Raises:
        ValueError: The store holds no episodes.
    """
    results_dir = Path(results_dir)
    with ResultsStore(results_dir, readonly=True) as store:
        frame = store.to_frame()
    if frame.empty:
        raise ValueError(f"{results_dir}: no stored episodes to report")
    methods = set(frame["method"].astype(str))
    if reference is None:
        reference = next((m for m in ("csac", "sac", "expert") if m in methods), None)
    return write_report(frame, results_dir, reference=reference).markdown
