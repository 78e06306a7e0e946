"""Linear probes of a learnt representation, and the report of ``arcrl probe``.

What ``arcrl probe`` asks of the context estimator (issue 24, "the context estimator
identifies the context"): can a linear read-out of the posterior mean tell a condition
from nominal driving? The probe is L2-regularised logistic regression on standardised
features, fitted by Newton's method (the problem is convex, so the fit is the unique
optimum and deterministic), with the two classes weighted equally; it is scored by
balanced accuracy (the mean of the two classes' recalls: 0.5 for a read-out that knows
nothing, whatever the class shares).

:func:`report` turns the traces of :mod:`arcrl_sumo.experiment.probe` (one per probe
episode: the decisions' times after the condition's onset, posterior means, u, gates,
detector firings and the observation baseline's features) into the probe report.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LinearProbe:
    """A fitted logistic read-out: p(y = 1 | x) = sigmoid(w . (x - mean) / std + b)."""

    weights: np.ndarray
    bias: float
    mean: np.ndarray
    std: np.ndarray

    def decision(self, x: np.ndarray) -> np.ndarray:
        """The logit of each row of ``x`` (N, D)."""
        z = (np.asarray(x, dtype=np.float64) - self.mean) / self.std
        return z @ self.weights + self.bias

    def predict(self, x: np.ndarray) -> np.ndarray:
        """0/1 labels of the rows of ``x``."""
        return (self.decision(x) > 0.0).astype(np.int64)


def fit_probe(x: np.ndarray, y: np.ndarray, l2: float = 1e-2, iterations: int = 50) -> LinearProbe:
    """Fit a class-balanced L2 logistic regression to features ``x`` (N, D), labels ``y``.

    Raises:
        ValueError: for mismatched shapes or labels that are not both 0 and 1.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if x.ndim != 2 or len(x) != len(y):
        raise ValueError(f"fit_probe: features (N, D) and N labels, got {x.shape}, {y.shape}")
    if set(np.unique(y).tolist()) != {0.0, 1.0}:
        raise ValueError("fit_probe: needs examples of both classes (labels 0 and 1)")
    mean, std = x.mean(axis=0), x.std(axis=0)
    std = np.where(std > 1e-12, std, 1.0)
    z = np.hstack([(x - mean) / std, np.ones((len(x), 1))])
    positives = y.sum()
    weight = np.where(y > 0, 0.5 / positives, 0.5 / (len(y) - positives))
    theta = np.zeros(z.shape[1])
    ridge = np.full(z.shape[1], l2)
    ridge[-1] = 0.0  # the bias is not shrunk
    for _ in range(iterations):
        p = 1.0 / (1.0 + np.exp(-np.clip(z @ theta, -30.0, 30.0)))
        gradient = z.T @ (weight * (p - y)) + ridge * theta
        hessian = (z * (weight * p * (1.0 - p))[:, None]).T @ z + np.diag(ridge + 1e-10)
        step = np.linalg.solve(hessian, gradient)
        theta -= step
        if np.max(np.abs(step)) < 1e-10:
            break
    return LinearProbe(theta[:-1], float(theta[-1]), mean, std)


def balanced_accuracy(y: np.ndarray, predicted: np.ndarray) -> float:
    """Mean recall of classes 0 and 1 (NaN when either is absent from ``y``)."""
    y, predicted = np.asarray(y), np.asarray(predicted)
    recalls = []
    for label in (0, 1):
        members = y == label
        if not members.any():
            return float("nan")
        recalls.append(float((predicted[members] == label).mean()))
    return float(np.mean(recalls))


# -- the context probes of ``arcrl probe`` (traces from arcrl_sumo.experiment.probe) -----

SHIFTS = ("weather", "behaviour", "sensor")
CONDITIONS = ("nominal", *SHIFTS)
TIMINGS = ("start", "mid")
FIT_WINDOW_S = (0.0, 10.0)
"""Seconds after the onset whose decisions the probes are fitted on."""
BINS_S = ((0.0, 1.0), (1.0, 2.5), (2.5, 5.0), (5.0, 10.0))
TARGET_BIN = {"start": (2.5, 5.0), "mid": (5.0, 10.0)}
"""The bin whose accuracy the issue's bar applies to, per timing."""
TARGET_ACCURACY = 0.8
GATE_WINDOW_S = (2.5, 12.0)
"""Seconds after the onset the gates and the friction probe read (to the episode's cut)."""
FRICTION_LOW, FRICTION_HIGH = 0.6, 0.8


def _samples(
    trace: Mapping, window: tuple[float, float], key: str = "mean"
) -> tuple[np.ndarray, np.ndarray]:
    """(time after onset [s], features) of a trace's decisions inside ``window``.

    ``key``: ``mean`` (the posterior mean) or ``observed`` (the observation baseline).
    """
    t = np.asarray(trace["t_s"], dtype=np.float64)
    mean = np.asarray(trace[key], dtype=np.float64).reshape(len(t), -1)
    keep = (t >= window[0]) & (t < window[1])
    return t[keep], mean[keep]


def _stack(traces: Sequence[Mapping], label: int, window, key: str) -> tuple[np.ndarray, ...]:
    times, features, labels = [], [], []
    for trace in traces:
        t, x = _samples(trace, window, key)
        times.append(t)
        features.append(x)
        labels.append(np.full(len(t), label))
    if not times:
        return np.zeros(0), np.zeros((0, 0)), np.zeros(0, dtype=np.int64)
    return np.concatenate(times), np.concatenate(features), np.concatenate(labels)


def _probe(
    positive: Sequence[Mapping], negative: Sequence[Mapping], bins, key: str = "mean"
) -> dict:
    """Fit on the even episodes' decisions, score the odd episodes' per bin.

    ``key``: the features, ``mean`` (the posterior mean) or ``observed`` (the baseline).
    """

    def split(traces, parity):
        return [t for t in traces if t["index"] % 2 == parity]

    def stacked(window, parity):
        parts = [_stack(split(positive, parity), 1, window, key),
                 _stack(split(negative, parity), 0, window, key)]  # fmt: skip
        xs = [p[1] for p in parts if len(p[0])]
        y = np.concatenate([p[2] for p in parts])
        return (np.concatenate(xs) if xs else np.zeros((0, 0))), y

    x, y = stacked(FIT_WINDOW_S, 0)
    if len(np.unique(y)) < 2:
        return {"fitted": False, "bins": {}}
    probe = fit_probe(x, y)
    scores = {}
    for window in bins:
        xs, ys = stacked(window, 1)
        accuracy = balanced_accuracy(ys, probe.predict(xs)) if len(ys) else float("nan")
        scores[f"{window[0]:g}-{window[1]:g}s"] = {
            "balanced_accuracy": None if np.isnan(accuracy) else accuracy,
            "decisions": len(ys),
        }
    return {"fitted": True, "bins": scores, "fit_decisions": len(y)}


def report(traces: Sequence[Mapping]) -> dict:
    """The probe report of a set of traces (see the module docstring): plain data."""
    by = {}
    for trace in traces:
        by.setdefault((trace["condition"], trace["timing"]), []).append(trace)
    probes = {}
    for timing in TIMINGS:
        target = TARGET_BIN[timing]
        name = f"{target[0]:g}-{target[1]:g}s"
        for condition in SHIFTS:
            pair = by.get((condition, timing), []), by.get(("nominal", timing), [])
            result = _probe(*pair, BINS_S)
            accuracy = result["bins"].get(name, {}).get("balanced_accuracy")
            result |= {
                "target_bin": name,
                "target_accuracy": accuracy,
                "meets_target": accuracy is not None and accuracy >= TARGET_ACCURACY,
            }
            # The same probe on the observation itself (the scalars' 2.5 s means): how
            # visible the condition is to any estimator of this window.
            observed = _probe(*pair, BINS_S, key="observed") if _has(pair, "observed") else None
            if observed is not None:
                observed["target_accuracy"] = (
                    observed["bins"].get(name, {}).get("balanced_accuracy")
                )
            result["observation_baseline"] = observed
            probes[f"{condition}/{timing}"] = result
    return {
        "episodes": len(traces),
        "outcomes": _outcomes(traces),
        "probes": probes,
        "friction": _friction(by.get(("friction", "start"), [])),
        "uncertainty": _uncertainty(by),
        "gates": _gates(by),
        "detector": _detector(by),
    }


def _text(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f}"


def _has(pair, key: str) -> bool:
    return all(key in trace for traces in pair for trace in traces)


def _outcomes(traces) -> dict[str, int]:
    out: dict[str, int] = {}
    for trace in traces:
        out[trace["outcome"]] = out.get(trace["outcome"], 0) + 1
    return out


def _friction(traces: Sequence[Mapping]) -> dict:
    low = [t for t in traces if t["friction"] is not None and t["friction"] < FRICTION_LOW]
    high = [t for t in traces if t["friction"] is not None and t["friction"] >= FRICTION_HIGH]

    def accuracy(key: str) -> float | None:
        if not _has((low, high), key):
            return None
        result = _probe(low, high, (GATE_WINDOW_S,), key)
        return next(iter(result["bins"].values()), {}).get("balanced_accuracy")

    return {
        "low_episodes": len(low),
        "high_episodes": len(high),
        "window": f"{GATE_WINDOW_S[0]:g}-{GATE_WINDOW_S[1]:g}s",
        "balanced_accuracy": accuracy("mean"),
        "observation_baseline": accuracy("observed"),
    }


def _window_mean(trace: Mapping, key: str, window) -> np.ndarray | None:
    """The mean of a trace's ``key`` over its decisions inside ``window`` (None: none)."""
    t, values = _samples(trace, window, key)
    return values.mean(axis=0) if len(t) else None


def _uncertainty(by) -> dict:
    out = {}
    for condition in CONDITIONS:
        early, late = [], []
        for trace in by.get((condition, "mid"), []):
            a, b = _window_mean(trace, "u", (0.0, 1.0)), _window_mean(trace, "u", (10.0, 11.0))
            if a is not None and b is not None:
                early.append(float(a[0]))
                late.append(float(b[0]))
        out[condition] = {
            "u_0_1s": float(np.mean(early)) if early else None,
            "u_10_11s": float(np.mean(late)) if late else None,
            "episodes": len(early),
            "higher_early": int(sum(a > b for a, b in zip(early, late, strict=True))),
        }
    return out


def _gates(by) -> dict:
    """Mean gates per condition (2.5-12 s after the onset), and the specialisation.

    Per named expert: the difference of its gate between its condition's episodes and
    nominal ones (95 % bootstrap CI over episodes).
    """
    per_episode: dict[str, list[np.ndarray]] = {}
    for condition in (*CONDITIONS, "friction"):
        for timing in TIMINGS:
            for trace in by.get((condition, timing), []):
                m = _window_mean(trace, "gates", GATE_WINDOW_S)
                if m is not None and len(m):
                    per_episode.setdefault(condition, []).append(m)
    out: dict = {c: [float(v) for v in np.mean(m, axis=0)] for c, m in per_episode.items()}
    names = next((t["experts"] for ts in by.values() for t in ts if t.get("experts")), None)
    specialisation = {}
    nominal = per_episode.get("nominal")
    if nominal is not None and names is not None:
        for condition, expert in SPECIALISTS.items():
            if condition not in per_episode:
                continue
            k = list(names).index(expert)
            shown = np.array([m[k] for m in per_episode[condition]])
            base = np.array([m[k] for m in nominal])
            low, high = _bootstrap_difference(shown, base)
            specialisation[condition] = {
                "expert": expert,
                "difference": float(shown.mean() - base.mean()),
                "ci95": [low, high],
                "higher": bool(low > 0.0),
            }
    return {"experts": names, "mean": out, "specialisation": specialisation}


SPECIALISTS = {"weather": "low_friction", "sensor": "degraded_perception",
               "behaviour": "dense_interaction"}  # fmt: skip
"""The expert whose gate should rise under each condition (the issue's table)."""


def _bootstrap_difference(a: np.ndarray, b: np.ndarray, resamples: int = 4000) -> tuple:
    """95 % percentile bootstrap CI of mean(a) - mean(b), episodes resampled (seeded)."""
    rng = np.random.default_rng(0)
    draws = (rng.choice(a, (resamples, len(a))).mean(axis=1)
             - rng.choice(b, (resamples, len(b))).mean(axis=1))  # fmt: skip
    return float(np.percentile(draws, 2.5)), float(np.percentile(draws, 97.5))


def _detector(by) -> dict:
    out = {}
    for condition in CONDITIONS:
        before = after = 0
        traces = by.get((condition, "mid"), [])
        for trace in traces:
            before += int((_samples(trace, (-10.0, 0.0), "fired")[1] > 0).sum())
            after += int((_samples(trace, (0.0, 10.0), "fired")[1] > 0).sum())
        out[condition] = {"episodes": len(traces), "before_10s": before, "after_10s": after}
    return out


def format_report(result: Mapping) -> str:
    """The report as text tables."""
    lines = [f"{result['episodes']} probe episodes; outcomes {result['outcomes']}", ""]
    header = f"{'probe':<20}" + "".join(f"{b[0]:g}-{b[1]:g}s".rjust(10) for b in BINS_S)
    lines += ["balanced accuracy (held-out episodes) by time after the onset", header]

    def cells(probe) -> str:
        out = []
        for window in BINS_S:
            value = probe["bins"].get(f"{window[0]:g}-{window[1]:g}s", {}).get("balanced_accuracy")
            out.append(("-" if value is None else f"{value:.2f}").rjust(10))
        return "".join(out)

    for name, probe in result["probes"].items():
        verdict = "meets" if probe["meets_target"] else "below"
        lines.append(f"{name:<20}{cells(probe)}   {verdict} {TARGET_ACCURACY:g} in "
                     f"{probe['target_bin']}")  # fmt: skip
        if probe.get("observation_baseline"):
            lines.append(f"{'  observation':<20}{cells(probe['observation_baseline'])}")
    f = result["friction"]
    accuracy = "-" if f["balanced_accuracy"] is None else f"{f['balanced_accuracy']:.2f}"
    lines += ["", f"friction < {FRICTION_LOW} vs >= {FRICTION_HIGH} (no rain), {f['window']}: "
              f"{accuracy} ({f['low_episodes']} low, {f['high_episodes']} high episodes; "
              f"observation baseline {_text(f['observation_baseline'])})"]  # fmt: skip
    lines += [
        "",
        "uncertainty u after a mid-episode onset: 0-1 s vs 10-11 s (episodes higher early)",
    ]
    for condition, u in result["uncertainty"].items():
        if u["episodes"]:
            lines.append(f"  {condition:<10} {u['u_0_1s']:.4f} vs {u['u_10_11s']:.4f} "
                         f"({u['higher_early']}/{u['episodes']})")  # fmt: skip
    gates = result["gates"]["mean"]
    if gates:
        width = max(len(g) for g in gates.values())
        names = result["gates"].get("experts") or [str(k) for k in range(width)]
        lines += ["", "mean gate occupancy 2.5-12 s after the onset",
                  f"{'condition':<12}" + "".join(n.rjust(21) for n in names)]  # fmt: skip
        for condition, values in gates.items():
            lines.append(f"{condition:<12}" + "".join(f"{g:21.3f}" for g in values))
        for condition, d in result["gates"]["specialisation"].items():
            lines.append(f"  {d['expert']} gate, {condition} - nominal: {d['difference']:+.3f} "
                         f"(95% CI {d['ci95'][0]:+.3f} to {d['ci95'][1]:+.3f})")  # fmt: skip
    lines += ["", "change-detector firings, 10 s before vs 10 s after a mid-episode onset"]
    for condition, d in result["detector"].items():
        if d["episodes"]:
            lines.append(f"  {condition:<10} {d['before_10s']} vs {d['after_10s']} "
                         f"({d['episodes']} episodes)")  # fmt: skip
    return "\n".join(lines)
