"""Does a context checkpoint identify the context? ``arcrl probe --checkpoint PATH``.

Issue 24's test of the context estimator (ARCRL and the latent-context baseline), on
held-out (``eval``) town episodes of ``nominal-urban``:

* **Conditions.** Each shift (weather, behaviour, sensor) at full intensity, and nominal
  driving, each either from the start of the drive (``start``) or switched on unannounced
  at control step 400 (``mid``; the nominal "onset" is the same step). Every probe episode
  is cut 12 s after its onset.
* **Probes** (the report: :mod:`arcrl_sumo.analysis.probes`). Per condition and timing, a
  class-balanced linear probe from the posterior mean to "this condition vs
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
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from arcrl_sumo.agents.experts import EXPERTS
from arcrl_sumo.contract.control import CONTROL_PERIOD_S
from arcrl_sumo.contract.observation import SCALAR_HEAD, SCALAR_TAIL
from arcrl_sumo.experiment.pool import run_tasks

FAMILY = "nominal-urban"
SHIFTS = ("weather", "behaviour", "sensor")
CONDITIONS = ("nominal", *SHIFTS)
TIMINGS = ("start", "mid")
MID_STEP = 400
"""Control step of the mid-episode onset (the shifts' own ``at_step``, 20 s at 20 Hz)."""
HORIZON_S = 12.0
"""Seconds each probe episode runs after its onset."""
STEPS_PER_S = round(1.0 / CONTROL_PERIOD_S)
"""Control steps per second (20)."""
RAW_WINDOW = 25
"""Decisions the observation baseline averages (the estimator's 2.5 s window at 10 Hz)."""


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
    from arcrl_sumo.experiment.curriculum import Stage
    from arcrl_sumo.scenarios.config import Uniform
    from arcrl_sumo.scenarios.sampler import load_family
    from arcrl_sumo.scenarios.shifts import apply_shift

    if timing not in TIMINGS:
        raise ValueError(f"probe timing must be one of {TIMINGS}, got {timing!r}")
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
    """Every probe episode: ``episodes`` per (condition, timing), and friction episodes.

    Twice as many friction episodes: their probe keeps only the ones below 0.6 and from 0.8
    up (about two thirds).
    """
    tasks = [
        ProbeTask(str(checkpoint), condition, timing, seed + k)
        for timing in TIMINGS
        for condition in CONDITIONS
        for k in range(episodes)
    ]
    tasks += [
        ProbeTask(str(checkpoint), "friction", "start", seed + k) for k in range(2 * episodes)
    ]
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

        limit = task.onset_step + round(HORIZON_S * STEPS_PER_S)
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
            "t_s": [(r[0] - task.onset_step) / STEPS_PER_S for r in rows],
            "experts": list(EXPERTS) if rows and len(rows[0][3]) == len(EXPERTS) else None,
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


def collect(tasks: Sequence[ProbeTask], workers: int = 2, progress: bool = True) -> list[dict]:
    """The traces of ``tasks``, in task order, from ``workers`` processes."""
    return run_tasks(ProbeWorker, tasks, workers, "probe episodes", progress)
