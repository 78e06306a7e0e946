"""PPO (Schulman et al. 2017): clipped surrogate, GAE(lambda), optionally Lagrangian.

On-policy: every collection round's steps are learnt from and dropped. Per round,
:meth:`PPO.learn` takes each worker's steps in order, computes the values of the
observations and next observations, the advantages by GAE (Schulman et al. 2016),
A_t = delta_t + gamma lambda (1 - end_t) A_(t+1), delta_t = r_t + gamma^k (1 - terminated_t)
V(s'_t) - V(s_t) (k the steps a held action spans; a truncated episode and the round's last
step bootstrap from V(s'), as gymnasium's contract says), normalises them, and runs
``epochs`` passes of minibatches of the clipped surrogate
L = -E[min(rho A, clip(rho, 1 - eps, 1 + eps) A)] + c_v (V - R)^2 - c_e H, rho the
probability ratio against the policy that collected the round.

The policy is SAC's tanh-Gaussian actor (the same network, so a BC warm start copies into
it), acting through :class:`~arcrl_sumo.control.policy.ActorPolicy` like the SAC family;
its entropy is estimated by -log pi of the stored actions. With ``lagrangian``, a cost value
head per channel gives cost advantages by the same GAE, the surrogate adds
sum_k lambda_k rho A_Ck (clipped the pessimistic way), and the multipliers follow Eq. 10 on
the measured cost rates, as CSAC's do (PPO-Lagrangian, Ray et al. 2019).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, NamedTuple

import numpy as np
import torch
from torch import nn

from arcrl_sumo.agents.common import (
    RunningNormalizer,
    _default_budgets,
    _range,
    action_scaler,
    check_action_map,
    check_checkpoint,
    check_config,
    checkpoint_header,
    config_from_dict,
    config_to_dict,
    derive_seeds,
    linear_decay,
    load_optimizer_state,
    make_generator,
    policy_action,
    seeded_initialisation,
)
from arcrl_sumo.agents.networks import TanhGaussianActor, mlp

ACTION_EPSILON = 1e-5
"""Stored actions are clamped into (-1 + eps, 1 - eps) before atanh."""


@dataclass(frozen=True)
class PPOConfig:
    """PPO hyperparameters (defaults: Schulman et al. 2017, CleanRL's continuous PPO).

    Attributes:
        hidden_sizes: Hidden layer widths of the actor and the value network.
        lr: Adam learning rate of actor and value network.
        gamma: Discount factor per environment step.
        gae_lambda: GAE's lambda.
        clip_ratio: epsilon of the clipped surrogate.
        epochs: Passes over each round's steps.
        batch_size: Steps per minibatch.
        value_coef: Weight of the value loss.
        entropy_coef: Weight of the entropy bonus.
        max_grad_norm: Gradient norm clip of each step.
        target_kl: Stop a round's epochs once the approximate KL to the collecting policy
            exceeds this (None: never).
        log_std_min: Lower bound of the actor's pre-tanh log standard deviation.
        log_std_max: Upper bound of it.
        action_map: ``affine`` or ``centred`` (see :class:`~arcrl_sumo.agents.common.
            ActionScaler`).
        normalize_observations: Normalise observations with running statistics.
        observation_clip: Normalised observations are clipped to +- this [std].
        terminal_penalty: Subtracted from the reward of a step that ends the episode with a
            critical event (the training loop applies it).
        init: ``none`` or ``bc`` (the cloned actor and normaliser copied in; the
            demonstrations feed the BC term).
        bc_weight: Weight of the BC term, w x E_demo[|tanh(mean(s)) - a_demo|^2] (no
            critic scale: PPO's loss is on the advantages' unit scale).
        bc_decay_updates: The BC weight falls linearly to 0 over this many minibatch steps.
        lagrangian: Constrain the cost channels with multipliers (PPO-Lagrangian).
        cost_budgets: Episode budget d_k per cost channel (with ``lagrangian``).
        expected_episode_steps: Episode length the budgets refer to [steps].
        lambda_lr: Step size of the multipliers (``normalised``, as the small CSAC's).
        lambda_max: Upper end of the multipliers' interval.
        seed: Seed of every random draw of the agent.
    """

    hidden_sizes: tuple[int, ...] = field(default=(256, 256), metadata=_range(1, 1 << 16))
    lr: float = field(default=3e-4, metadata=_range(0.0, 1.0))
    gamma: float = field(default=0.99, metadata=_range(0.0, 0.9999))
    gae_lambda: float = field(default=0.95, metadata=_range(0.0, 1.0))
    clip_ratio: float = field(default=0.2, metadata=_range(0.0, 1.0))
    epochs: int = field(default=10, metadata=_range(1, 1000))
    batch_size: int = field(default=256, metadata=_range(1, 1 << 20))
    value_coef: float = field(default=0.5, metadata=_range(0.0, 1e3))
    entropy_coef: float = field(default=0.0, metadata=_range(0.0, 1e3))
    max_grad_norm: float = field(default=0.5, metadata=_range(0.0, 1e6))
    target_kl: float | None = field(default=None, metadata=_range(0.0, 1e3))
    log_std_min: float = -5.0
    log_std_max: float = 2.0
    action_map: Literal["affine", "centred"] = "affine"
    normalize_observations: bool = True
    observation_clip: float = field(default=10.0, metadata=_range(1e-3, math.inf))
    terminal_penalty: float = field(default=0.0, metadata=_range(0.0, 1e6))
    init: Literal["none", "bc"] = "none"
    bc_weight: float = field(default=0.0, metadata=_range(0.0, 1e3))
    bc_decay_updates: int = field(default=0, metadata=_range(0, 1 << 34))
    lagrangian: bool = False
    cost_budgets: dict[str, float] = field(
        default_factory=_default_budgets, metadata=_range(0.0, math.inf)
    )
    expected_episode_steps: int = field(default=6000, metadata=_range(1, 1 << 31))
    lambda_lr: float = field(default=0.05, metadata=_range(0.0, math.inf))
    lambda_max: float = field(default=10.0, metadata=_range(0.0, math.inf))
    seed: int = field(default=0, metadata=_range(0, 2**63 - 1))

    def __post_init__(self) -> None:
        check_config(self)
        if not self.hidden_sizes:
            raise ValueError("PPOConfig.hidden_sizes: needs at least one layer")
        if not self.log_std_min < self.log_std_max:
            raise ValueError("PPOConfig.log_std_min: must be below log_std_max")
        check_action_map(self)
        if self.init not in ("none", "bc"):
            raise ValueError(f"PPOConfig.init: none or bc, not {self.init!r}")
        if self.bc_weight > 0 and self.init != "bc":
            raise ValueError("PPOConfig.bc_weight: needs demonstrations (init: bc)")
        if self.lagrangian and not self.cost_budgets:
            raise ValueError("PPOConfig.cost_budgets: the Lagrangian needs a cost channel")

    @property
    def cost_names(self) -> tuple[str, ...]:
        """The constrained channels, in order (none without ``lagrangian``)."""
        return tuple(self.cost_budgets) if self.lagrangian else ()

    def bc_weight_at(self, updates: int) -> float:
        """The BC term's weight after ``updates`` minibatch steps (linear decay to 0)."""
        return linear_decay(self.bc_weight, self.bc_decay_updates, updates)


class Rollout(NamedTuple):
    """One worker's steps of a round, in order (numpy, environment units).

    ``ends`` marks the steps after which the next step is not this episode's continuation
    (terminated, truncated, or the round's last step); ``discount`` is gamma^k of each step
    (k plant steps per decision); ``costs`` (T, K) are the constrained channels' costs.
    """

    obs: np.ndarray
    action: np.ndarray
    reward: np.ndarray
    next_obs: np.ndarray
    terminated: np.ndarray
    ends: np.ndarray
    discount: np.ndarray
    costs: np.ndarray


def gae(
    reward: np.ndarray,
    value: np.ndarray,
    next_value: np.ndarray,
    terminated: np.ndarray,
    ends: np.ndarray,
    discount: np.ndarray,
    lam: float,
) -> np.ndarray:
    """GAE(lambda) advantages over one worker's ordered steps (see the module)."""
    advantages = np.zeros(len(reward), dtype=np.float64)
    running = 0.0
    for t in range(len(reward) - 1, -1, -1):
        delta = reward[t] + discount[t] * (1.0 - terminated[t]) * next_value[t] - value[t]
        running = delta + discount[t] * lam * (1.0 - ends[t]) * running
        advantages[t] = running
    return advantages


class PPO:
    """PPO with a tanh-Gaussian actor, a value network and optional cost values."""

    kind = "ppo"

    def __init__(
        self,
        obs_dim: int,
        action_low: Sequence[float] | np.ndarray,
        action_high: Sequence[float] | np.ndarray,
        config: PPOConfig | None = None,
        device: torch.device | str = "cpu",
    ) -> None:
        """Create the agent.

        Args:
            obs_dim: Observation size.
            action_low: Lower action bound per dimension, in environment units.
            action_high: Upper action bound per dimension, in environment units.
            config: Hyperparameters (defaults when None).
            device: Torch device of networks and computation.
        """
        self.config = config = config if config is not None else PPOConfig()
        if not isinstance(config, PPOConfig):
            raise TypeError("ppo agent: config must be a PPOConfig")
        self.obs_dim, self.device = int(obs_dim), torch.device(device)
        self.scaler = action_scaler(action_low, action_high, config.action_map)
        self.action_dim = self.scaler.action_dim
        self.cost_names = config.cost_names
        init_seed, update_seed, act_seed = derive_seeds(config.seed, 3)
        with seeded_initialisation(init_seed):
            self.actor = TanhGaussianActor(
                obs_dim, self.action_dim, config.hidden_sizes, config.log_std_min,
                config.log_std_max,
            )  # fmt: skip
            # the reward value and one value per constrained cost channel: (B, 1 + K)
            self.value = mlp(obs_dim, config.hidden_sizes, 1 + len(self.cost_names), nn.Tanh)
        self.obs_normalizer = RunningNormalizer(
            obs_dim, clip=config.observation_clip, enabled=config.normalize_observations
        )
        for module in (self.actor, self.value, self.obs_normalizer):
            module.to(self.device)
        params = [*self.actor.parameters(), *self.value.parameters()]
        self.optimizer = torch.optim.Adam(params, lr=config.lr, eps=1e-5)
        self.generator = make_generator(update_seed, self.device)
        self.act_generator = make_generator(act_seed, self.device)
        self.lambdas = torch.zeros(len(self.cost_names), device=self.device)
        self.updates = 0
        self.rounds = 0

    @staticmethod
    def default_config() -> PPOConfig:
        """The config used when none is given."""
        return PPOConfig()

    # -----------------------------------------------------------------------------------
    # Acting
    # -----------------------------------------------------------------------------------

    def act(self, observation: np.ndarray, deterministic: bool = False) -> np.ndarray:
        """Action(s) in environment units for raw observation(s) (O,) or (N, O)."""
        generator = None if deterministic else self.act_generator
        return policy_action(self.actor, self.obs_normalizer, self.scaler, observation, generator)

    def observe(self, observation: np.ndarray) -> None:
        """Fold raw observation(s) into the normaliser."""
        self.obs_normalizer.update(observation)

    # -----------------------------------------------------------------------------------
    # Learning
    # -----------------------------------------------------------------------------------

    def learn(
        self,
        rollouts: Sequence[Rollout],
        demonstrations=None,
    ) -> dict[str, float]:
        """One round: advantages by GAE on each rollout, then the clipped-surrogate epochs.

        Args:
            rollouts: Each worker's steps of the round, in order (see :class:`Rollout`).
            demonstrations: A sampler of (observations, actions) for the BC term
                (``sample(batch_size)``), or None.

        Returns:
            ``policy_loss``, ``value_loss``, ``entropy``, ``approx_kl``, ``clip_fraction``,
            ``epochs`` (run before ``target_kl`` stopped them), ``updates``, and per
            constrained channel ``lambda/<name>``; ``bc_mse`` with demonstrations.
        """
        rollouts = [r for r in rollouts if len(r.obs)]
        if not rollouts:
            return {}
        config = self.config
        obs = torch.as_tensor(np.concatenate([r.obs for r in rollouts]), device=self.device)
        next_obs = torch.as_tensor(
            np.concatenate([r.next_obs for r in rollouts]), device=self.device
        )
        with torch.no_grad():
            x, next_x = self.obs_normalizer(obs), self.obs_normalizer(next_obs)
            values = self.value(x).cpu().numpy().astype(np.float64)
            next_values = self.value(next_x).cpu().numpy().astype(np.float64)
        channels = 1 + len(self.cost_names)
        advantages = np.zeros((len(obs), channels))
        start = 0
        for r in rollouts:
            rows = slice(start, start + len(r.obs))
            signals = [r.reward, *(r.costs[:, k] for k in range(len(self.cost_names)))]
            for c, signal in enumerate(signals):
                advantages[rows, c] = gae(
                    signal, values[rows, c], next_values[rows, c], r.terminated, r.ends,
                    r.discount, config.gae_lambda,
                )  # fmt: skip
            start += len(r.obs)
        returns = torch.as_tensor(advantages + values, dtype=torch.float32, device=self.device)
        adv = torch.as_tensor(advantages, dtype=torch.float32, device=self.device)
        adv = (adv - adv.mean(0)) / (adv.std(0) + 1e-8)
        action = torch.as_tensor(np.concatenate([r.action for r in rollouts]), device=self.device)
        unit = self.scaler.to_unit(action).clamp(-1.0 + ACTION_EPSILON, 1.0 - ACTION_EPSILON)
        with torch.no_grad():
            old_log_prob = self.actor.log_prob(x, unit)
        stats = self._epochs(x, unit, old_log_prob, adv, returns, demonstrations)
        self.rounds += 1
        stats["updates"] = float(self.updates)
        stats |= {f"lambda/{n}": v for n, v in self.lambda_dict().items()}
        return stats

    def _epochs(self, x, unit, old_log_prob, adv, returns, demonstrations) -> dict[str, float]:
        config = self.config
        n = len(x)
        sums: dict[str, float] = {}
        count, epochs = 0, 0
        for _ in range(config.epochs):
            order = torch.randperm(n, generator=self.generator, device=self.device)
            kls = []
            for begin in range(0, n, config.batch_size):
                rows = order[begin : begin + config.batch_size]
                log_prob = self.actor.log_prob(x[rows], unit[rows])
                ratio = (log_prob - old_log_prob[rows]).exp()
                low, high = 1.0 - config.clip_ratio, 1.0 + config.clip_ratio
                reward_adv = adv[rows, 0]
                surrogate = torch.min(ratio * reward_adv, ratio.clamp(low, high) * reward_adv)
                policy_loss = -surrogate.mean()
                for k in range(len(self.cost_names)):  # costs: the pessimistic clip
                    cost_adv = adv[rows, 1 + k]
                    worse = torch.max(ratio * cost_adv, ratio.clamp(low, high) * cost_adv)
                    policy_loss = policy_loss + self.lambdas[k] * worse.mean()
                policy_loss = policy_loss / (1.0 + self.lambdas.sum())
                value_loss = (self.value(x[rows]) - returns[rows]).square().mean()
                entropy = -log_prob.mean()
                loss = policy_loss + config.value_coef * value_loss - config.entropy_coef * entropy
                bc = self._bc_term(demonstrations)
                if bc is not None:
                    loss = loss + bc[0]
                    sums["bc_mse"] = sums.get("bc_mse", 0.0) + bc[1]
                self.optimizer.zero_grad(set_to_none=True)
                loss.backward()
                nn.utils.clip_grad_norm_(
                    [*self.actor.parameters(), *self.value.parameters()], config.max_grad_norm
                )
                self.optimizer.step()
                self.updates += 1
                with torch.no_grad():
                    log_ratio = log_prob - old_log_prob[rows]
                    kl = float(((log_ratio.exp() - 1.0) - log_ratio).mean())
                    clipped = float(((ratio - 1.0).abs() > config.clip_ratio).float().mean())
                kls.append(kl)
                for key, value in (
                    ("policy_loss", policy_loss.item()), ("value_loss", value_loss.item()),
                    ("entropy", entropy.item()), ("approx_kl", kl), ("clip_fraction", clipped),
                ):  # fmt: skip
                    sums[key] = sums.get(key, 0.0) + value
                count += 1
            epochs += 1
            if config.target_kl is not None and np.mean(kls) > config.target_kl:
                break
        out = {k: v / count for k, v in sums.items()}
        out["epochs"] = float(epochs)
        return out

    def _bc_term(self, demonstrations) -> tuple[torch.Tensor, float] | None:
        weight = self.config.bc_weight_at(self.updates)
        if demonstrations is None or weight <= 0.0:
            return None
        obs, action = demonstrations.sample(self.config.batch_size, self.device)
        target = self.scaler.to_unit(action).clamp(-1.0, 1.0)
        mean, _ = self.actor(self.obs_normalizer(obs))
        mse = (torch.tanh(mean) - target).square().sum(dim=-1).mean()
        return weight * mse, mse.item()

    def update_lagrange(self, measured_costs: Mapping[str, float]) -> dict[str, float]:
        """Eq. (10) with the normalised step: lambda_k + eta clip((J_k - d_k) / d_k, -1, 1).

        ``measured_costs``: each constrained channel's mean cost per step since the last
        call (J_k is ``expected_episode_steps`` times it).
        """
        if not self.cost_names:
            return {}
        config = self.config
        for k, name in enumerate(self.cost_names):
            budget = max(float(config.cost_budgets[name]), 1e-6)
            episode = config.expected_episode_steps * float(measured_costs[name])
            step = config.lambda_lr * float(np.clip((episode - budget) / budget, -1.0, 1.0))
            self.lambdas[k] = float(np.clip(float(self.lambdas[k]) + step, 0.0, config.lambda_max))
        return self.lambda_dict()

    def lambda_dict(self) -> dict[str, float]:
        """Current multipliers by channel name."""
        return dict(zip(self.cost_names, self.lambdas.tolist(), strict=True))

    # -----------------------------------------------------------------------------------
    # Checkpoints
    # -----------------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume training exactly (tensors and plain data only)."""
        state = checkpoint_header(self.kind, self.obs_dim, self.scaler) | {
            "config": config_to_dict(self.config),
            "actor": self.actor.state_dict(),
            "value": self.value.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "obs_normalizer": self.obs_normalizer.state_dict(),
            "generator": self.generator.get_state(),
            "act_generator": self.act_generator.get_state(),
            "lambdas": self.lambdas.clone(),
            "updates": self.updates,
            "rounds": self.rounds,
        }
        return copy.deepcopy(state)

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` (same kind, sizes and bounds)."""
        check_checkpoint(state, self.kind, self.obs_dim, self.scaler)
        self.actor.load_state_dict(state["actor"])
        self.value.load_state_dict(state["value"])
        load_optimizer_state(self.optimizer, state["optimizer"])
        self.obs_normalizer.load_state_dict(state["obs_normalizer"])
        self.generator.set_state(state["generator"])
        self.act_generator.set_state(state["act_generator"])
        self.lambdas = state["lambdas"].to(self.device).clone()
        self.updates, self.rounds = int(state["updates"]), int(state["rounds"])

    @classmethod
    def from_state_dict(cls, state: Mapping[str, Any], device: torch.device | str = "cpu"):
        """A new agent built from a checkpoint's own config, then restored from it."""
        config = config_from_dict(PPOConfig, state["config"])
        agent = cls(state["obs_dim"], state["action_low"], state["action_high"], config, device)
        agent.load_state_dict(state)
        return agent
