"""Experiment profiles (``experiments/<profile>.yaml``) and the domain-randomisation spec.

A profile sizes a run: ``smoke`` (CI, minutes), ``small`` (about an hour on a 2-core laptop),
``paper`` (the paper's 1.2 M environment steps x 5 seeds, for a Ray cluster). Files are
strict: an unknown key or an out-of-range value is an error naming the file and the field.
"""

from __future__ import annotations

import dataclasses
import random
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from arcrl_sumo.agents.common import ARCRLConfig, BCConfig, CSACConfig, LatentConfig, SACConfig
from arcrl_sumo.agents.ppo import PPOConfig
from arcrl_sumo.control.interface import ActionInterface
from arcrl_sumo.experiment.curriculum import ContextLevels, Curriculum
from arcrl_sumo.scenarios.config import (
    SHIFT_NAMES,
    FieldProblem,
    ScenarioConfigError,
    Uniform,
    display_path,
    from_mapping,
    load_yaml,
)

EXPERIMENTS_DIR = Path(__file__).resolve().parents[2] / "experiments"
"""The repository's ``experiments/`` folder."""

PROFILES = ("smoke", "small", "paper")

AGENT_CONFIGS = {
    "sac": SACConfig, "drsac": SACConfig, "csac": CSACConfig, "bc": BCConfig,
    "ppo": PPOConfig, "arcrl": ARCRLConfig, "latent": LatentConfig,
}  # fmt: skip
"""Training method -> the config class its ``agent:`` section of a profile sets."""

SIZED_BY_PROFILE = {
    "hidden_sizes": "hidden",
    "batch_size": "batch_size",
    "buffer_capacity": "replay_capacity",
    "learning_starts": "random_steps",
    "seed": "the --seed of the run",
}
"""Agent config fields the profile's own fields (or the run) set: not in ``agent:``."""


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
        learner_threads: Torch threads of the learner's updates. Collection and updates
            alternate, so during the update phase the workers' cores are idle; 2 on a
            2-core machine puts both to work on the updates (``benchmarks/train.py``
            measures the gain).
        batch_size: Minibatch size.
        replay_capacity: Replay buffer size [transitions].
        hidden: Hidden layer widths of every network.
        checkpoint_every: Checkpoint period [environment steps].
        families: Scenario family -> weight of the training episodes.
        towns: Networks ``TOWN=all`` trains on; empty: every network of the families.
        bc_demo_steps: Expert demonstration steps for behavioural cloning.
        bc_epochs: Passes over the demonstrations.
        bc_noise_std: DART noise of the demonstrations: the expert's executed action gets
            Gaussian noise of this standard deviation per dimension (steering rate [rad/s],
            acceleration [m/s^2]); the label stays its clean action
            (:class:`~arcrl_sumo.experiment.policies.Demonstrator`). (0, 0): plain BC.
        seeds: Training seeds the profile is meant for (documentation; ``--seed`` runs one).
        eval_episodes_per_family: Evaluation episodes per scenario family and policy.
        eval_expected_duration: What an evaluation of this size takes (for humans).
        agent: Per method (``sac``, ``csac``, ``drsac``, ``bc``), the agent hyperparameters
            that differ from the config defaults (:class:`~arcrl_sumo.agents.common.
            SACConfig`, ``CSACConfig``, ``BCConfig``), e.g. ``agent: {csac: {gamma: 0.995,
            cost_critic: heads, cost_budgets: {collision: 1.0, ...}}}``; checked when the
            profile is loaded, recorded in the run's ``config.json``.
        action: The action interface every method of the run learns in
            (:class:`~arcrl_sumo.control.interface.ActionInterface`): ``{kind: raw}`` (the
            ego's command) or ``{kind: residual, steer_rate_radps, accel_mps2,
            time_constant_s, steer_jerk_mps3}`` (a correction to the observation-only base
            driver), each with its ``policy_hz`` and filter; recorded in ``config.json``,
            the checkpoint and the evaluation rows.
        curriculum: None (every episode drawn from ``families`` and ``towns``) or the
            stages the SAC-family methods move through by outcome
            (:class:`~arcrl_sumo.experiment.curriculum.Curriculum`); BC's demonstrations
            (and those of ``init: bc``) cover the whole distribution.
        context_curriculum: The context methods' (``arcrl``, ``latent``) outcome curriculum
            over the randomised contexts' intensity
            (:class:`~arcrl_sumo.experiment.curriculum.ContextLevels`); None: they draw the
            whole range from the start, as domain-randomised SAC does.
    """

    profile: str
    description: str
    env_steps: int = field(metadata={"range": (1, 10**9)})
    workers: int = field(metadata={"range": (1, 4096)})
    steps_per_collect: int = field(metadata={"range": (1, 10**6)})
    random_steps: int = field(metadata={"range": (0, 10**9)})
    updates_per_step: float = field(metadata={"range": (0.0, 64.0)})
    learner_threads: int = field(default=1, metadata={"range": (1, 256)})
    batch_size: int = field(metadata={"range": (1, 65536)})
    replay_capacity: int = field(metadata={"range": (1, 10**8)})
    hidden: tuple[int, ...] = field(metadata={"range": (1, 65536)})
    checkpoint_every: int = field(metadata={"range": (1, 10**9)})
    families: dict[str, float] = field(metadata={"range": (0.0, 1e6)})
    towns: tuple[str, ...] = ()
    bc_demo_steps: int = field(metadata={"range": (1, 10**9)})
    bc_epochs: int = field(metadata={"range": (1, 10**6)})
    bc_noise_std: tuple[float, ...] = field(default=(0.0, 0.0), metadata={"range": (0.0, 10.0)})
    seeds: tuple[int, ...] = (0,)
    eval_episodes_per_family: int = field(default=25, metadata={"range": (1, 10**7)})
    eval_expected_duration: str = ""
    agent: dict[str, dict[str, Any]] = field(default_factory=dict)
    action: ActionInterface = field(default_factory=ActionInterface)
    curriculum: Curriculum | None = None
    context_curriculum: ContextLevels | None = None

    def __post_init__(self) -> None:
        for method, overrides in self.agent.items():
            if method not in AGENT_CONFIGS:
                raise FieldProblem(
                    f"agent.{method}", f"unknown method; known: {list(AGENT_CONFIGS)}"
                )
            for name in overrides:
                if name in SIZED_BY_PROFILE:
                    raise FieldProblem(
                        f"agent.{method}.{name}", f"set by the profile ({SIZED_BY_PROFILE[name]})"
                    )
        if not self.families or sum(self.families.values()) <= 0:
            raise FieldProblem("families", "must give at least one family a positive weight")
        if not self.hidden:
            raise FieldProblem("hidden", "must list at least one layer width")
        if len(self.bc_noise_std) != 2:
            raise FieldProblem(
                "bc_noise_std", "two standard deviations: [steering rate, acceleration]"
            )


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

    def draw(self, rng: random.Random, level: float = 1.0) -> tuple[str, float]:
        """One (shift name, intensity) draw.

        ``level`` (0-1, a context curriculum's) narrows the intensity range to its first
        ``level``: low + U(0, level) (high - low).
        """
        names = sorted(self.shifts)
        name = rng.choices(names, [self.shifts[n] for n in names])[0]
        low, high = self.intensity.low, self.intensity.high
        return name, rng.uniform(low, low + min(max(level, 0.0), 1.0) * (high - low))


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
    for method in profile.agent:
        agent_config(profile, method, display_path(path))
    check_names(profile, display_path(path))
    return profile


def check_names(profile: Profile, source: str = "<profile>") -> None:
    """The profile's families load and its towns exist, each in a category its families draw.

    Checked when the profile is loaded, so that a run naming an unknown family or network
    stops before it writes anything (not in a rollout worker, after its run folder is made).

    Raises:
        ScenarioConfigError: naming ``source`` and the ``families.<name>`` or ``towns[k]``
            at fault (a family file's own error is quoted).
    """
    from arcrl_sumo.networks.registry import find
    from arcrl_sumo.scenarios.sampler import load_family

    categories: set[str] = set()
    for name, weight in profile.families.items():
        try:
            family = load_family(name)
        except ScenarioConfigError as error:
            unknown = error.source == name and not error.field
            problem = error.problem if unknown else str(error)
            raise ScenarioConfigError(source, f"families.{name}", problem) from None
        if weight > 0:
            categories.update(family.categories)
    for k, town in enumerate(profile.towns):
        try:
            entry = find(town)
        except KeyError as error:
            raise ScenarioConfigError(source, f"towns[{k}]", str(error.args[0])) from None
        except ValueError as error:
            raise ScenarioConfigError(source, f"towns[{k}]", str(error)) from None
        if entry.category not in categories:
            raise ScenarioConfigError(
                source,
                f"towns[{k}]",
                f"{town} is a {entry.category} network; the profile's families draw from "
                f"{', '.join(sorted(categories))}",
            )


def agent_config(profile: Profile, method: str, source: str = "<profile>"):
    """The agent config of ``method`` under ``profile``.

    The config defaults, the profile's ``agent.<method>`` overrides, and the fields the
    profile sizes (hidden widths, batch, replay capacity, random warm-up steps); the seed
    is the run's.

    Raises:
        ScenarioConfigError: naming ``source`` and the ``agent.<method>.<field>`` at fault.
    """
    cls = AGENT_CONFIGS[method]
    overrides = profile.agent.get(method, {})
    try:
        config = from_mapping(cls, overrides, source)
    except ScenarioConfigError as error:
        raise ScenarioConfigError(
            source, f"agent.{method}.{error.field}".rstrip("."), error.problem
        ) from None
    except ValueError as error:  # the config's own cross-field checks
        raise ScenarioConfigError(source, f"agent.{method}", str(error)) from None
    sized = {"hidden_sizes": tuple(profile.hidden), "batch_size": profile.batch_size}
    if cls not in (BCConfig, PPOConfig):  # the off-policy learners' replay and warm-up
        sized |= {
            "buffer_capacity": profile.replay_capacity,
            "learning_starts": profile.random_steps,
        }
    return dataclasses.replace(config, **sized)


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
