"""Linear probes of the context (``arcrl probe``): the read-out's known answers, the report."""

from __future__ import annotations

import math

import numpy as np
import pytest

from arcrl_sumo.analysis import probes
from arcrl_sumo.analysis.probes import balanced_accuracy, fit_probe
from arcrl_sumo.experiment import probe


def test_balanced_accuracy_is_the_mean_of_the_two_recalls():
    y = np.array([0, 0, 0, 0, 1, 1])
    predicted = np.array([0, 0, 0, 1, 1, 0])
    assert balanced_accuracy(y, predicted) == pytest.approx((3 / 4 + 1 / 2) / 2)
    assert math.isnan(balanced_accuracy(np.zeros(3), np.zeros(3)))


def test_the_probe_reaches_the_bayes_accuracy_of_two_gaussians_whatever_the_class_shares():
    # N(-1, 1) against N(+1, 1) in the first feature, noise in the second: the Bayes rule
    # splits at 0 and each class's recall is Phi(1) = 0.8413; 4x more of one class must not
    # move the class-balanced boundary.
    rng = np.random.default_rng(0)
    n0, n1 = 40_000, 10_000
    x = np.vstack([
        np.column_stack([rng.normal(-1, 1, n0), rng.normal(0, 5, n0)]),
        np.column_stack([rng.normal(1, 1, n1), rng.normal(0, 5, n1)]),
    ])  # fmt: skip
    y = np.r_[np.zeros(n0), np.ones(n1)].astype(int)
    fitted = fit_probe(x, y)
    boundary = -fitted.bias * fitted.std[0] / fitted.weights[0] + fitted.mean[0]
    assert boundary == pytest.approx(0.0, abs=0.05)
    assert abs(fitted.weights[1]) < 0.05 * abs(fitted.weights[0])
    phi1 = 0.5 * (1 + math.erf(1 / math.sqrt(2)))
    assert balanced_accuracy(y, fitted.predict(x)) == pytest.approx(phi1, abs=0.01)
    with pytest.raises(ValueError, match="both classes"):
        fit_probe(x[:5], np.zeros(5))


def _trace(condition, timing, index, level, u0=0.02, friction=0.9, seed=0):
    # decisions every 2 steps from 0 to onset + 12 s; the posterior mean sits at `level`
    # in its first dimension from 1 s after the onset on (nominal: 0), with noise
    rng = np.random.default_rng(seed)
    onset = 400 if timing == "mid" else 0
    steps = list(range(0, onset + 240, 2))
    t = (np.array(steps) - onset) / 20.0
    shown = np.where(t >= 1.0, level, 0.0)
    mean = np.column_stack([shown + rng.normal(0, 0.3, len(t)), rng.normal(0, 1, len(t))])
    u = np.where((t >= 0) & (t < 2), u0 * 3, u0)
    gates = np.tile([0.7, 0.1, 0.1, 0.1] if level == 0 else [0.1, 0.1, 0.7, 0.1], (len(t), 1))
    fired = ((t >= 0.5) & (t < 0.6)).astype(float) if level else np.zeros(len(t))
    return {
        "condition": condition, "timing": timing, "index": index, "network": "n",
        "outcome": "step_limit", "onset_step": onset, "friction": friction, "step": steps,
        "t_s": t.tolist(), "experts": ["free_flow", "dense_interaction", "low_friction",
                                       "degraded_perception"],
        "mean": mean.tolist(), "u": u.tolist(), "gates": gates.tolist(), "fired": fired.tolist(),
        "observed": np.column_stack([np.where(t >= 0, level, 0.0), rng.normal(0, 1, len(t))]
                                    ).tolist(),
    }  # fmt: skip


def test_the_report_separates_a_visible_context_and_not_an_invisible_one():
    traces, seed = [], 0
    for timing in probes.TIMINGS:
        for index in range(6):
            for condition, level in (("nominal", 0), ("weather", 2.0), ("behaviour", 0),
                                     ("sensor", 2.0)):  # fmt: skip
                seed += 1
                traces.append(_trace(condition, timing, index, level, seed=seed))
    for index in range(6):  # friction: invisible (the same posterior for low and high)
        seed += 1
        traces.append(_trace("friction", "start", index, 0, friction=0.4 + 0.1 * index, seed=seed))
    result = probes.report(traces)
    weather = result["probes"]["weather/start"]
    assert weather["meets_target"] and weather["target_accuracy"] > 0.95
    assert result["probes"]["sensor/mid"]["bins"]["5-10s"]["balanced_accuracy"] > 0.95
    # before the context shows (0-1 s) the probe cannot know
    assert weather["bins"]["0-1s"]["balanced_accuracy"] < 0.7
    behaviour = result["probes"]["behaviour/mid"]
    assert not behaviour["meets_target"] and behaviour["target_accuracy"] < 0.7
    friction = result["friction"]
    assert (friction["low_episodes"], friction["high_episodes"]) == (2, 2)
    u = result["uncertainty"]["weather"]
    assert u["u_0_1s"] == pytest.approx(0.06) and u["u_10_11s"] == pytest.approx(0.02)
    assert u["higher_early"] == u["episodes"] == 6
    gates = result["gates"]
    assert gates["mean"]["weather"] == pytest.approx([0.1, 0.1, 0.7, 0.1])
    assert gates["mean"]["nominal"] == pytest.approx([0.7, 0.1, 0.1, 0.1])
    low_friction = gates["specialisation"]["weather"]
    assert low_friction["difference"] == pytest.approx(0.6) and low_friction["higher"]
    assert gates["specialisation"]["behaviour"]["ci95"] == pytest.approx([0.0, 0.0])
    # the observation baseline: here the observed scalars carry the condition only in
    # the first column, from the onset on
    assert result["probes"]["sensor/start"]["observation_baseline"]["target_accuracy"] > 0.95
    assert result["detector"]["weather"] == {"episodes": 6, "before_10s": 0, "after_10s": 6}
    text = probes.format_report(result)
    assert "weather/start" in text and "low_friction" in text


def test_the_probe_families_realise_each_condition_from_its_onset():
    nominal = probe.probe_family("nominal", "start")
    assert nominal.categories == ("towns",) and nominal.shift.name == "nominal"
    mid = probe.probe_family("sensor", "mid")
    assert (mid.shift.name, mid.shift.at_step) == ("sensor", probe.MID_STEP)
    assert probe.probe_family("weather", "start").shift.at_step is None
    dry = probe.probe_family("friction", "start")
    assert (dry.weather.friction.low, dry.weather.friction.high) == (0.38, 1.0)
    assert dry.weather.rain_intensity.high == 0.0
    tasks = probe.plan("ck.pt", episodes=3, seed=10)
    assert len(tasks) == 3 * (len(probe.CONDITIONS) * 2 + 2)
    assert sorted({t.index for t in tasks if t.condition != "friction"}) == [10, 11, 12]
    with pytest.raises(ValueError, match="condition"):
        probe.probe_family("fog", "start")


def test_probe_refuses_a_file_that_is_not_a_context_checkpoint(tmp_path):
    from helpers import run_cli

    bogus = tmp_path / "checkpoint.pt"
    bogus.write_bytes(b"not a checkpoint")
    result = run_cli("probe", "--checkpoint", str(bogus), "--episodes", "1")
    assert result.returncode == 2
    assert "not a training checkpoint" in result.stderr and "Traceback" not in result.stderr
