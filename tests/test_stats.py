"""Statistics against known answers: coverage, null rejection rates, hand computations.

Coverage loops use 2,000 resamples per interval (not 10,000) to stay fast; the percentile
bootstrap's coverage does not depend on that number beyond Monte Carlo noise.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd
import pytest

from arcrl_sumo.analysis.stats import (
    ENDPOINT_NAMES,
    Interval,
    bootstrap_ci,
    cluster_bootstrap_ci,
    endpoint_ci,
    endpoint_value,
    operationally_superior,
    paired_difference,
    paired_differences,
    permutation_test,
    ratio_of_sums,
    resampled_sums,
    seed_summaries,
    summarize,
)

COVERAGE_RESAMPLES = 2_000


def episodes(n: int, method: str = "sac", train_seed: int | None = 0, **columns) -> pd.DataFrame:
    """n episodes on route seeds 0..n-1 with neutral metrics, overridden by ``columns``."""
    frame = pd.DataFrame(
        {
            "method": method,
            "train_seed": train_seed,
            "family": "nominal-urban",
            "network": "grid_regular",
            "route_seed": np.arange(n),
            "shift": "nominal",
            "intensity": 0.0,
            "completed": True,
            "distance_km": 2.0,
            "travel_time_s": 300.0,
            "collisions": 0,
            "road_departures": 0,
            "signal_violations": 0,
            "energy_kwh_per_km": 0.18,
            "lateral_jerk_p95": 1.0,
            "longitudinal_jerk_p95": 1.0,
            "min_ttc_s": 3.0,
            "ttc_exposure_s": 0.0,
        }
    )
    for name, values in columns.items():
        frame[name] = values
    return frame


def test_bernoulli_ci_coverage_is_nominal():
    rng = np.random.default_rng(2024)
    covered = 0
    for _ in range(400):
        sample = rng.random(200) < 0.7
        ci = bootstrap_ci(sample, np.mean, n_resamples=COVERAGE_RESAMPLES, seed=rng)
        covered += ci.low <= 0.7 <= ci.high
    # measured 0.9725 here; 0.954 over 6,000 further datasets (0.7 is a lattice point of
    # the n = 200 sample mean, so the inclusive bounds cover it a little more often)
    assert 0.92 <= covered / 400 <= 0.98


def test_collision_rate_ci_coverage_for_known_poisson_rate():
    rate_per_1000km = 20.0
    rng = np.random.default_rng(7)
    covered = 0
    for _ in range(400):
        km = rng.uniform(1.8, 7.4, 300)
        collisions = rng.poisson(rate_per_1000km * km / 1000.0)
        ci = bootstrap_ci(
            (collisions * 1000.0, km), ratio_of_sums, n_resamples=COVERAGE_RESAMPLES, seed=rng
        )
        covered += ci.low <= rate_per_1000km <= ci.high
    assert 0.92 <= covered / 400 <= 0.98  # measured 0.945


def test_endpoint_ci_resamples_numerator_and_denominator_together():
    rng = np.random.default_rng(3)
    km = rng.uniform(1.8, 7.4, 500)
    frame = episodes(500, distance_km=km, collisions=rng.poisson(0.05 * km))
    by_frame = endpoint_ci(frame, "collisions_per_1000km", n_resamples=3000, seed=11)
    by_arrays = bootstrap_ci(
        (frame["collisions"].to_numpy() * 1000.0, km), ratio_of_sums, n_resamples=3000, seed=11
    )
    # the same draws through the vectorised count path and the generic gather path
    np.testing.assert_allclose(by_frame, by_arrays, rtol=1e-12)
    assert by_frame.estimate == pytest.approx(1000 * frame["collisions"].sum() / km.sum())


def test_bootstrap_is_seeded_and_fast():
    values = np.random.default_rng(0).random(12_000)
    started = time.perf_counter()
    first = bootstrap_ci(values, np.mean, n_resamples=10_000, seed=5)
    elapsed = time.perf_counter() - started
    assert first == bootstrap_ci(values, np.mean, n_resamples=10_000, seed=5)
    assert first != bootstrap_ci(values, np.mean, n_resamples=10_000, seed=6)
    assert elapsed < 10.0  # about 1 s on one shared core: 10,000 x 12,000 draws
    sums = resampled_sums(np.ones((50, 2)), 10_000, seed=0)
    assert sums.shape == (10_000, 2) and np.all(sums == 50.0)


def test_endpoint_definitions_by_hand():
    frame = episodes(
        4,
        completed=[True, True, False, True],
        distance_km=[1.0, 3.0, 0.5, 4.0],
        travel_time_s=[100.0, 300.0, 20.0, 400.0],
        collisions=[0, 1, 1, 0],
        energy_kwh_per_km=[0.2, 0.1, 0.4, 0.15],
        min_ttc_s=[2.0, math.inf, 1.0, np.nan],  # inf / NaN (stored None): no finite minimum
        lateral_jerk_p95=[1.0, 2.0, 3.0, 6.0],
    )
    assert endpoint_value(frame, "completion_rate") == 0.75
    # ratio of sums: 2 collisions in 8.5 km, not the mean of per-episode rates
    assert endpoint_value(frame, "collisions_per_1000km") == pytest.approx(2 / 8.5 * 1000)
    assert endpoint_value(frame, "travel_time_s") == pytest.approx(800 / 3)  # completed only
    kwh = 0.2 * 1.0 + 0.1 * 3.0 + 0.4 * 0.5 + 0.15 * 4.0
    assert endpoint_value(frame, "energy_kwh_per_km") == pytest.approx(kwh / 8.5)
    assert endpoint_value(frame, "min_ttc_s") == pytest.approx(1.5)
    assert endpoint_value(frame, "lateral_jerk_p95") == pytest.approx(3.0)
    assert math.isnan(endpoint_value(episodes(2, completed=False), "travel_time_s"))

    summary = summarize(frame, by="method", n_resamples=500, seed=1).set_index("endpoint")
    assert list(summary.index) == list(ENDPOINT_NAMES)
    for name in ("completion_rate", "collisions_per_1000km", "min_ttc_s"):
        direct = endpoint_ci(frame, name, n_resamples=500, seed=1)
        np.testing.assert_allclose(summary.loc[name, ["estimate", "low", "high"]], direct[:3])


def test_paired_difference_matches_hand_computation():
    a = pd.concat(
        [  # two training seeds on route seeds 0..4
            episodes(5, "arcrl", 0, completed=[1, 1, 0, 1, 1], travel_time_s=[10, 20, 99, 40, 50]),
            episodes(5, "arcrl", 1, completed=[1, 0, 0, 1, 1], travel_time_s=[30, 99, 99, 20, 50]),
        ]
    )
    b = episodes(4, "expert", None, completed=[0, 1, 0, 1], travel_time_s=[99, 30, 99, 20])
    diff = paired_difference(a, b, "completion_rate", key="route_seed", n_resamples=4000, seed=3)
    # shared route seeds 0..3: a per route 1, 0.5, 0, 1 (mean 0.625); b 0, 1, 0, 1 (0.5)
    assert diff.n_pairs == 4
    assert diff.a_value == pytest.approx(0.625) and diff.b_value == pytest.approx(0.5)
    assert diff.difference.estimate == pytest.approx(0.125)
    # with equal replication it is the bootstrap of the per-pair differences (same draws)
    per_pair = np.array([1.0, 0.5, 0.0, 1.0]) - np.array([0.0, 1.0, 0.0, 1.0])
    direct = bootstrap_ci(per_pair, np.mean, n_resamples=4000, seed=3)
    np.testing.assert_allclose(diff.difference, direct, atol=1e-12)

    # travel time over completed episodes: a (10+30+20+40+20)/5 = 24, b (30+20)/2 = 25
    travel = paired_difference(a, b, "travel_time_s", key="route_seed", n_resamples=500)
    assert travel.difference.estimate == pytest.approx(-1.0)
    both = paired_differences(a, b, ["completion_rate", "travel_time_s"], key="route_seed")
    assert both["completion_rate"].difference.estimate == pytest.approx(0.125)


def test_cluster_bootstrap_is_wider_when_scenarios_are_correlated():
    rng = np.random.default_rng(5)
    networks = np.repeat(np.arange(20), 50)

    def frame(spread: float) -> pd.DataFrame:
        p = np.clip(rng.normal(0.7, spread, 20), 0.05, 0.95)[networks]
        return episodes(len(networks), completed=rng.random(len(networks)) < p, network=networks)

    correlated = frame(0.15)
    iid = endpoint_ci(correlated, "completion_rate", n_resamples=4000, seed=1)
    clustered = cluster_bootstrap_ci(correlated, "completion_rate", n_resamples=4000, seed=1)
    assert clustered.estimate == iid.estimate
    assert (clustered.high - clustered.low) > 1.8 * (iid.high - iid.low)  # measured 2.4x

    independent = frame(0.0)  # no scenario effect: about the same width
    iid = endpoint_ci(independent, "completion_rate", n_resamples=4000, seed=1)
    clustered = cluster_bootstrap_ci(independent, "completion_rate", "network", n_resamples=4000)
    assert 0.6 < (clustered.high - clustered.low) / (iid.high - iid.low) < 1.5  # measured 0.86


def test_permutation_test_exact_answers():
    assert permutation_test([1, 2, 3, 4, 5], [6, 7, 8, 9, 10]) == pytest.approx(2 / 252)
    assert permutation_test([1, 2, 3], [1, 2, 3]) == 1.0
    # 5 + 5 seeds: 252 splits, enumerated, so the seed does not matter
    assert permutation_test([1, 3, 2, 5, 4], [2, 4, 6, 3, 5], seed=1) == permutation_test(
        [1, 3, 2, 5, 4], [2, 4, 6, 3, 5], seed=2
    )
    with pytest.raises(ValueError):
        permutation_test([], [1.0])


@pytest.mark.parametrize(("seeds", "n_permutations"), [(5, 10_000), (12, 2_000)])
def test_permutation_test_rejects_at_nominal_rate_under_null(seeds, n_permutations):
    # 5 + 5 seeds: exact enumeration; 12 + 12 (2.7 M splits): random permutations
    rng = np.random.default_rng(seeds)
    p_values = [
        permutation_test(
            rng.normal(0.9, 0.02, seeds), rng.normal(0.9, 0.02, seeds), n_permutations, seed=rng
        )
        for _ in range(300)
    ]
    rate = np.mean(np.array(p_values) <= 0.05)
    assert 0.02 <= rate <= 0.09  # measured 0.060 (5 seeds) and 0.050 (12 seeds)


def test_permutation_test_has_power_under_a_clear_effect():
    rng = np.random.default_rng(1)
    p_values = [
        permutation_test(rng.normal(0.97, 0.01, 5), rng.normal(0.92, 0.01, 5), seed=rng)
        for _ in range(100)
    ]
    assert np.mean(np.array(p_values) <= 0.05) >= 0.95  # measured 1.0


def test_seed_summaries_feed_the_permutation_test():
    frame = pd.concat(
        [episodes(10, "sac", s, completed=np.arange(10) < 6 + s % 2) for s in range(4)]
    )
    summary = seed_summaries(frame, "completion_rate")
    assert summary.to_dict() == {0: 0.6, 1: 0.7, 2: 0.6, 3: 0.7}
    assert seed_summaries(episodes(3, "expert", None), "completion_rate").empty


def test_operational_superiority_verdicts():
    rng = np.random.default_rng(9)
    n = 400
    km = rng.uniform(1.8, 7.4, n)
    collisions = rng.poisson(0.02 * km)
    baseline = episodes(n, "sac", distance_km=km, completed=rng.random(n) < 0.80,
                        collisions=collisions)  # fmt: skip
    better = episodes(n, "arcrl", distance_km=km, completed=rng.random(n) < 0.95,
                      collisions=collisions)  # fmt: skip
    verdict = operationally_superior(better, baseline, n_resamples=2000)
    assert verdict.superior and bool(verdict)
    assert verdict.completion.difference.low > 0 and verdict.worse == ()

    riskier = better.assign(collisions=rng.poisson(0.2 * km))  # gain, but 10x collisions
    verdict = operationally_superior(riskier, baseline, n_resamples=2000)
    assert not verdict.superior
    assert verdict.completion.difference.low > 0
    assert verdict.worse == ("collisions_per_1000km",)
    assert any("collisions_per_1000km significantly worse" in r for r in verdict.reasons)

    closer = better.assign(min_ttc_s=1.0 + 0.1 * rng.random(n))  # min TTC lower: worse
    assert operationally_superior(closer, baseline, n_resamples=2000).worse == ("min_ttc_s",)

    same = baseline.assign(method="copy")  # no gain at all
    verdict = operationally_superior(same, baseline, n_resamples=2000)
    assert not verdict.superior and "no significant gain" in verdict.reasons[0]


def test_interval_formatting():
    assert Interval(0.931, 0.9, 0.96).format(2) == "0.93 [0.90, 0.96]"
    assert Interval(-0.0004, -0.003, 0.002).format(3, signed=True) == "+0.000 [-0.003, 0.002]"
    assert Interval(math.nan, math.nan, math.nan).format() == "n/a"
    assert Interval(0.1, 0.2, 0.3).excludes_zero() and not Interval(0.1, -0.2, 0.3).excludes_zero()
