"""Training runs: ``arcrl train --method sac|csac|drsac|bc --town all|NAME --profile P``.

A run directory per (method, town set, seed): ``<runs>/<method>/<town>/seed<k>/`` with

- ``config.json``: the resolved request and profile;
- ``checkpoint.pt``: the latest checkpoint (agent, replay buffer, counters, the workers'
  next episode indices), written atomically (temporary file + ``os.replace``) and loadable
  with ``torch.load(..., weights_only=True)``;
- ``metrics.csv`` and ``tensorboard/``: one row per update phase (see
  :mod:`~arcrl_sumo.experiment.metrics_log`);
- ``demonstrations.npz`` (behavioural cloning, and SAC-family runs with ``init: bc``): the
  expert's steps and driving hours.

A killed run resumes from its last checkpoint (automatically, or ``--resume``; ``--fresh``
starts over). At every checkpoint the workers start new episodes, in an uninterrupted run as
in a resumed one, so a resumed run continues exactly as the uninterrupted run would have.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from arcrl_sumo import contract
from arcrl_sumo.agents.arcrl import ARCRL, LatentContextSAC
from arcrl_sumo.agents.bc import BehaviourCloning, Dataset
from arcrl_sumo.agents.common import config_to_dict, seed_everything
from arcrl_sumo.agents.csac import CSAC
from arcrl_sumo.agents.ppo import PPO, Rollout
from arcrl_sumo.agents.replay import DemonstrationSampler, EpisodeReplay, ReplayBuffer
from arcrl_sumo.agents.sac import SAC
from arcrl_sumo.control.interface import ActionInterface
from arcrl_sumo.control.policy import ActorPolicy, rollout_policy
from arcrl_sumo.experiment import curriculum as staging
from arcrl_sumo.experiment.metrics_log import MetricsLog
from arcrl_sumo.experiment.policies import Demonstrator, RandomPolicy
from arcrl_sumo.experiment.profiles import Profile, agent_config, load_profile
from arcrl_sumo.experiment.rollout import (
    Collected,
    EnvSpec,
    MixedSource,
    Transition,
    flatten,
    make_pool,
)

METHODS = ("sac", "csac", "drsac", "bc", "ppo", "arcrl", "latent")
RANDOMISED = ("drsac", "arcrl", "latent")
"""Methods that train on randomised contexts (``experiments/domain-randomisation.yaml``):
domain-randomised SAC over the whole range, the context methods under the profile's
``context_curriculum`` (:class:`~arcrl_sumo.experiment.curriculum.ContextLevels`)."""
CHECKPOINT = "checkpoint.pt"
RUNS_DIR = Path("runs")


@dataclass(frozen=True)
class TrainRequest:
    """One training run.

    Attributes:
        method: sac, csac, drsac or bc.
        town: ``all`` (the profile's networks) or one network name.
        profile: Profile name or path (``experiments/<profile>.yaml``).
        seed: Training seed.
        workers: Rollout workers (None: the profile's).
        backend: ``local`` (process pool) or ``ray``.
        address: Ray cluster address (None: a local Ray instance).
        runs_dir: Where run directories go.
        resume: True: resume (error if no checkpoint); False: start over; None: resume when
            a checkpoint exists.
        progress: Show a progress bar.
        device: Torch device of the learner (``cpu`` or ``cuda[:k]``); rollouts stay on CPU
            processes and checkpoints hold CPU tensors, so a run resumes and evaluates on
            any machine. Bitwise determinism is promised on CPU only.
    """

    method: str = "csac"
    town: str = "all"
    profile: str = "small"
    seed: int = 0
    workers: int | None = None
    backend: str = "local"
    address: str | None = None
    runs_dir: Path = RUNS_DIR
    resume: bool | None = None
    progress: bool = True
    device: str = "cpu"


@dataclass(frozen=True)
class TrainResult:
    """What a finished run reports."""

    run_dir: Path
    env_steps: int
    updates: int
    episodes: int
    checkpoint: Path


def run_directory(request: TrainRequest) -> Path:
    """``<runs>/<method>/<town>/seed<k>``."""
    return Path(request.runs_dir) / request.method / request.town / f"seed{request.seed}"


def action_bounds(profile: Profile | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The policy's action box (float32 low, high) under ``profile``'s action interface.

    ``raw`` (and no profile): the training ego's bounds (steering rate, acceleration);
    ``residual``: the correction's box.
    """
    interface = profile.action if profile is not None else ActionInterface()
    return interface.policy_bounds()


def env_spec(request: TrainRequest, profile: Profile) -> EnvSpec:
    """The training environment of a request."""
    if request.town == "all":
        networks = tuple(profile.towns)
    else:
        from arcrl_sumo.networks.registry import find

        try:
            find(request.town)
        except KeyError as error:
            raise ValueError(f"--town {request.town}: {error.args[0]}") from None
        networks = (request.town,)
    return EnvSpec(
        families=dict(profile.families),
        networks=networks,
        split="train",
        randomise=request.method in RANDOMISED,
        action=profile.action,
    )


def make_agent(method: str, profile: Profile, seed: int, obs_dim: int, device: str = "cpu"):
    """A fresh agent of ``method`` configured by ``profile`` (:func:`agent_config`)."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    low, high = action_bounds(profile)
    config = dataclasses.replace(agent_config(profile, method), seed=seed)
    cls = {
        "sac": SAC, "drsac": SAC, "csac": CSAC, "bc": BehaviourCloning, "ppo": PPO,
        "arcrl": ARCRL, "latent": LatentContextSAC,
    }[method]  # fmt: skip
    return cls(obs_dim, low, high, config, check_device(device))


def check_device(device: str) -> torch.device:
    """The learner's torch device, or a ValueError saying why it cannot be used."""
    try:
        resolved = torch.device(device)
    except (RuntimeError, TypeError) as error:
        raise ValueError(f"--device {device}: not a torch device ({error})") from None
    if resolved.type == "cuda" and not torch.cuda.is_available():
        raise ValueError(
            f"--device {device}: no CUDA device here (torch {torch.__version__}, "
            f"CUDA build {torch.version.cuda or 'none'}); use --device cpu"
        )
    if resolved.type not in ("cpu", "cuda"):
        raise ValueError(f"--device {device}: cpu or cuda[:k]")
    return resolved


def train(request: TrainRequest) -> TrainResult:
    """Run (or resume) a training run to the profile's environment-step budget.

    Raises:
        ValueError: for a bad method, town, profile or backend.
        FileNotFoundError: ``resume=True`` without a checkpoint.
    """
    if request.method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {request.method!r}")
    check_device(request.device)
    profile = load_profile(request.profile)  # its families and towns exist
    workers = request.workers or profile.workers
    spec = env_spec(request, profile)  # --town exists
    stages = ()
    if profile.curriculum is not None and request.method != "bc":
        stages = profile.curriculum.stages
    try:  # episodes to draw (in every stage), before anything is written
        MixedSource(spec, stages)
    except ValueError as error:
        raise ValueError(f"profile {request.profile}: {error}") from None
    run_dir = run_directory(request)
    checkpoint_path = run_dir / CHECKPOINT
    resume = request.resume
    if resume is None:
        resume = checkpoint_path.exists()
    if resume and not checkpoint_path.exists():
        raise FileNotFoundError(f"--resume: no checkpoint at {checkpoint_path}")
    saved = None
    if resume and request.method != "bc":  # BC records or reloads its demonstrations
        saved = load_checkpoint(checkpoint_path, hint=FRESH_HINT)
        _check_checkpoint(saved, request, workers, checkpoint_path, profile)
        print(
            f"resuming from step {saved['counters']['env_steps']} ({run_dir})",
            file=sys.stderr,
            flush=True,
        )
    run_dir.mkdir(parents=True, exist_ok=True)
    _write_json(
        run_dir / "config.json",
        {
            "request": {k: str(v) for k, v in dataclasses.asdict(request).items()},
            "workers": workers,
            "profile": dataclasses.asdict(profile),
            "agent": config_to_dict(agent_config(profile, request.method)),
        },
    )
    seed_everything(request.seed)
    torch.set_num_threads(profile.learner_threads)
    if request.method == "bc":
        return _train_bc(request, profile, workers, run_dir)
    return _train_sac(request, profile, workers, run_dir, saved)


# -- SAC family ------------------------------------------------------------------------


def _train_sac(request, profile: Profile, workers: int, run_dir: Path, saved: dict | None):
    """Train (``saved``: resume from this checked checkpoint, see :func:`train`)."""
    resume = saved is not None

    agent = make_agent(
        request.method, profile, request.seed, contract.OBSERVATION_SIZE, request.device
    )
    low, high = action_bounds(profile)
    if isinstance(agent, ARCRL):  # the context needs each transition's history
        replay = EpisodeReplay(
            profile.replay_capacity,
            contract.OBSERVATION_SIZE,
            len(low),
            contract.COST_CHANNELS,
            seed=request.seed,
            informative_share=agent.config.informative_share,
            balanced=agent.config.balanced_sampling,
        )
    elif isinstance(agent, PPO):  # on-policy: each round is learnt from and dropped
        replay = None
    else:
        replay = ReplayBuffer(
            profile.replay_capacity,
            contract.OBSERVATION_SIZE,
            len(low),
            contract.COST_CHANNELS,
            seed=request.seed,
        )
    state = {
        "env_steps": 0, "updates": 0, "episodes": 0, "rounds": 0, "skipped": 0,
        "next_indices": None,
    }  # fmt: skip
    checkpoint_path = run_dir / CHECKPOINT
    demonstrations = None
    if resume:
        try:
            agent.load_state_dict(saved["agent"])
            if replay is not None:
                replay.load_state_dict(saved["replay"])
        except (KeyError, RuntimeError, ValueError, TypeError) as error:
            first = str(error).strip().splitlines()[0] if str(error).strip() else ""
            raise ValueError(
                f"{checkpoint_path}: does not fit this run's agent or replay "
                f"({type(error).__name__}: {first}); {FRESH_HINT}"
            ) from None
        state = dict(saved["counters"])
        if agent.config.init == "bc":
            demonstrations = _saved_demonstrations(run_dir, saved, request.seed)
    elif agent.config.init == "bc":
        demonstrations = _warm_start(agent, replay, request, profile, workers, run_dir, state)
    # A warm-started agent acts with its cloned policy from the first step.
    # PPO explores with its own policy from the first step.
    warm_up = 0 if agent.config.init == "bc" or isinstance(agent, PPO) else profile.random_steps
    spec = env_spec(request, profile)
    curriculum, progress = profile.curriculum, None
    if curriculum is not None:
        progress = staging.Progress.from_dict(state.get("curriculum"))
    levels, level_progress = profile.context_curriculum, None
    if levels is not None and isinstance(agent, ARCRL):
        level_progress = staging.LevelProgress.from_dict(state.get("context_levels"), levels)
    log = MetricsLog(run_dir, resume_step=state["env_steps"] if resume else None)
    pool = make_pool(
        spec,
        workers,
        request.seed,
        request.backend,
        request.address,
        next_indices=state["next_indices"],
    )
    bar = _progress(profile.env_steps, state["env_steps"], request)
    restart = resume  # a resumed run starts fresh episodes, as the killed run did
    next_checkpoint = (
        state["env_steps"] // profile.checkpoint_every + 1
    ) * profile.checkpoint_every
    try:
        while state["env_steps"] < profile.env_steps:
            started, cpu_started = time.perf_counter(), time.process_time()
            if state["env_steps"] < warm_up:
                policy = RandomPolicy(low, high, seed=request.seed * 1000 + state["rounds"])
            else:
                policy = rollout_policy(agent, seed=request.seed * 1000 + state["rounds"])
            stage = None if progress is None else curriculum.stages[progress.stage]
            level = 1.0 if level_progress is None else level_progress.level
            results = pool.collect(policy, profile.steps_per_collect, restart, stage, level)
            restart = False
            collected = time.perf_counter()
            transitions, episodes = flatten(results)
            if replay is not None:
                near = level_progress is not None and level_progress.backed_off
                _store(agent, replay, results, hold=profile.action.hold_steps,
                       near_violations=near)  # fmt: skip
            state["env_steps"] += len(transitions)
            state["episodes"] += len(episodes)
            state["rounds"] += 1
            state["next_indices"] = [r.next_index for r in results]
            if isinstance(agent, PPO):
                agent.observe(np.stack([t.obs for t in transitions]))
                losses = agent.learn(
                    rollouts(agent, results, profile.action.hold_steps), demonstrations
                )
                state["updates"] = agent.updates
            else:
                losses = _updates(agent, replay, profile, state, warm_up, demonstrations)
            row = _round_metrics(transitions, episodes, losses, agent, started)
            row.update(_utilisation(results, started, collected, cpu_started))
            if isinstance(agent, PPO) and agent.cost_names:
                measured = {n: row[f"cost_{n}_per_step"] for n in contract.COST_CHANNELS}
                lambdas = agent.update_lagrange(measured)
                row.update({f"lambda_{k}": v for k, v in lambdas.items()})
            if isinstance(agent, CSAC):
                # The multipliers answer the learnt policy's costs, never the warm-up's
                # uniform random actions (they held no policy to constrain).
                lambdas = agent.lambda_dict()
                if isinstance(policy, ActorPolicy):
                    measured = {n: row[f"cost_{n}_per_step"] for n in contract.COST_CHANNELS}
                    lambdas = agent.update_lagrange(measured)
                row.update({f"lambda_{k}": v for k, v in lambdas.items()})
                row.update({f"budget_{k}": v for k, v in agent.config.cost_budgets.items()})
            if level_progress is not None:
                row["context_level"] = level  # the level this round drew from
                if isinstance(policy, ActorPolicy):
                    budget = agent.step_budgets[agent.cost_names.index("collision")]
                    moved = staging.observe_levels(
                        levels, level_progress, episodes, budget, state["env_steps"]
                    )
                    if moved:
                        bar.write(
                            f"context curriculum: level {level:.2f} -> "
                            f"{level_progress.level:.2f} at {state['env_steps']:,} steps"
                        )
                state["context_levels"] = level_progress.as_dict()
            if progress is not None:
                row["curriculum_stage"] = progress.stage  # the stage this round drew from
                # The stage answers the learnt policy's outcomes, as the multipliers do.
                if isinstance(policy, ActorPolicy) and staging.observe(
                    curriculum, progress, episodes, state["env_steps"]
                ):
                    bar.write(
                        f"curriculum: {stage.name} -> "
                        f"{curriculum.stages[progress.stage].name} at "
                        f"{state['env_steps']:,} steps"
                    )
                state["curriculum"] = progress.as_dict()
                completion, violations = staging.window_rates(progress)
                row.update(
                    curriculum_completion=completion,
                    curriculum_violations=violations,
                )
            skipped = sum(len(r.skipped) for r in results)
            state["skipped"] = state.get("skipped", 0) + skipped  # old checkpoints lack it
            row.update(
                updates=state["updates"],
                episodes_total=state["episodes"],
                episodes_skipped=state["skipped"],
            )
            log.log(state["env_steps"], row)
            bar.update(len(transitions))
            done = state["env_steps"] >= profile.env_steps
            if state["env_steps"] >= next_checkpoint or done:
                _save_checkpoint(
                    checkpoint_path,
                    agent,
                    replay,
                    state,
                    request,
                    workers,
                    profile.action,
                    demonstrations,
                )
                next_checkpoint += profile.checkpoint_every
                restart = True
    finally:
        bar.close()
        pool.close()
        log.close()
    return TrainResult(
        run_dir, state["env_steps"], state["updates"], state["episodes"], checkpoint_path
    )


def critical_ends(transitions: list[Transition]) -> np.ndarray:
    """1.0 for each transition that ends its episode with a critical event, else 0.0.

    Critical: contact (collision cost 1), a road departure or a red light, the events that
    terminate an episode without completing it.
    """
    return np.array(
        [
            float(
                t.terminated
                and (
                    t.costs["collision"] >= 1.0
                    or t.costs["road_departure"] > 0.0
                    or t.costs["red_light"] > 0.0
                )
            )
            for t in transitions
        ],
        dtype=np.float32,
    )


def n_step_returns(
    reward: np.ndarray,
    costs: np.ndarray,
    terminated: np.ndarray,
    ends: np.ndarray,
    n: int,
    gamma: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """n-step sums over consecutive steps of one worker, never across an episode's end.

    For each step t: R_t = sum_(i<k) gamma^i r_(t+i) and the same for every cost column,
    over the k <= n steps up to the first step that ends its episode (``ends``: terminated
    or truncated) or the end of the arrays (a later call continues the episode; a shorter
    return is still a valid target).

    Args:
        reward: Rewards (T,).
        costs: Costs (T, K).
        terminated: Terminal flags (T,).
        ends: Flags of the steps that end their episode, terminated or truncated (T,).
        n: Longest return.
        gamma: Discount per step.

    Returns:
        ``reward`` (T,), ``costs`` (T, K), ``last`` (T,): the index of the step whose next
        observation and ``terminated`` flag the return bootstraps from, and ``horizon``
        (T,): k.
    """
    steps = len(reward)
    total = np.zeros(steps, np.float64)
    cost_total = np.zeros(costs.shape, np.float64)
    last = np.arange(steps)
    horizon = np.zeros(steps, np.float32)
    alive = np.ones(steps, dtype=bool)
    for i in range(n):
        index = np.arange(steps) + i
        alive &= index < steps
        taken = np.minimum(index, steps - 1)[alive]
        total[alive] += gamma**i * reward[taken]
        cost_total[alive] += gamma**i * costs[taken]
        last[alive] = taken
        horizon[alive] += 1
        alive[alive] = ~ends[taken]
    return total.astype(np.float32), cost_total.astype(np.float32), last, horizon


def _returns(transitions: list[Transition], penalty: float, channels, n: int, gamma: float):
    """One worker's steps as arrays and their n-step sums (:func:`n_step_returns`).

    Returns ``terminated`` and ``ends`` (T,), then n_step_returns' reward (with the terminal
    penalty on critical ends), costs of ``channels`` (T, K), ``last`` and ``horizon``.
    """
    terminated = np.array([t.terminated for t in transitions])
    ends = np.array([t.terminated or t.truncated for t in transitions])
    costs = np.array([[t.costs[c] for c in channels] for t in transitions], np.float32)
    returns = n_step_returns(
        np.array([t.reward for t in transitions], dtype=np.float32)
        - penalty * critical_ends(transitions),
        costs.reshape(len(transitions), len(channels)),
        terminated,
        ends,
        n,
        gamma,
    )
    return (terminated, ends, *returns)


def _store(
    agent,
    replay: ReplayBuffer,
    results: list[Collected],
    observe: bool = True,
    hold: int = 1,
    demonstration: bool = False,
    near_violations: bool = False,
) -> None:
    """Each worker's steps into the replay, as n-step transitions (``config.n_step``).

    With ``near_violations`` (a context curriculum that backed off) the steps with a
    positive safety cost (:data:`NEAR_VIOLATION_CHANNELS`) that did not end their episode
    are flagged informative, so an episode replay oversamples them.

    With a policy that holds each action for ``hold`` plant steps (``policy_hz`` below 20),
    a transition starts at a step where the policy chose (``Transition.decision``) and
    spans ``n_step`` decisions (``n_step * hold`` plant steps), so it bootstraps from a
    state where the policy chooses again: the replay holds the decision process the policy
    acts in. A window cut between two decisions by the end of a collection call is dropped
    (the next call continues the episode, the window's later starts are stored).
    """
    penalty = float(getattr(agent.config, "terminal_penalty", 0.0))
    n_step = int(getattr(agent.config, "n_step", 1)) * hold
    for result in results:
        transitions = result.transitions
        if not transitions:
            continue
        obs = np.stack([t.obs for t in transitions])
        if observe:
            agent.observe(obs)
        terminated, ends, reward, costs, last, horizon = _returns(
            transitions, penalty, contract.COST_CHANNELS, n_step, agent.config.gamma
        )
        keep = np.ones(len(transitions), dtype=bool)
        if hold > 1:
            decided = np.array([t.decision for t in transitions])
            keep = decided & ((horizon.astype(np.int64) % hold == 0) | ends[last])
        arrays = {
            "obs": obs[keep],
            "action": np.stack([t.action for t in transitions])[keep],
            "reward": reward[keep],
            "next_obs": np.stack([t.next_obs for t in transitions])[last][keep],
            "terminated": terminated[last][keep],
            "costs": costs[keep],
            "horizon": horizon[keep],
        }
        if isinstance(replay, EpisodeReplay):
            # Episode links: a kept step starts an episode when an earlier step of this
            # call ended the episode before it (the stream's last call may have, too).
            episode = np.concatenate([[0], np.cumsum(ends)[:-1]])[keep]
            starts = np.concatenate([[episode[0] > 0], episode[1:] != episode[:-1]])
            arrays |= {
                "stream": result.worker, "starts": starts, "closed": bool(ends[-1]),
                "demonstration": demonstration,
                "category": np.array([t.category for t in transitions], np.int8)[keep],
                "informative": _informative(transitions, near_violations)[keep],
            }  # fmt: skip
        replay.add_batch(**arrays)


NEAR_VIOLATION_CHANNELS = ("collision", "road_departure", "red_light")
"""Cost channels whose positive cost on a step that goes on marks a near-violation (the
collision channel's TTC risk, a margin to the road edge or a red light; not jerk)."""


def _informative(transitions: list, near_violations: bool) -> np.ndarray:
    """The steps' informative flags, plus their near-violations when asked (see _store)."""
    flags = np.array([t.informative for t in transitions])
    if near_violations:
        costly = np.array([
            any(t.costs.get(name, 0.0) > 0.0 for name in NEAR_VIOLATION_CHANNELS)
            for t in transitions
        ])  # fmt: skip
        ended = np.array([t.terminated or t.truncated for t in transitions])
        flags |= costly & ~ended
    return flags


def rollouts(agent: PPO, results: list[Collected], hold: int = 1) -> list[Rollout]:
    """Each worker's round as a PPO :class:`Rollout` of the policy's decisions.

    With a held action (``hold`` plant steps a decision) a decision's reward and costs are
    the discounted sums over its hold, its next observation the next decision's, its
    discount gamma^k; the round's last decision ends the rollout (GAE bootstraps there).
    """
    penalty = float(agent.config.terminal_penalty)
    out = []
    for result in results:
        transitions = result.transitions
        if not transitions:
            continue
        terminated, ends, reward, costs, last, horizon = _returns(
            transitions, penalty, agent.cost_names, hold, agent.config.gamma
        )
        keep = np.array([t.decision for t in transitions])
        end = ends[last].astype(np.float32)
        end[np.flatnonzero(keep)[-1]] = 1.0  # the round's last decision
        out.append(
            Rollout(
                obs=np.stack([t.obs for t in transitions])[keep],
                action=np.stack([t.action for t in transitions])[keep],
                reward=reward[keep],
                next_obs=np.stack([t.next_obs for t in transitions])[last][keep],
                terminated=terminated[last][keep].astype(np.float32),
                ends=end[keep],
                discount=(agent.config.gamma ** horizon[keep]).astype(np.float32),
                costs=costs[keep],
            )
        )
    return out


def _updates(
    agent,
    replay: ReplayBuffer,
    profile: Profile,
    state: dict,
    warm_up: int,
    demonstrations: DemonstrationSampler | None = None,
):
    """The update phase after a collection round: ``updates_per_step`` per new step."""
    if state["env_steps"] < warm_up or len(replay) < profile.batch_size:
        return {}
    target = math.floor(state["env_steps"] * profile.updates_per_step)
    done = state["updates"]
    sums: dict[str, float] = {}
    count = 0
    for _ in range(max(target - done, 0)):
        demo = None
        if demonstrations is not None and agent.config.bc_weight_at(agent.updates) > 0:
            demo = demonstrations.sample(profile.batch_size)
        if isinstance(agent, ARCRL):  # demonstrations with their history, from the replay
            batch, windows, informative = replay.sample_windows(
                profile.batch_size, agent.chain_length
            )
            if demo is not None:
                demo = replay.sample_windows(
                    profile.batch_size, agent.config.context_window, demonstrations=True
                )[:2]
            stats = agent.update(batch, demo, windows, informative)
        else:
            stats = agent.update(replay.sample(profile.batch_size), demo)
        for key, value in stats.items():
            sums[key] = sums.get(key, 0.0) + float(value)
        count += 1
    state["updates"] = done + count
    return {k: v / count for k, v in sums.items()} if count else {}


def _utilisation(results, started: float, collected: float, cpu_started: float) -> dict:
    """Where a round's time went.

    ``collect_s`` and ``update_s``: wall-clock of the two phases; ``cpu_utilisation``: the
    CPU time of the learner and of every worker over the round's wall-clock time on all the
    cores this process may use (1.0: every core busy throughout).
    """
    now = time.perf_counter()
    cpu = time.process_time() - cpu_started + sum(r.cpu_s for r in results)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return {
        "collect_s": collected - started,
        "update_s": now - collected,
        "cpu_utilisation": cpu / max((now - started) * (cores or 1), 1e-9),
    }


def _round_metrics(transitions, episodes, losses, agent, started: float) -> dict[str, float]:
    elapsed = max(time.perf_counter() - started, 1e-9)
    row: dict[str, float] = {"steps_per_s": len(transitions) / elapsed}
    for name in contract.COST_CHANNELS:
        values = [t.costs[name] for t in transitions]
        row[f"cost_{name}_per_step"] = float(np.mean(values)) if values else 0.0
    if episodes:
        row["episodes"] = len(episodes)
        row["return_mean"] = float(np.mean([e["return"] for e in episodes]))
        row["completion_rate"] = float(np.mean([bool(e["completed"]) for e in episodes]))
        row["collisions_per_episode"] = float(np.mean([e["collisions"] for e in episodes]))
        for name in contract.COST_CHANNELS:
            row[f"cost_{name}_per_episode"] = float(np.mean([e[f"cost_{name}"] for e in episodes]))
    if hasattr(agent, "alpha"):  # the SAC family's temperature
        row["alpha"] = float(agent.alpha)
    row.update(losses)
    return row


# -- behavioural cloning -----------------------------------------------------------------


def _train_bc(request, profile: Profile, workers: int, run_dir: Path) -> TrainResult:

    low, high = action_bounds(profile)
    data_path = run_dir / DEMONSTRATIONS
    if data_path.exists():
        dataset = Dataset.load(data_path)
        box = (tuple(float(v) for v in low), tuple(float(v) for v in high))
        if (dataset.action_low, dataset.action_high) != box:
            raise ValueError(
                f"{data_path}: demonstrations labelled for the action box "
                f"{dataset.action_low}..{dataset.action_high}, the profile's interface "
                f"({profile.action.kind}) has {box[0]}..{box[1]}; delete the file to record anew"
            )
    else:
        dataset, _ = _record_demonstrations(request, profile, workers)
        dataset.save(data_path)
    agent, stats = _clone(dataset, request, profile)
    log = MetricsLog(run_dir)
    log.log(dataset.steps, stats)
    log.close()
    state = {"env_steps": dataset.steps, "updates": agent.updates, "episodes": 0}
    checkpoint_path = run_dir / CHECKPOINT
    _save_checkpoint(checkpoint_path, agent, None, state, request, workers, profile.action)
    return TrainResult(run_dir, dataset.steps, agent.updates, 0, checkpoint_path)


def _record_demonstrations(
    request, profile: Profile, workers: int
) -> tuple[Dataset, list[Collected]]:
    """The profile's DART demonstrations: the dataset and each worker's transitions.

    The demonstrator labels for the profile's interface itself (under ``residual`` the
    label is the correction to the base); the workers execute its (noisy) expert action as
    it is, with no composer.
    """
    low, high = action_bounds(profile)
    per_worker = math.ceil(profile.bc_demo_steps / workers)
    spec = dataclasses.replace(env_spec(request, profile), action=ActionInterface())
    teacher = Demonstrator(profile.action, profile.bc_noise_std, seed=request.seed)
    pool = make_pool(spec, workers, request.seed, request.backend, request.address)
    try:
        results = pool.collect(teacher, per_worker)
    finally:
        pool.close()
    transitions, episodes = flatten(results)
    dataset = Dataset(
        obs=np.stack([t.obs for t in transitions]).astype(np.float32),
        action=np.stack([t.action for t in transitions]).astype(np.float32),
        action_low=tuple(float(v) for v in low),
        action_high=tuple(float(v) for v in high),
        source="expert" if not any(profile.bc_noise_std) else "expert+dart",
        seeds=tuple(int(e["seed"]) for e in episodes),
    )
    return dataset, results


def _clone(dataset: Dataset, request, profile: Profile) -> tuple[BehaviourCloning, dict]:
    """A BC learner fitted to ``dataset`` for ``bc_epochs`` passes, and its statistics."""
    agent = make_agent("bc", profile, request.seed, contract.OBSERVATION_SIZE, request.device)
    steps = max(1, profile.bc_epochs * math.ceil(dataset.steps / profile.batch_size))
    stats = agent.fit(dataset, steps)
    return agent, {
        "demo_steps": dataset.steps,
        "driving_hours": dataset.driving_hours,
        "updates": agent.updates,
        "action_error": agent.action_error(dataset),
        **stats,
    }


DEMONSTRATIONS = "demonstrations.npz"
"""The run's demonstrations file (BC, and SAC-family runs with ``init: bc``)."""

WARM_START_FIELDS = ("hidden_sizes", "action_map", "log_std_min", "log_std_max")
"""Actor settings a warm-started agent must share with the ``bc`` settings of the profile."""


def _warm_start(
    agent, replay: ReplayBuffer, request, profile: Profile, workers: int, run_dir: Path, state
) -> DemonstrationSampler:
    """``init: bc``: clone fresh demonstrations into ``agent`` and seed its replay.

    The cloned actor and its observation normaliser (fitted to the demonstrations) are
    copied into the agent; the demonstrated transitions go into the replay labelled with
    the demonstrator's clean action, their rewards and costs those of the executed noisy
    action. Returns the sampler of the actor loss's BC term.

    Raises:
        ValueError: when the profile's ``bc`` actor settings differ from the agent's.
    """
    bc_config = agent_config(profile, "bc")
    differ = [
        f"{name} {getattr(bc_config, name)} vs {getattr(agent.config, name)}"
        for name in WARM_START_FIELDS
        if getattr(bc_config, name) != getattr(agent.config, name)
    ]
    if differ:
        raise ValueError(
            f"init: bc: the profile's agent.bc and agent.{request.method} actors differ "
            f"({'; '.join(differ)}); the cloned actor cannot be copied"
        )
    if request.progress:  # the bar starts after this phase
        print(
            f"init: bc: recording {profile.bc_demo_steps:,} demonstration steps on {workers} "
            f"worker(s), then cloning them ({profile.bc_epochs} passes)",
            file=sys.stderr,
            flush=True,
        )
    dataset, results = _record_demonstrations(request, profile, workers)
    dataset.save(run_dir / DEMONSTRATIONS)
    cloned, stats = _clone(dataset, request, profile)
    if isinstance(agent, ARCRL):
        agent.load_cloned(cloned.actor, cloned.obs_normalizer)
    else:
        agent.actor.load_state_dict(cloned.actor.state_dict())
        agent.obs_normalizer.load_state_dict(cloned.obs_normalizer.state_dict())
    # The normaliser has seen them; an on-policy learner keeps no replay to seed.
    if replay is not None:
        hold = profile.action.hold_steps
        _store(agent, replay, results, observe=False, hold=hold, demonstration=True)
    state["demo_steps"] = dataset.steps
    state["bc_action_error"] = stats["action_error"]
    return DemonstrationSampler(dataset.obs, dataset.action, seed=request.seed)


def _saved_demonstrations(run_dir: Path, saved: dict, seed: int) -> DemonstrationSampler:
    """The sampler of a resumed ``init: bc`` run, over its recorded demonstrations.

    Raises:
        FileNotFoundError: when the run's demonstrations file is gone.
    """
    path = run_dir / DEMONSTRATIONS
    if not path.exists():
        raise FileNotFoundError(
            f"{path}: the demonstrations of this init: bc run are missing; they cannot be "
            "recorded again without changing the run (start over with --fresh)"
        )
    dataset = Dataset.load(path)
    sampler = DemonstrationSampler(dataset.obs, dataset.action, seed=seed)
    if "demonstrations" in saved:
        sampler.load_state_dict(saved["demonstrations"])
    return sampler


# -- checkpoints ---------------------------------------------------------------------------


def _save_checkpoint(
    path: Path,
    agent,
    replay,
    state: dict,
    request,
    workers: int,
    action: ActionInterface,
    demonstrations: DemonstrationSampler | None = None,
) -> None:
    """Atomic write: a temporary file in the same folder, then ``os.replace``."""
    payload = {
        "method": request.method,
        "town": request.town,
        "seed": int(request.seed),
        "workers": int(workers),
        "action": action.as_dict(),
        "agent": _on_cpu(agent.state_dict()),
        "counters": {
            k: (list(v) if isinstance(v, list) else v) for k, v in state.items() if v is not None
        },
    }
    if replay is not None:
        payload["replay"] = replay.state_dict()
    if demonstrations is not None:
        payload["demonstrations"] = demonstrations.state_dict()
    tmp = path.with_name(path.name + ".tmp")
    torch.save(payload, tmp)
    with open(tmp, "rb") as handle:
        os.fsync(handle.fileno())
    os.replace(tmp, path)


def _on_cpu(value):
    """``value`` with every tensor in it moved to the CPU (checkpoints load anywhere)."""
    if isinstance(value, torch.Tensor):
        return value.cpu()
    if isinstance(value, dict):
        return {k: _on_cpu(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(_on_cpu(v) for v in value)
    return value


FRESH_HINT = "start over with --fresh (the run folder's checkpoint is then replaced)"
"""What a run whose checkpoint cannot be resumed can do."""


def _check_checkpoint(
    saved: dict, request: TrainRequest, workers: int, path: Path, profile: Profile
) -> None:
    counters = saved.get("counters")
    if not isinstance(counters, dict) or not isinstance(counters.get("env_steps"), int):
        raise ValueError(f"{path}: not a training checkpoint (no step counters); {FRESH_HINT}")
    for key, value in (("method", request.method), ("seed", request.seed)):
        if saved.get(key) != value:
            raise ValueError(f"{path}: checkpoint {key} {saved.get(key)!r} != {value!r}")
    saved_action = ActionInterface.from_dict(saved.get("action"))
    if saved_action != profile.action:
        raise ValueError(
            f"{path}: the run learnt in action interface {saved_action.as_dict()}, the "
            f"profile {profile.profile} sets {profile.action.as_dict()}"
        )
    if saved.get("workers") != workers:
        raise ValueError(
            f"{path}: the run used {saved.get('workers')} workers; resume with --workers "
            f"{saved.get('workers')} (episode streams are per worker)"
        )
    saved["counters"].setdefault("next_indices", None)


def load_checkpoint(path: Path | str, mmap: bool = False, hint: str = "") -> dict:
    """A run's checkpoint (``weights_only=True``), or a ValueError naming the file and why.

    The file is checked first: not empty, a whole zip archive (``torch.save``'s format)
    whose members match their checksums, holding a dict with ``method`` and ``agent``; a
    truncated, zero-byte or damaged file is caught here, before anything runs. ``mmap``
    maps the tensors instead of reading them (a cheap check of a large checkpoint).
    ``hint`` is appended to the error (what the user can do).

    Raises:
        FileNotFoundError: No such file.
        ValueError: The file is not a readable training checkpoint.
    """
    import zipfile

    path = Path(path)
    suffix = f"; {hint}" if hint else ""
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such checkpoint")

    def unreadable(why: str) -> ValueError:
        return ValueError(f"{path}: not a readable checkpoint ({why}){suffix}")

    try:
        size = path.stat().st_size
        if size == 0:
            raise unreadable("the file is empty")
        with zipfile.ZipFile(path) as archive:
            bad = archive.testzip()
        if bad is not None:
            raise unreadable(f"{bad} is damaged: its checksum does not match")
        saved = torch.load(path, weights_only=True, mmap=mmap, map_location="cpu")
    except (zipfile.BadZipFile, EOFError) as error:
        raise unreadable(f"truncated or not a torch.save file: {error}") from None
    except OSError as error:
        raise unreadable(error.strerror or str(error)) from None
    except ValueError:
        raise
    except Exception as error:  # torch's unpickler: a foreign or corrupt file
        lines = str(error).strip().splitlines()
        raise unreadable(f"{type(error).__name__}: {lines[0] if lines else ''}") from None
    if not isinstance(saved, dict) or "method" not in saved or "agent" not in saved:
        raise ValueError(f"{path}: not a training checkpoint (no 'method' and 'agent'){suffix}")
    return saved


def _write_json(path: Path, data: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=str), encoding="utf-8")
    os.replace(tmp, path)


def _progress(total: int, initial: int, request: TrainRequest):
    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=initial,
        unit="step",
        desc=f"{request.method} {request.town} seed {request.seed}",
        disable=not request.progress,
        dynamic_ncols=True,
    )
