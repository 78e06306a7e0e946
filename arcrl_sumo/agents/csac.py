"""Constrained SAC: SAC with per-channel cost-critic ensembles and projected multipliers.

The ARCRL paper's constrained machinery without its context parts:

* Cost critics. Each cost channel k has an ensemble of E critics Q_Ck^(m). Their shared TD
  target takes the *larger* estimate, y_k = c_k + gamma (1 - done) max_m Q'_Ck^(m)(s', a'),
  so that the safety evaluation errs pessimistic (the paper: "the cost target uses the
  larger of the two estimates"). By default the max runs over all E target members
  (``cost_target_members=None``); ``cost_target_members=2`` takes the larger of two members
  drawn at random per update and channel, the paper's wording for E > 2.
* Upper-confidence cost (Eq. 8): Qbar_Ck = mean_m Q_Ck^(m) + kappa_u std_m Q_Ck^(m), with the
  population standard deviation over the E members (zero for identical members).
* Actor loss (Eq. 9, no context): E[alpha log pi - min_i Q_Ri + sum_k lambda_k Qbar_Ck].
* Multipliers (Eq. 10): lambda_k <- clip(lambda_k + eta_lambda (J_Ck - d_k), 0, lambda_max),
  by :meth:`CSAC.update_lagrange`, called by the training loop with measured costs; or,
  with ``lambda_update="normalised"``, the step eta_lambda clip((J_Ck - d_k) / d_k, -1, 1),
  which can fall as fast as it rises.

Budget mapping. Budgets d_k are given per *episode* (cumulative undiscounted cost, Eq. 2)
together with ``expected_episode_steps`` T. The scales involved:

* per-step budget b_k = d_k / T: the mean cost per step that the budget allows;
* critic-value budget v_k = b_k / (1 - gamma): the discounted cost value Q_Ck of a policy
  that incurs exactly b_k every step, the number to compare critic estimates with
  (:attr:`CSAC.value_budgets`; it is reported, not used in the update).

J_Ck is measured, not estimated by the critics. :meth:`CSAC.update_lagrange` takes either
the mean cost per step over the transitions collected since its last call (``per="step"``,
the default; J_Ck = T x that mean, so a budget is effectively a cost *rate*, robust to
episodes of varying length and to truncation) or the mean cumulative cost of the episodes
finished since the last call (``per="episode"``, J_Ck used as is). Either way the violation
J_Ck - d_k is in episode units, the unit of the budgets and of ``lambda_lr``.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from typing import Any, Literal

import numpy as np
import torch

from arcrl_sumo.agents.common import (
    CSACConfig,
    load_optimizer_state,
    make_generator,
    seeded_initialisation,
)
from arcrl_sumo.agents.networks import CostCriticEnsemble, CostCriticHeads
from arcrl_sumo.agents.replay import Batch
from arcrl_sumo.agents.sac import SAC, frozen, optimizer_step, soft_update, td_target


def upper_confidence(values: torch.Tensor, kappa: float, dim: int) -> torch.Tensor:
    """Eq. (8): mean + kappa * std over ensemble members along ``dim`` (population std).

    The square root is guarded so that identical members give exactly the mean and a zero
    (not NaN) gradient.
    """
    mean = values.mean(dim=dim)
    var = values.var(dim=dim, unbiased=False)
    positive = var > 0
    std = torch.where(positive, torch.where(positive, var, 1.0).sqrt(), 0.0)
    return mean + kappa * std


def pessimistic_value(
    values: torch.Tensor, members: int | None, generator: torch.Generator | None = None
) -> torch.Tensor:
    """The larger estimate over ensemble members: (K, E, B) -> (K, B).

    Args:
        values: Target critics' values, member axis 1.
        members: None for the max over all E members; n for the max over n members drawn
            without replacement, per channel.
        generator: Source of the member draw.
    """
    num_costs, ensemble_size, _ = values.shape
    if members is None or members >= ensemble_size:
        return values.max(dim=1).values
    scores = torch.rand(num_costs, ensemble_size, generator=generator, device=values.device)
    chosen = scores.argsort(dim=1)[:, :members]  # (K, n)
    subset = values.gather(1, chosen[:, :, None].expand(-1, -1, values.shape[2]))
    return subset.max(dim=1).values


def step_budget(episode_budget: float, expected_episode_steps: int) -> float:
    """Per-step budget b = d / T of an episode budget d over T expected steps."""
    return episode_budget / expected_episode_steps


def value_budget(per_step_budget: float, gamma: float) -> float:
    """Discounted cost value of incurring ``per_step_budget`` every step: b / (1 - gamma)."""
    return per_step_budget / (1.0 - gamma)


class CSAC(SAC):
    """Constrained soft actor-critic with ensemble cost critics and Lagrange multipliers."""

    kind = "csac"
    config: CSACConfig

    def __init__(
        self,
        obs_dim: int,
        action_low: Sequence[float] | np.ndarray,
        action_high: Sequence[float] | np.ndarray,
        config: CSACConfig | None = None,
        device: torch.device | str = "cpu",
    ) -> None:
        """Create the agent (SAC's networks, plus the cost critics and multipliers).

        Args:
            obs_dim: Observation size.
            action_low: Lower action bound per dimension, in environment units.
            action_high: Upper action bound per dimension, in environment units.
            config: Hyperparameters and budgets (defaults when None).
            device: Torch device of networks and computation.
        """
        super().__init__(obs_dim, action_low, action_high, config, device)
        config = self.config
        self.cost_names = config.cost_names
        k, e = len(self.cost_names), config.ensemble_size
        hidden = config.cost_hidden_sizes or config.hidden_sizes
        critic = CostCriticHeads if config.cost_critic == "heads" else CostCriticEnsemble
        with seeded_initialisation(self._spare_seeds[0]):
            self.cost_critic = critic(obs_dim, self.action_dim, k, e, hidden)
            self.cost_critic_target = critic(obs_dim, self.action_dim, k, e, hidden)
        self.cost_critic_target.load_state_dict(self.cost_critic.state_dict())
        self.cost_critic_target.requires_grad_(False)
        self.cost_critic.to(self.device)
        self.cost_critic_target.to(self.device)
        self.cost_critic_optimizer = torch.optim.Adam(
            self.cost_critic.parameters(), lr=config.cost_critic_lr
        )
        self.cost_generator = make_generator(self._spare_seeds[1], self.device)
        """Member draws of the cost target (used when ``cost_target_members`` is set)."""
        self.lambdas = torch.full((k,), config.initial_lambda, device=self.device)
        """Lagrange multipliers lambda_k, in the order of :attr:`cost_names`."""
        self.lagrange_updates = 0
        self.episode_budgets = tuple(float(config.cost_budgets[n]) for n in self.cost_names)
        """d_k: cumulative cost allowed per episode."""
        self.step_budgets = tuple(
            step_budget(d, config.expected_episode_steps) for d in self.episode_budgets
        )
        """b_k = d_k / T: mean cost per step allowed."""
        self.value_budgets = tuple(value_budget(b, config.gamma) for b in self.step_budgets)
        """v_k = b_k / (1 - gamma): the budget on the scale of the cost critics."""

    @staticmethod
    def default_config() -> CSACConfig:
        """The config used when none is given."""
        return CSACConfig()

    # -----------------------------------------------------------------------------------
    # Cost critics
    # -----------------------------------------------------------------------------------

    def cost_targets(
        self,
        costs: torch.Tensor,
        done: torch.Tensor,
        next_obs: torch.Tensor,
        next_action: torch.Tensor,
        discount: torch.Tensor | float | None = None,
    ) -> torch.Tensor:
        """TD targets of the cost critics, taking the larger target estimate: (K, B).

        Args:
            costs: Costs per channel (K, B).
            done: Termination flags (B,).
            next_obs: Normalised next observations (B, O).
            next_action: Next actions in [-1, 1] (B, A), sampled from the policy.
            discount: Per-transition gamma^n (B,) of n-step transitions (None: gamma).
        """
        with torch.no_grad():
            next_values = self.cost_critic_target(next_obs, next_action)  # (K, E, B)
            larger = pessimistic_value(
                next_values, self.config.cost_target_members, self.cost_generator
            )
            gamma = self.config.gamma if discount is None else discount
            return td_target(costs, done, larger, gamma)

    def upper_confidence_cost(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Eq. (8) for normalised observations and [-1, 1] actions: (K, B)."""
        return upper_confidence(self.cost_critic(obs, action), self.config.kappa_u, dim=1)

    # -----------------------------------------------------------------------------------
    # Learning
    # -----------------------------------------------------------------------------------

    def update(
        self, batch: Batch, demonstrations: tuple[torch.Tensor, torch.Tensor] | None = None
    ) -> dict[str, float]:
        """One gradient step of reward critics, cost critics, actor and temperature.

        ``demonstrations``: as for :meth:`SAC.update` (the BC term of the actor loss).

        Returns:
            SAC's keys (see :meth:`SAC.update`) plus ``cost_critic_loss``, ``penalty``
            (mean sum_k lambda_k Qbar_Ck of the policy's actions) and, per channel
            ``<name>``: ``cost_q/<name>`` (ensemble mean on the batch's actions),
            ``cost_target/<name>``, ``cost_ucb/<name>`` (Qbar of the policy's actions)
            and ``lambda/<name>``.
        """
        obs, next_obs, action = self.prepare(batch)
        reward, done = batch.reward.to(self.device), batch.done.to(self.device)
        costs = batch.select_costs(self.cost_names).to(self.device).T  # (K, B)
        discount = self.discount(batch)
        alpha = self.log_alpha.detach().exp()

        # Reward critics: clipped double-Q soft target.
        with torch.no_grad():
            next_action, next_log_pi = self.actor.sample(next_obs, self.generator)
        stats = self.reward_critic_step(
            obs, action, reward, done, next_obs, next_action, next_log_pi, alpha, discount
        )

        # Cost critics: every member regresses onto the larger target estimate.
        target_cost = self.cost_targets(costs, done, next_obs, next_action, discount)  # (K, B)
        cost_q = self.cost_critic(obs, action)  # (K, E, B)
        cost_critic_loss = (cost_q - target_cost[:, None]).square().mean(dim=-1).sum()
        optimizer_step(self.cost_critic_optimizer, cost_critic_loss)

        # Actor, Eq. (9): alpha log pi - min_i Q_Ri + sum_k lambda_k Qbar_Ck (Eq. 8).
        pi, log_pi = self.actor.sample(obs, self.generator)
        with frozen(self.critic, self.cost_critic):
            q_pi = self.critic(obs, pi).min(dim=0).values
            cost_ucb = self.upper_confidence_cost(obs, pi)  # (K, B)
        penalty = (self.lambdas[:, None] * cost_ucb).sum(dim=0)
        bc_loss, bc_stats = self.demonstration_loss(q_pi, demonstrations)
        actor_loss = (alpha * log_pi - q_pi + penalty).mean() + bc_loss
        optimizer_step(self.actor_optimizer, actor_loss)

        # Temperature, target critics (reward and cost), counter.
        stats |= self.finish_update(log_pi.detach())
        soft_update(self.cost_critic_target, self.cost_critic, self.config.tau)
        per_channel = zip(
            self.cost_names,
            cost_q.detach().mean(dim=(1, 2)).tolist(),
            target_cost.mean(dim=1).tolist(),
            cost_ucb.detach().mean(dim=1).tolist(),
            self.lambdas.tolist(),
            strict=True,
        )
        stats |= bc_stats | {
            "actor_loss": actor_loss.item(),
            "cost_critic_loss": cost_critic_loss.item(),
            "penalty": float(penalty.detach().mean()),
        }
        for name, q_mean, target_mean, ucb_mean, lam in per_channel:
            stats |= {
                f"cost_q/{name}": q_mean,
                f"cost_target/{name}": target_mean,
                f"cost_ucb/{name}": ucb_mean,
                f"lambda/{name}": lam,
            }
        return stats

    def update_lagrange(
        self, measured_costs: Mapping[str, float], per: Literal["step", "episode"] = "step"
    ) -> dict[str, float]:
        """Eq. (10): lambda_k <- clip(lambda_k + eta_lambda (J_Ck - d_k), 0, lambda_max).

        With ``lambda_update="normalised"`` the violation is taken relative to the budget
        and clipped to [-1, 1], so that a multiplier falls as fast as it rises.

        Args:
            measured_costs: Per channel, the measured cost: with ``per="step"`` the mean
                cost per environment step since the last call (J_Ck is T times it); with
                ``per="episode"`` the mean cumulative cost of the episodes finished since
                the last call (J_Ck). Extra channels are ignored.
            per: Scale of ``measured_costs``, see above.

        Returns:
            The new multipliers by channel name.

        Raises:
            KeyError: when a constrained channel is missing.
            ValueError: for an unknown ``per``.
        """
        missing = [n for n in self.cost_names if n not in measured_costs]
        if missing:
            raise KeyError(f"update_lagrange: no measured cost for channel(s) {missing}")
        if per not in ("step", "episode"):
            raise ValueError(f"update_lagrange: per must be step or episode, not {per!r}")
        scale = self.config.expected_episode_steps if per == "step" else 1
        episode_cost = torch.tensor(
            [scale * float(measured_costs[n]) for n in self.cost_names],
            dtype=self.lambdas.dtype,
            device=self.device,
        )
        budgets = torch.tensor(self.episode_budgets, dtype=self.lambdas.dtype, device=self.device)
        violation = episode_cost - budgets
        if self.config.lambda_update == "normalised":
            violation = (violation / budgets.clamp(min=1e-6)).clamp(-1.0, 1.0)
        self.lambdas = (self.lambdas + self.config.lambda_lr * violation).clamp(
            0.0, self.config.lambda_max
        )
        self.lagrange_updates += 1
        return self.lambda_dict()

    def lambda_dict(self) -> dict[str, float]:
        """Current multipliers by channel name."""
        return dict(zip(self.cost_names, self.lambdas.tolist(), strict=True))

    # -----------------------------------------------------------------------------------
    # Checkpoints
    # -----------------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        """SAC's state (see :meth:`SAC.state_dict`) plus the cost critics and multipliers.

        Added keys: ``cost_names``, ``cost_critic``, ``cost_critic_target``,
        ``cost_critic_optimizer``, ``cost_generator``, ``lambdas``, ``lagrange_updates``.
        """
        return super().state_dict() | copy.deepcopy(
            {
                "cost_names": list(self.cost_names),
                "cost_critic": self.cost_critic.state_dict(),
                "cost_critic_target": self.cost_critic_target.state_dict(),
                "cost_critic_optimizer": self.cost_critic_optimizer.state_dict(),
                "cost_generator": self.cost_generator.get_state(),
                "lambdas": self.lambdas.clone(),
                "lagrange_updates": self.lagrange_updates,
            }
        )

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` (same kind, sizes, bounds and cost channels).

        Raises:
            ValueError: for another agent's checkpoint, different sizes, bounds or channels.
        """
        if list(state.get("cost_names", [])) != list(self.cost_names):
            raise ValueError(
                f"csac agent: checkpoint cost channels {state.get('cost_names')} are not "
                f"{list(self.cost_names)}"
            )
        super().load_state_dict(state)
        self.cost_critic.load_state_dict(state["cost_critic"])
        self.cost_critic_target.load_state_dict(state["cost_critic_target"])
        load_optimizer_state(self.cost_critic_optimizer, state["cost_critic_optimizer"])
        self.cost_generator.set_state(state["cost_generator"])
        self.lambdas = state["lambdas"].to(self.device).clone()
        self.lagrange_updates = int(state["lagrange_updates"])
