"""The curriculum by outcome: its stages' draws on the real scenario sampler, its test."""

from __future__ import annotations

import pytest

from arcrl_sumo.experiment.curriculum import Advance, Curriculum, Progress, Stage, observe
from arcrl_sumo.experiment.rollout import EnvSpec, MixedSource
from arcrl_sumo.scenarios.config import FieldProblem, Uniform

FIRST = Stage(
    name="intersections",
    categories=("intersections",),
    train_length_km={"intersections": Uniform(0.2, 0.3)},
    advance=Advance(completion=0.6, violations=0.25),
)
LAST = Stage(name="all", categories=("towns", "intersections", "highways"))


def test_a_stage_draws_only_its_categories_and_route_lengths():
    spec = EnvSpec(families={"nominal-urban": 1.0, "dense-highway": 1.0})
    source = MixedSource(spec, (FIRST, LAST))
    source.stage = FIRST
    for index in range(6):
        episode = source("train", index)
        assert episode.family == "nominal-urban"  # dense-highway has no intersections
        assert episode.spec.category == "intersections"
        assert 200.0 <= episode.spec.route_length_m <= 300.0 + 50.0  # sampler tolerance
    source.stage = None  # unstaged: the families' own mixture, highways included
    families = {source("train", index).family for index in range(12)}
    assert families == {"nominal-urban", "dense-highway"}
    # The same index under the same stage is the same episode.
    source.stage = FIRST
    assert source("train", 3).spec == source("train", 3).spec
    highways = Stage(name="highways", categories=("highways",))
    with pytest.raises(ValueError, match="curriculum stage highways: none of the run's"):
        MixedSource(EnvSpec(families={"nominal-urban": 1.0}), (highways,))


def test_stages_advance_on_their_own_episodes_when_both_bands_hold():
    curriculum = Curriculum(window=4, stages=(FIRST, LAST))
    progress = Progress()

    def rows(*outcomes, stage="intersections"):
        return [{"outcome": o, "completed": o == "completed", "stage": stage} for o in outcomes]

    # The test needs 4 episodes, at least 3 completed and at most 1 critical.
    assert not observe(curriculum, progress, rows("completed", "completed"), 100)
    assert not observe(curriculum, progress, rows("collision", "stuck", stage="all"), 200)
    assert progress.window == [1, 1]  # the other stage's episodes do not count
    assert not observe(curriculum, progress, rows("road_departure"), 300)
    assert not observe(curriculum, progress, rows("time_limit"), 400)  # 2 of 4 done
    # The window slides: the oldest completed drops; 2 critical of 4 is outside the band.
    assert not observe(curriculum, progress, rows("red_light"), 500)
    assert progress.window == [1, 2, 0, 2]
    assert observe(curriculum, progress, rows("completed", "completed", "completed"), 600)
    # (the window was then [red_light, completed x 3]: 3/4 completed, 1/4 critical)
    assert progress.stage == 1 and progress.window == [] and progress.advanced_at == [600]
    # The last stage never advances; the progress round-trips through the checkpoint.
    assert not observe(curriculum, progress, rows(*["completed"] * 8, stage="all"), 700)
    assert Progress.from_dict(progress.as_dict()) == progress


def test_a_curriculum_must_be_well_formed():
    with pytest.raises(FieldProblem, match="required for all but the last"):
        Curriculum(stages=(LAST, LAST.__class__(name="x", categories=("towns",))))
    with pytest.raises(FieldProblem, match="the last stage runs to the end"):
        Curriculum(stages=(FIRST,))
    with pytest.raises(FieldProblem, match="repeat"):
        Curriculum(stages=(FIRST, FIRST.__class__(name="intersections", categories=("towns",))))
    with pytest.raises(FieldProblem, match="not one of the stage's categories"):
        Stage(name="x", categories=("towns",), train_length_km={"highways": Uniform(1, 2)})


def test_a_stage_with_nothing_to_draw_is_refused_before_the_run_starts(tmp_path):
    from helpers import run_cli
    from test_train import TINY

    profile = tmp_path / "staged.yaml"
    profile.write_text(
        TINY.format(name="staged", steps=300)
        + "curriculum:\n  stages:\n"
        + "    - {name: towns-first, categories: [towns],"
        + " advance: {completion: 0.5, violations: 0.2}}\n"
        + "    - {name: rest, categories: [intersections]}\n",
        encoding="utf-8",
    )
    runs = tmp_path / "runs"
    result = run_cli(
        "train", "--no-progress", "--method", "sac", "--profile", str(profile),
        "--runs-dir", str(runs),
    )  # fmt: skip
    assert result.returncode == 2
    assert "curriculum stage towns-first: none of the run's families" in result.stderr
    assert str(profile) in result.stderr and not runs.exists()


def _episode(completed: bool, collision: float, level: float, seconds: float = 50.0) -> dict:
    return {
        "completed": completed, "costs": {"collision": collision},
        "travel_time_s": seconds, "context_level": level,
    }  # fmt: skip


def test_the_context_level_rises_after_three_good_trials_and_backs_off_over_budget():
    from arcrl_sumo.experiment.curriculum import ContextLevels, LevelProgress, observe_levels

    levels = ContextLevels(start=0.5, step=0.25, window=2, trials=3, completion=0.92)
    progress = LevelProgress.from_dict(None, levels)
    budget = 1e-3  # per step; an episode of 50 s is 1,000 steps
    good = [_episode(True, 0.5, 0.5)] * 2  # 100 % completed, 0.5 / 1000 = half the budget
    assert observe_levels(levels, progress, good, budget, 100) == 0
    assert observe_levels(levels, progress, good, budget, 200) == 0
    assert (progress.level, progress.passed) == (0.5, 2)
    # one failed episode in a trial (50 % <= 92 %) restarts the count of good trials
    assert observe_levels(levels, progress, [good[0], _episode(False, 0.0, 0.5)], budget, 300) == 0
    assert progress.passed == 0
    for k in range(2):
        assert observe_levels(levels, progress, good, budget, 400 + k) == 0
    assert observe_levels(levels, progress, good, budget, 500) == 1
    assert progress.level == 0.75 and progress.changes == [[500, 0.75]]
    # episodes drawn at the old level no longer count
    assert observe_levels(levels, progress, good, budget, 600) == 0 and not progress.trial
    # a trial over the collision budget (3 / 1000 a step) backs off and replays near-misses
    risky = [_episode(True, 3.0, 0.75)] * 2
    assert observe_levels(levels, progress, risky, budget, 700) == -1
    assert progress.level == 0.5 and progress.backed_off
    again = LevelProgress.from_dict(progress.as_dict(), levels)
    assert again == progress


def test_the_level_cuts_the_randomised_intensity_range():
    import random

    from arcrl_sumo.experiment.profiles import load_randomisation

    spec = load_randomisation()
    low, high = spec.intensity.low, spec.intensity.high
    for level in (0.0, 0.25, 1.0):
        rng = random.Random(3)
        drawn = [spec.draw(rng, level)[1] for _ in range(400)]
        top = low + level * (high - low)
        assert min(drawn) >= low and max(drawn) <= top + 1e-12
        if level > 0:  # uniform over the cut range: its upper tenth is reached
            assert max(drawn) > low + 0.9 * (top - low)


def test_a_backed_off_curriculum_replays_near_violations_but_not_jerk():
    import numpy as np

    from arcrl_sumo.experiment.rollout import Transition
    from arcrl_sumo.experiment.train import _informative

    def step(costs, terminated=False, informative=False):
        zero = np.zeros(2, np.float32)
        return Transition(zero, zero, 0.0, zero, terminated, False, costs, True, 0, informative)

    steps = [
        step({"collision": 0.0, "jerk": 3.0}),  # jerk alone: not a near-violation
        step({"collision": 0.2, "jerk": 0.0}),  # TTC risk on a step that goes on
        step({"road_departure": 1.0}, terminated=True),  # the violation itself ends it
        step({"collision": 0.0}, informative=True),  # a shift step stays flagged
    ]
    assert _informative(steps, False).tolist() == [False, False, False, True]
    assert _informative(steps, True).tolist() == [False, True, False, True]
