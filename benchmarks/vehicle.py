"""Ego vehicle cost per 50 ms control cycle (all substeps), median and p99.

Baselines measured in the same run: a minimal pure-Python kinematic bicycle step (the
floor of any Python vehicle model) and one SUMO step (``libsumo.simulationStep``) of a
signalised intersection with traffic, the other half of every co-simulation cycle.
Target: <= 100 us per cycle on one core.
"""

from __future__ import annotations

import math
import random
import statistics
import time

import libsumo

from arcrl_sumo.networks.library import LIBRARY_ROOT
from arcrl_sumo.vehicle import VehicleModel, VehicleParams, VehicleState

CYCLES = 20_000
DT = 0.05


def _percentiles(samples: list[float]) -> tuple[float, float]:
    ordered = sorted(samples)
    return statistics.median(ordered), ordered[int(0.99 * (len(ordered) - 1))]


def _kinematic_step(state: list[float], steer: float, accel: float) -> None:
    x, y, yaw, v = state
    length = 2.8
    state[0] = x + v * math.cos(yaw) * DT
    state[1] = y + v * math.sin(yaw) * DT
    state[2] = yaw + v * math.tan(steer) / length * DT
    state[3] = max(0.0, v + accel * DT)


def _ego_samples(params: VehicleParams, mu: float) -> list[float]:
    rng = random.Random(0)
    model = VehicleModel(params)
    model.reset(VehicleState(vx_mps=15.0))
    samples = []
    for k in range(CYCLES):
        if k % 400 == 0:  # keep the speed in the scenarios' range
            model.reset(VehicleState(vx_mps=rng.uniform(0.0, 35.0)))
        action = (rng.uniform(-0.3, 0.3), rng.uniform(-8.0, 3.0))
        start = time.perf_counter()
        model.step(action, DT, mu=mu, grade=0.02)
        samples.append(time.perf_counter() - start)
    return samples


def _sumo_samples() -> list[float]:
    net = LIBRARY_ROOT / "intersections" / "x4_signal_fixed_2x2.net.xml"
    libsumo.start(
        [
            "sumo",
            "-n",
            str(net),
            "--step-length",
            str(DT),
            "--no-step-log",
            "true",
            "--no-warnings",
            "true",
        ]
    )
    try:
        routes = [
            ("C_L0_C", "C_C_L2"),
            ("C_L2_C", "C_C_L0"),
            ("C_L1_C", "C_C_L3"),
            ("C_L3_C", "C_C_L1"),
        ]
        for k, edges in enumerate(routes):
            libsumo.route.add(f"r{k}", list(edges))
        for k in range(400):
            libsumo.vehicle.add(f"v{k}", f"r{k % 4}", depart=str(k * 1.5), departLane="best")
        samples = []
        for _ in range(4000):
            start = time.perf_counter()
            libsumo.simulationStep()
            samples.append(time.perf_counter() - start)
        return samples
    finally:
        libsumo.close()


def run() -> dict:
    rows = []
    kin_state = [0.0, 0.0, 0.0, 15.0]
    kin = []
    for _ in range(CYCLES):
        start = time.perf_counter()
        _kinematic_step(kin_state, 0.01, 0.1)
        kin.append(time.perf_counter() - start)
    kin_median, kin_p99 = _percentiles(kin)
    sumo_median, sumo_p99 = _percentiles(_sumo_samples())
    for label, params, mu in [
        ("ego, ABS on, mu 1.0", VehicleParams(), 1.0),
        ("ego, ABS on, mu 0.4", VehicleParams(), 0.4),
    ]:
        median, p99 = _percentiles(_ego_samples(params, mu))
        rows.append(
            {
                "case": label,
                "substeps": params.substeps,
                "median_us": round(1e6 * median, 1),
                "p99_us": round(1e6 * p99, 1),
                "target_us": 100.0,
                "over_kinematic_step": round(median / kin_median, 1),
                "over_sumo_step": round(median / sumo_median, 3),
            }
        )
    rows.append(
        {
            "case": "baseline: kinematic bicycle step",
            "substeps": 1,
            "median_us": round(1e6 * kin_median, 2),
            "p99_us": round(1e6 * kin_p99, 2),
            "target_us": "",
            "over_kinematic_step": 1.0,
            "over_sumo_step": round(kin_median / sumo_median, 4),
        }
    )
    rows.append(
        {
            "case": "baseline: SUMO step, 4-leg signal + traffic",
            "substeps": "",
            "median_us": round(1e6 * sumo_median, 1),
            "p99_us": round(1e6 * sumo_p99, 1),
            "target_us": "",
            "over_kinematic_step": round(sumo_median / kin_median, 1),
            "over_sumo_step": 1.0,
        }
    )
    return {
        "name": "vehicle",
        "notes": f"{CYCLES} control cycles of {DT} s with seeded random actions, speeds 0-35 m/s; "
        "time per cycle includes all substeps and the state dataclass",
        "rows": rows,
    }
