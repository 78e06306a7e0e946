"""ARCRL's online adaptation, the learning side: adapter snapshots, candidates, shadow tests.

The paper ("Runtime Adaptation and Stability Control"; ``../shared/SPEC.md``, "Online
adaptation") changes only the experts' low-rank adapters online, with the backbone, the
critics, the multipliers and the shield frozen. The parts here are torch only (no threads,
no SUMO); :mod:`arcrl_sumo.control.runtime` schedules them beside the control loop.

* :class:`Snapshot`: an immutable, versioned copy of the actor's adapter tensors. The
  control thread acts on the accepted snapshot; a rollback loads an older one, bit for bit.
* :class:`Adapter`: a learner copy of the actor and the checkpoint's frozen critics.
  :meth:`Adapter.candidate` takes at most ``max_steps`` gradient steps of the actor loss
  (Eq. 9: alpha(c) log pi - min Q_R + sum_k lambda_k Q_C,k^UCB, with the checkpoint's
  multipliers and temperature) on the adapters alone, at the rate of Eq. 7,
  eta_0 exp(-beta_u u) / (1 + beta_d D), with the adapters' gradient norm clipped to
  adapter_grad_bound exp(-beta_u u) and the step shrunk into Eq. 11's trust region
  delta_0 exp(-beta_u u) around the accepted snapshot (its KL measured on the last batch).
  It stops, and yields no candidate, as soon as its measured time passes the budget (an
  overrun never extends a deadline).
* :meth:`Adapter.shadow`: the commit test. On held-out states (never used for a gradient) the
  candidate must predict a higher return, min_i Q_R,i(s, c, pi(s, c)), than the accepted
  snapshot and no higher upper-confidence cost in any channel, on the current context
  neighbourhood (each held-out state with its own context) and on the same states under the
  two nearest adverse contexts (:func:`context_prototypes`). Otherwise the old snapshot stays.
* :func:`context_prototypes`: one point per context category in the estimator's own context
  space, the most probable context of the category under the category head and the N(0, I)
  prior. The adverse ones (weather, behaviour, sensor) are the "nearest adverse contexts".

The encoder's normalisation statistics are marked adaptable (:func:`~arcrl_sumo.agents.
experts.adaptable_parameters`), but this adapter leaves them as trained (not built yet):
changing them changes every stored context, so the shadow test would have to re-encode its
held-out windows (50 windows of 25 decisions: 5.3 ms of CPU time, measured on a loaded
2-core machine, inside a candidate's 120 ms).
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

import torch
import torch.nn.functional as F

from arcrl_sumo.agents.arcrl import ARCRL, fit_trust_region, policy_kl
from arcrl_sumo.agents.common import _range, check_config
from arcrl_sumo.agents.context import adaptation_rate, trust_region
from arcrl_sumo.agents.csac import upper_confidence
from arcrl_sumo.agents.replay import CONTEXT_CATEGORIES
from arcrl_sumo.agents.sac import frozen

ADVERSE = ("weather", "behaviour", "sensor")
"""The adverse context categories (:data:`~arcrl_sumo.agents.replay.CONTEXT_CATEGORIES`)."""


@dataclass(frozen=True)
class AdaptationConfig:
    """Settings of one adaptation candidate and its shadow test.

    Attributes:
        max_steps: Gradient steps per candidate (the paper: at most 4).
        learning_rate: eta_0 of Eq. 7.
        batch_size: Recent states per gradient step.
        matched: Matched replay states (nearest contexts of the trip so far) per step.
        return_margin: The candidate's predicted return must exceed the accepted
            snapshot's by more than this (mean over the held-out sets).
        cost_tolerance: It may raise no channel's upper-confidence cost by more than this
            on any held-out set.
        prototype_steps: Optimiser steps of :func:`context_prototypes`.
        seed: Seed of the candidates' action noise.
    """

    max_steps: int = field(default=4, metadata=_range(1, 1000))
    learning_rate: float = field(default=1e-3, metadata=_range(0.0, 1.0))
    batch_size: int = field(default=64, metadata=_range(1, 1 << 20))
    matched: int = field(default=32, metadata=_range(0, 1 << 20))
    return_margin: float = field(default=0.0, metadata=_range(0.0, 1e9))
    cost_tolerance: float = field(default=0.0, metadata=_range(0.0, 1e9))
    prototype_steps: int = field(default=200, metadata=_range(0, 100_000))
    seed: int = 0

    def __post_init__(self) -> None:
        check_config(self)


class Snapshot(NamedTuple):
    """An accepted (or candidate) set of adapter weights.

    Attributes:
        version: 0 for the checkpoint's own adapters, then one more per accepted candidate.
        tensors: Adapter name (``actor.adapter_parameters()``) -> a private copy.
    """

    version: int
    tensors: Mapping[str, torch.Tensor]

    def equal(self, other: Snapshot) -> bool:
        """Whether both hold bit-identical tensors under the same names."""
        return self.tensors.keys() == other.tensors.keys() and all(
            torch.equal(t, other.tensors[k]) for k, t in self.tensors.items()
        )


def take_snapshot(actor, version: int) -> Snapshot:
    """Copy ``actor``'s adapters into a :class:`Snapshot`."""
    tensors = {n: p.detach().clone() for n, p in actor.adapter_parameters()}
    return Snapshot(int(version), tensors)


def load_snapshot(actor, snapshot: Snapshot) -> None:
    """Copy a snapshot's tensors into ``actor``'s adapters (in place).

    Raises:
        KeyError: The snapshot lacks one of the actor's adapters.
    """
    with torch.no_grad():
        for name, param in actor.adapter_parameters():
            param.copy_(snapshot.tensors[name])


class AdaptationData(NamedTuple):
    """States for a candidate or a shadow test: normalised observations and their context."""

    obs: torch.Tensor
    """(N, O) observations, through the checkpoint's (frozen) normaliser."""
    context: torch.Tensor
    """(N, C) posterior means when the states were seen."""
    u: torch.Tensor
    """(N,) uncertainties when the states were seen."""

    def __len__(self) -> int:
        return int(self.obs.shape[0])

    def take(self, index: torch.Tensor) -> AdaptationData:
        """The rows at ``index``."""
        return AdaptationData(self.obs[index], self.context[index], self.u[index])

    def with_context(self, context: torch.Tensor) -> AdaptationData:
        """The same states under one context (C,) for all of them."""
        return AdaptationData(self.obs, context.expand_as(self.context), self.u)

    @staticmethod
    def cat(*parts: AdaptationData) -> AdaptationData:
        """The rows of ``parts`` one after another."""
        return AdaptationData(*(torch.cat(ts) for ts in zip(*parts, strict=True)))


class Candidate(NamedTuple):
    """What :meth:`Adapter.candidate` made of one batch."""

    snapshot: Snapshot | None
    """The candidate's adapters (None: overrun, no candidate)."""
    steps: int
    """Gradient steps taken."""
    learning_rate: float
    """eta_t of Eq. 7."""
    kl: float
    """Mean KL of the candidate policy to the accepted one on the batch."""
    elapsed_s: float
    """Measured time of the candidate's steps [s]."""
    overrun: bool
    """The budget ran out before the candidate was complete."""


class ShadowResult(NamedTuple):
    """The shadow evaluator's verdict on one candidate."""

    committed: bool
    reason: str
    """``better return, no higher risk`` or why not (which set, which channel)."""
    return_gain: float
    """Mean predicted return, candidate minus accepted, over the held-out sets."""
    cost_gain: dict[str, float]
    """Per channel the largest rise of the upper-confidence cost over the sets."""
    sets: tuple[str, ...]
    """The held-out sets: ``neighbourhood`` and the two adverse contexts by category."""


@torch.enable_grad()
def context_prototypes(estimator, steps: int = 200, lr: float = 0.05) -> torch.Tensor:
    """One context (C,) per category: argmin_z CE(head(z), category) + |z|^2 / 2, (4, C).

    The category head of the estimator names the context category of a context sample; the
    quadratic is the N(0, I) prior's, so each point is the category's most probable context
    under the head and the prior (deterministic: Adam from z = 0, ``steps`` steps).
    """
    head = estimator.category_head
    z = torch.zeros(len(CONTEXT_CATEGORIES), head.in_features, requires_grad=True)
    target = torch.arange(len(CONTEXT_CATEGORIES))
    optimizer = torch.optim.Adam([z], lr=lr)
    with frozen(head):
        for _ in range(steps):
            loss = F.cross_entropy(head(z), target) + 0.5 * z.square().sum(dim=-1).mean()
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
    return z.detach()


class Adapter:
    """The learner side of online adaptation for one ARCRL checkpoint (one thread uses it)."""

    def __init__(self, agent: ARCRL, config: AdaptationConfig | None = None) -> None:
        """Copy ``agent``'s actor, critics, multipliers and temperature; find its prototypes.

        Everything is frozen but the copied actor's adapters.
        """
        self.config = config = config or AdaptationConfig()
        self.agent_config = agent.config
        self.actor = copy.deepcopy(agent.actor).cpu()
        self.actor.requires_grad_(False)
        self.adapters = [p for _, p in self.actor.adapter_parameters()]
        for param in self.adapters:
            param.requires_grad_(True)
        self.critic = copy.deepcopy(agent.critic).cpu().requires_grad_(False)
        self.cost_critic = copy.deepcopy(agent.cost_critic).cpu().requires_grad_(False)
        self.cost_names = tuple(agent.cost_names)
        self.lambdas = agent.lambdas.detach().cpu().clone()
        self.alpha = float(agent.log_alpha.detach().exp())
        self.kappa_u = float(agent.config.kappa_u)
        self.prototypes = context_prototypes(agent.context, config.prototype_steps)
        self.generator = torch.Generator().manual_seed(config.seed)

    # -- the pieces of the actor loss -----------------------------------------------------

    def _critic_input(self, data: AdaptationData) -> torch.Tensor:
        return torch.cat([data.obs, data.context, data.u[:, None]], dim=-1)

    def _ucb(self, critic_obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return upper_confidence(self.cost_critic(critic_obs, action), self.kappa_u, dim=1)

    def actor_loss(self, data: AdaptationData) -> torch.Tensor:
        """Eq. 9 on ``data`` with the checkpoint's alpha(c), critics and multipliers."""
        pi, log_pi, _ = self.actor.sample(data.obs, data.context, data.u,
                                          generator=self.generator)  # fmt: skip
        critic_obs = self._critic_input(data)
        q = self.critic(critic_obs, pi).min(dim=0).values
        penalty = (self.lambdas[:, None] * self._ucb(critic_obs, pi)).sum(dim=0)
        alpha = self.alpha * (1.0 + self.agent_config.alpha_spread * data.u)
        return (alpha * log_pi - q + penalty).mean()

    # -- a candidate ----------------------------------------------------------------------

    def candidate(
        self,
        accepted: Snapshot,
        batches: list[AdaptationData],
        u: float,
        shift: float,
        budget_s: float = math.inf,
        clock: Callable[[], float] = time.perf_counter,
    ) -> Candidate:
        """Up to ``max_steps`` steps from ``accepted``, one per batch (fewer batches: fewer).

        Args:
            accepted: The snapshot the control thread acts on now.
            batches: Training states, one batch per gradient step.
            u: The current uncertainty u_t (Eq. 7, 11 and the gradient bound).
            shift: D_t of Eq. 7: the share of the batches' states after the detector fired.
            budget_s: Measured time the candidate may take; past it, no candidate.
            clock: The time source (a test may pass a slow one).
        """
        start = clock()
        cfg, agent_cfg = self.config, self.agent_config
        load_snapshot(self.actor, accepted)
        lr = adaptation_rate(cfg.learning_rate, agent_cfg.beta_u, agent_cfg.beta_d, u, shift)
        optimizer = torch.optim.Adam(self.adapters, lr=lr)
        bound = agent_cfg.adapter_grad_bound * math.exp(-agent_cfg.beta_u * u)
        steps = 0
        for batch in batches[: cfg.max_steps]:
            loss = self.actor_loss(batch)
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(self.adapters, bound)
            optimizer.step()
            steps += 1
            if clock() - start > budget_s:
                return Candidate(None, steps, lr, math.nan, clock() - start, True)
        # Eq. 11 around the accepted snapshot, on the last batch's states
        data = batches[steps - 1] if steps else None
        kl = 0.0
        if data is not None:
            inputs = (data.obs, data.context, data.u)
            candidate = [p.detach().clone() for p in self.actor.parameters()]
            load_snapshot(self.actor, accepted)
            with torch.no_grad():
                old = self.actor(*inputs)
            before = [p.detach().clone() for p in self.actor.parameters()]
            with torch.no_grad():
                for p, c in zip(self.actor.parameters(), candidate, strict=True):
                    p.copy_(c)
            bound_kl = trust_region(agent_cfg.trust_region, agent_cfg.beta_u, u)
            kl, _ = fit_trust_region(self.actor, inputs, old, before, bound_kl)
        elapsed = clock() - start
        if elapsed > budget_s:
            return Candidate(None, steps, lr, kl, elapsed, True)
        return Candidate(take_snapshot(self.actor, accepted.version + 1), steps, lr, kl,
                         elapsed, False)  # fmt: skip

    # -- the shadow test ------------------------------------------------------------------

    def adverse_contexts(self, context: torch.Tensor) -> list[tuple[str, torch.Tensor]]:
        """The two adverse prototypes nearest to ``context`` (C,), nearest first.

        The adverse category the context itself is read as (by the category head) is left
        out: its neighbourhood is the current one.
        """
        adverse = [CONTEXT_CATEGORIES.index(c) for c in ADVERSE]
        distance = (self.prototypes[adverse] - context[None]).square().sum(dim=-1)
        order = torch.argsort(distance).tolist()
        picked = [adverse[k] for k in order][:2]
        return [(CONTEXT_CATEGORIES[k], self.prototypes[k]) for k in picked]

    @torch.no_grad()
    def evaluate(self, snapshot: Snapshot, data: AdaptationData) -> tuple[float, torch.Tensor]:
        """A snapshot's predicted return and per-channel upper-confidence cost (K,) on ``data``.

        Of its deterministic policy, as means over the states.
        """
        load_snapshot(self.actor, snapshot)
        action = self.actor.act(data.obs, data.context, data.u)
        critic_obs = self._critic_input(data)
        value = self.critic(critic_obs, action).min(dim=0).values.mean()
        return float(value), self._ucb(critic_obs, action).mean(dim=1)

    def shadow(
        self, accepted: Snapshot, candidate: Snapshot, held_out: AdaptationData,
        context: torch.Tensor,
    ) -> ShadowResult:  # fmt: skip
        """Commit ``candidate`` only if it predicts a higher return and no higher risk.

        The sets are ``held_out`` with its own contexts (the current neighbourhood) and the
        same states under the two adverse prototypes nearest to ``context`` (C,, the
        current posterior mean).
        """
        cfg = self.config
        sets = [("neighbourhood", held_out)]
        sets += [(name, held_out.with_context(z)) for name, z in self.adverse_contexts(context)]
        gains, rises = [], []
        for _, data in sets:
            value_old, cost_old = self.evaluate(accepted, data)
            value_new, cost_new = self.evaluate(candidate, data)
            gains.append(value_new - value_old)
            rises.append(cost_new - cost_old)
        return_gain = sum(gains) / len(gains)
        rise = torch.stack(rises)  # (sets, K)
        cost_gain = {n: float(rise[:, k].max()) for k, n in enumerate(self.cost_names)}
        names = tuple(n for n, _ in sets)
        worst = torch.nonzero(rise > cfg.cost_tolerance)
        if len(worst):
            s, k = worst[0].tolist()
            reason = (f"higher {self.cost_names[k]} risk on the {names[s]} set "
                      f"(+{float(rise[s, k]):.4g})")  # fmt: skip
            return ShadowResult(False, reason, return_gain, cost_gain, names)
        if not return_gain > cfg.return_margin:
            reason = f"return not higher ({return_gain:+.4g})"
            return ShadowResult(False, reason, return_gain, cost_gain, names)
        return ShadowResult(True, "better return, no higher risk", return_gain, cost_gain,
                            names)  # fmt: skip

    @torch.no_grad()
    def divergence(self, new: Snapshot, old: Snapshot, data: AdaptationData) -> float:
        """Mean KL(new || old) of two snapshots' fused policies on ``data``."""
        load_snapshot(self.actor, new)
        out_new = self.actor(data.obs, data.context, data.u)
        load_snapshot(self.actor, old)
        out_old = self.actor(data.obs, data.context, data.u)
        return float(policy_kl(out_new, out_old).mean())
