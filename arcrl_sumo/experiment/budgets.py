"""Cost budgets calibrated from a reference driver: ``arcrl budgets --profile small``.

A budget d_k (Eq. 2) must be reachable by a driver that completes its routes, or the
multiplier of that channel climbs to its cap and the penalty drowns the reward. This runs a
reference controller (the expert by default, or the base driver) on the profile's training
episodes, measures each cost channel per step, and states it both per episode of
``expected_episode_steps`` (the unit of ``agent.csac.cost_budgets``) and per 1,000 km (the
paper's unit for safety endpoints); the suggested budget is ``margin`` times the measured
episode cost, at least :data:`MIN_BUDGET` (a channel the reference never incurs, such as
red-light running, still gets a reachable, non-zero budget), for the profile's
``agent.csac.cost_budgets``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from arcrl_sumo import contract

MIN_BUDGET = 0.5
"""Smallest suggested budget: half a unit of cost per expected episode."""


@dataclass(frozen=True)
class Calibration:
    """What a reference driver costs, and the budgets that follow.

    Attributes:
        controller: The reference controller.
        steps: Control steps measured.
        episodes: Episodes that ended within them.
        completed: Of those, completed.
        km: Distance driven over the measured steps [km].
        per_step: Mean cost per step, per channel.
        per_episode: ``per_step`` times ``expected_episode_steps`` (the budgets' unit).
        per_1000_km: Cost summed over the steps per 1,000 km driven (None: no distance).
        expected_episode_steps: The episode length the budgets refer to [steps].
        margin: Suggested budget = margin x ``per_episode``, at least :data:`MIN_BUDGET`.
        budgets: The suggested budgets.
    """

    controller: str
    steps: int
    episodes: int
    completed: int
    km: float
    per_step: dict[str, float]
    per_episode: dict[str, float]
    per_1000_km: dict[str, float | None]
    expected_episode_steps: int
    margin: float
    budgets: dict[str, float]

    def as_dict(self) -> dict:
        """Plain data (for ``--json``)."""
        return dataclasses.asdict(self)


def summarise(
    costs: np.ndarray,
    km: float,
    controller: str,
    episodes: list[dict],
    expected_episode_steps: int,
    margin: float,
) -> Calibration:
    """The calibration of per-step costs ``costs`` (steps x channels) over ``km`` driven."""
    if costs.ndim != 2 or costs.shape[1] != len(contract.COST_CHANNELS) or len(costs) == 0:
        raise ValueError(
            f"costs: expected (steps, {len(contract.COST_CHANNELS)}), got {costs.shape}"
        )
    if margin <= 0.0 or not math.isfinite(margin):
        raise ValueError(f"margin: must be positive, got {margin}")
    names = contract.COST_CHANNELS
    per_step = {n: float(v) for n, v in zip(names, costs.mean(axis=0), strict=True)}
    per_episode = {n: v * expected_episode_steps for n, v in per_step.items()}
    totals = costs.sum(axis=0)
    per_km = {
        n: float(t) * 1000.0 / km if km > 0 else None for n, t in zip(names, totals, strict=True)
    }
    return Calibration(
        controller=controller,
        steps=len(costs),
        episodes=len(episodes),
        completed=sum(bool(e["completed"]) for e in episodes),
        km=km,
        per_step=per_step,
        per_episode=per_episode,
        per_1000_km=per_km,
        expected_episode_steps=expected_episode_steps,
        margin=margin,
        budgets={n: round(max(margin * v, MIN_BUDGET), 4) for n, v in per_episode.items()},
    )


def calibrate(
    profile_name: str,
    controller: str = "expert",
    steps: int = 20_000,
    workers: int | None = None,
    seed: int = 0,
    margin: float = 1.5,
) -> Calibration:
    """Measure ``controller`` on ``profile_name``'s training episodes (``steps`` in all).

    Raises:
        ValueError: for a bad profile, controller, step count or margin.
    """
    from arcrl_sumo.control.base import available
    from arcrl_sumo.experiment.policies import RegisteredController
    from arcrl_sumo.experiment.profiles import agent_config, load_profile
    from arcrl_sumo.experiment.rollout import EnvSpec, flatten, make_pool

    if steps < 1:
        raise ValueError(f"steps: must be positive, got {steps}")
    if controller not in available():
        raise ValueError(f"unknown controller {controller!r}; available: {', '.join(available())}")
    profile = load_profile(profile_name)
    workers = workers or profile.workers
    expected = agent_config(profile, "csac").expected_episode_steps
    spec = EnvSpec(families=dict(profile.families), networks=tuple(profile.towns))
    pool = make_pool(spec, workers, seed)
    try:
        transitions, episodes = flatten(
            pool.collect(RegisteredController(controller), math.ceil(steps / workers))
        )
    finally:
        pool.close()
    costs = np.array([[t.costs[n] for n in contract.COST_CHANNELS] for t in transitions])
    speed = contract.OBSERVATION_LAYOUT["ego"].start  # ego.vx_mps
    km = float(sum(t.obs[speed] for t in transitions)) * contract.CONTROL_PERIOD_S / 1000.0
    return summarise(costs, km, controller, episodes, expected, margin)
