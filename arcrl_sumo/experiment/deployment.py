"""Deployment studies of an arcrl checkpoint: ``arcrl deploy-study --checkpoint PATH``.

The paper's two studies of the embedded controller, on held-out intersection episodes of
``nominal-urban`` under the combined shift at its default intensity (:func:`study_family`;
the same indices, so the same routes, traffic and shift draws, in every variant), through
the runtime controller
(:class:`~arcrl_sumo.control.runtime.ARCRLController`):

* **Quantisation**: the experts' and context estimator's weights as trained (``fp32``) and
  rounded post-training to 16-bit and 8-bit (:mod:`arcrl_sumo.agents.quantise`), adaptation
  off: the weights' memory, completion, and the gates' calibration (the episodes' mean
  largest gate and mean gate entropy: over-confident gates have a larger maximum and a
  smaller entropy).
* **Compute stress**: the full controller (shield and adaptation on, ``cpu`` budget mode)
  with its full compute, and with 35% less (measured times divided by 0.65 before they meet
  the budgets) and a seeded scheduling jitter of up to 2 ms a cycle: the share of adaptation
  candidates kept (not discarded for an overrun or lateness), late policy outputs replaced,
  the shield's intervention rate and the collisions.

The report is :mod:`arcrl_sumo.analysis.deployment`'s.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from arcrl_sumo.experiment.pool import run_tasks

FAMILY = "nominal-urban"
CATEGORY = "intersections"
SHIFT = "combined"
VARIANTS: dict[str, dict] = {
    "fp32": {"shield": False, "config": {"adapt": False}},
    "fp16": {"shield": False, "config": {"adapt": False, "precision": "fp16"}},
    "int8": {"shield": False, "config": {"adapt": False, "precision": "int8"}},
    "full compute": {"shield": True, "config": {"budget_mode": "cpu"}},
    "35% less compute, 2 ms jitter": {
        "shield": True,
        "config": {"budget_mode": "cpu", "compute_scale": 0.65, "jitter_ms": 2.0},
    },
}
"""The variants: the controller's shield and its :class:`RuntimeConfig` fields."""


@dataclass(frozen=True)
class DeployTask:
    """One episode of one variant."""

    checkpoint: str
    variant: str
    index: int


def plan(checkpoint: str | Path, episodes: int, seed: int = 0) -> list[DeployTask]:
    """Every variant on indices ``seed .. seed + episodes - 1``."""
    return [
        DeployTask(str(checkpoint), variant, index)
        for index in range(seed, seed + episodes)
        for variant in VARIANTS
    ]


def study_family():
    """The family of the study's episodes: ``FAMILY``'s ``CATEGORY`` under ``SHIFT``."""
    from arcrl_sumo.experiment.curriculum import Stage
    from arcrl_sumo.scenarios.sampler import load_family
    from arcrl_sumo.scenarios.shifts import apply_shift, load_shift

    family = Stage(name=CATEGORY, categories=(CATEGORY,)).family(load_family(FAMILY))
    return apply_shift(family, SHIFT, load_shift(SHIFT).intensity)


class DeployWorker:
    """Runs deployment-study episodes in one process (one SUMO)."""

    def __init__(self) -> None:
        """The environment on the family's intersections (SUMO starts at the first episode)."""
        from arcrl_sumo.env import DriveEnv
        from arcrl_sumo.env.episode import episode_source

        self.env = DriveEnv(episode_source=episode_source(study_family()), split="eval")
        self._controllers: dict[tuple, object] = {}

    def run(self, task: DeployTask) -> dict:
        """One episode's row: outcome, shield counts, adaptation counts, gate calibration."""
        from arcrl_sumo.control.runtime import ARCRLController, RuntimeConfig
        from arcrl_sumo.experiment.episode import run_episode

        key = (task.checkpoint, task.variant)
        if key not in self._controllers:
            variant = VARIANTS[task.variant]
            self._controllers[key] = ARCRLController(
                task.checkpoint, shield=variant["shield"], config=RuntimeConfig(**variant["config"])
            )
        controller = self._controllers[key]
        result = run_episode(self.env, controller, task.index)
        metrics = result.metrics
        return {
            "variant": task.variant,
            "index": task.index,
            "network": metrics.network,
            "outcome": metrics.outcome,
            "completed": bool(metrics.completed),
            "collisions": int(metrics.collisions),
            "distance_km": float(metrics.distance_km),
            "steps": result.steps,
            "shielded": bool(VARIANTS[task.variant]["shield"]),
            "shield": dict(controller.counts),
            "policy": controller.summary() if result.started else {},
            "memory_bytes": list(controller.memory_bytes),
        }

    def close(self) -> None:
        """Stop SUMO and the controllers' adaptation threads."""
        self.env.close()
        for controller in self._controllers.values():
            controller.close()


def collect(tasks: Sequence[DeployTask], workers: int = 2, progress: bool = True) -> list[dict]:
    """The rows of ``tasks``, in task order, from ``workers`` processes."""
    return run_tasks(DeployWorker, tasks, workers, "deployment episodes", progress)
