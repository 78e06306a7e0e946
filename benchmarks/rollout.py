"""Environment steps per second collected by the rollout pool with 1 and 2 workers.

Each worker is a process with its own SUMO (``LocalPool``); the policy draws uniform random
actions (no learner in the loop), on the smoke profile's intersection with nominal-urban
traffic. Timed: ``ROUNDS`` collection rounds of ``STEPS`` steps per worker after one warm-up
round (SUMO start, first episode). The scaling ratio is the 2-worker rate over the 1-worker
rate measured in the same run (2.0 would be perfect on two free cores).
"""

from __future__ import annotations

import time

from arcrl_sumo.experiment.policies import RandomPolicy
from arcrl_sumo.experiment.rollout import EnvSpec, flatten, make_pool
from arcrl_sumo.experiment.train import action_bounds

NETWORK = "x4_signal_fixed_1x1"
STEPS = 500
ROUNDS = 4


def _rate(workers: int) -> float:
    low, high = action_bounds()
    spec = EnvSpec(families={"nominal-urban": 1.0}, networks=(NETWORK,))
    pool = make_pool(spec, workers, seed=0)
    try:
        pool.collect(RandomPolicy(low, high), STEPS)  # warm-up: SUMO start, first episode
        started = time.perf_counter()
        total = 0
        for k in range(ROUNDS):
            transitions, _ = flatten(pool.collect(RandomPolicy(low, high, seed=k), STEPS))
            total += len(transitions)
        return total / (time.perf_counter() - started)
    finally:
        pool.close()


def run() -> dict:
    one = _rate(1)
    two = _rate(2)
    return {
        "name": "rollout",
        "notes": f"LocalPool, random actions, {NETWORK}, {ROUNDS} rounds x {STEPS} steps per "
        "worker after a warm-up round; fused perception",
        "rows": [
            {"workers": 1, "env_steps_per_s": round(one, 1), "scaling": 1.0},
            {"workers": 2, "env_steps_per_s": round(two, 1), "scaling": round(two / one, 2)},
        ],
    }
