"""What every agent shares: configs, action scaling, observation normalisation, seeding.

Agents never import SUMO, the environment or the controllers: they see observations as flat
float vectors, actions as vectors between the environment's bounds and costs as named
channels. The few facts they need about the environment (the cost channels, the control
period) come from :mod:`arcrl_sumo.contract`, which depends on nothing.

Configs are frozen dataclasses in the form that the scenario loader
(:func:`arcrl_sumo.scenarios.config.from_mapping`) builds from YAML: plain typed fields with
``metadata["range"]`` bounds, checked here as well when a config is built in code.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import math
import random
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, TypeVar

import numpy as np
import torch
from torch import nn

C = TypeVar("C")


# ---------------------------------------------------------------------------------------
# Configs
# ---------------------------------------------------------------------------------------


def _range(low: float, high: float) -> dict[str, tuple[float, float]]:
    return {"range": (low, high)}


def check_config(config: object) -> None:
    """Check every field with ``metadata["range"]`` of a config dataclass.

    Numbers, ``None`` (skipped), every item of a tuple and every value of a dict are checked.

    Raises:
        ValueError: naming the class, the field and the offending value.
    """
    name = type(config).__name__
    for spec in dataclasses.fields(config):  # type: ignore[arg-type]
        if "range" not in spec.metadata:
            continue
        low, high = spec.metadata["range"]
        value = getattr(config, spec.name)
        if isinstance(value, Mapping):
            items = list(value.values())
        elif isinstance(value, (tuple, list)):
            items = list(value)
        else:
            items = [value]
        for item in items:
            if item is None:
                continue
            if isinstance(item, bool) or not isinstance(item, (int, float)):
                raise ValueError(f"{name}.{spec.name}: {item!r} is not a number")
            if not low <= item <= high:  # also rejects NaN
                raise ValueError(f"{name}.{spec.name}: {item:g} is outside [{low:g}, {high:g}]")


def config_to_dict(config: object) -> dict[str, Any]:
    """A config as plain data (tuples as lists), safe for ``torch.load(weights_only=True)``."""

    def plain(value: Any) -> Any:
        if isinstance(value, (tuple, list)):
            return [plain(v) for v in value]
        if isinstance(value, Mapping):
            return {str(k): plain(v) for k, v in value.items()}
        return value

    return {f.name: plain(getattr(config, f.name)) for f in dataclasses.fields(config)}  # type: ignore[arg-type]


def config_from_dict(cls: type[C], data: Mapping[str, Any]) -> C:
    """Rebuild a config saved by :func:`config_to_dict` (lists back to tuples).

    Raises:
        ValueError: for a key that is not a field of ``cls``.
    """
    names = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    unknown = sorted(set(data) - names)
    if unknown:
        raise ValueError(f"{cls.__name__}: unknown field(s) {', '.join(unknown)}")
    values = {k: tuple(v) if isinstance(v, list) else v for k, v in data.items()}
    return cls(**values)


@dataclass(frozen=True)
class SACConfig:
    """Soft actor-critic hyperparameters (defaults: Haarnoja et al. 2018, CleanRL).

    Attributes:
        hidden_sizes: Hidden layer widths of the actor and of every critic.
        actor_lr: Adam learning rate of the actor.
        critic_lr: Adam learning rate of the reward critics.
        alpha_lr: Adam learning rate of the entropy temperature log(alpha).
        gamma: Discount factor per environment step (0.99 at 20 Hz: a 2 s horizon).
        tau: Polyak averaging rate of the target critics per update.
        batch_size: Transitions per update (sampled by the training loop).
        buffer_capacity: Replay buffer capacity in transitions (used by the training loop).
        learning_starts: Environment steps of uniform random actions before the first update
            (used by the training loop).
        initial_alpha: Entropy temperature before any tuning.
        autotune_alpha: Tune alpha towards ``target_entropy`` (else alpha stays fixed).
        target_entropy: Target policy entropy [nats]; None means -|A| (-2 for driving).
        log_std_min: Lower bound of the actor's pre-tanh log standard deviation.
        log_std_max: Upper bound of the actor's pre-tanh log standard deviation.
        action_map: How the policy's [-1, 1] maps onto the action box: ``affine`` (unit 0 is
            the box's middle: -3.5 m/s^2 for the ego) or ``centred`` (piecewise linear,
            unit 0 is 0 in every dimension: no steering, no acceleration; see
            :class:`ActionScaler`).
        normalize_observations: Normalise observations with running mean and variance.
        observation_clip: Normalised observations are clipped to +- this [std].
        terminal_penalty: Subtracted from the reward of a step that ends the episode with a
            critical event (contact, road departure, red light) when it goes into the
            replay; the training loop applies it (0: none, the paper's reward). For the
            unconstrained methods, for which the cost channels are otherwise invisible.
        init: How the training loop starts the agent. ``none``: fresh networks, then
            ``learning_starts`` steps of uniform random actions. ``bc``: a warm start from
            demonstrations: the loop records the profile's DART demonstrations, clones them
            (the profile's ``bc`` agent settings), copies the cloned actor and its
            observation normaliser into this agent, seeds the replay with the demonstrated
            transitions and skips the random warm-up.
        bc_weight: Weight w of a behaviour-cloning term in the actor loss,
            w x mean|Q| x E_demo[|tanh(mean(s)) - a_demo|^2] in [-1, 1] action units on a
            minibatch of the demonstrations (TD3+BC's scaling by the critic's magnitude,
            Fujimoto & Gu 2021: w = 0.4 is their alpha = 2.5); needs ``init: bc``.
        bc_decay_updates: The BC weight falls linearly from ``bc_weight`` to 0 over this
            many updates (0: it stays constant).
        n_step: Length of the n-step returns of the critics' targets: the training loop
            stores sum_i gamma^i r_(t+i) over up to n steps of one episode with the
            observation n steps on, and the target bootstraps with gamma^n (1: one-step TD).
        seed: Seed of every random draw of the agent (initialisation, sampling).
    """

    hidden_sizes: tuple[int, ...] = field(default=(256, 256), metadata=_range(1, 1 << 16))
    actor_lr: float = field(default=3e-4, metadata=_range(0.0, 1.0))
    critic_lr: float = field(default=3e-4, metadata=_range(0.0, 1.0))
    alpha_lr: float = field(default=3e-4, metadata=_range(0.0, 1.0))
    gamma: float = field(default=0.99, metadata=_range(0.0, 0.9999))
    tau: float = field(default=0.005, metadata=_range(0.0, 1.0))
    batch_size: int = field(default=256, metadata=_range(1, 1 << 20))
    buffer_capacity: int = field(default=1_000_000, metadata=_range(1, 1 << 34))
    learning_starts: int = field(default=5_000, metadata=_range(0, 1 << 34))
    initial_alpha: float = field(default=1.0, metadata=_range(1e-8, 1e4))
    autotune_alpha: bool = True
    target_entropy: float | None = None
    log_std_min: float = -5.0
    log_std_max: float = 2.0
    action_map: Literal["affine", "centred"] = "affine"
    normalize_observations: bool = True
    observation_clip: float = field(default=10.0, metadata=_range(1e-3, math.inf))
    terminal_penalty: float = field(default=0.0, metadata=_range(0.0, 1e6))
    init: Literal["none", "bc"] = "none"
    bc_weight: float = field(default=0.0, metadata=_range(0.0, 1e3))
    bc_decay_updates: int = field(default=0, metadata=_range(0, 1 << 34))
    n_step: int = field(default=1, metadata=_range(1, 1000))
    seed: int = field(default=0, metadata=_range(0, 2**63 - 1))

    def __post_init__(self) -> None:
        check_config(self)
        name = type(self).__name__
        if not self.hidden_sizes:
            raise ValueError(f"{name}.hidden_sizes: needs at least one layer")
        if not self.log_std_min < self.log_std_max:
            raise ValueError(f"{name}.log_std_min: must be below log_std_max")
        check_action_map(self)
        if self.init not in ("none", "bc"):
            raise ValueError(f"{name}.init: none or bc, not {self.init!r}")
        if self.bc_weight > 0 and self.init != "bc":
            raise ValueError(f"{name}.bc_weight: needs demonstrations (init: bc)")

    def bc_weight_at(self, updates: int) -> float:
        """The BC term's weight after ``updates`` updates (linear decay to 0)."""
        return linear_decay(self.bc_weight, self.bc_decay_updates, updates)


def linear_decay(weight: float, decay_updates: int, updates: int) -> float:
    """``weight`` falling linearly to 0 over ``decay_updates`` updates (0: constant)."""
    if decay_updates == 0:
        return weight
    return weight * max(0.0, 1.0 - updates / decay_updates)


def _default_budgets() -> dict[str, float]:
    return {"collision": 1.0, "road_departure": 0.5, "red_light": 0.5, "jerk": 10.0}


@dataclass(frozen=True)
class CSACConfig(SACConfig):
    """Constrained SAC: SAC plus per-channel cost-critic ensembles and Lagrange multipliers.

    Budgets are per episode (cumulative undiscounted cost d_k of Eq. 2) and are mapped to the
    per-step scale with ``expected_episode_steps``: see :mod:`arcrl_sumo.agents.csac`.

    Attributes:
        cost_budgets: Episode budget d_k per cost channel, in the channel's cost units summed
            over an episode; the keys name the channels (their order is the cost order). The
            defaults are placeholders for experiments to set.
        expected_episode_steps: Episode length the budgets refer to [steps]; 6000 steps are
            300 s at 20 Hz, a 3.3 km route at 11 m/s.
        ensemble_size: Cost critics per channel (E of Eq. 8).
        kappa_u: Weight of the ensemble standard deviation in the upper-confidence cost.
        cost_target_members: Ensemble members whose largest target estimate is the cost TD
            target: None for all E members, 2 for the larger of two members drawn at random
            per update and channel.
        cost_critic_lr: Adam learning rate of the cost critics.
        cost_critic: ``ensemble``: K x E independent critics (one network per channel and
            member, :class:`~arcrl_sumo.agents.networks.CostCriticEnsemble`); ``heads``: E
            critics with one head per channel (:class:`~arcrl_sumo.agents.networks.
            CostCriticHeads`), about K times cheaper to update.
        cost_hidden_sizes: Hidden layer widths of the cost critics (None: ``hidden_sizes``).
        lambda_lr: Step size eta_lambda of the multiplier update: per unit of episode-budget
            violation (``projected``), or the largest step a round may take (``normalised``).
        lambda_update: ``projected``: Eq. (10), lambda_k + eta (J_k - d_k); a multiplier
            then rises with the violation but falls at most eta d_k a round.
            ``normalised``: lambda_k + eta clip((J_k - d_k) / d_k, -1, 1) (``d_k`` at least
            ``1e-6``), which rises and falls at the same rate: eta a round at most.
        lambda_max: Upper end of the multiplier interval [0, lambda_max] (Eq. 10).
        initial_lambda: Multiplier value before any update.
    """

    cost_budgets: dict[str, float] = field(
        default_factory=_default_budgets, metadata=_range(0.0, math.inf)
    )
    expected_episode_steps: int = field(default=6000, metadata=_range(1, 1 << 31))
    ensemble_size: int = field(default=3, metadata=_range(1, 64))
    kappa_u: float = field(default=1.0, metadata=_range(0.0, 100.0))
    cost_target_members: int | None = field(default=None, metadata=_range(1, 64))
    cost_critic_lr: float = field(default=3e-4, metadata=_range(0.0, 1.0))
    cost_critic: Literal["ensemble", "heads"] = "ensemble"
    cost_hidden_sizes: tuple[int, ...] | None = field(default=None, metadata=_range(1, 1 << 16))
    lambda_lr: float = field(default=0.01, metadata=_range(0.0, math.inf))
    lambda_update: Literal["projected", "normalised"] = "projected"
    lambda_max: float = field(default=100.0, metadata=_range(0.0, math.inf))
    initial_lambda: float = field(default=0.0, metadata=_range(0.0, math.inf))

    def __post_init__(self) -> None:
        super().__post_init__()
        name = type(self).__name__
        if not self.cost_budgets:
            raise ValueError(f"{name}.cost_budgets: needs at least one cost channel")
        members = self.cost_target_members
        if members is not None and members > self.ensemble_size:
            raise ValueError(
                f"{name}.cost_target_members: {members} is above ensemble_size {self.ensemble_size}"
            )
        if self.lambda_update not in ("projected", "normalised"):
            raise ValueError(
                f"{name}.lambda_update: projected or normalised, not {self.lambda_update!r}"
            )
        if self.cost_critic not in ("ensemble", "heads"):
            raise ValueError(f"{name}.cost_critic: ensemble or heads, not {self.cost_critic!r}")
        if self.cost_hidden_sizes is not None and not self.cost_hidden_sizes:
            raise ValueError(f"{name}.cost_hidden_sizes: needs at least one layer")
        if self.initial_lambda > self.lambda_max:
            raise ValueError(f"{name}.initial_lambda: above lambda_max {self.lambda_max:g}")

    @property
    def cost_names(self) -> tuple[str, ...]:
        """The constrained cost channels, in order."""
        return tuple(self.cost_budgets)


@dataclass(frozen=True)
class ARCRLConfig(CSACConfig):
    """ARCRL: constrained SAC with a context estimator, gated experts and uncertainty scaling.

    CSAC's fields configure the critics, budgets and multipliers; these configure the parts
    of :mod:`arcrl_sumo.agents.context` and :mod:`arcrl_sumo.agents.experts`.

    Attributes:
        context_dim: Size of the context c.
        context_hidden: Width of the context encoder (GRU state, embeddings).
        context_window: Decisions in a context window (25 at a 10 Hz policy rate: 2.5 s;
            50 at 20 Hz).
        context_shift: Decisions between the starts of the two windows of a temporal /
            InfoNCE pair: the window's length by default, adjacent windows (the later one
            starts where the earlier one ends), so that what the pair shares is what
            persists over 5 s of one episode (the weather, the sensors, the traffic's
            manner), not the present state two overlapping windows share. (With 2, the
            windows overlapping in 23 of 25 decisions, a linear probe from the posterior
            mean told weather, sensor or behaviour episodes from nominal ones no better than
            0.42-0.73 balanced accuracy, where the window's own observation scalars gave
            0.94-0.99 for weather and sensor: ``arcrl probe``, docs/learning.md.)
        context_update_every: Decisions between re-estimates of the context when acting.
        context_lr: Adam learning rate of the context estimator.
        context_every: The estimator takes a step of Eq. 4 every this many updates (the
            others only read the context of their minibatch, without gradients: the
            paper's alternation of critic, context and actor updates).
        lambda_pred: Weight of the dynamics-prediction term of Eq. 4.
        lambda_temp: Weight of the temporal-consistency term.
        lambda_nce: Weight of the InfoNCE term.
        lambda_kl: Weight of the KL to N(0, I).
        lambda_category: Weight of the category term added to Eq. 4 (see
            :class:`~arcrl_sumo.agents.context.ContextConfig`).
        radius_m: Agents within this distance enter the context's attention [m].
        wheelbase_m: Wheelbase of the single-track model behind the step features' model
            errors (the ego's; see :func:`~arcrl_sumo.agents.context.step_features`).
        num_experts: Experts M (4: free flow, dense interaction, low friction, degraded
            perception).
        adapter_rank: Rank of every expert adapter.
        adapter_alpha: Adapter scale numerator (alpha / r).
        adapted_layers: Backbone hidden layers (the last ones) carrying adapters; the heads
            always carry them.
        gate_temperature: tau_g of Eq. 5.
        gate_spread: kappa_g: the gates' temperature is tau_g (1 + kappa_g u).
        gate_entropy: Weight of the gate-entropy bonus until every expert is used.
        gate_entropy_final: The weight it decays to once they are.
        gate_entropy_decay_updates: Updates over which it decays.
        gate_min_usage: Running mean gate every expert must reach first.
        gate_roles: Weight of the experts' roles in the actor loss: the cross-entropy of
            the gates against the expert of each row's context category (nominal -> free
            flow, behaviour -> dense interaction, weather -> low friction, sensor ->
            degraded perception; :data:`~arcrl_sumo.agents.experts.EXPERT_ROLES`). The
            gates see only (mu, u), so this teaches them to read the roles off the
            estimated context; it needs 4 experts, 0 turns it off.
        alpha_spread: The entropy coefficient alpha(c) = alpha (1 + alpha_spread u): a
            wider action distribution where the context is uncertain.
        beta_u: Uncertainty scale of the learning rate (Eq. 7), the trust region (Eq. 11)
            and the adapters' gradient bound.
        beta_d: Shift scale of the learning rate (Eq. 7); D_t is the minibatch's share of
            informative transitions (detector firings, shift steps).
        trust_region: delta_0 of Eq. 11: the largest mean KL (pre-tanh, fused policy) one
            actor update may move; a larger step is halved until it fits.
        adapter_grad_bound: The adapters' gradient norm is clipped to this times
            exp(-beta_u u).
        detector_threshold: Divergence of the latest posterior from the reference that
            counts as an exceedance [nats].
        detector_consecutive: Exceedances in a row that fire the detector.
        detector_rate: Rate of the detector's exponential reference posterior.
        boost_updates: Context updates of raised exploration after a firing.
        exploration_boost: Added to the fused log-std while exploration is raised.
        informative_share: Minibatch share drawn from informative transitions.
        balanced_sampling: Minibatches balanced over the context categories (nominal,
            weather, behaviour, sensor) instead of uniform over the replay.
    """

    context_dim: int = field(default=8, metadata=_range(1, 1024))
    context_hidden: int = field(default=32, metadata=_range(1, 1 << 14))
    context_window: int = field(default=25, metadata=_range(1, 10_000))
    context_shift: int = field(default=25, metadata=_range(1, 10_000))
    context_update_every: int = field(default=2, metadata=_range(1, 10_000))
    context_lr: float = field(default=3e-4, metadata=_range(0.0, 1.0))
    context_every: int = field(default=2, metadata=_range(1, 1 << 20))
    lambda_pred: float = field(default=1.0, metadata=_range(0.0, 1e6))
    lambda_temp: float = field(default=0.1, metadata=_range(0.0, 1e6))
    lambda_nce: float = field(default=0.1, metadata=_range(0.0, 1e6))
    lambda_kl: float = field(default=1e-3, metadata=_range(0.0, 1e6))
    lambda_category: float = field(default=1.0, metadata=_range(0.0, 1e6))
    radius_m: float = field(default=70.0, metadata=_range(0.0, 1e4))
    wheelbase_m: float = field(default=2.8, metadata=_range(0.1, 100.0))
    num_experts: int = field(default=4, metadata=_range(1, 64))
    adapter_rank: int = field(default=1, metadata=_range(1, 1024))
    adapter_alpha: float = field(default=1.0, metadata=_range(0.0, 1e4))
    adapted_layers: int = field(default=0, metadata=_range(0, 64))
    gate_temperature: float = field(default=1.0, metadata=_range(1e-4, 1e4))
    gate_spread: float = field(default=4.0, metadata=_range(0.0, 1e4))
    gate_entropy: float = field(default=0.01, metadata=_range(0.0, 1e4))
    gate_entropy_final: float = field(default=0.001, metadata=_range(0.0, 1e4))
    gate_entropy_decay_updates: int = field(default=10_000, metadata=_range(0, 1 << 34))
    gate_min_usage: float = field(default=0.05, metadata=_range(0.0, 1.0))
    gate_roles: float = field(default=0.05, metadata=_range(0.0, 1e4))
    alpha_spread: float = field(default=1.0, metadata=_range(0.0, 1e4))
    beta_u: float = field(default=1.0, metadata=_range(0.0, 1e4))
    beta_d: float = field(default=1.0, metadata=_range(0.0, 1e4))
    trust_region: float = field(default=0.05, metadata=_range(0.0, 1e4))
    adapter_grad_bound: float = field(default=1.0, metadata=_range(0.0, 1e6))
    detector_threshold: float = field(default=2.0, metadata=_range(0.0, 1e9))
    detector_consecutive: int = field(default=3, metadata=_range(1, 1000))
    detector_rate: float = field(default=0.05, metadata=_range(0.0, 1.0))
    boost_updates: int = field(default=10, metadata=_range(0, 1 << 20))
    exploration_boost: float = field(default=0.5, metadata=_range(0.0, 10.0))
    informative_share: float = field(default=0.25, metadata=_range(0.0, 1.0))
    balanced_sampling: bool = True

    def __post_init__(self) -> None:
        super().__post_init__()
        name = type(self).__name__
        if self.adapted_layers > len(self.hidden_sizes):
            raise ValueError(
                f"{name}.adapted_layers: {self.adapted_layers} is more than the "
                f"{len(self.hidden_sizes)} hidden layers"
            )
        if self.gate_min_usage > 1.0 / self.num_experts:
            raise ValueError(f"{name}.gate_min_usage: {self.gate_min_usage} is above 1/num_experts")
        if self.gate_roles > 0 and self.num_experts != 4:
            raise ValueError(
                f"{name}.gate_roles: the roles name 4 experts, not {self.num_experts} "
                "(set gate_roles: 0)"
            )


@dataclass(frozen=True)
class LatentConfig(ARCRLConfig):
    """The latent-context baseline: ARCRL's context estimator feeding one SAC actor.

    The same estimator, loss, critics and budgets as ARCRL (so that the comparison isolates
    what the experts and the uncertainty scaling add), with one expert (no gates), no
    uncertainty scaling of the learning rate, the entropy or the gradients, no trust
    region, no change-detector exploration and uniform replay sampling. Every field can
    still be set; these are only its defaults.
    """

    num_experts: int = field(default=1, metadata=_range(1, 64))
    gate_spread: float = field(default=0.0, metadata=_range(0.0, 1e4))
    gate_entropy: float = field(default=0.0, metadata=_range(0.0, 1e4))
    gate_entropy_final: float = field(default=0.0, metadata=_range(0.0, 1e4))
    gate_min_usage: float = field(default=0.0, metadata=_range(0.0, 1.0))
    gate_roles: float = field(default=0.0, metadata=_range(0.0, 1e4))
    alpha_spread: float = field(default=0.0, metadata=_range(0.0, 1e4))
    beta_u: float = field(default=0.0, metadata=_range(0.0, 1e4))
    beta_d: float = field(default=0.0, metadata=_range(0.0, 1e4))
    trust_region: float = field(default=1e4, metadata=_range(0.0, 1e4))
    adapter_grad_bound: float = field(default=1e6, metadata=_range(0.0, 1e6))
    exploration_boost: float = field(default=0.0, metadata=_range(0.0, 10.0))
    informative_share: float = field(default=0.0, metadata=_range(0.0, 1.0))
    balanced_sampling: bool = False


@dataclass(frozen=True)
class BCConfig:
    """Behavioural cloning of the SAC actor network from demonstrations.

    Attributes:
        hidden_sizes: Hidden layer widths of the actor (the SAC actor's, to warm-start it).
        lr: Adam learning rate.
        batch_size: Demonstration steps per update.
        loss: ``nll``: negative log-likelihood of the demonstrated action under the
            tanh-Gaussian policy (trains mean and spread); ``mse``: squared error of the
            deterministic action tanh(mean) (trains the mean only).
        action_epsilon: For ``nll``, normalised actions are clamped into
            [-1 + eps, 1 - eps] so that atanh stays finite for actions at the bounds.
        log_std_min: Lower bound of the actor's pre-tanh log standard deviation.
        log_std_max: Upper bound of the actor's pre-tanh log standard deviation.
        action_map: How the policy's [-1, 1] maps onto the action box: ``affine`` (unit 0 is
            the box's middle: -3.5 m/s^2 for the ego) or ``centred`` (piecewise linear,
            unit 0 is 0 in every dimension: no steering, no acceleration; see
            :class:`ActionScaler`).
        normalize_observations: Normalise observations with the dataset's mean and variance.
        observation_clip: Normalised observations are clipped to +- this [std].
        seed: Seed of initialisation and minibatch sampling.
    """

    hidden_sizes: tuple[int, ...] = field(default=(256, 256), metadata=_range(1, 1 << 16))
    lr: float = field(default=3e-4, metadata=_range(0.0, 1.0))
    batch_size: int = field(default=256, metadata=_range(1, 1 << 20))
    loss: Literal["nll", "mse"] = "nll"
    action_epsilon: float = field(default=1e-3, metadata=_range(1e-7, 0.5))
    log_std_min: float = -5.0
    log_std_max: float = 2.0
    action_map: Literal["affine", "centred"] = "affine"
    normalize_observations: bool = True
    observation_clip: float = field(default=10.0, metadata=_range(1e-3, math.inf))
    seed: int = field(default=0, metadata=_range(0, 2**63 - 1))

    def __post_init__(self) -> None:
        check_config(self)
        if self.loss not in ("nll", "mse"):
            raise ValueError(f"BCConfig.loss: {self.loss!r} is not one of nll, mse")
        if not self.hidden_sizes:
            raise ValueError("BCConfig.hidden_sizes: needs at least one layer")
        check_action_map(self)
        if not self.log_std_min < self.log_std_max:
            raise ValueError("BCConfig.log_std_min: must be below log_std_max")


# ---------------------------------------------------------------------------------------
# Seeding
# ---------------------------------------------------------------------------------------


def seed_everything(seed: int) -> None:
    """Seed Python's, NumPy's and torch's global generators (for scripts and tests).

    The agents do not rely on this: they draw from their own generators seeded from their
    config, so their results do not depend on what else used the global generators.
    """
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


def derive_seeds(seed: int, count: int) -> list[int]:
    """``count`` independent 63-bit seeds derived from ``seed`` (NumPy SeedSequence)."""
    words = np.random.SeedSequence(seed).generate_state(2 * count, dtype=np.uint32)
    return [int(words[2 * k]) << 31 ^ int(words[2 * k + 1]) for k in range(count)]


@contextlib.contextmanager
def seeded_initialisation(seed: int) -> Iterator[None]:
    """Run a block (network construction) with torch's CPU generator seeded, then restore it.

    Module initialisation draws from the global generator; forking it keeps the agent's
    initial parameters a function of its seed only, without disturbing the caller.
    """
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        yield


def make_generator(seed: int, device: torch.device | str) -> torch.Generator:
    """A torch generator on ``device`` seeded with ``seed``."""
    generator = torch.Generator(device=device)
    generator.manual_seed(seed)
    return generator


# ---------------------------------------------------------------------------------------
# Actions and observations
# ---------------------------------------------------------------------------------------

ArrayOrTensor = TypeVar("ArrayOrTensor", np.ndarray, torch.Tensor)


class ActionScaler:
    """Map between the environment's action box [low, high] and the policy's [-1, 1].

    ``centre=None``: affine, unit 0 is the middle of the box (for the acceleration box
    [-11, 4] m/s^2 that is -3.5 m/s^2: the untrained policy brakes). With ``centre`` per
    dimension: piecewise linear, [-1, 0] onto [low, centre] and [0, 1] onto [centre, high],
    so unit 0 is ``centre`` (e.g. 0 m/s^2 and 0 rad/s).

    Works on NumPy arrays and torch tensors of shape (..., A), keeping type, dtype and device.
    """

    def __init__(
        self,
        low: Sequence[float] | np.ndarray,
        high: Sequence[float] | np.ndarray,
        centre: Sequence[float] | np.ndarray | None = None,
    ):
        """Create the scaler.

        Args:
            low: Lower action bound per dimension, in environment units.
            high: Upper action bound per dimension, in environment units.
            centre: The action unit 0 maps to, per dimension, strictly inside the box
                (None: the middle, the affine map).

        Raises:
            ValueError: for bounds that are not finite, of different lengths, or not
                low < high in every dimension; for a centre not strictly inside.
        """
        self.low = np.asarray(low, dtype=np.float64).reshape(-1)
        self.high = np.asarray(high, dtype=np.float64).reshape(-1)
        if self.low.shape != self.high.shape or self.low.size == 0:
            raise ValueError(f"action bounds: low {self.low} and high {self.high} do not match")
        if not (np.all(np.isfinite(self.low)) and np.all(np.isfinite(self.high))):
            raise ValueError("action bounds: must be finite")
        if not np.all(self.low < self.high):
            raise ValueError(f"action bounds: low {self.low} must be below high {self.high}")
        self.centre = None if centre is None else np.asarray(centre, dtype=np.float64).reshape(-1)
        if self.centre is not None and (
            self.centre.shape != self.low.shape
            or not np.all((self.low < self.centre) & (self.centre < self.high))
        ):
            raise ValueError(
                f"action centre {self.centre} must lie inside ({self.low}, {self.high})"
            )
        self._tensors: dict[tuple[torch.dtype, torch.device], tuple[torch.Tensor, ...]] = {}

    @property
    def action_dim(self) -> int:
        """Number of action dimensions."""
        return int(self.low.size)

    def _bounds(self, like: ArrayOrTensor) -> tuple[Any, Any]:
        if isinstance(like, torch.Tensor):
            key = (like.dtype, like.device)
            if key not in self._tensors:
                self._tensors[key] = tuple(
                    torch.as_tensor(b, dtype=like.dtype, device=like.device) for b in self._arrays()
                )
            return self._tensors[key]
        return tuple(b.astype(like.dtype, copy=False) for b in self._arrays())

    def _arrays(self) -> tuple[np.ndarray, ...]:
        return (self.low, self.high) if self.centre is None else (self.low, self.high, self.centre)

    def to_unit(self, action: ArrayOrTensor) -> ArrayOrTensor:
        """Environment action -> [-1, 1] (not clipped)."""
        if self.centre is None:
            low, high = self._bounds(action)
            return 2.0 * (action - low) / (high - low) - 1.0
        low, high, centre = self._bounds(action)
        below = (action - centre) / (centre - low)
        above = (action - centre) / (high - centre)
        return _where(action < centre, below, above)

    def from_unit(self, unit: ArrayOrTensor) -> ArrayOrTensor:
        """[-1, 1] -> environment action (not clipped)."""
        if self.centre is None:
            low, high = self._bounds(unit)
            return low + 0.5 * (unit + 1.0) * (high - low)
        low, high, centre = self._bounds(unit)
        return _where(unit < 0.0, centre + unit * (centre - low), centre + unit * (high - centre))


def check_action_map(config) -> None:
    """Raise ValueError naming the config class unless its ``action_map`` is known."""
    if config.action_map not in ("affine", "centred"):
        raise ValueError(
            f"{type(config).__name__}.action_map: affine or centred, not {config.action_map!r}"
        )


def action_scaler(low, high, action_map: str) -> ActionScaler:
    """The scaler of an agent's ``action_map`` (``centred``: unit 0 is the zero action)."""
    centre = np.zeros(np.asarray(low).size) if action_map == "centred" else None
    return ActionScaler(low, high, centre)


def _where(condition, yes, no):
    """``torch.where`` or ``np.where`` by the operands' type."""
    if isinstance(yes, torch.Tensor):
        return torch.where(condition, yes, no)
    return np.where(condition, yes, no)


class RunningNormalizer(nn.Module):
    """Observation normalisation by running mean and variance (Chan et al. parallel update).

    Statistics are float64 buffers, so they travel in ``state_dict`` and checkpoints. The
    normaliser only changes when :meth:`update` is called; :meth:`forward` is pure.
    """

    def __init__(
        self, size: int, clip: float = 10.0, epsilon: float = 1e-8, enabled: bool = True
    ) -> None:
        """Create the normaliser.

        Args:
            size: Observation size.
            clip: Normalised values are clipped to [-clip, clip].
            epsilon: Added to the variance before the square root.
            enabled: False makes the normaliser the identity (and :meth:`update` a no-op).
        """
        super().__init__()
        self.clip, self.epsilon, self.enabled = float(clip), float(epsilon), bool(enabled)
        self.register_buffer("mean", torch.zeros(size, dtype=torch.float64))
        self.register_buffer("var", torch.ones(size, dtype=torch.float64))
        self.register_buffer("count", torch.zeros((), dtype=torch.float64))

    @torch.no_grad()
    def update(self, observations: np.ndarray | torch.Tensor) -> None:
        """Fold a batch of observations, shape (N, size) or (size,), into the statistics."""
        if not self.enabled:
            return
        x = torch.as_tensor(observations, dtype=torch.float64, device=self.mean.device)
        x = x.reshape(-1, self.mean.numel())
        n = x.shape[0]
        if n == 0:
            return
        batch_mean = x.mean(dim=0)
        batch_var = x.var(dim=0, unbiased=False)
        total = self.count + n
        delta = batch_mean - self.mean
        m2 = self.var * self.count + batch_var * n + delta.square() * self.count * n / total
        self.mean += delta * n / total
        self.var.copy_(m2 / total)
        self.count.copy_(total)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        """Normalised and clipped observations, in the input's dtype."""
        if not self.enabled:
            return observations
        mean = self.mean.to(observations.dtype)
        std = torch.sqrt(self.var + self.epsilon).to(observations.dtype)
        return ((observations - mean) / std).clamp(-self.clip, self.clip)


def policy_action(
    actor: nn.Module,
    normalizer: RunningNormalizer,
    scaler: ActionScaler,
    observation: np.ndarray,
    generator: torch.Generator | None,
) -> np.ndarray:
    """Environment action(s) of a tanh-Gaussian actor for observation(s) (no gradient).

    Args:
        actor: A :class:`~arcrl_sumo.agents.networks.TanhGaussianActor`.
        normalizer: The agent's observation normaliser.
        scaler: The agent's action scaler.
        observation: Shape (O,) or (N, O).
        generator: Draw a stochastic action from this generator; None for the deterministic
            action tanh(mean).

    Returns:
        Float32 action(s) in environment units, shape (A,) or (N, A).
    """
    device = next(actor.parameters()).device
    obs = torch.as_tensor(np.asarray(observation, dtype=np.float32), device=device)
    single = obs.ndim == 1
    with torch.no_grad():
        x = normalizer(obs.reshape(1, -1) if single else obs)
        unit = actor.act(x) if generator is None else actor.sample(x, generator)[0]
        action = scaler.from_unit(unit).cpu().numpy().astype(np.float32)
    return action[0] if single else action


def checkpoint_header(kind: str, obs_dim: int, scaler: ActionScaler) -> dict[str, Any]:
    """The identifying entries of an agent checkpoint: kind, sizes and action bounds."""
    return {
        "kind": kind,
        "obs_dim": int(obs_dim),
        "action_low": scaler.low.tolist(),
        "action_high": scaler.high.tolist(),
    }


def check_checkpoint(state: Mapping[str, Any], kind: str, obs_dim: int, scaler: ActionScaler):
    """Refuse a checkpoint of another agent kind, observation size or action bounds.

    Raises:
        ValueError: naming what differs.
    """
    if state.get("kind") != kind:
        raise ValueError(f"{kind} agent: the checkpoint is of kind {state.get('kind')!r}")
    expected = checkpoint_header(kind, obs_dim, scaler)
    for key in ("obs_dim", "action_low", "action_high"):
        saved = list(state[key]) if isinstance(state[key], (list, tuple)) else state[key]
        if saved != expected[key]:
            raise ValueError(f"{kind} agent: checkpoint {key} {saved}, the agent's {expected[key]}")


def load_optimizer_state(optimizer: torch.optim.Optimizer, state: Mapping[str, Any]) -> None:
    """Load an optimiser state without sharing its tensors with ``state``.

    ``Optimizer.load_state_dict`` keeps tensors that already have the right dtype and device,
    and steps update them in place: two agents loaded from one checkpoint dict would then
    share (and doubly advance) their Adam moments.
    """
    optimizer.load_state_dict(copy.deepcopy(dict(state)))
