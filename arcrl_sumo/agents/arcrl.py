"""The ARCRL agent: constrained SAC that acts on an estimated context through gated experts.

The paper's learner (Eq. 3-11; ``../shared/SPEC.md``, "ARCRL agent") on top of
:class:`~arcrl_sumo.agents.csac.CSAC`:

* The context. A :class:`~arcrl_sumo.agents.context.ContextEstimator` reads the chain of
  the last ``context_window`` decisions before a transition (the replay's links,
  :class:`~arcrl_sumo.agents.replay.EpisodeReplay`) and returns the posterior
  N(mu, diag sigma^2); u is its mean variance. It learns by its own loss (Eq. 4) on pairs of
  adjacent windows (``context_shift`` decisions apart); the actor and critics see mu and u detached,
  so a reward cannot buy a context that does not describe the world.
* The critics are CSAC's, on the observation extended by (mu, u): Q_R(s, a, c) and the
  cost ensembles' upper-confidence cost (Eq. 8). The context of s' is taken as that of s
  (it describes the last 2.5 s and changes on that scale; a transition spans 0.05-0.5 s).
* The actor is a :class:`~arcrl_sumo.agents.experts.MixtureActor` (Eq. 5, 6). Its loss is
  Eq. 9 with the entropy coefficient alpha(c) = alpha (1 + alpha_spread u), minus the gate-
  entropy bonus that :class:`~arcrl_sumo.agents.experts.GateUsage` keeps on until every
  expert is used, plus ``gate_roles`` times the gates' cross-entropy against the expert of
  each row's context category (the replay's label: the four experts' named roles; the gates
  read only the detached (mu, u), so they must find the role in the estimated context).
* Uncertainty scaling. The actor's learning rate is actor_lr exp(-beta_u u) / (1 + beta_d D)
  (Eq. 7; u the minibatch's mean uncertainty, D its share of informative transitions); the
  adapters' gradient norm is clipped to adapter_grad_bound exp(-beta_u u); a step whose mean
  KL (fused pre-tanh Gaussians, before and after) exceeds delta_0 exp(-beta_u u) (Eq. 11) is
  halved until it fits.
* Acting. :class:`ContextTracker` holds one episode's window, re-estimates the context every
  ``context_update_every`` decisions, runs the change detector on every estimate and raises
  the exploration noise for ``boost_updates`` estimates after it fires.
"""

from __future__ import annotations

import copy
import math
from collections import deque
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
import torch
from torch import nn

from arcrl_sumo.agents.common import (
    ARCRLConfig,
    LatentConfig,
    RunningNormalizer,
    derive_seeds,
    load_optimizer_state,
    make_generator,
    seeded_initialisation,
)
from arcrl_sumo.agents.context import (
    RESIDUALS,
    SCALAR_SIZE,
    TARGET_SIZE,
    ChangeDetector,
    ContextBatch,
    ContextConfig,
    ContextEstimator,
    DetectorConfig,
    DetectorState,
    Posterior,
    context_loss,
    gaussian_kl,
    prediction_target,
    step_features,
    trust_region,
    uncertainty,
    window_agents,
)
from arcrl_sumo.agents.csac import CSAC
from arcrl_sumo.agents.experts import (
    GateUsage,
    MixtureActor,
    adaptable_share,
    gate_entropy,
    role_loss,
)
from arcrl_sumo.agents.replay import Batch, Windows
from arcrl_sumo.agents.sac import frozen, optimizer_step, soft_update
from arcrl_sumo.contract.observation import AGENT_FIELDS, OBSERVATION_SIZE


class ContextInput(NamedTuple):
    """The estimator's input for a batch of windows: step features and agent rows."""

    steps: torch.Tensor
    agents: torch.Tensor


def context_config(config: ARCRLConfig) -> ContextConfig:
    """The estimator's settings taken from the agent's config."""
    return ContextConfig(
        context_dim=config.context_dim,
        hidden_size=config.context_hidden,
        radius_m=config.radius_m,
        lambda_pred=config.lambda_pred,
        lambda_temp=config.lambda_temp,
        lambda_nce=config.lambda_nce,
        lambda_kl=config.lambda_kl,
        lambda_category=config.lambda_category,
    )


def window_input(
    obs: torch.Tensor, prev_action: torch.Tensor, valid: torch.Tensor, wheelbase_m: float
) -> ContextInput:
    """Step features and agent rows of windows of raw observations (B, T, O)."""
    return ContextInput(
        step_features(obs, prev_action, valid, wheelbase_m), window_agents(obs, valid)
    )


class ARCRL(CSAC):
    """Constrained SAC with a context posterior, gated low-rank experts and uncertainty scaling."""

    kind = "arcrl"
    config: ARCRLConfig

    def __init__(
        self,
        obs_dim: int,
        action_low: Sequence[float] | np.ndarray,
        action_high: Sequence[float] | np.ndarray,
        config: ARCRLConfig | None = None,
        device: torch.device | str = "cpu",
    ) -> None:
        """Create the agent: CSAC's critics on (observation, mu, u), the estimator, the experts.

        Args:
            obs_dim: Observation size (the layout of :mod:`arcrl_sumo.contract`).
            action_low: Lower action bound per dimension, in environment units.
            action_high: Upper action bound per dimension, in environment units.
            config: Hyperparameters (defaults when None).
            device: Torch device of networks and computation.
        """
        config = config if config is not None else self.default_config()
        if not isinstance(config, type(self.default_config())):
            expected = type(self.default_config()).__name__
            raise TypeError(f"{self.kind} agent: config must be a {expected}")
        super().__init__(obs_dim + config.context_dim + 1, action_low, action_high, config, device)
        self.obs_dim = int(obs_dim)
        self.obs_normalizer = RunningNormalizer(
            obs_dim, clip=config.observation_clip, enabled=config.normalize_observations
        ).to(self.device)
        init_seed, noise_seed = derive_seeds(self._spare_seeds[2], 2)
        step_dim = SCALAR_SIZE + self.action_dim + len(RESIDUALS) + 1
        with seeded_initialisation(init_seed):
            self.context = ContextEstimator(
                step_dim, len(AGENT_FIELDS), self.action_dim, TARGET_SIZE, context_config(config)
            )
            self.actor = MixtureActor(
                obs_dim,
                config.context_dim,
                self.action_dim,
                config.hidden_sizes,
                num_experts=config.num_experts,
                rank=config.adapter_rank,
                lora_alpha=config.adapter_alpha,
                adapted_layers=config.adapted_layers,
                gate_temperature=config.gate_temperature,
                gate_spread=config.gate_spread,
                log_std_min=config.log_std_min,
                log_std_max=config.log_std_max,
            )
        self.context.to(self.device)
        self.actor.to(self.device)
        self.actor_optimizer = torch.optim.Adam(self.actor.parameters(), lr=config.actor_lr)
        self.context_optimizer = torch.optim.Adam(self.context.parameters(), lr=config.context_lr)
        self.context_generator = make_generator(noise_seed, self.device)
        self.gate_usage = GateUsage(
            config.num_experts,
            min_usage=config.gate_min_usage,
            initial=config.gate_entropy,
            final=config.gate_entropy_final,
            decay_updates=config.gate_entropy_decay_updates,
        )

    @staticmethod
    def default_config() -> ARCRLConfig:
        """The config used when none is given."""
        return ARCRLConfig()

    @property
    def chain_length(self) -> int:
        """Transitions of history a minibatch row needs: the window plus the pair shift."""
        return self.config.context_window + self.config.context_shift

    def load_cloned(self, actor: nn.Module, normalizer: RunningNormalizer) -> None:
        """A BC warm start: the cloned actor becomes every expert, its normaliser this one."""
        self.actor.load_backbone(actor, self.obs_dim)
        self.obs_normalizer.load_state_dict(normalizer.state_dict())

    def adaptable_share(self) -> tuple[int, int]:
        """(adaptable parameters, parameters of actor and estimator): see ``experts``."""
        return adaptable_share(self.actor, self.context)

    # -----------------------------------------------------------------------------------
    # Acting
    # -----------------------------------------------------------------------------------

    def act(self, observation: np.ndarray, deterministic: bool = False) -> np.ndarray:
        """Not offered: the policy needs the episode's history (use :class:`ContextTracker`)."""
        raise TypeError("arcrl agent: act through a ContextTracker, which keeps the history")

    def observe(self, observation: np.ndarray) -> None:
        """Fold raw observation(s) into the observation normaliser."""
        self.obs_normalizer.update(observation)

    def encode(self, inputs: ContextInput) -> Posterior:
        """The posterior of windows (no gradient)."""
        with torch.no_grad():
            return self.context(*inputs).posterior

    def augment(self, obs: torch.Tensor, posterior: Posterior) -> torch.Tensor:
        """The critics' input: normalised observation, context mean and uncertainty."""
        return torch.cat([obs, posterior.mean, uncertainty(posterior)[:, None]], dim=-1)

    # -----------------------------------------------------------------------------------
    # Learning
    # -----------------------------------------------------------------------------------

    def update(
        self,
        batch: Batch,
        demonstrations: tuple[Batch, Windows] | None = None,
        windows: Windows | None = None,
        informative: torch.Tensor | None = None,
    ) -> dict[str, float]:
        """One step of the estimator, reward and cost critics, actor and temperature.

        Args:
            batch: Replay minibatch.
            demonstrations: Demonstrations from the replay with their history (a batch and
                its windows, ``EpisodeReplay.sample_windows(..., demonstrations=True)``)
                for the BC term of the actor loss (``bc_weight``); None: no BC term.
            windows: The chains of :attr:`chain_length` transitions ending at the batch's
                rows (:meth:`EpisodeReplay.sample_windows`).
            informative: (B,) flags of the rows drawn as informative (D_t of Eq. 7).

        Returns:
            CSAC's keys plus, on the updates that train the estimator, ``context_loss`` and
            its terms (``context_pred``, ``context_temp``, ``context_nce``,
            ``context_kl``); ``uncertainty``,
            ``gate_entropy``, ``gate_weight``, ``usage/<k>``, ``actor_lr``, ``kl``,
            ``trust_bound`` and ``trust_scale``.
        """
        if windows is None:
            raise ValueError("arcrl agent: update needs the batch's context windows")
        config = self.config
        obs, next_obs, action = self.prepare(batch)
        windows = Windows(*(t.to(self.device) for t in windows))
        reward, done = batch.reward.to(self.device), batch.done.to(self.device)
        costs = batch.select_costs(self.cost_names).to(self.device).T  # (K, B)
        discount = self.discount(batch)

        # Context (Eq. 4): the earlier window predicts the step after it; both pair up.
        length = config.context_window
        chain = window_input(windows.obs, windows.prev_action, windows.valid, config.wheelbase_m)
        context_stats: dict[str, float] = {}
        if self.updates % config.context_every == 0:
            # the input statistics follow the replay's steps (a window's last step)
            self.context.update_statistics(chain.steps[:, -1][windows.valid[:, -1]])
            target, target_mask = prediction_target(windows.obs[:, length])
            target_mask &= (windows.valid[:, length - 1] & windows.valid[:, length])[:, None]
            pair = ContextBatch(
                chain, length, windows.action[:, length - 1], target, target_mask,
                windows.category,
            )  # fmt: skip
            loss, terms, current = context_loss(self.context, pair, self.context_generator)
            optimizer_step(self.context_optimizer, loss)
            posterior = Posterior(current.posterior.mean.detach(), current.posterior.var.detach())
            context_stats = {"context_loss": loss.item()}
            context_stats |= {f"context_{k}": v for k, v in terms.items()}
        else:
            posterior = self.encode(
                ContextInput(chain.steps[:, -length:], chain.agents[:, -length:])
            )
        u = uncertainty(posterior)
        critic_obs = self.augment(obs, posterior)
        critic_next = self.augment(next_obs, posterior)
        alpha_base = self.log_alpha.detach().exp()
        alpha = alpha_base * (1.0 + config.alpha_spread * u)

        # Reward critics and cost critics, on (s, c).
        with torch.no_grad():
            next_action, next_log_pi, _ = self.actor.sample(
                next_obs, posterior.mean, u, generator=self.generator
            )
        stats = self.reward_critic_step(
            critic_obs, action, reward, done, critic_next, next_action, next_log_pi, alpha,
            discount,
        )  # fmt: skip
        target_cost = self.cost_targets(costs, done, critic_next, next_action, discount)
        cost_q = self.cost_critic(critic_obs, action)
        cost_critic_loss = (cost_q - target_cost[:, None]).square().mean(dim=-1).sum()
        optimizer_step(self.cost_critic_optimizer, cost_critic_loss)

        # Actor (Eq. 9) with the gate-entropy bonus, Eq. 7's rate and Eq. 11's trust region.
        mean_u = float(u.mean())
        shift_share = 0.0 if informative is None else float(informative.float().mean())
        lr = (
            config.actor_lr
            * math.exp(-config.beta_u * mean_u)
            / (1.0 + config.beta_d * shift_share)
        )
        for group in self.actor_optimizer.param_groups:
            group["lr"] = lr
        before = [p.detach().clone() for p in self.actor.parameters()]
        with torch.no_grad():
            old = self.actor(obs, posterior.mean, u)
        pi, log_pi, out = self.actor.sample(obs, posterior.mean, u, generator=self.generator)
        with frozen(self.critic, self.cost_critic):
            q_pi = self.critic(critic_obs, pi).min(dim=0).values
            cost_ucb = self.upper_confidence_cost(critic_obs, pi)
        penalty = (self.lambdas[:, None] * cost_ucb).sum(dim=0)
        gate_weight = self.gate_usage.update(out.gates)
        entropy_of_gates = gate_entropy(out.gates).mean()
        bc_loss, bc_stats = self.demonstration_loss(q_pi, demonstrations)
        roles = role_loss(out.gates, windows.category) if config.gate_roles > 0 else None
        actor_loss = (
            (alpha * log_pi - q_pi + penalty).mean() - gate_weight * entropy_of_gates + bc_loss
        )
        if roles is not None:
            actor_loss = actor_loss + config.gate_roles * roles
        self.actor_optimizer.zero_grad(set_to_none=True)
        actor_loss.backward()
        bound = config.adapter_grad_bound * math.exp(-config.beta_u * mean_u)
        nn.utils.clip_grad_norm_([p for _, p in self.actor.adapter_parameters()], bound)
        self.actor_optimizer.step()
        kl, scale = self._trust_region(obs, posterior, u, old, before, mean_u)

        stats |= self.finish_update(log_pi.detach())
        soft_update(self.cost_critic_target, self.cost_critic, config.tau)
        stats |= bc_stats | {
            "actor_loss": actor_loss.item(),
            "cost_critic_loss": cost_critic_loss.item(),
            "penalty": float(penalty.detach().mean()),
            **context_stats,
            "uncertainty": mean_u,
            "gate_entropy": entropy_of_gates.item(),
            "gate_weight": gate_weight,
            **({} if roles is None else {"gate_roles": roles.item()}),
            "actor_lr": lr,
            "kl": kl,
            "trust_bound": trust_region(config.trust_region, config.beta_u, mean_u),
            "trust_scale": scale,
        }
        usage = self.gate_usage.usage
        stats |= {f"usage/{k}": float(v) for k, v in enumerate(usage.tolist())}
        for k, name in enumerate(self.cost_names):
            stats[f"lambda/{name}"] = float(self.lambdas[k])
            stats[f"cost_ucb/{name}"] = float(cost_ucb[k].detach().mean())
        return stats

    def demonstration_loss(
        self, q_pi: torch.Tensor, demonstrations: tuple[Batch, Windows] | None
    ) -> tuple[torch.Tensor | float, dict[str, float]]:
        """SAC's BC term (see :meth:`SAC.demonstration_loss`) for the fused policy.

        The demonstrations' context is estimated from their own history (no gradient).
        """
        weight = self.config.bc_weight_at(self.updates)
        if demonstrations is None or weight <= 0.0:
            return 0.0, {}
        batch, windows = demonstrations[0].to(self.device), demonstrations[1]
        windows = Windows(*(t.to(self.device) for t in windows))
        length = self.config.context_window
        posterior = self.encode(
            window_input(
                windows.obs[:, -length:], windows.prev_action[:, -length:],
                windows.valid[:, -length:], self.config.wheelbase_m,
            )
        )  # fmt: skip
        x = self.obs_normalizer(batch.obs)
        target = self.scaler.to_unit(batch.action).clamp(-1.0, 1.0)
        mean = self.actor(x, posterior.mean, uncertainty(posterior)).mean
        mse = (torch.tanh(mean) - target).square().sum(dim=-1).mean()
        scale = q_pi.detach().abs().mean()
        return weight * scale * mse, {"bc_mse": mse.item(), "bc_weight": weight}

    def _trust_region(self, obs, posterior, u, old, before, mean_u) -> tuple[float, float]:
        """Halve the actor's step until its mean KL fits Eq. 11's bound; (KL, step scale)."""
        bound = trust_region(self.config.trust_region, self.config.beta_u, mean_u)
        return fit_trust_region(self.actor, (obs, posterior.mean, u), old, before, bound)

    # -----------------------------------------------------------------------------------
    # Checkpoints
    # -----------------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        """CSAC's state plus the estimator, its optimiser and noise, and the gate usage."""
        return super().state_dict() | copy.deepcopy(
            {
                "context": self.context.state_dict(),
                "context_optimizer": self.context_optimizer.state_dict(),
                "context_generator": self.context_generator.get_state(),
                "gate_usage": self.gate_usage.state_dict(),
            }
        )

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` (same kind, sizes, bounds and channels)."""
        super().load_state_dict(state)
        self.context.load_state_dict(state["context"])
        load_optimizer_state(self.context_optimizer, state["context_optimizer"])
        self.context_generator.set_state(state["context_generator"])
        self.gate_usage.load_state_dict(state["gate_usage"])


class LatentContextSAC(ARCRL):
    """The recurrent latent-context baseline (``--method latent``): see :class:`LatentConfig`.

    ARCRL's estimator and constrained critics with a single actor: one expert, so the gates
    are 1, and none of the uncertainty scaling (the config's defaults).
    """

    kind = "latent"
    config: LatentConfig

    @staticmethod
    def default_config() -> LatentConfig:
        """The config used when none is given."""
        return LatentConfig()


def policy_kl(new, old) -> torch.Tensor:
    """KL(new || old) of the fused pre-tanh Gaussians of two actor passes, (B,).

    The tanh is a bijection, so this is also the KL of the squashed policies.
    """
    return gaussian_kl(
        Posterior(new.mean, (2.0 * new.log_std).exp()),
        Posterior(old.mean, (2.0 * old.log_std).exp()),
    )


def fit_trust_region(
    actor: nn.Module,
    inputs: tuple[torch.Tensor, torch.Tensor, torch.Tensor],
    old,
    before: Sequence[torch.Tensor],
    bound: float,
    halvings: int = 8,
) -> tuple[float, float]:
    """Halve an actor's last step until its mean KL to ``old`` fits ``bound`` (Eq. 11).

    ``inputs`` is the actor's (observation, context mean, u), ``old`` its pass before the
    step and ``before`` its parameters then (in ``actor.parameters()`` order). The step is
    halved at most ``halvings`` times. Returns (the KL after, the step's scale).
    """
    after = [p.detach().clone() for p in actor.parameters()]
    scale = 1.0
    for _ in range(halvings):
        with torch.no_grad():
            kl = float(policy_kl(actor(*inputs), old).mean())
        if kl <= bound:
            break
        scale *= 0.5
        with torch.no_grad():
            for p, b, a in zip(actor.parameters(), before, after, strict=True):
                p.copy_(b + scale * (a - b))
    return kl, scale


class ContextTracker:
    """One episode's context while acting: the window, the estimate, the change detector.

    Call :meth:`observe` with each decision's raw observation, act on the returned
    (mu, u), then :meth:`record` the action taken. The context is re-estimated on the
    first decision and every ``context_update_every`` decisions after; each estimate goes
    to the change detector, whose firing raises exploration for ``boost_updates``
    estimates.
    """

    def __init__(self, estimator: ContextEstimator, config: ARCRLConfig, action_dim: int) -> None:
        """Track with ``estimator`` (used as is: pass a copy to keep it from training)."""
        self.estimator, self.config, self.action_dim = estimator, config, int(action_dim)
        self.estimator_obs_dim = OBSERVATION_SIZE
        self.detector = ChangeDetector(
            DetectorConfig(
                threshold=config.detector_threshold,
                consecutive=config.detector_consecutive,
                reference_rate=config.detector_rate,
                boost_updates=config.boost_updates,
            )
        )
        self.reset()

    def reset(self) -> None:
        """A new episode: no history, no reference."""
        self._embedded: deque[torch.Tensor] = deque(maxlen=self.config.context_window)
        self._last_action = np.zeros(self.action_dim, dtype=np.float32)
        self._decisions = 0
        self.posterior: Posterior | None = None
        self.state = DetectorState(0.0, 0, False, False)
        self.detector.reset()

    def observe(self, observation: np.ndarray) -> tuple[Posterior, DetectorState]:
        """Take one decision's observation; the current posterior (1, C) and detector state.

        Each step is embedded once, when it arrives (the estimator embeds steps one by one,
        :meth:`ContextEstimator.embed`); an estimate runs the recurrent encoder over the
        cached embeddings, after the padding a window of a young episode starts with.
        """
        obs = torch.as_tensor(np.asarray(observation, dtype=np.float32))[None, None]
        prev = torch.from_numpy(self._last_action.copy())[None, None]
        self._embedded.append(self._embed(obs, prev, torch.ones(1, 1, dtype=torch.bool)))
        if self.posterior is None or self._decisions % self.config.context_update_every == 0:
            self.posterior = self._estimate()
            self.state = self.detector.update(Posterior(self.posterior.mean[0],
                                                        self.posterior.var[0]))  # fmt: skip
        else:
            self.state = self.state._replace(fired=False)
        self._decisions += 1
        return self.posterior, self.state

    def record(self, action: np.ndarray) -> None:
        """The action taken at the last observed decision (in the replay's units)."""
        self._last_action = np.asarray(action, dtype=np.float32)

    @property
    def exploration(self) -> float:
        """The log-std added to the fused policy now (the boost while it lasts)."""
        return self.config.exploration_boost if self.state.boosting else 0.0

    def _embed(self, obs: torch.Tensor, prev: torch.Tensor, valid: torch.Tensor) -> torch.Tensor:
        device = next(self.estimator.parameters()).device
        inputs = window_input(obs.to(device), prev.to(device), valid.to(device),
                              self.config.wheelbase_m)  # fmt: skip
        with torch.no_grad():
            return self.estimator.embed(*inputs)[0, 0]

    def _estimate(self) -> Posterior:
        steps = list(self._embedded)
        pad = self.config.context_window - len(steps)
        if pad:
            obs = torch.zeros(1, 1, self.estimator_obs_dim)
            empty = self._embed(obs, torch.zeros(1, 1, self.action_dim),
                                torch.zeros(1, 1, dtype=torch.bool))  # fmt: skip
            steps = [empty] * pad + steps
        with torch.no_grad():
            return self.estimator.encode(torch.stack(steps)[None]).posterior
