"""Perception cost per 50 ms control cycle (sensor models + fusion), median and p99.

Agents are placed at random within the co-simulation's context radius (70 m) and driven at
constant velocity; the ego drives east. Two sensor conditions: nominal, and the
combined-shift corruption (frame loss, low light, blur, lidar dropout, rain with ghosts,
fog). Baseline measured in the same run: one textbook numpy Kalman predict + update of a
single 4-state track (what a per-track loop would pay per object and sensor).
Target: <= 1000 us per cycle with 20 agents on one core.
"""

from __future__ import annotations

import math
import random
import statistics
import time

import numpy as np

from arcrl_sumo.perception import NOMINAL, FusionStack, SensorSettings
from arcrl_sumo.sim.world import Agent

CYCLES = 3000
DT = 0.05
AGENT_COUNTS = (8, 20, 40)
CORRUPTED = SensorSettings(
    camera_dropout=0.2,
    camera_luminance=0.6,
    camera_blur=0.35,
    lidar_dropout_scale=0.5,
    rain_intensity=0.8,
    visibility_m=400.0,
)


def _percentiles(samples: list[float]) -> tuple[float, float]:
    ordered = sorted(samples)
    return statistics.median(ordered), ordered[int(0.99 * (len(ordered) - 1))]


def _samples(settings: SensorSettings, count: int) -> list[float]:
    rng = random.Random(count)
    start = []
    for k in range(count):
        r, b = rng.uniform(5.0, 70.0), rng.uniform(-math.pi, math.pi)
        yaw = rng.choice((0.0, math.pi, 0.5 * math.pi, -0.5 * math.pi))
        start.append((f"v{k}", r * math.cos(b), r * math.sin(b), yaw, rng.uniform(0.0, 15.0)))
    stack = FusionStack(settings, seed=count)
    samples = []
    for step in range(CYCLES):
        t = step * DT
        ego_x = 10.0 * t
        agents = [
            Agent(
                vid,
                ego_x + x + (v * math.cos(yaw) - 10.0) * (t % 10.0),
                y + v * math.sin(yaw) * (t % 10.0),
                yaw,
                v,
                4.6,
                1.85,
                "passenger",
            )
            for vid, x, y, yaw, v in start
        ]
        began = time.perf_counter()
        stack.update(agents, ego_x, 0.0, 0.0, (1.7, 1.8, 0.002), ("G", 60.0), DT)
        samples.append(time.perf_counter() - began)
    return samples


def _kalman_baseline() -> list[float]:
    f = np.eye(4)
    f[0, 2] = f[1, 3] = DT
    q = 0.01 * np.eye(4)
    h = np.eye(2, 4)
    r = 0.05 * np.eye(2)
    x, p = np.zeros(4), np.eye(4)
    samples = []
    for k in range(CYCLES):
        z = np.array([0.5 * k * DT, 0.0])
        began = time.perf_counter()
        x = f @ x
        p = f @ p @ f.T + q
        s = h @ p @ h.T + r
        gain = p @ h.T @ np.linalg.inv(s)
        x = x + gain @ (z - h @ x)
        p = (np.eye(4) - gain @ h) @ p
        samples.append(time.perf_counter() - began)
    return samples


def run() -> dict:
    base_median, base_p99 = _percentiles(_kalman_baseline())
    rows = []
    for label, settings in (("nominal", NOMINAL), ("corrupted", CORRUPTED)):
        for count in AGENT_COUNTS:
            median, p99 = _percentiles(_samples(settings, count))
            rows.append(
                {
                    "case": f"{label}, {count} agents",
                    "median_us": round(1e6 * median, 1),
                    "p99_us": round(1e6 * p99, 1),
                    "target_us": 1000.0 if count == 20 else "",
                    "over_single_kf": round(median / base_median, 1),
                }
            )
    rows.append(
        {
            "case": "baseline: numpy KF predict + update, 1 track",
            "median_us": round(1e6 * base_median, 2),
            "p99_us": round(1e6 * base_p99, 2),
            "target_us": "",
            "over_single_kf": 1.0,
        }
    )
    return {
        "name": "perception",
        "notes": f"{CYCLES} cycles of {DT} s per case: FusionStack.update (lidar, camera, "
        "occlusion, ghosts, tracks, lane, signal); agents at random within 70 m",
        "rows": rows,
    }
