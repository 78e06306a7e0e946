"""The unannounced mid-episode shift: friction, SUMO traffic parameters and perception."""

import statistics

import pytest

from arcrl_sumo.control.base import make
from arcrl_sumo.env import DriveEnv
from arcrl_sumo.sim.traffic import weather_attributes


def _mean(rows, key, lo, hi):
    return statistics.fmean(r[key] for r in rows[lo:hi] if r[key] is not None)


def test_weather_attributes_scale_braking_headway_and_speed():
    dry = {"decel": "4.5", "emergencyDecel": "9", "accel": "2.6", "tau": "1.2", "speedFactor": "1"}
    assert weather_attributes(dry, 1.0) == dry
    wet = {k: float(v) for k, v in weather_attributes(dry, 0.5).items()}
    assert wet["decel"] == pytest.approx(2.25) and wet["emergencyDecel"] == pytest.approx(4.5)
    assert wet["accel"] == pytest.approx(2.6 * 0.75, rel=1e-3)
    assert wet["tau"] == pytest.approx(1.8) and wet["speedFactor"] == pytest.approx(0.875)
    with pytest.raises(ValueError, match="friction"):
        weather_attributes(dry, 0.0)


def test_combined_shift_switches_friction_traffic_and_sensors_at_its_step():
    env = DriveEnv(family="combined-shift", split="eval")
    expert = make("expert")
    try:
        obs, info = env.reset(seed=0)
        setup = info["episode"].setup
        at = setup.shift_at_step
        assert at == 400 and setup.shift_friction < 0.82 and setup.traffic.shift is not None
        expert.reset(info["episode"])
        rows = []
        for _ in range(at + 200):
            obs, _, terminated, truncated, info = env.step(expert.act(obs, info["context"]))
            rows.append(env.step_log())
            assert not (terminated or truncated), info["metrics"].outcome
    finally:
        env.close()
    # The step log shows the switch exactly at the configured step (row k is step k + 1).
    assert rows[at - 1]["step"] == at
    assert all(r["friction"] == 1.0 for r in rows[: at - 1])
    assert all(r["friction"] == setup.shift_friction for r in rows[at - 1 :])
    assert not rows[at - 2]["shifted"] and rows[at - 1]["shifted"]
    # SUMO vehicle parameters of the traffic around the ego: less braking, longer headways.
    before, after = (at - 100, at - 1), (at + 50, at + 200)
    assert _mean(rows, "traffic_decel_mean", *after) < 0.85 * _mean(
        rows, "traffic_decel_mean", *before
    )
    assert _mean(rows, "traffic_tau_mean", *after) > 1.2 * _mean(rows, "traffic_tau_mean", *before)
    # Perception confidences respond to the corruption itself.
    assert _mean(rows, "lane_confidence", *after) < 0.8 * _mean(rows, "lane_confidence", *before)
    assert _mean(rows, "track_std_mean_m", *after) > _mean(rows, "track_std_mean_m", *before)
