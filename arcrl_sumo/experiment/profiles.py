"""Experiment profiles (``experiments/<profile>.yaml``) and the domain-randomisation spec.

A profile sizes a run: ``smoke`` (CI, minutes), ``small`` (about an hour on a 2-core laptop),
``paper`` (the paper's 1.2 M environment steps x 5 seeds, for a Ray cluster). Files are
strict: an unknown key or an out-of-range value is an error naming the file and the field.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from pathlib import Path

from arcrl_sumo.scenarios.config import (
    SHIFT_NAMES,
    FieldProblem,
    ScenarioConfigError,
    Uniform,
    load_yaml,
)

EXPERIMENTS_DIR = Path(__file__).resolve().parents[2] / "experiments"
"""The repository's ``experiments/`` folder."""

PROFILES = ("smoke", "small", "paper")


@dataclass(frozen=True, kw_only=True)
class Profile:
    """How big a training run is.

    Attributes:
        profile: Profile name (must match the file name).
        description: One line for humans.
        env_steps: Environment steps over all workers [steps].
        workers: Default number of rollout workers (``--workers`` overrides).
        steps_per_collect: Steps each worker collects between update phases.
        random_steps: Uniform-random actions before the policy acts (SAC family) [steps].
        updates_per_step: Gradient updates per collected environment step [-].
        batch_size: Minibatch size.
        replay_capacity: Replay buffer size [transitions].
        hidden: Hidden layer widths of every network.
        checkpoint_every: Checkpoint period [environment steps].
        families: Scenario family -> weight of the training episodes.
        towns: Networks ``TOWN=all`` trains on; empty: every network of the families.
        bc_demo_steps: Expert demonstration steps for behavioural cloning.
        bc_epochs: Passes over the demonstrations.
        seeds: Training seeds the profile is meant for (documentation; ``--seed`` runs one).
        eval_episodes_per_family: Evaluation episodes per scenario family and policy.
        eval_expected_duration: What an evaluation of this size takes (for humans).
    """

    profile: str
    description: str
    env_steps: int = field(metadata={"range": (1, 10**9)})
    workers: int = field(metadata={"range": (1, 4096)})
    steps_per_collect: int = field(metadata={"range": (1, 10**6)})
    random_steps: int = field(metadata={"range": (0, 10**9)})
    updates_per_step: float = field(metadata={"range": (0.0, 64.0)})
    batch_size: int = field(metadata={"range": (1, 65536)})
    replay_capacity: int = field(metadata={"range": (1, 10**8)})
    hidden: tuple[int, ...] = field(metadata={"range": (1, 65536)})
    checkpoint_every: int = field(metadata={"range": (1, 10**9)})
    families: dict[str, float] = field(metadata={"range": (0.0, 1e6)})
    towns: tuple[str, ...] = ()
    bc_demo_steps: int = field(metadata={"range": (1, 10**9)})
    bc_epochs: int = field(metadata={"range": (1, 10**6)})
    seeds: tuple[int, ...] = (0,)
    eval_episodes_per_family: int = field(default=25, metadata={"range": (1, 10**7)})
    eval_expected_duration: str = ""

    def __post_init__(self) -> None:
        if not self.families or sum(self.families.values()) <= 0:
            raise FieldProblem("families", "must give at least one family a positive weight")
        if not self.hidden:
            raise FieldProblem("hidden", "must list at least one layer width")


@dataclass(frozen=True, kw_only=True)
class Randomisation:
    """The randomisation distribution of domain-randomised SAC.

    Attributes:
        shifts: Named shift -> weight; each training episode draws one.
        intensity: Uniform range of the drawn shift's intensity [0, 1].
    """

    shifts: dict[str, float] = field(metadata={"range": (0.0, 1e6)})
    intensity: Uniform = field(metadata={"range": (0.0, 1.0)})

    def __post_init__(self) -> None:
        for name in self.shifts:
            if name not in SHIFT_NAMES:
                raise FieldProblem(f"shifts.{name}", f"unknown shift; known: {SHIFT_NAMES}")
        if sum(self.shifts.values()) <= 0:
            raise FieldProblem("shifts", "must give at least one shift a positive weight")

    def draw(self, rng: random.Random) -> tuple[str, float]:
        """One (shift name, intensity) draw."""
        names = sorted(self.shifts)
        name = rng.choices(names, [self.shifts[n] for n in names])[0]
        return name, rng.uniform(self.intensity.low, self.intensity.high)


def load_profile(name_or_path: str | Path) -> Profile:
    """Load ``experiments/<name>.yaml`` (or a path).

    Raises:
        ScenarioConfigError: naming the file and field, or listing the known profiles.
    """
    path = _resolve(name_or_path)
    profile = load_yaml(Profile, path)
    if profile.profile != path.stem:
        raise ScenarioConfigError(
            str(path), "profile", f"{profile.profile!r} does not match the file name"
        )
    return profile


def load_randomisation(path: str | Path | None = None) -> Randomisation:
    """The domain-randomisation spec (default ``experiments/domain-randomisation.yaml``)."""
    return load_yaml(Randomisation, path or EXPERIMENTS_DIR / "domain-randomisation.yaml")


def _resolve(name_or_path: str | Path) -> Path:
    text = str(name_or_path)
    path = Path(text)
    if text.endswith((".yaml", ".yml")) or path.exists():
        return path
    path = EXPERIMENTS_DIR / f"{text}.yaml"
    if not path.exists():
        known = ", ".join(sorted(p.stem for p in EXPERIMENTS_DIR.glob("*.yaml")))
        raise ScenarioConfigError(text, "", f"no such profile; known: {known}")
    return path
