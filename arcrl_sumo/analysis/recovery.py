"""The recovery report: adaptation on against off after an unannounced shift.

Reads the traces of :mod:`arcrl_sumo.experiment.recovery` (one per episode and setting):

* **Curve.** Mean reward per second in 1 s bins after the shift, per setting.
* **Recovery time.** Per episode, its post-shift asymptote A is the mean reward per second
  over the last ``tail_s`` seconds of the horizon; the recovery time is the start of the
  first 1 s bin from the post-shift trough on whose mean reaches 0.95 A (an episode cut
  short, or with A <= 0, has none).
* **Paired differences** (on minus off, on the episodes where both have a value): the
  recovery time and the post-shift reward, with 95% percentile-bootstrap intervals.
* **Adaptation.** Candidates, commits and rejections by reason over the adapting episodes.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping, Sequence

import numpy as np

from arcrl_sumo.analysis.stats import bootstrap_ci

STEPS_PER_S = 20
"""Control steps per second of the traces."""


def bins(rewards: Sequence[float], steps_per_s: int = STEPS_PER_S) -> np.ndarray:
    """Reward per second in whole 1 s bins (a partial last bin is dropped)."""
    values = np.asarray(rewards, dtype=float)
    whole = len(values) // steps_per_s
    return values[: whole * steps_per_s].reshape(whole, steps_per_s).sum(axis=1)


def recovery_time(
    rewards: Sequence[float], horizon_s: float, tail_s: float = 5.0, share: float = 0.95
) -> float:
    """Seconds after the shift to the first 1 s bin at ``share`` of the asymptote (or nan).

    The asymptote is the mean per-second reward of the last ``tail_s`` seconds of a trace
    that covers the whole ``horizon_s``; the bins are searched from the post-shift trough
    (the lowest bin) on, so the speed carried into the shift does not count as recovered.
    """
    per_second = bins(rewards)
    if len(per_second) < int(horizon_s) or tail_s < 1:
        return math.nan
    asymptote = float(per_second[-int(tail_s) :].mean())
    if not asymptote > 0:
        return math.nan
    trough = int(np.argmin(per_second))
    reached = np.flatnonzero(per_second[trough:] >= share * asymptote)
    return float(trough + reached[0]) if len(reached) else math.nan


def report(traces: Sequence[Mapping], horizon_s: float, tail_s: float = 5.0) -> dict:
    """The report of the traces (see the module docstring)."""
    by = {(t["index"], bool(t["adapt"])): t for t in traces}
    settings = {"on": True, "off": False}
    out: dict = {"horizon_s": horizon_s, "tail_s": tail_s, "settings": {}}
    for name, adapt in settings.items():
        chosen = [t for (_, a), t in sorted(by.items()) if a is adapt]
        curves = [bins(t["rewards"]) for t in chosen]
        width = int(horizon_s)
        full = np.array([c[:width] for c in curves if len(c) >= width])
        times = [recovery_time(t["rewards"], horizon_s, tail_s) for t in chosen]
        out["settings"][name] = {
            "episodes": len(chosen),
            "curve": full.mean(axis=0).round(4).tolist() if len(full) else [],
            "recovery_s_mean": _nanmean(times),
            "recovered": int(np.isfinite(times).sum()) if times else 0,
            "violations": sum(t["violations"] > 0 for t in chosen),
            "outcomes": dict(Counter(t["outcome"] for t in chosen)),
            "reward_after_shift": _nanmean([sum(t["rewards"]) for t in chosen]),
        }
    pairs = [(by[(i, True)], by[(i, False)]) for i, a in sorted(by) if a and (i, False) in by]
    time_diff = [
        recovery_time(a["rewards"], horizon_s, tail_s) - recovery_time(b["rewards"], horizon_s,
                                                                          tail_s)
        for a, b in pairs
    ]  # fmt: skip
    time_diff = [d for d in time_diff if math.isfinite(d)]
    reward_diff = [sum(a["rewards"]) - sum(b["rewards"]) for a, b in pairs]
    out["paired"] = {
        "pairs": len(pairs),
        "recovery_s_on_minus_off": _interval(time_diff),
        "pairs_with_both_recovered": len(time_diff),
        "reward_on_minus_off": _interval(reward_diff),
        "identical_rewards": sum(a["rewards"] == b["rewards"] for a, b in pairs),
    }
    decisions = [d for t in traces if t["adapt"] for d in t["decisions"]]
    reasons = Counter(d["reason"].split(" (")[0] for d in decisions if d["verdict"] == "rejected")
    out["adaptation"] = {
        "candidates": len(decisions),
        "verdicts": dict(Counter(d["verdict"] for d in decisions)),
        "rejections_by_reason": dict(reasons.most_common()),
        "episodes_with_a_commit": sum(
            any(d["verdict"] == "committed" for d in t["decisions"]) for t in traces if t["adapt"]
        ),
        "triggers": sum(t["summary"].get("adapt_triggers", 0) for t in traces if t["adapt"]),
    }
    return out


def _nanmean(values: Sequence[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return float(np.mean(finite)) if finite else math.nan


def _interval(values: Sequence[float]) -> dict:
    if not values:
        return {"estimate": math.nan, "low": math.nan, "high": math.nan}
    ci = bootstrap_ci(np.asarray(values, dtype=float))
    return {"estimate": ci.estimate, "low": ci.low, "high": ci.high}


def format_report(result: Mapping) -> str:
    """The report as text."""
    lines = [f"recovery after the weather shift at step 400 ({result['horizon_s']:g} s after it)"]
    for name, s in result["settings"].items():
        lines.append(
            f"adaptation {name}: {s['episodes']} episodes, {s['violations']} with a violation, "
            f"recovered {s['recovered']} in {s['recovery_s_mean']:.2f} s on average, reward "
            f"after the shift {s['reward_after_shift']:.3f}; outcomes {s['outcomes']}"
        )
        lines.append("  reward per second: " + " ".join(f"{v:.3f}" for v in s["curve"]))
    p = result["paired"]
    t, r = p["recovery_s_on_minus_off"], p["reward_on_minus_off"]
    lines.append(
        f"paired ({p['pairs']} pairs, {p['identical_rewards']} identical): recovery time on - off "
        f"{t['estimate']:+.2f} s [{t['low']:+.2f}, {t['high']:+.2f}] over "
        f"{p['pairs_with_both_recovered']}; reward on - off {r['estimate']:+.3f} "
        f"[{r['low']:+.3f}, {r['high']:+.3f}]"
    )
    a = result["adaptation"]
    lines.append(
        f"adaptation: {a['triggers']} triggers, {a['candidates']} candidates {a['verdicts']}, "
        f"{a['episodes_with_a_commit']} episodes with a commit; rejections: "
        f"{a['rejections_by_reason']}"
    )
    return "\n".join(lines)
