"""Safety shield latency per 50 ms cycle (tubes + barriers + QP), median and p99.

Scenes of 8, 20 and 40 tracked vehicles around an ego at 12 m/s on a straight lane: a car
35 m ahead and seeded traffic on two crossing roads. Two cases per scene size:

- **worst**: the car ahead is stopped and each cycle proposes a seeded, smoothly varying
  action with strong acceleration, so almost every cycle needs the QP (projected), often
  with SQP re-linearisations;
- **typical**: the car ahead drives at the ego's speed, the traffic moves on at its
  velocity (crossing traffic waits), and the proposals are gentle, so the proposal
  satisfies every barrier and passes unchanged (accepted: no QP).

The typical rows time the cycles that accept the proposal without a QP (the status counts
show all cycles).
Both QP back ends run the same scenes: the fast path (persistent direct Clarabel) and cvxpy
(DPP, Clarabel). References in the same run: the bare QP of the same size solved by
Clarabel directly and through cvxpy, without building tubes or barriers; their difference
is cvxpy's overhead per solve. Times are wall time of ``Shield.filter``; ``p99_cpu_ms`` is
the thread's CPU time (what the shield's budget is checked on), which leaves out
preemption by other processes on a shared machine. Building a shield (outside the timed
cycles, once per case) compiles or loads its numba kernels and warms them up.
Targets on one core: fast path p99 <= 1 ms at 40 agents; cvxpy within the 4 ms budget.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

import numpy as np

from arcrl_sumo.perception.types import Track
from arcrl_sumo.shield import NOMINAL_COVARIANCE, LaneGeometry, Shield, ShieldConfig, ShieldInput
from arcrl_sumo.shield.qp import ClarabelProjection, CvxpyProjection, padded
from arcrl_sumo.vehicle import VehicleModel, VehicleParams, VehicleState

CYCLES = 1500
AGENTS = (8, 20, 40)
CASES = ("worst", "typical")
TARGET_P99_MS = {"fast": 1.0, "cvxpy": 4.0}
EGO_SPEED_MPS = 12.0
DT_S = 0.05


def _percentiles(samples: list[float]) -> tuple[float, float]:
    ordered = sorted(samples)
    return statistics.median(ordered), ordered[int(0.99 * (len(ordered) - 1))]


def _scene(count: int, rng: np.random.Generator, case: str) -> tuple[Track, ...]:
    """The car ahead and traffic; in the typical case the crossing traffic waits."""
    lead_speed = 0.0 if case == "worst" else EGO_SPEED_MPS
    tracks = [
        Track("ahead", 35.0, 0.0, lead_speed, 0.0, 0.0, 4.5, 1.8, covariance=NOMINAL_COVARIANCE)
    ]
    for k in range(count - 1):
        direction = rng.choice([-1.0, 1.0])
        if k % 2:  # along the ego's road, either direction, either lane
            x, y = rng.uniform(-60.0, 70.0), (3.2 if direction < 0 else -3.2) * rng.choice([1, 2])
            vx, vy = direction * rng.uniform(0.0, 14.0), 0.0
        elif case == "worst":  # on the crossing road at x = 40
            x, y = 40.0 + rng.choice([-1.6, 1.6]), rng.uniform(-60.0, 60.0)
            vx, vy = 0.0, direction * rng.uniform(0.0, 14.0)
        else:  # waiting on the crossing road, facing the junction
            x, y = 40.0 + rng.choice([-1.6, 1.6]), direction * rng.uniform(15.0, 60.0)
            vx, vy = 0.0, 0.0
        yaw = float(np.arctan2(vy, vx)) if vx or vy else 0.0
        if case != "worst" and k % 2 == 0:
            yaw = -float(np.sign(y)) * np.pi / 2.0
        tracks.append(Track(f"v{k}", x, y, vx, vy, yaw, 4.5, 1.8, covariance=NOMINAL_COVARIANCE))
    return tuple(tracks)


def _proposal(case: str, noise: np.ndarray, ego: VehicleState) -> np.ndarray:
    if case == "worst":  # strong acceleration towards the stopped car
        return np.clip([0.3 * noise[0], 2.5 + 3.0 * noise[1]], [-0.6, -9.0], [0.6, 4.0])
    # Cruising: lane keeping on the lane along y = 0 and a gently varying acceleration.
    target = -0.05 * ego.y_m - 0.5 * ego.yaw_rad
    return np.array([np.clip(4.0 * (target - ego.steer_rad), -0.3, 0.3), 0.3 * noise[1]])


def _shield_samples(backend: str, count: int, case: str) -> dict:
    params = VehicleParams()
    shield = Shield(params, ShieldConfig(budget_s=1.0), backend=backend)  # no cycle is cut
    rng = np.random.default_rng(count)
    model = VehicleModel(params)
    wall, cpu, accepted_wall, accepted_cpu = [], [], [], []
    statuses: dict[str, int] = {}
    noise = np.zeros(2)
    for k in range(CYCLES):
        if k % 100 == 0:  # a fresh scene every 5 s
            ego = model.reset(VehicleState(vx_mps=EGO_SPEED_MPS))
            lane = LaneGeometry.from_frenet(ego, params, 0.0, 0.0, 1.6)
            tracks = _scene(count, rng, case)
            shield.reset()
        elif case == "typical":  # the traffic moves on (the worst case keeps it frozen)
            tracks = tuple(
                replace(t, x_m=t.x_m + DT_S * t.vx_mps, y_m=t.y_m + DT_S * t.vy_mps) for t in tracks
            )
        noise = 0.9 * noise + 0.1 * rng.standard_normal(2)
        inp = ShieldInput(ego=model.state, tracks=tracks, lane=lane, time_s=DT_S * k)
        proposal = _proposal(case, noise, model.state)
        start, cpu_start = time.perf_counter(), time.thread_time()
        action, report = shield.filter(proposal, inp)
        cpu.append(time.thread_time() - cpu_start)
        wall.append(time.perf_counter() - start)
        statuses[report.status] = statuses.get(report.status, 0) + 1
        if report.status == "accepted" and report.solve_time_s == 0.0:  # no QP
            accepted_wall.append(wall[-1])
            accepted_cpu.append(cpu[-1])
        model.step(action)
    if case == "typical":  # the latency of a proposal accepted as it is
        wall, cpu = accepted_wall, accepted_cpu
    median, p99 = _percentiles(wall)
    return {"median": median, "p99": p99, "p99_cpu": _percentiles(cpu)[1], "statuses": statuses}


def _bare_samples(solver_cls, rows: int) -> list[float]:
    config = ShieldConfig()
    solver = solver_cls(rows, (config.weight_steer_rate, config.weight_accel), 1e3)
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


def _row(case: str, median: float, p99: float, p99_cpu, target, bare: float, statuses) -> dict:
    return {
        "case": case,
        "median_ms": round(1e3 * median, 3),
        "p99_ms": round(1e3 * p99, 3),
        "p99_cpu_ms": round(1e3 * p99_cpu, 3) if p99_cpu is not None else "",
        "target_p99_ms": target,
        "over_bare_qp": round(median / bare, 1),
        "accepted/projected/replaced": "/".join(
            str(statuses.get(k, 0)) for k in ("accepted", "projected", "replaced")
        )
        if statuses
        else "",
    }


def run() -> dict:
    rows_qp = ShieldConfig().rows
    bare_median, bare_p99 = _percentiles(_bare_samples(ClarabelProjection, rows_qp))
    cvxpy_median, cvxpy_p99 = _percentiles(_bare_samples(CvxpyProjection, rows_qp))
    rows = []
    for backend in ("fast", "cvxpy"):
        for count in AGENTS:
            for case in CASES:
                s = _shield_samples(backend, count, case)
                target = TARGET_P99_MS[backend] if count == AGENTS[-1] else ""
                rows.append(
                    _row(
                        f"{backend}, {case}, {count} agents",
                        s["median"],
                        s["p99"],
                        s["p99_cpu"],
                        target,
                        bare_median,
                        s["statuses"],
                    )
                )
    rows.append(
        _row(
            "reference: bare QP, direct Clarabel", bare_median, bare_p99, None, "", bare_median, {}
        )
    )
    rows.append(
        _row("reference: bare QP, cvxpy", cvxpy_median, cvxpy_p99, None, "", bare_median, {})
    )
    overhead = 1e3 * (cvxpy_median - bare_median)
    return {
        "name": "shield",
        "notes": f"{CYCLES} cycles per case, wall time of Shield.filter (track arrays, margins, "
        "tubes, barriers, SQP solves, report); p99_cpu_ms: the thread's CPU time; the bare "
        f"QPs have the same rows and box; cvxpy overhead per solve: {overhead:.2f} ms "
        "(median, over the direct Clarabel solve)",
        "rows": rows,
    }
