"""Safety shield latency per 50 ms cycle (tubes + barriers + QP), median and p99.

Scenes of 8, 20 and 40 tracked vehicles around an ego at 12 m/s on a straight lane: a
stopped car ahead and seeded traffic on two crossing roads. Each cycle proposes a seeded,
smoothly varying action with strong acceleration, so most cycles need the QP (projected)
and some pass unchanged (accepted). Both QP back ends run the same scenes: the fast path
(persistent direct Clarabel) and cvxpy (DPP, Clarabel). Baseline in the same run: the bare
QP of the same size solved directly by Clarabel, without building tubes or barriers.
Targets on one core: fast path p99 <= 1 ms at 40 agents; cvxpy within the 4 ms budget.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from arcrl_sumo.perception.types import Track
from arcrl_sumo.shield import NOMINAL_COVARIANCE, LaneGeometry, Shield, ShieldConfig, ShieldInput
from arcrl_sumo.shield.qp import ClarabelProjection, padded
from arcrl_sumo.vehicle import VehicleModel, VehicleParams, VehicleState

CYCLES = 1500
AGENTS = (8, 20, 40)


def _percentiles(samples: list[float]) -> tuple[float, float]:
    ordered = sorted(samples)
    return statistics.median(ordered), ordered[int(0.99 * (len(ordered) - 1))]


def _scene(count: int, rng: np.random.Generator) -> tuple[Track, ...]:
    tracks = [Track("stopped", 35.0, 0.0, 0.0, 0.0, 0.0, 4.5, 1.8, covariance=NOMINAL_COVARIANCE)]
    for k in range(count - 1):
        if k % 2:  # along the ego's road, either direction, either lane
            direction = rng.choice([-1.0, 1.0])
            x, y = rng.uniform(-60.0, 70.0), (3.2 if direction < 0 else -3.2) * rng.choice([1, 2])
            vx, vy = direction * rng.uniform(0.0, 14.0), 0.0
        else:  # on the crossing road at x = 40
            direction = rng.choice([-1.0, 1.0])
            x, y = 40.0 + rng.choice([-1.6, 1.6]), rng.uniform(-60.0, 60.0)
            vx, vy = 0.0, direction * rng.uniform(0.0, 14.0)
        yaw = float(np.arctan2(vy, vx)) if vx or vy else 0.0
        tracks.append(Track(f"v{k}", x, y, vx, vy, yaw, 4.5, 1.8, covariance=NOMINAL_COVARIANCE))
    return tuple(tracks)


def _shield_samples(backend: str, count: int) -> dict:
    params = VehicleParams()
    shield = Shield(params, ShieldConfig(budget_s=1.0), backend=backend)  # no cycle is cut
    rng = np.random.default_rng(count)
    model = VehicleModel(params)
    samples, projected = [], []
    statuses: dict[str, int] = {}
    noise = np.zeros(2)
    for k in range(CYCLES):
        if k % 100 == 0:  # a fresh scene every 5 s
            ego = model.reset(VehicleState(vx_mps=12.0))
            lane = LaneGeometry.from_frenet(ego, params, 0.0, 0.0, 1.6)
            tracks = _scene(count, rng)
            shield.reset()
        noise = 0.9 * noise + 0.1 * rng.standard_normal(2)
        proposal = np.clip([0.3 * noise[0], 2.5 + 3.0 * noise[1]], [-0.6, -9.0], [0.6, 4.0])
        inp = ShieldInput(ego=model.state, tracks=tracks, lane=lane, time_s=0.05 * k)
        start = time.perf_counter()
        action, report = shield.filter(proposal, inp)
        elapsed = time.perf_counter() - start
        samples.append(elapsed)
        statuses[report.status] = statuses.get(report.status, 0) + 1
        if report.status == "projected":
            projected.append(elapsed)
        model.step(action)
    median, p99 = _percentiles(samples)
    p_median, p_p99 = _percentiles(projected) if projected else (float("nan"),) * 2
    return {
        "median": median,
        "p99": p99,
        "projected_median": p_median,
        "projected_p99": p_p99,
        "statuses": statuses,
    }


def _bare_samples(rows: int) -> list[float]:
    config = ShieldConfig()
    solver = ClarabelProjection(rows, (config.weight_steer_rate, config.weight_accel), 1e3)
    rng = np.random.default_rng(0)
    lower, upper = np.array([-0.6, -9.81]), np.array([0.6, 4.0])
    samples = []
    for _ in range(CYCLES):
        g, r = padded(rng.normal(size=(rows, 2)), rng.normal(size=rows), rows)
        proposal = rng.uniform(lower, upper)
        start = time.perf_counter()
        solver.solve(proposal, g, r, lower, upper)
        samples.append(time.perf_counter() - start)
    return samples


def run() -> dict:
    rows = []
    bare_median, bare_p99 = _percentiles(_bare_samples(ShieldConfig().rows))
    for backend, target in (("fast", 1.0), ("cvxpy", 4.0)):
        for count in AGENTS:
            s = _shield_samples(backend, count)
            rows.append(
                {
                    "case": f"{backend}, {count} agents",
                    "median_ms": round(1e3 * s["median"], 3),
                    "p99_ms": round(1e3 * s["p99"], 3),
                    "projected_median_ms": round(1e3 * s["projected_median"], 3),
                    "projected_p99_ms": round(1e3 * s["projected_p99"], 3),
                    "target_p99_ms": target if count == 40 else "",
                    "over_bare_qp": round(s["median"] / bare_median, 1),
                    "accepted/projected/replaced": "/".join(
                        str(s["statuses"].get(k, 0)) for k in ("accepted", "projected", "replaced")
                    ),
                }
            )
    rows.append(
        {
            "case": "baseline: bare QP, direct Clarabel",
            "median_ms": round(1e3 * bare_median, 3),
            "p99_ms": round(1e3 * bare_p99, 3),
            "projected_median_ms": "",
            "projected_p99_ms": "",
            "target_p99_ms": "",
            "over_bare_qp": 1.0,
            "accepted/projected/replaced": "",
        }
    )
    return {
        "name": "shield",
        "notes": f"{CYCLES} cycles per case, wall time of Shield.filter (track arrays, margins, "
        "tubes, barriers, SQP solves, report); the bare QP has the same rows and box",
        "rows": rows,
    }
