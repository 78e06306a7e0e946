"""Policy inference per control step: ARCRL's context + experts against a plain actor.

One decision of a rollout policy, as ``arcrl simulate --controller policy`` runs it: the
observation in, the action out. ARCRL's (:class:`~arcrl_sumo.control.policy.
ContextActorPolicy`) includes the window update, the context estimate (every
``context_update_every`` decisions: the p99 is an estimating decision) and the change
detector; the baseline in the same run is the SAC family's actor
(:class:`~arcrl_sumo.control.policy.ActorPolicy`) on the same observations. Observations
hold 0, 8 or all 12 agent slots (the observation's ``MAX_AGENTS``: more tracked agents
than 12 do not reach the policy, so 20 or 40 agents cost what 12 cost). Networks at the
`small` profile's size (256 x 256), one torch thread, deterministic actions.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
import torch

from arcrl_sumo.agents import ARCRL, CSAC, ARCRLConfig, CSACConfig
from arcrl_sumo.contract import AGENT_FIELDS, MAX_AGENTS, OBSERVATION_LAYOUT, OBSERVATION_SIZE
from arcrl_sumo.control.policy import rollout_policy

HIDDEN = (256, 256)
DECISIONS = 400
WARMUP = 50
LOW, HIGH = [-0.15, -2.0], [0.15, 2.0]


def _observations(agents: int, count: int) -> np.ndarray:
    rng = np.random.default_rng(agents)
    obs = rng.normal(size=(count, OBSERVATION_SIZE)).astype(np.float32)
    rows = obs[:, OBSERVATION_LAYOUT["agents"]].reshape(count, MAX_AGENTS, len(AGENT_FIELDS))
    rows[..., AGENT_FIELDS.index("s_m")] *= 20.0
    rows[..., AGENT_FIELDS.index("mask")] = 0.0
    rows[:, :agents, AGENT_FIELDS.index("mask")] = 1.0
    obs[:, OBSERVATION_LAYOUT["agents"]] = rows.reshape(count, -1)
    return obs


def _time(policy, observations: np.ndarray) -> list[float]:
    policy.reset(None)
    samples = []
    for k, obs in enumerate(observations):
        start = time.perf_counter()
        policy.act(obs)
        if k >= WARMUP:
            samples.append(time.perf_counter() - start)
    return samples


def run() -> dict:
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        arcrl = rollout_policy(
            ARCRL(OBSERVATION_SIZE, LOW, HIGH, ARCRLConfig(hidden_sizes=HIDDEN)), True
        )
        csac = rollout_policy(
            CSAC(OBSERVATION_SIZE, LOW, HIGH, CSACConfig(hidden_sizes=HIDDEN)), True
        )
        rows = []
        for agents in (0, 8, MAX_AGENTS):
            observations = _observations(agents, DECISIONS + WARMUP)
            base = _time(csac, observations)
            ours = _time(arcrl, observations)
            for name, samples in (("actor (CSAC)", base), ("ARCRL context + experts", ours)):
                ordered = sorted(samples)
                rows.append(
                    {
                        "case": name,
                        "agents": agents,
                        "median_ms": round(1e3 * statistics.median(samples), 3),
                        "p99_ms": round(1e3 * ordered[int(0.99 * (len(ordered) - 1))], 3),
                        "over_actor_median": round(
                            statistics.median(samples) / statistics.median(base), 2
                        ),
                    }
                )
    finally:
        torch.set_num_threads(threads)
    return {
        "name": "policy",
        "notes": f"one decision of a rollout policy (observation in, action out), "
        f"{DECISIONS} timed decisions after {WARMUP}, hidden {HIDDEN}, one torch thread; "
        "ARCRL re-estimates its context (GRU over the 25-decision window, attention over the "
        "agents) every 2 decisions, so its p99 is an estimating decision; goal p99 <= 2 ms",
        "rows": rows,
    }
