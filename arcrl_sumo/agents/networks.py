"""Networks of the actor-critic agents: MLP, tanh-Gaussian actor, critic ensembles.

Critic ensembles (the twin reward critics, the per-channel cost-critic ensembles) are one
module with stacked weights, evaluated with batched matrix products: N critics cost one
kernel per layer instead of N, and the ensemble's members stay independent (own weights,
own initialisation).

All actions here are in the policy's [-1, 1] box; scaling to the environment's bounds is
:class:`~arcrl_sumo.agents.common.ActionScaler`'s job.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn

LOG_2 = math.log(2.0)
LOG_SQRT_2PI = 0.5 * math.log(2.0 * math.pi)


def mlp(
    in_features: int,
    hidden_sizes: Sequence[int],
    out_features: int,
    activation: type[nn.Module] = nn.ReLU,
) -> nn.Sequential:
    """A multilayer perceptron: Linear-activation pairs, then a linear output layer."""
    layers: list[nn.Module] = []
    width = in_features
    for hidden in hidden_sizes:
        layers += [nn.Linear(width, hidden), activation()]
        width = hidden
    layers.append(nn.Linear(width, out_features))
    return nn.Sequential(*layers)


class TanhGaussianActor(nn.Module):
    """Gaussian policy squashed by tanh into [-1, 1] (SAC, Haarnoja et al. 2018, App. C).

    The log standard deviation is bounded smoothly into [log_std_min, log_std_max] with a
    tanh (as in CleanRL), which keeps its gradient alive at the bounds.
    """

    def __init__(
        self,
        obs_dim: int,
        action_dim: int,
        hidden_sizes: Sequence[int] = (256, 256),
        log_std_min: float = -5.0,
        log_std_max: float = 2.0,
    ) -> None:
        """Create the actor.

        Args:
            obs_dim: Observation size.
            action_dim: Action size.
            hidden_sizes: Widths of the shared hidden layers.
            log_std_min: Lower bound of the pre-tanh log standard deviation.
            log_std_max: Upper bound of the pre-tanh log standard deviation.
        """
        super().__init__()
        hidden_sizes = tuple(hidden_sizes)
        self.trunk = nn.Sequential(mlp(obs_dim, hidden_sizes[:-1], hidden_sizes[-1]), nn.ReLU())
        self.mean_head = nn.Linear(hidden_sizes[-1], action_dim)
        self.log_std_head = nn.Linear(hidden_sizes[-1], action_dim)
        self.log_std_min, self.log_std_max = float(log_std_min), float(log_std_max)

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Pre-tanh mean and log standard deviation, each (B, A)."""
        features = self.trunk(obs)
        squashed = torch.tanh(self.log_std_head(features))
        log_std = self.log_std_min + 0.5 * (self.log_std_max - self.log_std_min) * (squashed + 1)
        return self.mean_head(features), log_std

    def sample(
        self, obs: torch.Tensor, generator: torch.Generator | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """A reparameterised action and its log-probability.

        Args:
            obs: Normalised observations (B, O).
            generator: Source of the Gaussian noise (the global generator when None).

        Returns:
            Action in (-1, 1), shape (B, A), differentiable in the parameters; and its
            log-density under the squashed policy, shape (B,).
        """
        mean, log_std = self(obs)
        noise = torch.randn(mean.shape, generator=generator, device=mean.device, dtype=mean.dtype)
        pre_tanh = mean + log_std.exp() * noise
        return torch.tanh(pre_tanh), _squashed_log_prob(pre_tanh, mean, log_std)

    def act(self, obs: torch.Tensor) -> torch.Tensor:
        """Deterministic action tanh(mean), shape (B, A)."""
        mean, _ = self(obs)
        return torch.tanh(mean)

    def log_prob(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Log-density (B,) of actions strictly inside (-1, 1) (clamp them before)."""
        mean, log_std = self(obs)
        return _squashed_log_prob(torch.atanh(action), mean, log_std)


def _squashed_log_prob(
    pre_tanh: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor
) -> torch.Tensor:
    """Log-density of a = tanh(u): log N(u; mean, std) - sum log(1 - tanh(u)^2).

    log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)) is the overflow-free form.
    """
    gaussian = -0.5 * ((pre_tanh - mean) / log_std.exp()).square() - log_std - LOG_SQRT_2PI
    jacobian = 2.0 * (LOG_2 - pre_tanh - F.softplus(-2.0 * pre_tanh))
    return (gaussian - jacobian).sum(dim=-1)


class EnsembleLinear(nn.Module):
    """N independent linear layers applied with one batched matrix product.

    Weights have shape (N, in, out); each member is initialised like ``nn.Linear``
    (uniform in +-1/sqrt(in) for weights and bias).
    """

    def __init__(self, num_members: int, in_features: int, out_features: int) -> None:
        """Create N layers mapping ``in_features`` to ``out_features``."""
        super().__init__()
        bound = 1.0 / math.sqrt(in_features)
        self.weight = nn.Parameter(
            torch.empty(num_members, in_features, out_features).uniform_(-bound, bound)
        )
        self.bias = nn.Parameter(torch.empty(num_members, 1, out_features).uniform_(-bound, bound))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """(N, B, in) -> (N, B, out)."""
        return torch.baddbmm(self.bias, x, self.weight)


class QEnsemble(nn.Module):
    """N state-action value networks Q_i(s, a), evaluated together; output (N, B).

    Two members are SAC's twin critics (clipped double Q); K * E members hold K cost
    channels' ensembles of E (see :class:`CostCriticEnsemble`).
    """

    def __init__(
        self,
        obs_dim: int,
        action_dim: int,
        hidden_sizes: Sequence[int] = (256, 256),
        num_members: int = 2,
    ) -> None:
        """Create the ensemble.

        Args:
            obs_dim: Observation size.
            action_dim: Action size.
            hidden_sizes: Hidden layer widths of every member.
            num_members: Number of independent critics N.
        """
        super().__init__()
        self.num_members = int(num_members)
        widths = [obs_dim + action_dim, *hidden_sizes, 1]
        self.layers = nn.ModuleList(
            EnsembleLinear(self.num_members, a, b) for a, b in itertools.pairwise(widths)
        )

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Values of every member for a shared batch: (B, O), (B, A) -> (N, B)."""
        x = torch.cat([obs, action], dim=-1).expand(self.num_members, -1, -1)
        for layer in self.layers[:-1]:
            x = F.relu(layer(x))
        return self.layers[-1](x).squeeze(-1)


class CostCriticEnsemble(nn.Module):
    """Per cost channel an ensemble of E critics Q_Ck^(m); output (K, E, B)."""

    def __init__(
        self,
        obs_dim: int,
        action_dim: int,
        num_costs: int,
        ensemble_size: int = 3,
        hidden_sizes: Sequence[int] = (256, 256),
    ) -> None:
        """Create K ensembles of E cost critics.

        Args:
            obs_dim: Observation size.
            action_dim: Action size.
            num_costs: Number of cost channels K.
            ensemble_size: Critics per channel E.
            hidden_sizes: Hidden layer widths of every member.
        """
        super().__init__()
        self.num_costs, self.ensemble_size = int(num_costs), int(ensemble_size)
        self.members = QEnsemble(obs_dim, action_dim, hidden_sizes, num_costs * ensemble_size)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """(B, O), (B, A) -> (K, E, B); member m of channel k is flat member k * E + m."""
        values = self.members(obs, action)
        return values.reshape(self.num_costs, self.ensemble_size, -1)


class CostCriticHeads(nn.Module):
    """E cost critics, each one network with a head per cost channel; output (K, E, B).

    The members stay independent (the ensemble's spread is Eq. 8's uncertainty); within a
    member the K channels share the hidden layers, so an update costs about what E critics
    cost instead of K x E: the faster learner beside :class:`CostCriticEnsemble`.
    """

    def __init__(
        self,
        obs_dim: int,
        action_dim: int,
        num_costs: int,
        ensemble_size: int = 3,
        hidden_sizes: Sequence[int] = (128, 128),
    ) -> None:
        """Create E critics with K heads.

        Args:
            obs_dim: Observation size.
            action_dim: Action size.
            num_costs: Number of cost channels K (heads per member).
            ensemble_size: Critics E.
            hidden_sizes: Hidden layer widths of every member.
        """
        super().__init__()
        self.num_costs, self.ensemble_size = int(num_costs), int(ensemble_size)
        widths = [obs_dim + action_dim, *hidden_sizes]
        self.layers = nn.ModuleList(
            EnsembleLinear(self.ensemble_size, a, b) for a, b in itertools.pairwise(widths)
        )
        self.heads = EnsembleLinear(self.ensemble_size, widths[-1], self.num_costs)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """(B, O), (B, A) -> (K, E, B): head k of member m is channel k's m-th critic."""
        x = torch.cat([obs, action], dim=-1).expand(self.ensemble_size, -1, -1)
        for layer in self.layers:
            x = F.relu(layer(x))
        return self.heads(x).permute(2, 0, 1)
