"""Gradient updates per second of SAC, constrained SAC, ARCRL and BC (driving sizes).

Batch 256, hidden sizes (256, 256), the environment's observation (OBSERVATION_SIZE floats)
and 2-D action; constrained SAC with the four cost channels and 3 cost critics each. One
update is the full ``update(batch)`` call (all critics, actor, temperature, targets), on a
batch already sampled; replay sampling is timed as its own row. ARCRL's update includes its
context estimator (a step of Eq. 4 every ``context_every`` updates, the context of every
row otherwise: chains of the window plus the pair shift, 25 + 25 transitions by default,
from an episode replay) and its row reports ``over_csac_heads``, its cost against the
constrained SAC it extends, in the same run.
Baseline in the same run: one forward + backward pass of a plain MLP of the critic's size
(obs + action -> 256 -> 256 -> 1) on the same batch, so ``over_mlp_fwd_bwd`` compares
across machines. ``per_s`` is 1 / median (robust to other load on shared machines);
``mean_ms`` shows that load. One torch thread, so that the numbers do not depend on how
many cores are free, except the last two rows: the `small` profile's learner with 2
threads.
"""

from __future__ import annotations

import itertools
import statistics
import time

import numpy as np
import torch

from arcrl_sumo.agents import (
    ARCRL,
    CSAC,
    SAC,
    ARCRLConfig,
    BCConfig,
    BehaviourCloning,
    CSACConfig,
    EpisodeReplay,
    ReplayBuffer,
    SACConfig,
    mlp,
)
from arcrl_sumo.contract import COST_CHANNELS, OBSERVATION_SIZE
from arcrl_sumo.vehicle import VehicleParams

BATCH = 256
HIDDEN = (256, 256)
WARMUP = 10
UPDATES = 100
TRANSITIONS = 20_000
LEARNER_THREADS = 2


def _bounds() -> tuple[list[float], list[float]]:
    p = VehicleParams()
    return [-p.max_steer_rate_rad_s, p.min_accel_mps2], [p.max_steer_rate_rad_s, p.max_accel_mps2]


def _buffer(low: list[float], high: list[float]) -> ReplayBuffer:
    rng = np.random.default_rng(0)
    buffer = ReplayBuffer(TRANSITIONS, OBSERVATION_SIZE, 2, cost_names=COST_CHANNELS)
    n = TRANSITIONS
    buffer.add_batch(
        rng.normal(size=(n, OBSERVATION_SIZE)).astype(np.float32),
        rng.uniform(low, high, size=(n, 2)).astype(np.float32),
        rng.normal(size=n).astype(np.float32),
        rng.normal(size=(n, OBSERVATION_SIZE)).astype(np.float32),
        rng.random(n) < 0.01,
        (rng.random((n, len(COST_CHANNELS))) < 0.05).astype(np.float32),
    )
    return buffer


def _time(step, count: int) -> list[float]:
    for _ in range(WARMUP):
        step()
    samples = []
    for _ in range(count):
        start = time.perf_counter()
        step()
        samples.append(time.perf_counter() - start)
    return samples


def _mlp_step():
    net = mlp(OBSERVATION_SIZE + 2, HIDDEN, 1)
    x = torch.randn(BATCH, OBSERVATION_SIZE + 2)

    def step() -> None:
        net.zero_grad(set_to_none=True)
        net(x).square().mean().backward()

    return step


def _cases(low: list[float], high: list[float], buffer: ReplayBuffer) -> list[tuple[str, object]]:
    sac = SAC(OBSERVATION_SIZE, low, high, SACConfig(hidden_sizes=HIDDEN))
    csac = CSAC(OBSERVATION_SIZE, low, high, CSACConfig(hidden_sizes=HIDDEN))
    heads = CSAC(OBSERVATION_SIZE, low, high, CSACConfig(hidden_sizes=HIDDEN, cost_critic="heads"))
    heads_128 = CSAC(
        OBSERVATION_SIZE,
        low,
        high,
        CSACConfig(hidden_sizes=HIDDEN, cost_critic="heads", cost_hidden_sizes=(128, 128)),
    )
    bc = BehaviourCloning(OBSERVATION_SIZE, low, high, BCConfig(hidden_sizes=HIDDEN))
    batches = itertools.cycle([buffer.sample(BATCH) for _ in range(8)])
    arcrl = ARCRL(
        OBSERVATION_SIZE, low, high, ARCRLConfig(hidden_sizes=HIDDEN, cost_critic="heads")
    )
    episodes = _episode_replay(buffer)
    windowed = itertools.cycle(
        [episodes.sample_windows(BATCH, arcrl.chain_length) for _ in range(8)]
    )

    def arcrl_update() -> None:
        batch, windows, flags = next(windowed)
        arcrl.update(batch, windows=windows, informative=flags)

    def bc_update() -> None:
        batch = next(batches)
        bc.update(batch.obs, batch.action)

    return [
        ("baseline: MLP forward+backward", _mlp_step()),
        ("SAC update", lambda: sac.update(next(batches))),
        ("constrained SAC update (4 channels x 3)", lambda: csac.update(next(batches))),
        ("constrained SAC update (3 critics x 4 heads)", lambda: heads.update(next(batches))),
        (
            "constrained SAC update (3 critics x 4 heads, cost hidden 128)",
            lambda: heads_128.update(next(batches)),
        ),
        ("ARCRL update (context + 4 experts, 3 critics x 4 heads)", arcrl_update),
        ("BC update (nll)", bc_update),
        ("replay sample", lambda: buffer.sample(BATCH)),
        (
            f"episode replay sample with windows ({arcrl.config.context_window} + "
            f"{arcrl.config.context_shift})",
            lambda: episodes.sample_windows(BATCH, arcrl.chain_length),
        ),
    ]


def _episode_replay(buffer: ReplayBuffer) -> EpisodeReplay:
    """The buffer's transitions as 200-step episodes of one stream."""
    n = TRANSITIONS
    episodes = EpisodeReplay(n, OBSERVATION_SIZE, 2, cost_names=COST_CHANNELS)
    batch = buffer.batch_at(np.arange(n))
    episodes.add_batch(
        batch.obs.numpy(), batch.action.numpy(), batch.reward.numpy(), batch.next_obs.numpy(),
        batch.done.numpy() > 0, batch.costs.numpy(), starts=np.arange(n) % 200 == 0,
    )  # fmt: skip
    return episodes


def run() -> dict:
    low, high = _bounds()
    buffer = _buffer(low, high)
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # one learner per core; more threads only measure the load
    try:
        cases = _cases(low, high, buffer)
        timings = {name: _time(step, UPDATES) for name, step in cases}
        # The `small` profile's learner (learner_threads: 2): both cores on the updates,
        # which the workers leave idle while the learner updates.
        torch.set_num_threads(LEARNER_THREADS)
        heads = dict(cases)["constrained SAC update (3 critics x 4 heads)"]
        timings[f"constrained SAC update (3 critics x 4 heads), {LEARNER_THREADS} threads"] = _time(
            heads, UPDATES
        )
        arcrl = dict(cases)["ARCRL update (context + 4 experts, 3 critics x 4 heads)"]
        timings[f"ARCRL update, {LEARNER_THREADS} threads"] = _time(arcrl, UPDATES)
    finally:
        torch.set_num_threads(threads)
    reference = statistics.median(next(iter(timings.values())))
    shipped = statistics.median(timings["constrained SAC update (4 channels x 3)"])
    heads_median = {
        1: statistics.median(timings["constrained SAC update (3 critics x 4 heads)"]),
        LEARNER_THREADS: statistics.median(
            timings[f"constrained SAC update (3 critics x 4 heads), {LEARNER_THREADS} threads"]
        ),
    }
    rows = []
    for name, samples in timings.items():
        median = statistics.median(samples)
        rows.append(
            {
                "case": name,
                "per_s": round(1.0 / median, 1),
                "median_ms": round(1e3 * median, 3),
                "mean_ms": round(1e3 * statistics.fmean(samples), 3),
                "over_mlp_fwd_bwd": round(median / reference, 2),
                "speed_over_csac_ensemble": round(shipped / median, 2)
                if name.startswith("constrained")
                else None,
                "over_csac_heads": round(
                    median / heads_median[LEARNER_THREADS if "threads" in name else 1], 2
                )
                if name.startswith("ARCRL")
                else None,
            }
        )
    return {
        "name": "train",
        "notes": f"gradient updates only (no environment): batch {BATCH}, hidden {HIDDEN}, "
        f"observation {OBSERVATION_SIZE}, action 2, {UPDATES} timed calls after {WARMUP} "
        "warm-up, CPU, one torch thread unless the case says otherwise; environment steps per "
        "second with 1 and 2 workers are the runner's benchmark, and a training run's "
        "metrics.csv reports its steps/s and cpu_utilisation per round",
        "rows": rows,
    }
