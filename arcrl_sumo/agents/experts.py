"""ARCRL's actor: four experts on one backbone, each a low-rank adapter, fused by gates.

The paper (Eq. 5, 6; ``../shared/SPEC.md``, "ARCRL agent"):

* :class:`LoRALinear`: a linear layer shared by the experts plus, per expert i, a low-rank
  correction (alpha / r) B_i A_i (Hu et al. 2021, LoRA): W_i = W + (alpha / r) B_i A_i with
  A_i (r x in; stored transposed) drawn at random and B_i (out x r) zero, so every expert
  starts as the backbone and the experts part as their adapters learn. All experts run in
  one batched product (input and output (M, B, features)).
* :class:`MixtureActor`: the backbone maps the normalised observation and the context mean
  to each expert's tanh-Gaussian
  (pre-tanh mean and log-std, (M, B, A)). By default only the mean and log-std heads
  carry adapters, of rank 1: each expert turns the shared features into its action along
  a direction of its own, the hidden layers are computed once for all experts, and the
  adapters are 1.7% of the default policy (actor and context estimator, 256 x 256;
  ``adapted_layers`` puts adapters on the last hidden layers too, at M times their cost:
  on one layer the actor's forward pass measured 8.3 ms against 1.5 ms, batch 256).
  The gates (Eq. 5) are
  g = softmax(z(c) / (tau_g (1 + kappa_g u))): the logits come from the context mean, the
  temperature from the uncertainty u, so a higher posterior variance spreads the gates
  (the entropy of a softmax rises with its temperature). The fused action (Eq. 6) is
  tanh(sum_i g_i mu_i + sigma epsilon) with log sigma = sum_i g_i log sigma_i: a Gaussian
  before the tanh, so its log-density is SAC's.
* :class:`GateUsage`: each expert's running mean gate; the gate-entropy bonus keeps its
  initial weight until every expert has reached the minimum usage, and only then decays.
* :func:`adaptable_parameters`: the only parameters the runtime controller may change
  online, the adapters and the context encoder's normalisation layers.

The expert order (:data:`EXPERTS`) names what each is meant for; nothing forces a
specialisation except the data the gates route to it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, NamedTuple

import torch
import torch.nn.functional as F
from torch import nn

from arcrl_sumo.agents.networks import _squashed_log_prob

EXPERTS = ("free_flow", "dense_interaction", "low_friction", "degraded_perception")
"""The four experts of the paper, in gate order."""

EXPERT_ROLES = {
    "nominal": "free_flow",
    "behaviour": "dense_interaction",
    "weather": "low_friction",
    "sensor": "degraded_perception",
}
"""The expert each context category (:data:`~arcrl_sumo.agents.replay.CONTEXT_CATEGORIES`)
is the role of (``ARCRLConfig.gate_roles``)."""


def role_targets(category: torch.Tensor) -> torch.Tensor:
    """The expert index (gate order) of each context category index (B,)."""
    from arcrl_sumo.agents.replay import CONTEXT_CATEGORIES

    table = torch.tensor([EXPERTS.index(EXPERT_ROLES[c]) for c in CONTEXT_CATEGORIES])
    return table.to(category.device)[category]


def role_loss(gates: torch.Tensor, category: torch.Tensor) -> torch.Tensor:
    """Mean cross-entropy of gates (B, 4) against the experts of their rows' categories."""
    picked = gates.gather(1, role_targets(category)[:, None]).squeeze(1)
    return -picked.clamp_min(1e-8).log().mean()


class LoRALinear(nn.Module):
    """A shared linear layer with a rank-r adapter per expert; (M, B, in) -> (M, B, out)."""

    def __init__(
        self, in_features: int, out_features: int, num_experts: int, rank: int, alpha: float
    ) -> None:
        """Create the shared layer (``nn.Linear`` initialisation) and the adapters.

        Args:
            in_features: Input width.
            out_features: Output width.
            num_experts: Adapters M.
            rank: Rank r of every adapter.
            alpha: Scale numerator: the correction is (alpha / r) B A.
        """
        super().__init__()
        self.base = nn.Linear(in_features, out_features)
        self.num_experts, self.rank = int(num_experts), int(rank)
        self.scale = float(alpha) / self.rank
        bound = 1.0 / math.sqrt(in_features)
        self.lora_a = nn.Parameter(
            torch.empty(self.num_experts, in_features, self.rank).uniform_(-bound, bound)
        )
        self.lora_b = nn.Parameter(torch.zeros(self.num_experts, self.rank, out_features))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Expert i's output is row i: base(x_i) + scale x_i A_i^T B_i^T.

        ``x`` is (M, B, in), or (B, in) when every expert reads the same input (the
        shared layer is then computed once).
        """
        if x.ndim == 2:
            low = torch.matmul(x, self.lora_a)  # (M, B, r)
            return self.base(x) + self.scale * torch.bmm(low, self.lora_b)
        return self.base(x) + self.scale * torch.bmm(torch.bmm(x, self.lora_a), self.lora_b)


def gate_entropy(gates: torch.Tensor) -> torch.Tensor:
    """Entropy of each row of gates (B, M) -> (B,) [nats]."""
    return -(gates * gates.clamp(min=1e-12).log()).sum(dim=-1)


class ExpertOutput(NamedTuple):
    """One forward pass of the mixture."""

    means: torch.Tensor
    """Each expert's pre-tanh mean (M, B, A)."""
    log_stds: torch.Tensor
    """Each expert's pre-tanh log standard deviation (M, B, A)."""
    gates: torch.Tensor
    """Gate weights (B, M), rows summing to 1."""
    mean: torch.Tensor
    """Fused pre-tanh mean (B, A)."""
    log_std: torch.Tensor
    """Fused pre-tanh log standard deviation (B, A)."""


class MixtureActor(nn.Module):
    """Gated experts with low-rank adapters on a shared backbone, a tanh-Gaussian policy."""

    def __init__(
        self,
        obs_dim: int,
        context_dim: int,
        action_dim: int,
        hidden_sizes: Sequence[int] = (256, 256),
        num_experts: int = len(EXPERTS),
        rank: int = 1,
        lora_alpha: float = 1.0,
        adapted_layers: int = 0,
        gate_hidden: int = 64,
        gate_temperature: float = 1.0,
        gate_spread: float = 4.0,
        log_std_min: float = -5.0,
        log_std_max: float = 2.0,
    ) -> None:
        """Create the actor.

        Args:
            obs_dim: Normalised observation size.
            context_dim: Context size (the posterior mean is fed to backbone and gates).
            action_dim: Action size.
            hidden_sizes: Backbone widths.
            num_experts: Experts M.
            rank: Adapter rank r.
            lora_alpha: Adapter scale numerator (the correction is alpha / r B A).
            adapted_layers: How many of the backbone's last hidden layers carry adapters
                (the heads always do); the layers before them are shared outright and
                computed once for all experts.
            gate_hidden: Width of the gate network's hidden layer.
            gate_temperature: tau_g of Eq. 5.
            gate_spread: kappa_g: the gates' temperature is tau_g (1 + kappa_g u).
            log_std_min: Lower bound of each expert's pre-tanh log standard deviation.
            log_std_max: Upper bound of it.
        """
        super().__init__()
        if num_experts < 1 or rank < 1:
            raise ValueError(f"MixtureActor: num_experts and rank must be >= 1, not "
                             f"{num_experts} and {rank}")  # fmt: skip
        if not 0 <= adapted_layers <= len(hidden_sizes):
            raise ValueError(f"MixtureActor.adapted_layers: 0 to {len(hidden_sizes)}, not "
                             f"{adapted_layers}")  # fmt: skip
        self.num_experts = int(num_experts)
        widths = [obs_dim + context_dim, *hidden_sizes]
        self.shared_layers = len(hidden_sizes) - adapted_layers
        self.layers = nn.ModuleList(
            nn.Linear(a, b) if i < self.shared_layers
            else LoRALinear(a, b, num_experts, rank, lora_alpha)
            for i, (a, b) in enumerate(itertools.pairwise(widths))
        )  # fmt: skip
        self.mean_head = LoRALinear(widths[-1], action_dim, num_experts, rank, lora_alpha)
        self.log_std_head = LoRALinear(widths[-1], action_dim, num_experts, rank, lora_alpha)
        self.gate = nn.Sequential(
            nn.Linear(context_dim, gate_hidden), nn.ReLU(), nn.Linear(gate_hidden, num_experts)
        )
        self.gate_temperature, self.gate_spread = float(gate_temperature), float(gate_spread)
        self.log_std_min, self.log_std_max = float(log_std_min), float(log_std_max)

    def gates(self, context: torch.Tensor, u: torch.Tensor) -> torch.Tensor:
        """Eq. (5): softmax(z(c) / (tau_g (1 + kappa_g u))), (B, C), (B,) -> (B, M)."""
        temperature = self.gate_temperature * (1.0 + self.gate_spread * u)
        return torch.softmax(self.gate(context) / temperature[:, None], dim=-1)

    def forward(self, obs: torch.Tensor, context: torch.Tensor, u: torch.Tensor) -> ExpertOutput:
        """Every expert's Gaussian, the gates and the fused Gaussian (before the tanh)."""
        x = torch.cat([obs, context], dim=-1)
        for layer in self.layers:  # (B, .) until the first adapted layer, then (M, B, .)
            x = F.relu(layer(x))
        means = self.mean_head(x)
        squashed = torch.tanh(self.log_std_head(x))
        log_stds = self.log_std_min + 0.5 * (self.log_std_max - self.log_std_min) * (squashed + 1.0)
        gates = self.gates(context, u)
        weights = gates.T[:, :, None]  # (M, B, 1)
        return ExpertOutput(
            means, log_stds, gates, (weights * means).sum(0), (weights * log_stds).sum(0)
        )

    def sample(
        self,
        obs: torch.Tensor,
        context: torch.Tensor,
        u: torch.Tensor,
        exploration: float = 0.0,
        generator: torch.Generator | None = None,
    ) -> tuple[torch.Tensor, torch.Tensor, ExpertOutput]:
        """A reparameterised fused action (B, A), its log-density (B,) and the pass.

        ``exploration`` is added to the fused log-std (the change detector's boost).
        """
        out = self(obs, context, u)
        log_std = out.log_std + exploration
        noise = torch.randn(out.mean.shape, generator=generator, dtype=out.mean.dtype)
        pre_tanh = out.mean + log_std.exp() * noise
        return torch.tanh(pre_tanh), _squashed_log_prob(pre_tanh, out.mean, log_std), out

    def act(self, obs: torch.Tensor, context: torch.Tensor, u: torch.Tensor) -> torch.Tensor:
        """Deterministic fused action tanh(sum_i g_i mu_i), (B, A)."""
        return torch.tanh(self(obs, context, u).mean)

    @torch.no_grad()
    def load_backbone(self, source: nn.Module, obs_dim: int) -> None:
        """Copy a :class:`~arcrl_sumo.agents.networks.TanhGaussianActor` into the backbone.

        Its linear layers (trunk, mean head, log-std head; the same widths) become the
        shared layers; the first layer's weights on the context inputs are set to 0 and the
        adapters' B to 0, so every expert, and so the fused policy under any gates and
        context, is the source's policy exactly (a BC warm start).

        Raises:
            ValueError: when the source's layer shapes do not match.
        """
        linears = [m for m in source.trunk.modules() if isinstance(m, nn.Linear)]
        linears += [source.mean_head, source.log_std_head]
        targets = [*self.layers, self.mean_head, self.log_std_head]
        if len(linears) != len(targets):
            raise ValueError(
                f"load_backbone: {len(linears)} linear layers, the mixture has {len(targets)}"
            )
        for i, (src, dst) in enumerate(zip(linears, targets, strict=True)):
            dst = dst.base if isinstance(dst, LoRALinear) else dst
            weight = torch.zeros_like(dst.weight)
            if i == 0:
                if src.weight.shape != (dst.weight.shape[0], obs_dim):
                    raise ValueError(f"load_backbone: first layer {tuple(src.weight.shape)}")
                weight[:, :obs_dim] = src.weight
            elif src.weight.shape != dst.weight.shape:
                raise ValueError(f"load_backbone: layer {i} {tuple(src.weight.shape)} is not "
                                 f"{tuple(dst.weight.shape)}")  # fmt: skip
            else:
                weight = src.weight
            dst.weight.copy_(weight)
            dst.bias.copy_(src.bias)
        for module in targets:
            if isinstance(module, LoRALinear):
                module.lora_b.zero_()

    def adapter_parameters(self) -> list[tuple[str, nn.Parameter]]:
        """The experts' adapters (every ``lora_a``, ``lora_b``), by name."""
        return [(n, p) for n, p in self.named_parameters() if ".lora_" in n]


def adaptable_parameters(actor: MixtureActor, encoder: nn.Module) -> list[tuple[str, nn.Parameter]]:
    """The parameters online adaptation may change: adapters and encoder normalisation.

    Names are prefixed ``actor.`` and ``encoder.``; ``encoder`` must offer
    ``norm_parameters()`` (the :class:`~arcrl_sumo.agents.context.ContextEstimator` does).
    """
    return [(f"actor.{n}", p) for n, p in actor.adapter_parameters()] + [
        (f"encoder.{n}", p) for n, p in encoder.norm_parameters()
    ]


def adaptable_share(actor: MixtureActor, encoder: nn.Module) -> tuple[int, int]:
    """(adaptable parameters, all parameters of actor and encoder): the policy's share."""
    adaptable = sum(p.numel() for _, p in adaptable_parameters(actor, encoder))
    total = sum(p.numel() for p in _chain(actor.parameters(), encoder.parameters()))
    return adaptable, total


def _chain(*iterables: Iterable[nn.Parameter]) -> Iterable[nn.Parameter]:
    for iterable in iterables:
        yield from iterable


class GateUsage:
    """Running mean gate per expert, and the gate-entropy bonus weight it allows.

    The weight stays at ``initial`` until every expert's usage reaches ``min_usage`` (the
    paper: entropy regularisation is reduced only after all experts reach a minimum usage
    rate, which prevents early gate collapse); from that update on it falls linearly to
    ``final`` over ``decay_updates`` updates. Once reached, the condition stays met.
    """

    def __init__(
        self,
        num_experts: int,
        min_usage: float = 0.05,
        rate: float = 0.01,
        initial: float = 0.01,
        final: float = 0.001,
        decay_updates: int = 10_000,
    ) -> None:
        """Create the tracker; the first minibatch's mean gates start the running mean."""
        if not 0.0 <= min_usage <= 1.0 / num_experts:
            raise ValueError(f"GateUsage.min_usage: in [0, 1/{num_experts}], not {min_usage}")
        self.usage: torch.Tensor | None = None
        self.min_usage, self.rate = float(min_usage), float(rate)
        self.initial, self.final, self.decay_updates = float(initial), float(final), decay_updates
        self.reached_at: int | None = None
        self.updates = 0

    def update(self, gates: torch.Tensor) -> float:
        """Take one minibatch's gates (B, M); return the entropy bonus weight to use now."""
        mean = gates.detach().double().mean(0)
        self.usage = (
            mean if self.usage is None else (1.0 - self.rate) * self.usage + self.rate * mean
        )
        if self.reached_at is None and bool((self.usage >= self.min_usage).all()):
            self.reached_at = self.updates
        self.updates += 1
        return self.weight()

    def weight(self) -> float:
        """The gate-entropy bonus weight after the updates seen so far."""
        if self.reached_at is None:
            return self.initial
        if self.decay_updates <= 0:
            return self.final
        done = min(1.0, (self.updates - self.reached_at) / self.decay_updates)
        return self.initial + (self.final - self.initial) * done

    def state_dict(self) -> dict[str, Any]:
        """Everything :meth:`load_state_dict` needs."""
        usage = None if self.usage is None else self.usage.tolist()
        return {"usage": usage, "reached_at": self.reached_at, "updates": self.updates}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore :meth:`state_dict`'s output."""
        usage = state["usage"]
        self.usage = None if usage is None else torch.tensor(usage, dtype=torch.float64)
        self.reached_at = state["reached_at"]
        self.updates = int(state["updates"])
