"""ARCRL's context estimator: what the ego has seen over the last 2.5 s, as a posterior.

The paper (Eq. 3, 4; ``../shared/SPEC.md``, "ARCRL agent") and its parts here:

* :class:`AgentAttention`: graph attention from the ego to the tracked agents within 70 m.
  The ego's step features ask, every agent's Frenet row answers; there is no positional
  code, so the pooled message is invariant to the order of the agent slots, and padded or
  distant slots are masked out of the softmax (no agent at all: a zero message).
* :class:`ContextEstimator`: per control step the ego features (observation scalars, the
  action, the one-step prediction error; normalised by running statistics) and the
  attention message go through a gated
  recurrent encoder (GRU) over the window; its last state gives the Gaussian posterior
  q(c | h) = N(mu(h), diag(sigma^2(h))) (Eq. 3) and a dynamics-prediction head predicts the
  next step's ego and agent state from (c, the present step, a): the history reaches it
  only through c.
* :func:`context_loss` (Eq. 4): lambda_p prediction + lambda_t temporal consistency +
  lambda_n InfoNCE (two adjacent windows of one episode are a positive pair, every other
  window of the batch a negative) + lambda_v KL(q || N(0, I)). The two windows are cut
  from one chain, whose steps are embedded once.
* :func:`uncertainty`: u_t, the mean posterior variance over the context dimensions. Under
  the KL term the prior's variance is 1, so u is about 1 where the history says nothing and
  falls towards 0 as it pins the context down.
* :class:`ChangeDetector`: the latest posterior against an exponential reference posterior;
  three consecutive exceedances of the divergence threshold fire it, and a firing raises
  exploration for a while.
* :func:`adaptation_rate` (Eq. 7) and :func:`trust_region` (Eq. 11): how uncertainty and
  detected shift shrink an update.

Nothing here knows SUMO: windows are tensors shaped by :mod:`arcrl_sumo.contract`'s
observation layout (:func:`agent_mask` reads the agents' slot mask and Frenet position).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import torch
import torch.nn.functional as F
from torch import nn

from arcrl_sumo.agents.common import RunningNormalizer, _range, check_config
from arcrl_sumo.contract.observation import (
    AGENT_FIELDS,
    MAX_AGENTS,
    OBSERVATION_LAYOUT,
    SCALAR_HEAD,
    SCALAR_TAIL,
)

MASK_FIELD = AGENT_FIELDS.index("mask")
S_FIELD = AGENT_FIELDS.index("s_m")
D_FIELD = AGENT_FIELDS.index("d_m")
_EGO = OBSERVATION_LAYOUT["ego"].start
VX, VY, YAW_RATE, AX, AY, STEER = (_EGO + i for i in range(6))
AGENTS = OBSERVATION_LAYOUT["agents"]
SCALAR_SIZE = (SCALAR_HEAD.stop - SCALAR_HEAD.start) + (SCALAR_TAIL.stop - SCALAR_TAIL.start)
RESIDUALS = ("yaw_rate_residual", "lateral_residual")
"""The one-step model errors among the step features (see :func:`step_features`)."""
CATEGORIES = 4
"""Context categories the category head names (``agents.replay.CONTEXT_CATEGORIES``)."""
PREDICTED_AGENTS = 4
"""Nearest agent slots whose next (s, d) the dynamics head predicts."""
TARGET_SIZE = 5 + 2 * PREDICTED_AGENTS
"""Size of :func:`prediction_target`: ego vx, vy, yaw rate, ax, ay and the agents' s, d."""


def step_features(
    obs: torch.Tensor, prev_action: torch.Tensor, valid: torch.Tensor, wheelbase_m: float
) -> torch.Tensor:
    """The ego's features of one step of a window: (..., O), (..., A), (...) -> (..., S).

    Columns: the observation's scalars (ego, path offset and heading error, lane, stop,
    route, perception), the action that led to this step, two one-step model errors and a
    valid flag (0 for the padding before an episode's first step, whose other columns are
    0). The model errors are those of the kinematic single-track model the ego obeys on
    dry road: the yaw rate against v_x tan(delta) / L, the lateral acceleration against
    v_x r. Both vanish while the tyres grip and grow as they slide, so they carry the
    friction the tyres' initial stiffness hides.
    """
    scalars = torch.cat([obs[..., SCALAR_HEAD], obs[..., SCALAR_TAIL]], dim=-1)
    vx, steer = obs[..., VX], obs[..., STEER]
    yaw_residual = obs[..., YAW_RATE] - vx * torch.tan(steer) / wheelbase_m
    lateral_residual = obs[..., AY] - vx * obs[..., YAW_RATE]
    residuals = torch.stack([yaw_residual, lateral_residual], dim=-1)
    keep = valid.to(obs.dtype)[..., None]
    return torch.cat([scalars, prev_action, residuals, torch.ones_like(keep)], dim=-1) * keep


def window_agents(obs: torch.Tensor, valid: torch.Tensor) -> torch.Tensor:
    """The agents' rows (..., N, F) of a window's observations; padding steps hold none."""
    agents = obs[..., AGENTS].reshape(*obs.shape[:-1], MAX_AGENTS, len(AGENT_FIELDS))
    return agents * valid.to(obs.dtype)[..., None, None]


def prediction_target(next_obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """The dynamics head's target from the next observation, and which entries exist.

    The ego's v_x, v_y, yaw rate, a_x, a_y and the (s, d) of the nearest
    :data:`PREDICTED_AGENTS` agent slots, scaled to about unit size (speeds / 10,
    accelerations / 3, positions / 20); an empty slot's entries do not exist.
    """
    ego = torch.stack(
        [next_obs[..., VX] / 10.0, next_obs[..., VY], next_obs[..., YAW_RATE],
         next_obs[..., AX] / 3.0, next_obs[..., AY] / 3.0], dim=-1,
    )  # fmt: skip
    agents = window_agents(next_obs, torch.ones(next_obs.shape[:-1], dtype=torch.bool))
    near = agents[..., :PREDICTED_AGENTS, :]
    positions = near[..., [S_FIELD, D_FIELD]].flatten(-2) / 20.0
    present = (near[..., MASK_FIELD] > 0.5).repeat_interleave(2, dim=-1)
    target = torch.cat([ego, positions], dim=-1)
    mask = torch.cat([torch.ones_like(ego, dtype=torch.bool), present], dim=-1)
    return target, mask


@dataclass(frozen=True)
class ContextConfig:
    """Hyperparameters of the context estimator and its loss (Eq. 3, 4).

    Attributes:
        context_dim: Size of the context c.
        hidden_size: GRU state and embedding width.
        attention_dim: Width of the attention's queries, keys and values.
        attention_heads: Heads of the agent attention (divides ``attention_dim``).
        radius_m: Agents farther than this from the ego are masked out [m].
        lambda_pred: Weight of the dynamics-prediction loss.
        lambda_temp: Weight of the temporal-consistency loss.
        lambda_nce: Weight of the InfoNCE loss.
        lambda_kl: Weight of the KL to N(0, I).
        lambda_category: Weight of the category term, an addition to Eq. 4: a linear head
            on the posterior sample must name the window's context category (nominal,
            weather, behaviour, sensor: the simulator's label of the transition). Without
            it (0) the self-supervised terms alone left the conditions unreadable from
            the posterior mean (``arcrl probe`` balanced accuracy 0.42-0.73 where the
            window's own observation scalars gave 0.83-1.0 for weather and sensor;
            docs/learning.md).
        nce_temperature: Temperature of the InfoNCE logits (cosine similarities / it).
        log_var_min: Lower bound of the posterior log-variance.
        log_var_max: Upper bound of the posterior log-variance.
    """

    context_dim: int = field(default=8, metadata=_range(1, 1024))
    hidden_size: int = field(default=32, metadata=_range(1, 1 << 14))
    attention_dim: int = field(default=16, metadata=_range(1, 1 << 14))
    attention_heads: int = field(default=2, metadata=_range(1, 64))
    radius_m: float = field(default=70.0, metadata=_range(0.0, 1e4))
    lambda_pred: float = field(default=1.0, metadata=_range(0.0, 1e6))
    lambda_temp: float = field(default=0.1, metadata=_range(0.0, 1e6))
    lambda_nce: float = field(default=0.1, metadata=_range(0.0, 1e6))
    lambda_kl: float = field(default=1e-3, metadata=_range(0.0, 1e6))
    lambda_category: float = field(default=1.0, metadata=_range(0.0, 1e6))
    nce_temperature: float = field(default=0.1, metadata=_range(1e-6, 1e6))
    log_var_min: float = -8.0
    log_var_max: float = 2.0

    def __post_init__(self) -> None:
        check_config(self)
        if self.attention_dim % self.attention_heads:
            raise ValueError(
                f"ContextConfig.attention_heads: {self.attention_heads} does not divide "
                f"attention_dim {self.attention_dim}"
            )
        if not self.log_var_min < self.log_var_max:
            raise ValueError("ContextConfig.log_var_min: must be below log_var_max")


def agent_mask(agents: torch.Tensor, radius_m: float) -> torch.Tensor:
    """Slots holding a track within ``radius_m`` of the ego: (..., N, F) -> (..., N) bool."""
    present = agents[..., MASK_FIELD] > 0.5
    near = torch.hypot(agents[..., S_FIELD], agents[..., D_FIELD]) <= radius_m
    return present & near


class AgentAttention(nn.Module):
    """Multi-head attention from one query (the ego) over a masked set of agents.

    Returns the pooled message (B, attention_dim): a weighted sum of the agents' values with
    weights from a softmax over the unmasked agents only; a row without any agent gets 0.
    """

    def __init__(self, query_dim: int, agent_dim: int, attention_dim: int, heads: int) -> None:
        """Create the projections (query from the ego, keys and values from the agents)."""
        super().__init__()
        self.heads, self.head_dim = heads, attention_dim // heads
        self.query = nn.Linear(query_dim, attention_dim)
        self.key = nn.Linear(agent_dim, attention_dim)
        self.value = nn.Linear(agent_dim, attention_dim)
        self.out = nn.Linear(attention_dim, attention_dim)

    def forward(
        self, query: torch.Tensor, agents: torch.Tensor, mask: torch.Tensor
    ) -> torch.Tensor:
        """(B, Q), (B, N, F), (B, N) bool -> (B, attention_dim)."""
        batch, slots = mask.shape
        q = self.query(query).view(batch, self.heads, 1, self.head_dim)
        k = self.key(agents).view(batch, slots, self.heads, self.head_dim).transpose(1, 2)
        v = self.value(agents).view(batch, slots, self.heads, self.head_dim).transpose(1, 2)
        scores = (q @ k.transpose(-1, -2)).squeeze(2) / math.sqrt(self.head_dim)  # (B, H, N)
        scores = scores.masked_fill(~mask[:, None, :], -torch.inf)
        any_agent = mask.any(dim=1)
        # a row with no agent: softmax over all -inf is NaN; give it uniform scores, then 0
        scores = torch.where(any_agent[:, None, None], scores, torch.zeros_like(scores))
        weights = torch.softmax(scores, dim=-1) * any_agent[:, None, None]
        pooled = (weights[:, :, None, :] @ v).reshape(batch, -1)  # (B, H * head_dim)
        return self.out(pooled) * any_agent[:, None]


class Posterior(NamedTuple):
    """A diagonal Gaussian over the context: mean and variance, each (B, C)."""

    mean: torch.Tensor
    var: torch.Tensor


class ContextEstimate(NamedTuple):
    """What the estimator returns for a batch of windows."""

    posterior: Posterior
    features: torch.Tensor
    """The window's last step as embedded (B, hidden + attention): the present, without
    the history, which the prediction head must take from the context."""


class ContextEstimator(nn.Module):
    """Gated temporal encoder with agent attention and a Gaussian posterior (Eq. 3).

    A window is three tensors: ``steps`` (B, T, S), the ego's per-step features (observation
    scalars, the action taken, the one-step prediction error), ``agents`` (B, T, N, F), the
    agent rows of the observation in the layout of :data:`AGENT_FIELDS`, and optionally
    ``mask`` (B, T, N) (default: :func:`agent_mask` at the configured radius).
    """

    def __init__(
        self,
        step_dim: int,
        agent_dim: int,
        action_dim: int,
        target_dim: int,
        config: ContextConfig | None = None,
    ) -> None:
        """Create the estimator.

        Args:
            step_dim: Per-step ego feature size S.
            agent_dim: Per-agent feature size F.
            action_dim: Size of the action fed to the prediction head.
            target_dim: Size of the next-step state the prediction head predicts.
            config: Hyperparameters (defaults when None).
        """
        super().__init__()
        self.config = config = config or ContextConfig()
        hidden = config.hidden_size
        self.step_stats = RunningNormalizer(step_dim)
        self.step_embed = nn.Linear(step_dim, hidden)
        self.embed_norm = nn.LayerNorm(hidden)
        self.attention = AgentAttention(
            hidden, agent_dim, config.attention_dim, config.attention_heads
        )
        self.encoder = nn.GRU(hidden + config.attention_dim, hidden, batch_first=True)
        self.state_norm = nn.LayerNorm(hidden)
        self.mean_head = nn.Linear(hidden, config.context_dim)
        self.log_var_head = nn.Linear(hidden, config.context_dim)
        self.category_head = nn.Linear(config.context_dim, CATEGORIES)
        self.predictor = nn.Sequential(
            nn.Linear(config.context_dim + hidden + config.attention_dim + action_dim, hidden),
            nn.ReLU(),
            nn.Linear(hidden, target_dim),
        )

    def norm_parameters(self) -> list[tuple[str, nn.Parameter]]:
        """The normalisation layers' affine parameters: the encoder's adaptable part.

        Beside them the input statistics (``step_stats``, buffers that
        :meth:`update_statistics` moves) adapt without gradients.
        """
        return [
            (f"{module_name}.{name}", param)
            for module_name in ("embed_norm", "state_norm")
            for name, param in getattr(self, module_name).named_parameters()
        ]

    def update_statistics(self, steps: torch.Tensor) -> None:
        """Fold step features (..., S) into the input normaliser's running statistics."""
        self.step_stats.update(steps.reshape(-1, steps.shape[-1]))

    def forward(
        self, steps: torch.Tensor, agents: torch.Tensor, mask: torch.Tensor | None = None
    ) -> ContextEstimate:
        """Posterior and encoder state of a batch of windows."""
        return self.encode(self.embed(steps, agents, mask))

    def embed(
        self, steps: torch.Tensor, agents: torch.Tensor, mask: torch.Tensor | None = None
    ) -> torch.Tensor:
        """The per-step encoder input (B, T, hidden + attention): ego embedding and message.

        Each step is embedded on its own, so overlapping windows can share one call.
        """
        batch, length, _ = steps.shape
        if mask is None:
            mask = agent_mask(agents, self.config.radius_m)
        embedded = F.relu(self.embed_norm(self.step_embed(self.step_stats(steps))))  # (B, T, H)
        message = self.attention(
            embedded.reshape(batch * length, -1),
            agents.reshape(batch * length, agents.shape[2], agents.shape[3]),
            mask.reshape(batch * length, -1),
        ).view(batch, length, -1)
        return torch.cat([embedded, message], dim=-1)

    def encode(self, embedded: torch.Tensor) -> ContextEstimate:
        """The recurrent encoder over embedded steps (B, T, ...) and the posterior heads."""
        _, last = self.encoder(embedded)
        state = self.state_norm(last[-1])
        log_var = self.log_var_head(state)
        low, high = self.config.log_var_min, self.config.log_var_max
        log_var = low + 0.5 * (high - low) * (torch.tanh(log_var) + 1.0)
        return ContextEstimate(Posterior(self.mean_head(state), log_var.exp()), embedded[:, -1])

    def predict(
        self, context: torch.Tensor, features: torch.Tensor, action: torch.Tensor
    ) -> torch.Tensor:
        """The dynamics head: the next step's state (B, target_dim) from c, now and a.

        ``features`` is the present step's embedding (no history) and ``action`` the action
        taken there. The history reaches the head only through the context sample (a head
        that saw the encoder's state would need no context at all).
        """
        return self.predictor(torch.cat([context, features, action], dim=-1))


def uncertainty(posterior: Posterior) -> torch.Tensor:
    """u_t: the posterior variance averaged over the context dimensions, (B,)."""
    return posterior.var.mean(dim=-1)


def gaussian_kl(p: Posterior, q: Posterior) -> torch.Tensor:
    """KL(p || q) of diagonal Gaussians, summed over dimensions: (B,)."""
    ratio = p.var / q.var
    return 0.5 * (ratio + (q.mean - p.mean).square() / q.var - 1.0 - ratio.log()).sum(dim=-1)


def kl_to_standard_normal(posterior: Posterior) -> torch.Tensor:
    """KL(q || N(0, I)) = 0.5 sum(sigma^2 + mu^2 - 1 - log sigma^2), (B,)."""
    mean, var = posterior
    return 0.5 * (var + mean.square() - 1.0 - var.log()).sum(dim=-1)


def info_nce(anchors: torch.Tensor, positives: torch.Tensor, temperature: float) -> torch.Tensor:
    """InfoNCE of B pairs (row i of both is a positive pair; the other rows are negatives).

    Cosine similarities over ``temperature`` as logits, cross-entropy towards the diagonal,
    averaged over both directions (anchor -> positive and back).
    """
    a = F.normalize(anchors, dim=-1)
    b = F.normalize(positives, dim=-1)
    logits = a @ b.T / temperature
    labels = torch.arange(a.shape[0], device=a.device)
    return 0.5 * (F.cross_entropy(logits, labels) + F.cross_entropy(logits.T, labels))


class ContextBatch(NamedTuple):
    """Training data of the context loss: pairs of windows of one episode.

    ``chain`` is a (steps, agents) pair of length ``window + shift``: the first window is
    its first ``window`` steps, the second (the later one) its last ``window``. ``action``
    (B, A) is the action at the first window's last step and ``target`` (B, D) the state it
    led to (the prediction head's target), ``target_mask`` (B, D) which of its entries
    exist (absent agents do not). ``category`` (B,): the context category of the second
    window's last step (None: no category term).
    """

    chain: tuple[torch.Tensor, torch.Tensor]
    window: int
    action: torch.Tensor
    target: torch.Tensor
    target_mask: torch.Tensor
    category: torch.Tensor | None = None


def context_loss(
    estimator: ContextEstimator,
    batch: ContextBatch,
    generator: torch.Generator | None = None,
) -> tuple[torch.Tensor, dict[str, float], ContextEstimate]:
    """Eq. (4): the weighted sum of the four terms, each term's value, the second estimate.

    The prediction and the InfoNCE use reparameterised samples of the posteriors (noise
    from ``generator``), the temporal term their means. The samples are what trains the
    variance: it must be small where the context matters to the prediction or tells the
    window's episode from the others, and the KL pulls it towards 1 elsewhere, so the
    uncertainty u says how well the window pins its context down. (With the means in the
    InfoNCE nothing but the prediction needed a small variance, and the next step is
    predicted from the present step almost as well without a context: measured over a
    `small` run, u rose from 0.43 to 0.96.) The second window's estimate (the later one:
    the context of the transition a minibatch row stands for) is returned for reuse.
    """
    config = estimator.config
    embedded = estimator.embed(*batch.chain)
    shift = embedded.shape[1] - batch.window
    first = estimator.encode(embedded[:, : batch.window])
    second = estimator.encode(embedded[:, shift:])
    sample, other = (_sample(e.posterior, generator) for e in (first, second))
    predicted = estimator.predict(sample, first.features, batch.action)
    weight = batch.target_mask.to(predicted.dtype)
    pred = ((predicted - batch.target).square() * weight).sum() / weight.sum().clamp(min=1.0)
    temp = (first.posterior.mean - second.posterior.mean).square().sum(dim=-1).mean()
    nce = info_nce(sample, other, config.nce_temperature)
    kl = kl_to_standard_normal(first.posterior).mean()
    total = (
        config.lambda_pred * pred
        + config.lambda_temp * temp
        + config.lambda_nce * nce
        + config.lambda_kl * kl
    )
    terms = {"pred": pred.item(), "temp": temp.item(), "nce": nce.item(), "kl": kl.item()}
    if batch.category is not None and config.lambda_category > 0:
        category = F.cross_entropy(estimator.category_head(other), batch.category)
        total = total + config.lambda_category * category
        terms["category"] = category.item()
    return total, terms, second


def _sample(posterior: Posterior, generator: torch.Generator | None) -> torch.Tensor:
    mean, var = posterior
    noise = torch.randn(mean.shape, generator=generator, dtype=mean.dtype, device=mean.device)
    return mean + var.sqrt() * noise


def adaptation_rate(eta0: float, beta_u: float, beta_d: float, u: float, shift: float) -> float:
    """Eq. (7): eta_t = eta_0 exp(-beta_u u_t) / (1 + beta_d D_t)."""
    return eta0 * math.exp(-beta_u * u) / (1.0 + beta_d * shift)


def trust_region(delta0: float, beta_u: float, u: float) -> float:
    """Eq. (11): the KL bound delta_0 exp(-beta_u u_t) of one policy update."""
    return delta0 * math.exp(-beta_u * u)


@dataclass(frozen=True)
class DetectorConfig:
    """Settings of the change detector.

    Attributes:
        threshold: A divergence KL(latest || reference) above this is an exceedance [nats].
        consecutive: Exceedances in a row that fire the detector (3: one perception error
            does not).
        reference_rate: The exponential reference posterior's rate per context update.
        boost_updates: Context updates of raised exploration after a firing.
    """

    threshold: float = field(default=2.0, metadata=_range(0.0, 1e9))
    consecutive: int = field(default=3, metadata=_range(1, 1000))
    reference_rate: float = field(default=0.05, metadata=_range(0.0, 1.0))
    boost_updates: int = field(default=20, metadata=_range(0, 1 << 20))

    def __post_init__(self) -> None:
        check_config(self)


class DetectorState(NamedTuple):
    """The detector after one context update (what the step log records)."""

    divergence: float
    exceedances: int
    fired: bool
    boosting: bool


class ChangeDetector:
    """The latest posterior against an exponential reference posterior (one episode).

    The reference starts at the first posterior and moves towards every later one with
    ``reference_rate`` (mean and variance averaged, the variance also taking in the spread
    of the means, so it is the moment match of the mixture). The detector fires on the
    update that completes ``consecutive`` exceedances in a row, once per run of them; a
    firing raises exploration for ``boost_updates`` updates.
    """

    def __init__(self, config: DetectorConfig | None = None) -> None:
        """Create a detector with no reference yet."""
        self.config = config or DetectorConfig()
        self.reset()

    def reset(self) -> None:
        """Forget the reference (a new episode)."""
        self.reference: Posterior | None = None
        self.exceedances = 0
        self.boost_left = 0
        self.firings = 0

    def update(self, posterior: Posterior) -> DetectorState:
        """Take one context update's posterior (tensors of shape (C,)); return the state."""
        latest = Posterior(posterior.mean.detach().double(), posterior.var.detach().double())
        if self.reference is None:
            self.reference = latest
            return DetectorState(0.0, 0, False, self.boost_left > 0)
        divergence = float(gaussian_kl(_row(latest), _row(self.reference))[0])
        fired = False
        if divergence > self.config.threshold:
            self.exceedances += 1
            if self.exceedances == self.config.consecutive:
                fired = True
                self.firings += 1
                self.boost_left = self.config.boost_updates
        else:
            self.exceedances = 0
        if self.boost_left > 0 and not fired:
            self.boost_left -= 1
        rate = self.config.reference_rate
        ref_mean, ref_var = self.reference
        mean = (1.0 - rate) * ref_mean + rate * latest.mean
        var = (1.0 - rate) * (ref_var + (ref_mean - mean).square()) + rate * (
            latest.var + (latest.mean - mean).square()
        )
        self.reference = Posterior(mean, var)
        return DetectorState(divergence, self.exceedances, fired, self.boost_left > 0)

    def state_dict(self) -> dict[str, Any]:
        """Everything :meth:`load_state_dict` needs to continue an episode."""
        reference = None if self.reference is None else [t.tolist() for t in self.reference]
        return {
            "reference": reference,
            "exceedances": self.exceedances,
            "boost_left": self.boost_left,
            "firings": self.firings,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore :meth:`state_dict`'s output."""
        reference = state["reference"]
        self.reference = (
            None
            if reference is None
            else Posterior(*(torch.tensor(v, dtype=torch.float64) for v in reference))
        )
        self.exceedances = int(state["exceedances"])
        self.boost_left = int(state["boost_left"])
        self.firings = int(state["firings"])


def _row(posterior: Posterior) -> Posterior:
    return Posterior(posterior.mean.reshape(1, -1), posterior.var.reshape(1, -1))
