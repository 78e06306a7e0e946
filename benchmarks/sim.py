"""Full environment step (SUMO + ego + observation + reward) against a raw SUMO step.

Busy towns: nominal-urban eval episodes at the top of the demand range (1,180 veh/h per
approach) with the demand corridor widened to 1 km ahead of the ego (``lookahead_m``) and a
2-minute warm-up, so that 100 to 200 vehicles are in the simulation.

The baseline is a twin of the same episode in a second process (libsumo runs one
simulation per process): the same seed and demand, its ego handed back to SUMO at the start
(SUMO's own car-following and lane changing on the whole route), so its traffic is that of
an ego driving the route, not of one standing in the way. The two run in lockstep, one
block of :data:`BLOCK` steps at a time each, the other waiting: both see the same
moments of this shared machine. The expert's actions are recorded in a first run of the
episode and replayed (same seed, same episode), so that between two SUMO steps only the
environment's own work runs (with the expert's numpy work in between as well, SUMO's step
took a quarter to a third longer). Only
``DriveEnv.step`` and the twin's ``simulationStep`` (its demand insertion excluded) are timed.
``sumo_in_env_us`` is SUMO's step inside the environment step, ``readback_us`` the read-back
of the ego's context subscription (the agents) and ``push_us`` the ego's ``moveToXY`` and
``setPreviousSpeed`` in it: libsumo work that any co-simulation with this data path pays.
The rest of the environment step is the platform's own work. The ``cpu_`` columns time
the same steps in the thread's CPU time (``time.thread_time``), which leaves out the time a
busy machine takes the core away. Both sides run on one core (they take turns). Targets: a
full step costs at most 2x the raw SUMO step, and >= 1,000 control steps/s on one core.
"""

from __future__ import annotations

import collections
import dataclasses
import multiprocessing
import os
import statistics
import time
from collections.abc import Callable

from arcrl_sumo.contract import CONTROL_PERIOD_S
from arcrl_sumo.control.base import make
from arcrl_sumo.env import DriveEnv, EpisodeInfo
from arcrl_sumo.env.episode import episode_source
from arcrl_sumo.sim.world import EGO_ID

CASES = [
    ("grid_regular", 2, "truth"),
    ("old_town", 0, "truth"),
    ("radial_ring", 1, "truth"),
    ("grid_regular", 2, "fused"),
    ("grid_regular", 2, "bare"),
    ("old_town", 0, "bare"),
]
"""(network, episode index, perception): ``truth`` is the issue's environment step (ground
truth through the perception interface); ``fused`` adds the onboard fusion stack; ``bare``
times :func:`_bare_step` instead, the same episode's libsumo data path alone."""
RATE_VEH_H = 1180.0
LOOKAHEAD_M = 1000.0
WARMUP_S = 120.0
STEPS = 1500
WARM_STEPS = 100
BLOCK = 100
"""Steps per lockstep block (each side runs one block while the other waits)."""
SUMO_SPEED_MODE = 31
SUMO_LANE_CHANGE_MODE = 1621
"""SUMO's default speed and lane-change modes (the twin's ego back under SUMO's control)."""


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


class _Twin:
    """The raw-SUMO twin of an episode: its ego driven by SUMO, its steps timed."""

    def __init__(self, network: str, index: int) -> None:
        self.env = DriveEnv(episode_source=_busy(network), split="eval", perception="truth")
        self.env.reset(seed=index)
        sim, api = self.env.sim, self.env.sim.api
        self.api, self.traffic = api, sim.traffic
        api.vehicle.setRoute(EGO_ID, list(sim.setup.route_edges[sim._window_start :]))
        api.vehicle.setSpeedMode(EGO_ID, SUMO_SPEED_MODE)
        api.vehicle.setLaneChangeMode(EGO_ID, SUMO_LANE_CHANGE_MODE)
        self.front_s = self.env.world.front_s_m
        self.odometer = api.vehicle.getDistance(EGO_ID)
        self.block(WARM_STEPS)

    def block(self, steps: int) -> tuple[list[float], list[float], list[int]]:
        """``steps`` raw SUMO steps: their wall-clock and CPU times [s], vehicle counts."""
        api, times, cpu_times, counts = self.api, [], [], []
        for _ in range(steps):
            if EGO_ID in api.vehicle.getIDList():  # (not once it has arrived)
                distance = api.vehicle.getDistance(EGO_ID)
                self.front_s += distance - self.odometer
                self.odometer = distance
            self.traffic.step(self.front_s)  # the same demand as the environment (not timed)
            start, cpu_start = time.perf_counter(), time.thread_time()
            api.simulationStep()
            cpu_times.append(time.thread_time() - cpu_start)
            times.append(time.perf_counter() - start)
            counts.append(api.vehicle.getIDCount())
        return times, cpu_times, counts


def _twin_main(connection, network: str, index: int, core: int | None) -> None:
    twin = _Twin(network, index)
    _pin(core)
    connection.send("ready")
    while (steps := connection.recv()) is not None:
        connection.send(twin.block(steps))
    twin.env.close()


def _stopwatch(*targets) -> tuple[collections.Counter, Callable[[], None]]:
    """Wrap functions in place to add up the time spent in them, by label.

    Args:
        targets: (label, owner, attribute name) of each function.

    Returns:
        The seconds spent by label (clear it to start over), and a function that puts the
        originals back.
    """
    spent: collections.Counter = collections.Counter()
    originals = [(owner, name, vars(owner)[name]) for _, owner, name in targets]
    for label, owner, name in targets:
        function = getattr(owner, name)

        def timed(*args, _function=function, _label=label, **kwargs):
            start = time.perf_counter()
            try:
                return _function(*args, **kwargs)
            finally:
                spent[_label] += time.perf_counter() - start

        setattr(owner, name, timed)

    def restore() -> None:
        for owner, name, original in originals:
            setattr(owner, name, original)

    return spent, restore


def _pin(core: int | None) -> None:
    """Run this process on ``core`` only (None: leave it, where the platform cannot pin)."""
    if core is not None:
        os.sched_setaffinity(0, {core})


def _case(network: str, index: int, perception: str) -> dict:
    # Both sides time their steps on the same core: the cores of a shared machine are not
    # equally busy (they take turns, so the one core costs neither side any time).
    allowed = os.sched_getaffinity(0) if hasattr(os, "sched_setaffinity") else None
    core = min(allowed) if allowed else None
    context = multiprocessing.get_context("spawn")  # a fresh process: its own libsumo
    here, there = context.Pipe()
    twin = context.Process(target=_twin_main, args=(there, network, index, core), daemon=True)
    twin.start()
    try:
        return _timed(here, network, index, perception, core)
    finally:
        here.send(None)
        twin.join(timeout=60)
        if allowed:
            os.sched_setaffinity(0, allowed)


def _expert_actions(network: str, index: int, perception: str) -> tuple[list, set[int]]:
    """The expert's actions over the benchmark's steps, and the steps (from 1) that end an
    episode."""
    env = DriveEnv(episode_source=_busy(network), split="eval", perception=perception)
    expert = make("expert")
    obs, info = env.reset(seed=index)
    expert.reset(info["episode"])
    actions, ends = [], set()
    for step in range(1, STEPS + WARM_STEPS + 1):
        actions.append(expert.act(obs, info["context"]))
        obs, _, terminated, truncated, info = env.step(actions[-1])
        if terminated or truncated:
            ends.add(step)
            obs, info = env.reset(seed=index)
            expert.reset(info["episode"])
    env.close()
    return actions, ends


def _bare_step(env: DriveEnv, action) -> tuple[bool, bool]:
    """What any co-simulation of this ego pays per step: the vehicle model, the ego's push
    into SUMO (its route window moved on), SUMO's step and the read-back of the agents; no
    give-way, events, observation, reward or costs, and the demand inserted before (untimed,
    as in the twin).

    Returns:
        (False, False): a bare step ends no episode (the replay resets where the recorded
        episode ended).
    """
    sim = env.sim
    low, high = env._action_low, env._action_high
    steer_rate = min(max(float(action[0]), low[0]), high[0])
    accel = min(max(float(action[1]), low[1]), high[1])
    grade = sim.path.grade_at(sim._segment)
    state = sim.model.step((steer_rate, accel), CONTROL_PERIOD_S, sim.friction, grade)
    sim._push_ego(state)
    sim.session.step()
    sim._advance_route()
    projection = sim._project_front(state)
    sim._segment, sim._front_s = projection.segment, projection.s_m
    sim.api.vehicle.getContextSubscriptionResults(EGO_ID)
    return False, False


def _env_step(env: DriveEnv, action) -> tuple[bool, bool]:
    _, _, terminated, truncated, _ = env.step(action)
    return terminated, truncated


def _timed(twin, network: str, index: int, perception: str, core: int | None) -> dict:
    # The expert's actions are recorded first and replayed (same seed, same episode): only
    # the environment's own work runs between two SUMO steps, as in the twin.
    bare = perception == "bare"
    perception = "truth" if bare else perception
    step_once = _bare_step if bare else _env_step
    actions, ends = _expert_actions(network, index, perception)
    env = DriveEnv(episode_source=_busy(network), split="eval", perception=perception)
    env.reset(seed=index)
    api = env.sim.api
    spent, restore = _stopwatch(
        ("sumo", api, "simulationStep"),
        ("readback", api.vehicle, "getContextSubscriptionResults"),
        ("push", api.vehicle, "moveToXY"),
        ("push", api.vehicle, "setPreviousSpeed"),
    )
    assert twin.recv() == "ready"
    _pin(core)
    env_times, env_cpu, vehicles = [], [], []
    inside = {label: [] for label in ("sumo", "readback", "push")}
    raw_times, raw_cpu, raw_vehicles = [], [], []
    for step, action in enumerate(actions, start=1):
        spent.clear()
        if bare:
            env.sim.traffic.step(env.sim._front_s)  # as in the twin: not timed
        start, cpu_start = time.perf_counter(), time.thread_time()
        terminated, truncated = step_once(env, action)
        cpu_time = time.thread_time() - cpu_start
        elapsed = time.perf_counter() - start
        if step > WARM_STEPS:
            env_times.append(elapsed)
            env_cpu.append(cpu_time)
            vehicles.append(api.vehicle.getIDCount())
            for label, times in inside.items():
                times.append(spent[label])
        if not bare and (terminated or truncated) != (step in ends):
            raise RuntimeError(f"{network}: the replayed episode parted from the recorded one")
        if step in ends:
            env.reset(seed=index)
        if step > WARM_STEPS and (step - WARM_STEPS) % BLOCK == 0:
            twin.send(BLOCK)
            times, cpu_times, counts = twin.recv()
            raw_times += times
            raw_cpu += cpu_times
            raw_vehicles += counts
    restore()
    env.close()
    env_mean, raw_mean = statistics.fmean(env_times), statistics.fmean(raw_times)
    # Medians as well: the machines are shared, and a few preempted steps move the means.
    env_median, raw_median = statistics.median(env_times), statistics.median(raw_times)
    return {
        "network": network,
        "perception": "bare" if bare else perception,
        "vehicles_mean": round(statistics.fmean(vehicles), 1),
        "raw_vehicles_mean": round(statistics.fmean(raw_vehicles), 1),
        "env_step_us": round(1e6 * env_mean, 1),
        "sumo_in_env_us": round(1e6 * statistics.fmean(inside["sumo"]), 1),
        "readback_us": round(1e6 * statistics.fmean(inside["readback"]), 1),
        "push_us": round(1e6 * statistics.fmean(inside["push"]), 1),
        "raw_sumo_step_us": round(1e6 * raw_mean, 1),
        "overhead_us": round(1e6 * (env_mean - raw_mean), 1),
        "env_over_raw": round(env_mean / raw_mean, 2),
        "median_over_raw": round(env_median / raw_median, 2),
        "cpu_env_us": round(1e6 * statistics.fmean(env_cpu), 1),
        "cpu_raw_us": round(1e6 * statistics.fmean(raw_cpu), 1),
        "cpu_over_raw": round(statistics.fmean(env_cpu) / statistics.fmean(raw_cpu), 2),
        "env_steps_per_s": round(1.0 / env_mean),
        "raw_steps_per_s": round(1.0 / raw_mean),
    }


def run() -> dict:
    return {
        "name": "sim",
        "notes": f"mean over {STEPS} steps after {WARM_STEPS} warm-up steps, against a raw "
        f"SUMO twin of the episode (its ego driven by SUMO) in lockstep blocks of {BLOCK}; "
        f"nominal-urban eval episodes at {RATE_VEH_H:.0f} veh/h per approach, demand "
        f"{LOOKAHEAD_M:.0f} m ahead, {WARMUP_S:.0f} s warm-up; the expert's recorded "
        "actions replayed; median_over_raw is the ratio of the medians (robust to preempted "
        "steps); target env_over_raw <= 2",
        "rows": [_case(*case) for case in CASES],
    }
