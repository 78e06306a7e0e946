"""Soft actor-critic (Haarnoja et al. 2018, "Soft Actor-Critic Algorithms and Applications").

Twin reward critics with the clipped double-Q target, Polyak-averaged target critics and
automatic entropy tuning towards -|A|. :meth:`SAC.update` is one gradient step of the
critics, the actor and the temperature, in that order, on one minibatch.

The agent works in the policy's [-1, 1] action box and normalised observations; batches,
:meth:`SAC.act` and the replay buffer use environment units and raw observations. The
training loop (not here) collects transitions, calls :meth:`SAC.observe` on each new
observation to update the normaliser, and :meth:`SAC.update` on sampled batches.
"""

from __future__ import annotations

import contextlib
import copy
import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np
import torch
from torch import nn

from arcrl_sumo.agents.common import (
    RunningNormalizer,
    SACConfig,
    action_scaler,
    check_checkpoint,
    checkpoint_header,
    config_from_dict,
    config_to_dict,
    derive_seeds,
    load_optimizer_state,
    make_generator,
    policy_action,
    seeded_initialisation,
)
from arcrl_sumo.agents.networks import QEnsemble, TanhGaussianActor
from arcrl_sumo.agents.replay import Batch


def td_target(
    reward: torch.Tensor,
    done: torch.Tensor,
    next_value: torch.Tensor,
    gamma: float | torch.Tensor,
) -> torch.Tensor:
    """Target r + gamma (1 - done) V(s'); ``next_value`` may have leading dims.

    ``gamma`` is a number or a per-transition discount (B,), gamma^n for n-step returns
    (:meth:`~arcrl_sumo.agents.replay.Batch.discount`).
    """
    return reward + gamma * (1.0 - done) * next_value


@torch.no_grad()
def soft_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    """Polyak averaging: target <- (1 - tau) target + tau source."""
    for target_param, param in zip(target.parameters(), source.parameters(), strict=True):
        target_param.lerp_(param, tau)


@contextlib.contextmanager
def frozen(*modules: nn.Module) -> Iterator[None]:
    """Evaluate modules without accumulating gradients in their parameters.

    The actor loss differentiates through the critics; their parameters need no gradient
    there, and skipping it saves the backward pass into their weights.
    """
    for module in modules:
        module.requires_grad_(False)
    try:
        yield
    finally:
        for module in modules:
            module.requires_grad_(True)


def optimizer_step(optimizer: torch.optim.Optimizer, loss: torch.Tensor) -> None:
    """Zero the gradients, back-propagate ``loss`` and step."""
    optimizer.zero_grad(set_to_none=True)
    loss.backward()
    optimizer.step()


class SAC:
    """Soft actor-critic agent with twin reward critics and entropy tuning."""

    kind = "sac"
    """Checkpoint tag; :meth:`load_state_dict` refuses another agent's state."""

    def __init__(
        self,
        obs_dim: int,
        action_low: Sequence[float] | np.ndarray,
        action_high: Sequence[float] | np.ndarray,
        config: SACConfig | None = None,
        device: torch.device | str = "cpu",
    ) -> None:
        """Create the agent with freshly initialised networks.

        Args:
            obs_dim: Observation size.
            action_low: Lower action bound per dimension, in environment units.
            action_high: Upper action bound per dimension, in environment units.
            config: Hyperparameters (defaults when None).
            device: Torch device of networks and computation.

        Raises:
            TypeError: for a config of another agent kind.
        """
        self.config = config = config if config is not None else self.default_config()
        if not isinstance(config, type(self.default_config())):
            expected = type(self.default_config()).__name__
            raise TypeError(f"{self.kind} agent: config must be a {expected}")
        self.obs_dim, self.device = int(obs_dim), torch.device(device)
        self.scaler = action_scaler(action_low, action_high, config.action_map)
        self.action_dim = self.scaler.action_dim
        self.target_entropy = (
            -float(self.action_dim) if config.target_entropy is None else config.target_entropy
        )
        init_seed, update_seed, act_seed, *self._spare_seeds = derive_seeds(config.seed, 6)
        with seeded_initialisation(init_seed):
            self.actor = TanhGaussianActor(
                obs_dim,
                self.action_dim,
                config.hidden_sizes,
                config.log_std_min,
                config.log_std_max,
            )
            self.critic = QEnsemble(obs_dim, self.action_dim, config.hidden_sizes, num_members=2)
            self.critic_target = QEnsemble(obs_dim, self.action_dim, config.hidden_sizes, 2)
        self.critic_target.load_state_dict(self.critic.state_dict())
        self.critic_target.requires_grad_(False)
        self.obs_normalizer = RunningNormalizer(
            obs_dim, clip=config.observation_clip, enabled=config.normalize_observations
        )
        for module in (self.actor, self.critic, self.critic_target, self.obs_normalizer):
            module.to(self.device)
        self.log_alpha = torch.tensor(
            math.log(config.initial_alpha), device=self.device, requires_grad=True
        )
        self.actor_optimizer = torch.optim.Adam(self.actor.parameters(), lr=config.actor_lr)
        self.critic_optimizer = torch.optim.Adam(self.critic.parameters(), lr=config.critic_lr)
        self.alpha_optimizer = torch.optim.Adam([self.log_alpha], lr=config.alpha_lr)
        self.generator = make_generator(update_seed, self.device)
        """Noise of the updates (sampled next and current actions)."""
        self.act_generator = make_generator(act_seed, self.device)
        """Exploration noise of :meth:`act` and :meth:`random_action`, apart from updates."""
        self.updates = 0

    @staticmethod
    def default_config() -> SACConfig:
        """The config used when none is given."""
        return SACConfig()

    # -----------------------------------------------------------------------------------
    # Acting
    # -----------------------------------------------------------------------------------

    @property
    def alpha(self) -> float:
        """Current entropy temperature."""
        return self.log_alpha.detach().exp().item()

    def act(self, observation: np.ndarray, deterministic: bool = False) -> np.ndarray:
        """Action(s) in environment units for raw observation(s) (O,) or (N, O).

        Stochastic actions sample the policy with the agent's exploration generator;
        deterministic ones are tanh(mean).
        """
        generator = None if deterministic else self.act_generator
        return policy_action(self.actor, self.obs_normalizer, self.scaler, observation, generator)

    def random_action(self) -> np.ndarray:
        """A uniform random action in environment units (warm-up before learning starts)."""
        unit = torch.rand(self.action_dim, generator=self.act_generator, device=self.device)
        return self.scaler.from_unit(2.0 * unit.cpu().numpy().astype(np.float32) - 1.0)

    def observe(self, observation: np.ndarray) -> None:
        """Fold raw observation(s) into the normaliser (call once per environment step)."""
        self.obs_normalizer.update(observation)

    # -----------------------------------------------------------------------------------
    # Learning
    # -----------------------------------------------------------------------------------

    def prepare(self, batch: Batch) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Normalised obs, next obs and [-1, 1] actions of a batch, on the agent's device.

        Stored actions are clamped into [-1, 1]; a controller's action outside the bounds was
        clipped by the environment before it acted.
        """
        batch = batch.to(self.device)
        action = self.scaler.to_unit(batch.action).clamp(-1.0, 1.0)
        return self.obs_normalizer(batch.obs), self.obs_normalizer(batch.next_obs), action

    def update(
        self, batch: Batch, demonstrations: tuple[torch.Tensor, torch.Tensor] | None = None
    ) -> dict[str, float]:
        """One gradient step of critics, actor and temperature, then the target critics.

        Args:
            batch: Replay minibatch.
            demonstrations: Raw observations and demonstrated actions (environment units)
                for the BC term of the actor loss (``bc_weight``); None: no BC term.

        Returns:
            ``critic_loss``, ``q`` (mean of both critics on the batch), ``target_q``,
            ``actor_loss``, ``alpha_loss``, ``alpha``, ``entropy`` (mean -log pi of the
            current policy) and ``updates`` (count after this one); with demonstrations
            also ``bc_mse`` and ``bc_weight``.
        """
        obs, next_obs, action = self.prepare(batch)
        reward, done = batch.reward.to(self.device), batch.done.to(self.device)
        discount = self.discount(batch)
        alpha = self.log_alpha.detach().exp()

        # Critics: regress both onto the clipped double-Q soft target.
        with torch.no_grad():
            next_action, next_log_pi = self.actor.sample(next_obs, self.generator)
        stats = self.reward_critic_step(
            obs, action, reward, done, next_obs, next_action, next_log_pi, alpha, discount
        )

        # Actor: minimise E[alpha log pi - min_i Q_i(s, pi(s))] (+ the BC term).
        pi, log_pi = self.actor.sample(obs, self.generator)
        with frozen(self.critic):
            q_pi = self.critic(obs, pi).min(dim=0).values
        bc_loss, bc_stats = self.demonstration_loss(q_pi, demonstrations)
        actor_loss = (alpha * log_pi - q_pi).mean() + bc_loss
        optimizer_step(self.actor_optimizer, actor_loss)

        # Temperature, target critics, counter.
        stats |= {"actor_loss": actor_loss.item()} | bc_stats
        return stats | self.finish_update(log_pi.detach())

    def discount(self, batch: Batch) -> torch.Tensor | float:
        """The bootstrap discount of each transition, gamma^horizon, on the agent's device."""
        discount = batch.discount(self.config.gamma)
        return discount.to(self.device) if isinstance(discount, torch.Tensor) else discount

    def demonstration_loss(
        self, q_pi: torch.Tensor, demonstrations: tuple[torch.Tensor, torch.Tensor] | None
    ) -> tuple[torch.Tensor | float, dict[str, float]]:
        """The BC term w x mean|Q| x E_demo[|tanh(mean(s)) - a|^2] of the actor loss.

        ``w`` is :meth:`~arcrl_sumo.agents.common.SACConfig.bc_weight_at` the update count;
        the scale mean|Q| of the policy's values on the replay batch (no gradient) keeps
        ``w`` independent of the reward's scale. Actions are compared in [-1, 1] units.

        Returns:
            The term (0.0 without demonstrations or at weight 0) and its statistics
            ``bc_mse`` and ``bc_weight``.
        """
        weight = self.config.bc_weight_at(self.updates)
        if demonstrations is None or weight <= 0.0:
            return 0.0, {}
        obs, action = demonstrations
        x = self.obs_normalizer(obs.to(self.device))
        target = self.scaler.to_unit(action.to(self.device)).clamp(-1.0, 1.0)
        mean, _ = self.actor(x)
        mse = (torch.tanh(mean) - target).square().sum(dim=-1).mean()
        scale = q_pi.detach().abs().mean()
        return weight * scale * mse, {"bc_mse": mse.item(), "bc_weight": weight}

    def reward_critic_step(
        self,
        obs: torch.Tensor,
        action: torch.Tensor,
        reward: torch.Tensor,
        done: torch.Tensor,
        next_obs: torch.Tensor,
        next_action: torch.Tensor,
        next_log_pi: torch.Tensor,
        alpha: torch.Tensor,
        discount: torch.Tensor | float | None = None,
    ) -> dict[str, float]:
        """Gradient step of the twin critics towards the clipped double-Q soft target.

        y = r + gamma (1 - done) (min_i Q'_i(s', a') - alpha log pi(a'|s')), a' ~ pi(s'),
        with Q' the target critics; both critics regress to the same y. ``discount``:
        per-transition gamma^n of n-step transitions (None: ``config.gamma``).

        Returns:
            ``critic_loss``, ``q`` and ``target_q`` (batch means).
        """
        with torch.no_grad():
            next_q = self.critic_target(next_obs, next_action).min(dim=0).values
            gamma = self.config.gamma if discount is None else discount
            target_q = td_target(reward, done, next_q - alpha * next_log_pi, gamma)
        q = self.critic(obs, action)  # (2, B)
        critic_loss = (q - target_q).square().mean(dim=1).sum()
        optimizer_step(self.critic_optimizer, critic_loss)
        return {
            "critic_loss": critic_loss.item(),
            "q": float(q.detach().mean()),
            "target_q": float(target_q.mean()),
        }

    def finish_update(self, log_pi: torch.Tensor) -> dict[str, float]:
        """Temperature step, Polyak update of the target critics, update counter.

        Returns:
            ``alpha_loss``, ``alpha`` (after the step), ``entropy`` and ``updates``.
        """
        alpha_loss = self.temperature_step(log_pi)
        soft_update(self.critic_target, self.critic, self.config.tau)
        self.updates += 1
        return {
            "alpha_loss": alpha_loss,
            "alpha": self.alpha,
            "entropy": float(-log_pi.mean()),
            "updates": float(self.updates),
        }

    def temperature_step(self, log_pi: torch.Tensor) -> float:
        """Gradient step on J(alpha) = E[-alpha (log pi + target entropy)]; returns J.

        A no-op returning 0 when the temperature is fixed (``autotune_alpha`` false).
        """
        if not self.config.autotune_alpha:
            return 0.0
        alpha_loss = -(self.log_alpha.exp() * (log_pi + self.target_entropy)).mean()
        optimizer_step(self.alpha_optimizer, alpha_loss)
        return alpha_loss.item()

    # -----------------------------------------------------------------------------------
    # Checkpoints
    # -----------------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume training exactly (tensors and plain data only).

        Keys: ``kind``, ``obs_dim``, ``action_low``, ``action_high``, ``config``, ``actor``,
        ``critic``, ``critic_target``, ``log_alpha``, ``actor_optimizer``,
        ``critic_optimizer``, ``alpha_optimizer``, ``obs_normalizer``, ``generator``,
        ``act_generator``, ``updates``. Loads with ``torch.load(..., weights_only=True)``.
        The tensors are copies, so the dict is a snapshot that later training leaves as is.
        """
        state = checkpoint_header(self.kind, self.obs_dim, self.scaler) | {
            "config": config_to_dict(self.config),
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "critic_target": self.critic_target.state_dict(),
            "log_alpha": self.log_alpha.detach().clone(),
            "actor_optimizer": self.actor_optimizer.state_dict(),
            "critic_optimizer": self.critic_optimizer.state_dict(),
            "alpha_optimizer": self.alpha_optimizer.state_dict(),
            "obs_normalizer": self.obs_normalizer.state_dict(),
            "generator": self.generator.get_state(),
            "act_generator": self.act_generator.get_state(),
            "updates": self.updates,
        }
        return copy.deepcopy(state)  # a snapshot: later updates must not change it

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` (same kind, sizes and bounds; any seed).

        Raises:
            ValueError: for another agent's checkpoint or different sizes or bounds.
        """
        check_checkpoint(state, self.kind, self.obs_dim, self.scaler)
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.critic_target.load_state_dict(state["critic_target"])
        with torch.no_grad():
            self.log_alpha.copy_(state["log_alpha"])
        load_optimizer_state(self.actor_optimizer, state["actor_optimizer"])
        load_optimizer_state(self.critic_optimizer, state["critic_optimizer"])
        load_optimizer_state(self.alpha_optimizer, state["alpha_optimizer"])
        self.obs_normalizer.load_state_dict(state["obs_normalizer"])
        self.generator.set_state(state["generator"])
        self.act_generator.set_state(state["act_generator"])
        self.updates = int(state["updates"])

    @classmethod
    def from_state_dict(cls, state: Mapping[str, Any], device: torch.device | str = "cpu"):
        """A new agent built from a checkpoint's own config, then restored from it."""
        config = config_from_dict(type(cls.default_config()), state["config"])
        agent = cls(state["obs_dim"], state["action_low"], state["action_high"], config, device)
        agent.load_state_dict(state)
        return agent
