"""The runtime controller's closed-loop cycle and its asynchronous adaptation.

**Cycle** rows: one 50 ms cycle of :class:`~arcrl_sumo.control.runtime.ARCRLController`
(the window update and context estimate, the gated experts, the residual interface's base
driver, the shield) at 8, 20 and 40 tracked agents, median and p99 of wall time on one
torch thread. The observation holds min(agents, 12) agent slots (more do not reach the
policy); the shield sees every agent, in the scenes of ``benchmarks/shield.py`` (the
typical case: moving traffic; the proposals are the untrained policy's on random
observations, so the shield projects often). The policy's and the shield's parts of the
same cycles are reported beside them (each part's own median and p99). Networks at the
`small` profile's size (256 x 256, the multi-head cost critic), untrained (the cost does not
depend on the weights). Goal: p99 <= 3 ms at 40 agents.

**Adaptation** rows: a trip replayed in real time (one cycle every 50 ms) with adaptation
open throughout, in the ``cpu`` budget mode (a candidate over its 120 ms of thread CPU
time, or unfinished after its 0.5 s period, is discarded), against the same trip with
adaptation off: the cycle's median and p99 in each (the issue's bar: p99 on within 10% of
off), the candidates' measured time (median, p99) and the share discarded for overrun.
"""

from __future__ import annotations

import statistics
import sys
import time
from dataclasses import replace

import numpy as np
import torch

from arcrl_sumo.agents import ARCRL, ARCRLConfig
from arcrl_sumo.contract import CONTROL_PERIOD_S, OBSERVATION_SIZE
from arcrl_sumo.control.interface import ActionInterface
from arcrl_sumo.control.runtime import ARCRLController, RuntimeConfig
from arcrl_sumo.shield import LaneGeometry, ShieldInput
from arcrl_sumo.vehicle import VehicleModel, VehicleParams, VehicleState
from benchmarks.policy import _observations
from benchmarks.shield import EGO_SPEED_MPS, _scene

HIDDEN = (256, 256)
AGENTS = (8, 20, 40)
CYCLES = 1000
WARMUP = 200
TRIP_CYCLES = 600
INTERFACE = ActionInterface(kind="residual", time_constant_s=0.5, policy_hz=20)
TARGET_P99_MS = 3.0


def _agent() -> ARCRL:
    low, high = INTERFACE.policy_bounds()
    config = ARCRLConfig(hidden_sizes=HIDDEN, cost_critic="heads")  # the `small` profile's
    return ARCRL(OBSERVATION_SIZE, low, high, config)


def _percentiles(samples) -> tuple[float, float]:
    ordered = sorted(samples)
    return statistics.median(ordered), ordered[int(0.99 * (len(ordered) - 1))]


class _Episode:
    """What ``reset`` needs of an episode: its seed and announced friction."""

    seed = 0

    class setup:  # mirrors EpisodeInfo.setup
        friction = 1.0


def _inputs(count: int, cycles: int) -> list[ShieldInput]:
    """The shield's inputs of a scene of ``count`` agents moving on (a fresh one every 5 s)."""
    params = VehicleParams()
    rng = np.random.default_rng(count)
    model = VehicleModel(params)
    inputs = []
    for k in range(cycles):
        if k % 100 == 0:
            ego = model.reset(VehicleState(vx_mps=EGO_SPEED_MPS))
            lane = LaneGeometry.from_frenet(ego, params, 0.0, 0.0, 1.6)
            tracks = _scene(count, rng, "typical")
        else:
            tracks = tuple(
                replace(t, x_m=t.x_m + CONTROL_PERIOD_S * t.vx_mps,
                        y_m=t.y_m + CONTROL_PERIOD_S * t.vy_mps)
                for t in tracks
            )  # fmt: skip
        inputs.append(ShieldInput(ego=model.state, tracks=tracks, lane=lane,
                                  time_s=CONTROL_PERIOD_S * k))  # fmt: skip
        model.step(np.array([0.0, 0.0]))
    return inputs


def _controller(agent: ARCRL, shield: bool, config: RuntimeConfig) -> ARCRLController:
    ctrl = ARCRLController(agent=agent, interface=INTERFACE, shield=shield, config=config)
    return ctrl


def _cycles(count: int, agent: ARCRL) -> list[dict]:
    observations = _observations(min(count, 12), CYCLES + WARMUP)
    feed = iter(_inputs(count, CYCLES + WARMUP))
    ctrl = _controller(agent, True, RuntimeConfig(adapt=False))
    ctrl.shielded._input = lambda context: next(feed)  # the scene's input, not a SUMO step's
    ctrl.reset(_Episode())
    parts = {"cycle": [], "policy": [], "shield": []}
    for k in range(CYCLES + WARMUP):
        start = time.perf_counter()
        ctrl.act(observations[k], object())
        took = time.perf_counter() - start
        if k >= WARMUP:
            parts["cycle"].append(took)
            parts["policy"].append(ctrl.last_inference_s)
            parts["shield"].append(ctrl.shielded.report.total_time_s)
    ctrl.close()
    statuses = "/".join(str(ctrl.counts[k]) for k in ("accepted", "projected", "replaced"))
    rows = []
    for case, name in (("cycle: context + experts + shield", "cycle"),
                       ("  of it the policy (context, experts, base driver)", "policy"),
                       ("  of it the shield", "shield")):  # fmt: skip
        median, p99 = _percentiles(parts[name])
        rows.append({
            "case": case, "agents": count, "median_ms": round(1e3 * median, 3),
            "p99_ms": round(1e3 * p99, 3),
            "target_p99_ms": TARGET_P99_MS if name == "cycle" and count == 40 else "",
            "accepted/projected/replaced": statuses if name == "shield" else "",
        })  # fmt: skip
    return rows


def _trip(agent: ARCRL, adapt: bool) -> tuple[list[float], ARCRLController]:
    observations = _observations(8, TRIP_CYCLES)
    ctrl = _controller(agent, False, RuntimeConfig(budget_mode="cpu", adapt_for_s=1e6))
    if not adapt:
        ctrl = _controller(agent, False, RuntimeConfig(budget_mode="cpu", adapt=False))
    ctrl.reset(_Episode())
    took = []
    next_cycle = time.perf_counter()
    for k in range(TRIP_CYCLES):
        if k == 2 * agent.config.context_window and adapt:
            ctrl.trigger()
        start = time.perf_counter()
        ctrl.act(observations[k], None)
        took.append(time.perf_counter() - start)
        next_cycle += CONTROL_PERIOD_S
        time.sleep(max(0.0, next_cycle - time.perf_counter()))
    ctrl.close()
    return took[WARMUP:], ctrl


def run() -> dict:
    threads = torch.get_num_threads()
    interval = sys.getswitchinterval()
    torch.set_num_threads(1)
    try:
        agent = _agent()
        rows = []
        for count in AGENTS:
            rows += _cycles(count, agent)
        off, _ = _trip(agent, adapt=False)
        on, ctrl = _trip(agent, adapt=True)
        decisions = ctrl.decisions
        elapsed = [d.elapsed_ms for d in decisions if d.verdict in ("committed", "rejected",
                                                                     "overrun")]  # fmt: skip
        discarded = sum(d.verdict in ("overrun", "late") for d in decisions)
        (off_median, off_p99), (on_median, on_p99) = _percentiles(off), _percentiles(on)
        cand_median, cand_p99 = _percentiles(elapsed) if elapsed else (float("nan"),) * 2
        for case, median, p99 in (("trip, adaptation off", off_median, off_p99),
                                  ("trip, adaptation on", on_median, on_p99)):  # fmt: skip
            rows.append({"case": case, "agents": 8, "median_ms": round(1e3 * median, 3),
                         "p99_ms": round(1e3 * p99, 3), "target_p99_ms": "",
                         "accepted/projected/replaced": ""})  # fmt: skip
        rows.append({
            "case": f"candidates ({len(decisions)}; {discarded} discarded, "
                    f"{discarded / max(1, len(decisions)):.0%}; CPU ms)",
            "agents": 8, "median_ms": round(cand_median, 3), "p99_ms": round(cand_p99, 3),
            "target_p99_ms": round(ctrl.config.candidate_budget_s * 1e3, 1),
            "accepted/projected/replaced": "",
        })  # fmt: skip
        ratio = on_p99 / off_p99
    finally:
        torch.set_num_threads(threads)
        sys.setswitchinterval(interval)
    return {
        "name": "runtime",
        "notes": f"cycle rows: {CYCLES} cycles after {WARMUP}, hidden {HIDDEN}, one torch "
        f"thread, policy at {INTERFACE.policy_hz:g} Hz (a decision every cycle), goal p99 <= "
        f"{TARGET_P99_MS} ms at 40 agents; trip rows: {TRIP_CYCLES} cycles in real time "
        f"(50 ms apart), adaptation open throughout (cpu budget mode): p99 on / off = "
        f"{ratio:.2f} (bar 1.10); the candidates' budget is 12 ms x 10 cycles",
        "rows": rows,
    }
