"""Full environment step (SUMO + ego + observation + reward) against a raw SUMO step.

Busy towns: nominal-urban eval episodes at the top of the demand range (1,180 veh/h per
approach) with the demand corridor widened to 1 km ahead of the ego (``lookahead_m``) and a
2-minute warm-up, so that 100 to 200 vehicles are in the simulation.

The baseline is measured in the same run and the same simulation: after timing
``DriveEnv.step`` (the expert choosing actions, its time excluded), the same SUMO keeps
running with ``simulationStep`` alone (the ego standing where it was, the demand still
flowing, untimed), so both see similar traffic. Targets: a full step costs at most 2x the
raw SUMO step, and >= 1,000 control steps/s on one core.
"""

from __future__ import annotations

import dataclasses
import statistics
import time

from arcrl_sumo.control.base import make
from arcrl_sumo.env import DriveEnv, EpisodeInfo
from arcrl_sumo.sim.episode import episode_source

CASES = [
    ("grid_regular", 2, "truth"),
    ("old_town", 0, "truth"),
    ("radial_ring", 1, "truth"),
    ("grid_regular", 2, "fused"),
]
"""(network, episode index, perception): ``truth`` is the issue's environment step (ground
truth through the perception interface); ``fused`` adds the onboard fusion stack."""
RATE_VEH_H = 1180.0
LOOKAHEAD_M = 1000.0
WARMUP_S = 120.0
STEPS = 1500
WARM_STEPS = 100


def _busy(network: str):
    base = episode_source("nominal-urban", network)

    def source(split: str, index: int) -> EpisodeInfo:
        info = base(split, index)
        traffic = dataclasses.replace(
            info.setup.traffic, urban_rate_veh_h=RATE_VEH_H, lookahead_m=LOOKAHEAD_M
        )
        setup = dataclasses.replace(info.setup, traffic=traffic, warmup_s=WARMUP_S)
        return dataclasses.replace(info, setup=setup)

    return source


def _case(network: str, index: int, perception: str) -> dict:
    env = DriveEnv(episode_source=_busy(network), split="eval", perception=perception)
    expert = make("expert")
    obs, info = env.reset(seed=index)
    expert.reset(info["episode"])
    env_times, vehicles = [], []
    steps = 0
    while steps < STEPS + WARM_STEPS:
        action = expert.act(obs, info)
        start = time.perf_counter()
        obs, _, terminated, truncated, info = env.step(action)
        elapsed = time.perf_counter() - start
        steps += 1
        if steps > WARM_STEPS:
            env_times.append(elapsed)
            vehicles.append(env.sim.api.vehicle.getIDCount())
        if terminated or truncated:
            obs, info = env.reset(seed=index)
            expert.reset(info["episode"])
    api = env.sim.api
    raw_times, raw_vehicles = [], []
    ego_s = env.world.front_s_m
    for _ in range(STEPS):
        env.sim.traffic.step(ego_s)  # keep the same demand flowing (not timed)
        start = time.perf_counter()
        api.simulationStep()
        raw_times.append(time.perf_counter() - start)
        raw_vehicles.append(api.vehicle.getIDCount())
    env.close()
    env_mean, raw_mean = statistics.fmean(env_times), statistics.fmean(raw_times)
    # Medians as well: the machines are shared, and a few preempted steps move the means.
    env_median, raw_median = statistics.median(env_times), statistics.median(raw_times)
    return {
        "network": network,
        "perception": perception,
        "vehicles_mean": round(statistics.fmean(vehicles), 1),
        "raw_vehicles_mean": round(statistics.fmean(raw_vehicles), 1),
        "env_step_us": round(1e6 * env_mean, 1),
        "raw_sumo_step_us": round(1e6 * raw_mean, 1),
        "overhead_us": round(1e6 * (env_mean - raw_mean), 1),
        "env_over_raw": round(env_mean / raw_mean, 2),
        "median_over_raw": round(env_median / raw_median, 2),
        "env_steps_per_s": round(1.0 / env_mean),
        "raw_steps_per_s": round(1.0 / raw_mean),
    }


def run() -> dict:
    return {
        "name": "sim",
        "notes": f"mean over {STEPS} steps after {WARM_STEPS} warm-up steps; nominal-urban eval "
        f"episodes at {RATE_VEH_H:.0f} veh/h per approach, demand {LOOKAHEAD_M:.0f} m ahead, "
        f"{WARMUP_S:.0f} s warm-up; expert controller time excluded; median_over_raw is the "
        "ratio of the medians (robust to preempted steps); target env_over_raw <= 2",
        "rows": [_case(*case) for case in CASES],
    }
