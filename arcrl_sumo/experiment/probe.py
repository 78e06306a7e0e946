"""Does a context checkpoint identify the context? ``arcrl probe --checkpoint PATH``.

Issue 24's test of the context estimator (ARCRL and the latent-context baseline), on
held-out (``eval``) town episodes of ``nominal-urban``:

* **Conditions.** Each shift (weather, behaviour, sensor) at full intensity, and nominal
  driving, each either from the start of the drive (``start``) or switched on unannounced
  at control step 400 (``mid``; the nominal "onset" is the same step). Every probe episode
  is cut 12 s after its onset.
* **Probes.** Per condition and timing, a class-balanced linear probe
  (:mod:`arcrl_sumo.analysis.probes`) from the posterior mean to "this condition vs
  nominal", fitted on the decisions of the even-numbered episodes between 0 and 10 s
  after the onset and scored on the odd-numbered (held-out) ones, per time bin after the
  onset. The issue's bar: balanced accuracy >= 0.8 by 5 s after the start (the 2.5-5 s
  bin) and by 10 s after a mid-episode shift (the 5-10 s bin).
* **Friction.** Dry-weather episodes (no rain, the family's visibility) with friction drawn
  from 0.38-1.0: the probe of friction < 0.6 against >= 0.8, reported without a target
  (friction shows only near the tyres' limit).
* **Uncertainty.** Mean u in the first second after a mid-episode shift against 10-11 s
  after it.
* **Gates** (ARCRL): mean gate occupancy of each expert per condition, 2.5-12 s after the
  onset; and the change detector's firings in the 10 s after a mid-episode onset against
  the 10 s before it.

Episodes run in worker processes (one SUMO each) and are deterministic by seed: the same
checkpoint, ``--episodes`` and ``--seed`` give the same report.
"""

from __future__ import annotations

import dataclasses
import multiprocessing as mp
import sys
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from arcrl_sumo.agents.experts import EXPERTS
from arcrl_sumo.analysis.probes import balanced_accuracy, fit_probe
from arcrl_sumo.contract.observation import SCALAR_HEAD, SCALAR_TAIL

FAMILY = "nominal-urban"
SHIFTS = ("weather", "behaviour", "sensor")
CONDITIONS = ("nominal", *SHIFTS)
TIMINGS = ("start", "mid")
MID_STEP = 400
"""Control step of the mid-episode onset (the shifts' own ``at_step``, 20 s at 20 Hz)."""
HORIZON_S = 12.0
"""Seconds each probe episode runs after its onset."""
FIT_WINDOW_S = (0.0, 10.0)
BINS_S = ((0.0, 1.0), (1.0, 2.5), (2.5, 5.0), (5.0, 10.0))
TARGET_BIN = {"start": (2.5, 5.0), "mid": (5.0, 10.0)}
"""The bin whose accuracy the issue's bar applies to, per timing."""
TARGET_ACCURACY = 0.8
GATE_WINDOW_S = (2.5, HORIZON_S)
RAW_WINDOW = 25
"""Decisions the observation baseline averages (the estimator's 2.5 s window at 10 Hz)."""
FRICTION_LOW, FRICTION_HIGH = 0.6, 0.8
STEPS_PER_S = 20


@dataclass(frozen=True)
class ProbeTask:
    """One probe episode: condition (a CONDITIONS entry or ``friction``), timing, index."""

    checkpoint: str
    condition: str
    timing: str
    index: int

    @property
    def onset_step(self) -> int:
        """Control step at which the condition starts."""
        return MID_STEP if self.timing == "mid" else 0


def probe_family(condition: str, timing: str):
    """The town family of one probe condition (see the module docstring).

    Raises:
        ValueError: for an unknown condition or timing.
    """
    from arcrl_sumo.scenarios.config import Uniform
    from arcrl_sumo.scenarios.sampler import load_family
    from arcrl_sumo.scenarios.shifts import apply_shift

    if timing not in TIMINGS:
        raise ValueError(f"probe timing must be one of {TIMINGS}, got {timing!r}")
    from arcrl_sumo.experiment.curriculum import Stage

    family = Stage(name="towns", categories=("towns",)).family(load_family(FAMILY))
    if condition == "friction":
        weather = dataclasses.replace(
            family.weather, friction=Uniform(0.38, 1.0), rain_intensity=Uniform(0.0, 0.0)
        )
        return dataclasses.replace(family, weather=weather)
    if condition == "nominal":
        return family
    if condition not in SHIFTS:
        raise ValueError(f"probe condition must be one of {(*CONDITIONS, 'friction')}")
    shifted = apply_shift(family, condition, 1.0)
    at_step = MID_STEP if timing == "mid" else None
    return dataclasses.replace(shifted, shift=dataclasses.replace(shifted.shift, at_step=at_step))


def check_checkpoint(checkpoint: str | Path) -> str:
    """The method of a checkpoint that has a context estimator.

    Raises:
        ValueError: naming the file, when it is not a training checkpoint or its method
            has no context (only ``arcrl`` and ``latent`` do).
    """
    from arcrl_sumo.agents.arcrl import ARCRL
    from arcrl_sumo.control.policy import load_agent

    agent = load_agent(checkpoint)
    if not isinstance(agent, ARCRL):
        raise ValueError(
            f"{checkpoint}: a {agent.kind} checkpoint has no context estimator to probe "
            "(probe an arcrl or latent checkpoint)"
        )
    return agent.kind


def plan(checkpoint: str | Path, episodes: int, seed: int = 0) -> list[ProbeTask]:
    """Every probe episode: ``episodes`` per (condition, timing), plus friction episodes."""
    tasks = [
        ProbeTask(str(checkpoint), condition, timing, seed + k)
        for timing in TIMINGS
        for condition in CONDITIONS
        for k in range(episodes)
    ]
    tasks += [ProbeTask(str(checkpoint), "friction", "start", seed + k) for k in range(episodes)]
    return tasks


class ProbeWorker:
    """Runs probe episodes in one process (one SUMO), recording the context per decision."""

    def __init__(self) -> None:
        """The environment (SUMO starts at the first episode) and no controller yet."""
        from arcrl_sumo.env import DriveEnv

        self._source = None
        self._sources: dict[tuple, object] = {}
        self._controllers: dict[str, object] = {}
        self.env = DriveEnv(episode_source=lambda split, index: self._source(split, index),
                            split="eval")  # fmt: skip

    def run(self, task: ProbeTask) -> dict:
        """One episode's trace: the decisions' times, posterior means, u, gates, firings."""
        from arcrl_sumo.control.base import make
        from arcrl_sumo.env.episode import episode_source
        from arcrl_sumo.experiment.episode import run_episode

        key = (task.condition, task.timing)
        if key not in self._sources:
            self._sources[key] = episode_source(probe_family(*key))
        self._source = self._sources[key]
        if task.checkpoint not in self._controllers:
            self._controllers[task.checkpoint] = make("policy", checkpoint=task.checkpoint)
        controller = self._controllers[task.checkpoint]
        hold = max(1, controller.interface.hold_steps)
        rows: list[tuple] = []
        count = [0]

        def on_step(record) -> None:
            step = count[0]
            count[0] += 1
            if step % hold:
                return
            d = controller.policy.diagnostics()
            mean = [v for k, v in sorted(_numbered(d, "context_"))]
            gates = [v for k, v in sorted(_numbered(d, "gate_"))]
            scalars = np.concatenate([record.observation[SCALAR_HEAD],
                                      record.observation[SCALAR_TAIL]])  # fmt: skip
            rows.append((step, mean, d.get("context_u", float("nan")), gates,
                         d.get("detector_fired", 0.0), scalars))  # fmt: skip

        limit = task.onset_step + int(HORIZON_S * STEPS_PER_S)
        result = run_episode(self.env, controller, task.index, on_step, limit)
        spec = getattr(self.env.episode, "spec", None)
        scalars = np.asarray([r[5] for r in rows], dtype=np.float64).reshape(len(rows), -1)
        return {
            "condition": task.condition,
            "timing": task.timing,
            "index": task.index,
            "network": result.metrics.network,
            "outcome": result.metrics.outcome,
            "onset_step": task.onset_step,
            "friction": None if spec is None else float(spec.weather.friction),
            "step": [r[0] for r in rows],
            "mean": [r[1] for r in rows],
            "u": [r[2] for r in rows],
            "gates": [r[3] for r in rows],
            "fired": [r[4] for r in rows],
            "observed": _window_means(scalars, RAW_WINDOW).tolist(),
        }

    def close(self) -> None:
        """Stop SUMO."""
        self.env.close()


def _window_means(values: np.ndarray, window: int) -> np.ndarray:
    """Each row's mean over it and the ``window - 1`` rows before it (fewer at the start)."""
    if len(values) == 0:
        return values
    cumulative = np.cumsum(np.vstack([np.zeros((1, values.shape[1])), values]), axis=0)
    ends = np.arange(1, len(values) + 1)
    starts = np.maximum(ends - window, 0)
    return (cumulative[ends] - cumulative[starts]) / (ends - starts)[:, None]


def _numbered(diagnostics: Mapping[str, float], prefix: str) -> Iterator[tuple[int, float]]:
    """(k, value) of the keys ``<prefix><k>`` (``context_3``, ``gate_0``)."""
    for key, value in diagnostics.items():
        tail = key[len(prefix) :]
        if key.startswith(prefix) and tail.isdigit():
            yield int(tail), float(value)


_WORKER: ProbeWorker | None = None


def _init_worker() -> None:
    global _WORKER
    import torch

    torch.set_num_threads(1)
    _WORKER = ProbeWorker()


def _run(task: ProbeTask) -> dict:
    return _WORKER.run(task)


def collect(tasks: Sequence[ProbeTask], workers: int = 2, progress: bool = True) -> list[dict]:
    """The traces of ``tasks``, in task order, from ``workers`` processes."""
    from tqdm import tqdm

    context = mp.get_context("spawn")
    traces: list[dict] = []
    with context.Pool(max(1, workers), initializer=_init_worker) as pool:
        bar = tqdm(total=len(tasks), desc="probe episodes", unit="ep", file=sys.stderr,
                   disable=not progress)  # fmt: skip
        for trace in pool.imap(_run, tasks):
            traces.append(trace)
            bar.update(1)
        bar.close()
    return traces


# -- the report ---------------------------------------------------------------------------


def _samples(
    trace: Mapping, window: tuple[float, float], key: str = "mean"
) -> tuple[np.ndarray, np.ndarray]:
    """(time after onset [s], features) of a trace's decisions inside ``window``.

    ``key``: ``mean`` (the posterior mean) or ``observed`` (the observation baseline).
    """
    t = (np.asarray(trace["step"], dtype=np.float64) - trace["onset_step"]) / STEPS_PER_S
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
    t = (np.asarray(trace["step"], dtype=np.float64) - trace["onset_step"]) / STEPS_PER_S
    values = np.asarray(trace[key], dtype=np.float64).reshape(len(t), -1)
    keep = (t >= window[0]) & (t < window[1])
    return values[keep].mean(axis=0) if keep.any() else None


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
    specialisation = {}
    nominal = per_episode.get("nominal")
    if nominal is not None and len(nominal[0]) == len(EXPERTS):
        for condition, expert in SPECIALISTS.items():
            if condition not in per_episode:
                continue
            k = EXPERTS.index(expert)
            shown = np.array([m[k] for m in per_episode[condition]])
            base = np.array([m[k] for m in nominal])
            low, high = _bootstrap_difference(shown, base)
            specialisation[condition] = {
                "expert": expert,
                "difference": float(shown.mean() - base.mean()),
                "ci95": [low, high],
                "higher": bool(low > 0.0),
            }
    return {"mean": out, "specialisation": specialisation}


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
            t = (np.asarray(trace["step"]) - trace["onset_step"]) / STEPS_PER_S
            fired = np.asarray(trace["fired"]) > 0
            before += int((fired & (t >= -10.0) & (t < 0.0)).sum())
            after += int((fired & (t >= 0.0) & (t < 10.0)).sum())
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
        names = EXPERTS if width == len(EXPERTS) else [str(k) for k in range(width)]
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
