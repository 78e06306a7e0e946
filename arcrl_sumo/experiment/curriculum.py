"""Curriculum by outcome: a profile's ``curriculum:``, shared by every SAC-family method.

Training moves through stages, each restricting which episodes the workers draw: the
network categories (intersections first, say) and, per category, the length of the
training routes (short town segments before longer ones). A stage is left for the next
when the last ``window`` episodes that started in it completed often enough and ended in a
critical event (contact, road departure, red light) rarely enough; the last stage runs to
the end of the budget. Stages only advance.

The stage is decided by the learner from the episodes that came back, sent to the workers
with each collection call, applied from each worker's next episode, and saved in the
checkpoint, so a run is as deterministic by seed with a curriculum as without, and a
resumed run continues in the stage (and with the window) it was killed in.

Example (``experiments/<profile>.yaml``)::

    curriculum:
      window: 10
      stages:
        - {name: intersections, categories: [intersections, highways],
           advance: {completion: 0.7, violations: 0.2}}
        - {name: short-towns, categories: [towns, intersections, highways],
           train_length_km: {towns: {low: 0.4, high: 1.0}},
           advance: {completion: 0.6, violations: 0.25}}
        - {name: towns, categories: [towns, intersections, highways]}
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from arcrl_sumo.contract.control import CONTROL_PERIOD_S
from arcrl_sumo.scenarios.config import (
    Category,
    FamilyConfig,
    FieldProblem,
    RouteLimits,
    Uniform,
)

CRITICAL_OUTCOMES = ("collision", "road_departure", "red_light")
"""Episode outcomes that count as a violation in the advance test."""


@dataclass(frozen=True, kw_only=True)
class Advance:
    """When a stage is done: over its last ``window`` episodes.

    Attributes:
        completion: Completed share at least this [0-1].
        violations: Share ending in a critical event at most this [0-1].
    """

    completion: float = field(metadata={"range": (0.0, 1.0)})
    violations: float = field(metadata={"range": (0.0, 1.0)})


@dataclass(frozen=True, kw_only=True)
class Stage:
    """One stage of a curriculum.

    Attributes:
        name: Stage name (metrics, logs).
        categories: Network categories its episodes are drawn from; a family keeps the
            categories it shares with the stage, and a family sharing none is not drawn.
        train_length_km: Per category, the length range of training routes [km] in this
            stage (instead of the family's); categories not listed keep the family's.
        advance: When to go on to the next stage; None for the last stage.
    """

    name: str
    categories: tuple[Category, ...]
    train_length_km: dict[Category, Uniform] = field(
        default_factory=dict, metadata={"range": (0.05, 50.0)}
    )
    advance: Advance | None = None

    def __post_init__(self) -> None:
        if not self.name.strip():
            raise FieldProblem("name", "must not be empty")
        if not self.categories:
            raise FieldProblem("categories", "must name at least one category")
        for category in self.train_length_km:
            if category not in self.categories:
                raise FieldProblem(
                    f"train_length_km.{category}",
                    f"{category} is not one of the stage's categories",
                )

    def family(self, config: FamilyConfig) -> FamilyConfig | None:
        """``config`` restricted to this stage (None: it shares no category with it)."""
        categories = tuple(c for c in config.categories if c in self.categories)
        if not categories:
            return None
        route = config.route
        by_category = {c: limits for c, limits in route.by_category.items() if c in categories}
        for category, length in self.train_length_km.items():
            if category in categories:
                limits = route.limits(category)
                by_category[category] = RouteLimits(
                    eval_length_km=limits.eval_length_km,
                    train_length_km=length,
                    interactions=limits.interactions,
                    train_interactions=limits.train_interactions,
                )
        return dataclasses.replace(
            config,
            categories=categories,
            route=dataclasses.replace(route, by_category=by_category),
        )


@dataclass(frozen=True, kw_only=True)
class Curriculum:
    """A profile's curriculum.

    Attributes:
        window: Episodes of a stage the advance test looks at (the last ones) [episodes].
        stages: The stages in order; every one but the last has ``advance``.
    """

    window: int = field(default=10, metadata={"range": (1, 10**6)})
    stages: tuple[Stage, ...]

    def __post_init__(self) -> None:
        if not self.stages:
            raise FieldProblem("stages", "must list at least one stage")
        names = [s.name for s in self.stages]
        if len(set(names)) != len(names):
            raise FieldProblem("stages", f"stage names repeat: {names}")
        for k, stage in enumerate(self.stages):
            last = k == len(self.stages) - 1
            if last and stage.advance is not None:
                raise FieldProblem(f"stages[{k}].advance", "the last stage runs to the end")
            if not last and stage.advance is None:
                raise FieldProblem(f"stages[{k}].advance", "required for all but the last stage")


@dataclass
class Progress:
    """Where a run is in its curriculum (saved in the checkpoint's counters).

    Attributes:
        stage: Index of the current stage.
        window: Outcomes of the current stage's latest episodes, oldest first:
            1 completed, 2 critical event, 0 otherwise (time limit, stuck).
        advanced_at: Environment steps at which each later stage began.
    """

    stage: int = 0
    window: list[int] = field(default_factory=list)
    advanced_at: list[int] = field(default_factory=list)

    def as_dict(self) -> dict:
        """Plain data (checkpoint counters)."""
        return {
            "stage": self.stage,
            "window": list(self.window),
            "advanced_at": list(self.advanced_at),
        }

    @classmethod
    def from_dict(cls, data: Mapping | None) -> Progress:
        """Rebuild from :meth:`as_dict` (None: the first stage)."""
        if not data:
            return cls()
        return cls(int(data["stage"]), list(data["window"]), list(data["advanced_at"]))


def outcome_code(episode: Mapping) -> int:
    """1 completed, 2 critical event, 0 otherwise, for an episode's metrics row."""
    if episode.get("outcome") in CRITICAL_OUTCOMES:
        return 2
    return 1 if episode.get("completed") else 0


def observe(
    curriculum: Curriculum, progress: Progress, episodes: Sequence[Mapping], env_steps: int
) -> bool:
    """Count a round's finished episodes and advance when the stage's test passes.

    Only episodes that started in the current stage count (their row's ``stage``);
    advancing empties the window. Returns whether the stage advanced.
    """
    stage = curriculum.stages[progress.stage]
    for episode in episodes:
        if episode.get("stage", stage.name) == stage.name:
            progress.window.append(outcome_code(episode))
    progress.window = progress.window[-curriculum.window :]
    test = stage.advance
    if test is None or len(progress.window) < curriculum.window:
        return False
    completion = sum(c == 1 for c in progress.window) / len(progress.window)
    violations = sum(c == 2 for c in progress.window) / len(progress.window)
    if completion >= test.completion and violations <= test.violations:
        progress.stage += 1
        progress.window = []
        progress.advanced_at.append(int(env_steps))
        return True
    return False


def window_rates(progress: Progress) -> tuple[float, float]:
    """Completed and critical shares of the current window (NaN when it is empty)."""
    if not progress.window:
        return float("nan"), float("nan")
    n = len(progress.window)
    return sum(c == 1 for c in progress.window) / n, sum(c == 2 for c in progress.window) / n


# ---------------------------------------------------------------------------------------
# The context methods' outcome curriculum over context difficulty
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class ContextLevels:
    """ARCRL's curriculum over how hard the randomised contexts are (``context_curriculum:``).

    The SPEC's "raise heterogeneity or sensor degradation when completion > 92 % and
    collision cost under budget for three trials; back off and replay near-violations when
    a budget is exceeded", for a profile's ``context_curriculum:``.

    The context methods (``arcrl``, ``latent``) train on randomised contexts (each episode
    draws a shift of ``experiments/domain-randomisation.yaml``: weather, behaviour, sensor or
    none) whose intensity range is cut at the current level (0-1,
    :meth:`~arcrl_sumo.experiment.profiles.Randomisation.draw`). Every ``window`` finished
    episodes drawn at the current level make a trial; after ``trials`` passing trials in a
    row (completed share above ``completion``, collision cost per step within its budget)
    the level rises by ``step``; a trial over the collision budget lowers it by ``step``
    and, until the next rise, near-violations (steps with a positive cost that did not end
    the episode) are flagged informative so that the replay oversamples them.

    Attributes:
        start: Level of the first episodes [0-1].
        step: Change of the level per rise or back-off [0-1].
        window: Episodes per trial.
        trials: Passing trials in a row that raise the level.
        completion: Completed share a trial must exceed [0-1].
    """

    start: float = field(default=0.25, metadata={"range": (0.0, 1.0)})
    step: float = field(default=0.25, metadata={"range": (0.0, 1.0)})
    window: int = field(default=10, metadata={"range": (1, 10**6)})
    trials: int = field(default=3, metadata={"range": (1, 10**6)})
    completion: float = field(default=0.92, metadata={"range": (0.0, 1.0)})


@dataclass
class LevelProgress:
    """Where a run is in its context curriculum (saved in the checkpoint's counters).

    Attributes:
        level: The current level [0-1].
        passed: Passing trials in a row at this level.
        trial: The current trial's episodes so far: [completed (0/1), collision cost, steps].
        backed_off: The last change was a back-off (near-violations are replayed).
        changes: [environment steps, new level] of every change.
    """

    level: float = 1.0
    passed: int = 0
    trial: list[list[float]] = field(default_factory=list)
    backed_off: bool = False
    changes: list[list[float]] = field(default_factory=list)

    def as_dict(self) -> dict:
        """Plain data (checkpoint counters)."""
        return {
            "level": self.level,
            "passed": self.passed,
            "trial": [list(t) for t in self.trial],
            "backed_off": self.backed_off,
            "changes": [list(c) for c in self.changes],
        }

    @classmethod
    def from_dict(cls, data: Mapping | None, levels: ContextLevels) -> LevelProgress:
        """Rebuild from :meth:`as_dict` (None: a fresh run at ``levels.start``)."""
        if not data:
            return cls(level=levels.start)
        return cls(
            float(data["level"]),
            int(data["passed"]),
            [list(t) for t in data["trial"]],
            bool(data["backed_off"]),
            [list(c) for c in data["changes"]],
        )


def observe_levels(
    levels: ContextLevels,
    progress: LevelProgress,
    episodes: Sequence[Mapping],
    collision_step_budget: float,
    env_steps: int,
) -> int:
    """Count a round's finished episodes; +1 when the level rose, -1 when it fell, else 0.

    Only episodes drawn at the current level count (their row's ``context_level``). A trial
    is judged when it holds ``levels.window`` episodes; ``collision_step_budget`` is the
    collision channel's per-step budget (the constrained learner's b = d / T).
    """
    change = 0
    for episode in episodes:
        if abs(float(episode.get("context_level", progress.level)) - progress.level) > 1e-9:
            continue
        cost = float((episode.get("costs") or {}).get("collision", 0.0))
        steps = max(float(episode.get("travel_time_s", 0.0)) * round(1.0 / CONTROL_PERIOD_S), 1.0)
        progress.trial.append([float(bool(episode.get("completed"))), cost, steps])
        if len(progress.trial) < levels.window:
            continue
        completed = sum(t[0] for t in progress.trial) / len(progress.trial)
        rate = sum(t[1] for t in progress.trial) / sum(t[2] for t in progress.trial)
        progress.trial = []
        if rate > collision_step_budget:
            progress.passed = 0
            if progress.level > 0.0:
                progress.level = max(0.0, round(progress.level - levels.step, 9))
                progress.changes.append([int(env_steps), progress.level])
                change = -1
            progress.backed_off = True
            break  # the rest of the round was drawn at the old level
        progress.passed = progress.passed + 1 if completed > levels.completion else 0
        if progress.passed >= levels.trials:
            progress.passed, progress.backed_off = 0, False
            if progress.level < 1.0:
                progress.level = min(1.0, round(progress.level + levels.step, 9))
                progress.changes.append([int(env_steps), progress.level])
                change = 1
                break
    return change
