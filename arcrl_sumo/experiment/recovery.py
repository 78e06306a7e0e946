"""Recovery after an unannounced shift: ``arcrl recovery --checkpoint PATH``.

Issue 25's comparison of the runtime controller with online adaptation on and off: the same
arcrl checkpoint (:class:`~arcrl_sumo.control.runtime.ARCRLController`, ``record`` budget
mode, so every episode is a function of its seed), the same held-out town episodes of
``nominal-urban`` with the full weather shift (rain, friction) switched on unannounced at
control step 400 (:func:`~arcrl_sumo.experiment.probe.probe_family`), each cut
``HORIZON_S`` after the shift. Every episode index runs once with adaptation on and once
off: the pairs share route, traffic and the shift's draw.

Each trace keeps the per-step reward after the shift and the adaptation's decisions; the
report (:mod:`arcrl_sumo.analysis.recovery`) gives the post-shift reward curve in 1 s bins
and the seconds each episode takes to reach 95% of its own post-shift asymptote. (A trip is
one episode: the controller starts every episode from the checkpoint's adapters, so the
recovery is counted in seconds of the trip, not in episodes.)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from arcrl_sumo.contract.control import CONTROL_PERIOD_S
from arcrl_sumo.experiment.pool import run_tasks
from arcrl_sumo.experiment.probe import MID_STEP

HORIZON_S = 20.0
"""Seconds each episode runs after the shift."""
STEPS_PER_S = round(1.0 / CONTROL_PERIOD_S)


@dataclass(frozen=True)
class RecoveryTask:
    """One episode: the checkpoint, adaptation on or off, the evaluation index."""

    checkpoint: str
    adapt: bool
    index: int


def plan(checkpoint: str | Path, episodes: int, seed: int = 0) -> list[RecoveryTask]:
    """Indices ``seed .. seed + episodes - 1``, each with adaptation on and off."""
    return [
        RecoveryTask(str(checkpoint), adapt, index)
        for index in range(seed, seed + episodes)
        for adapt in (True, False)
    ]


class RecoveryWorker:
    """Runs recovery episodes in one process (one SUMO), one controller per setting."""

    def __init__(self) -> None:
        """The environment (SUMO starts at the first episode)."""
        from arcrl_sumo.env import DriveEnv
        from arcrl_sumo.env.episode import episode_source
        from arcrl_sumo.experiment.probe import probe_family

        source = episode_source(probe_family("weather", "mid"))
        self.env = DriveEnv(episode_source=source, split="eval")
        self._controllers: dict[tuple, object] = {}

    def run(self, task: RecoveryTask) -> dict:
        """One episode's trace: rewards after the shift, outcome, adaptation decisions."""
        from arcrl_sumo.control.runtime import ARCRLController
        from arcrl_sumo.experiment.episode import run_episode

        key = (task.checkpoint, task.adapt)
        if key not in self._controllers:
            self._controllers[key] = ARCRLController(task.checkpoint, adapt=task.adapt)
        controller = self._controllers[key]
        rewards: list[float] = []
        step = [0]

        def on_step(record) -> None:
            if step[0] >= MID_STEP:
                rewards.append(float(record.reward))
            step[0] += 1

        limit = MID_STEP + round(HORIZON_S * STEPS_PER_S)
        result = run_episode(self.env, controller, task.index, on_step, limit)
        metrics = result.metrics
        violations = metrics.collisions + metrics.road_departures + metrics.signal_violations
        decisions = [d.as_dict() for d in controller.decisions]
        summary = controller.summary() if result.started else {}
        return {
            "index": task.index,
            "adapt": task.adapt,
            "network": metrics.network,
            "outcome": metrics.outcome,
            "steps": result.steps,
            "violations": int(violations),
            "rewards": rewards,
            "decisions": decisions,
            "summary": summary,
        }

    def close(self) -> None:
        """Stop SUMO and the controllers' adaptation threads."""
        self.env.close()
        for controller in self._controllers.values():
            controller.close()


def collect(tasks: Sequence[RecoveryTask], workers: int = 2, progress: bool = True) -> list[dict]:
    """The traces of ``tasks``, in task order, from ``workers`` processes."""
    return run_tasks(RecoveryWorker, tasks, workers, "recovery episodes", progress)
