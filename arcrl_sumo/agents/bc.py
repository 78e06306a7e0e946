"""Behavioural cloning of the SAC actor network from demonstrations.

The cloned policy is the same :class:`~arcrl_sumo.agents.networks.TanhGaussianActor` that
SAC trains, with the same observation normaliser, so a BC policy can warm-start SAC or
constrained SAC (copy ``actor`` and ``obs_normalizer`` state dicts across).

Two losses (``BCConfig.loss``):

* ``nll`` (default): maximise the log-likelihood of the demonstrated action under the
  tanh-Gaussian policy. Demonstrated actions are normalised to [-1, 1] and clamped into
  [-1 + eps, 1 - eps] (``action_epsilon``), because actions at the bounds (saturated
  braking, full steering rate) have atanh = +-inf. Trains the mean and the spread.
* ``mse``: squared error between the deterministic action tanh(mean) and the normalised
  demonstrated action. Trains the mean only; no clamping needed.

Either way the evaluated BC policy is the deterministic tanh(mean).

Demonstrations are a :class:`Dataset`, saved as ``.npz`` with JSON metadata: steps,
driving hours (steps x 0.05 s / 3600), the source controller and the episode seeds.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from arcrl_sumo.agents.common import (
    BCConfig,
    RunningNormalizer,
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
from arcrl_sumo.agents.networks import TanhGaussianActor
from arcrl_sumo.agents.sac import optimizer_step
from arcrl_sumo.contract import CONTROL_PERIOD_S

DATASET_FORMAT = "arcrl_sumo.demonstrations/1"
"""Format tag written into every dataset file's metadata."""


@dataclass(frozen=True)
class Dataset:
    """Demonstrated (observation, action) steps of one controller.

    Attributes:
        obs: Raw observations (N, O), float32.
        action: Demonstrated actions (N, A) in environment units, float32.
        action_low: Lower action bound per dimension of the environment [env units].
        action_high: Upper action bound per dimension of the environment [env units].
        source: Name of the demonstrating controller.
        seeds: Episode seeds the demonstrations were recorded on.
        episode: Index of the episode of each step (N,), int64 (all 0 when not given).
        control_period_s: Duration of one step [s].
    """

    obs: np.ndarray
    action: np.ndarray
    action_low: tuple[float, ...]
    action_high: tuple[float, ...]
    source: str = ""
    seeds: tuple[int, ...] = ()
    episode: np.ndarray | None = field(default=None, compare=False)
    control_period_s: float = CONTROL_PERIOD_S

    def __post_init__(self) -> None:
        obs = np.asarray(self.obs, dtype=np.float32)
        action = np.asarray(self.action, dtype=np.float32)
        steps = obs.shape[0]
        episode = np.zeros(steps, np.int64) if self.episode is None else self.episode
        episode = np.asarray(episode, dtype=np.int64)
        if obs.ndim != 2 or action.ndim != 2 or action.shape[0] != steps:
            raise ValueError(f"Dataset: obs {obs.shape} and action {action.shape} do not match")
        if episode.shape != (steps,):
            raise ValueError(f"Dataset: episode shape {episode.shape}, expected ({steps},)")
        if len(self.action_low) != action.shape[1] or len(self.action_high) != action.shape[1]:
            raise ValueError("Dataset: action bounds do not match the action size")
        for name, value in (("obs", obs), ("action", action), ("episode", episode)):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "action_low", tuple(float(v) for v in self.action_low))
        object.__setattr__(self, "action_high", tuple(float(v) for v in self.action_high))
        object.__setattr__(self, "seeds", tuple(int(s) for s in self.seeds))

    @property
    def steps(self) -> int:
        """Number of demonstrated steps."""
        return int(self.obs.shape[0])

    @property
    def driving_hours(self) -> float:
        """Demonstrated driving time: steps x control period / 3600 [h]."""
        return self.steps * self.control_period_s / 3600.0

    def metadata(self) -> dict[str, Any]:
        """The JSON metadata written with the arrays."""
        return {
            "format": DATASET_FORMAT,
            "steps": self.steps,
            "driving_hours": self.driving_hours,
            "control_period_s": self.control_period_s,
            "source": self.source,
            "seeds": list(self.seeds),
            "action_low": list(self.action_low),
            "action_high": list(self.action_high),
        }

    def save(self, path: Path | str) -> Path:
        """Write the dataset as a compressed ``.npz`` (no pickled objects); returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("wb") as handle:
            np.savez_compressed(
                handle,
                obs=self.obs,
                action=self.action,
                episode=self.episode,
                metadata=np.array(json.dumps(self.metadata())),
            )
        return path

    @classmethod
    def load(cls, path: Path | str) -> Dataset:
        """Read a dataset written by :meth:`save`.

        Raises:
            ValueError: for a file of another format or whose step count disagrees.
        """
        with np.load(Path(path), allow_pickle=False) as data:
            meta = json.loads(str(data["metadata"]))
            if meta.get("format") != DATASET_FORMAT:
                raise ValueError(f"{path}: not a demonstration dataset ({meta.get('format')})")
            dataset = cls(
                obs=data["obs"],
                action=data["action"],
                episode=data["episode"],
                action_low=tuple(meta["action_low"]),
                action_high=tuple(meta["action_high"]),
                source=meta["source"],
                seeds=tuple(meta["seeds"]),
                control_period_s=float(meta["control_period_s"]),
            )
        if dataset.steps != meta["steps"]:
            raise ValueError(f"{path}: {dataset.steps} steps, metadata says {meta['steps']}")
        return dataset


class BehaviourCloning:
    """Behavioural cloning of a tanh-Gaussian actor (see the module docstring for losses)."""

    kind = "bc"
    """Checkpoint tag; :meth:`load_state_dict` refuses another agent's state."""

    def __init__(
        self,
        obs_dim: int,
        action_low: Sequence[float] | np.ndarray,
        action_high: Sequence[float] | np.ndarray,
        config: BCConfig | None = None,
        device: torch.device | str = "cpu",
    ) -> None:
        """Create the learner with a freshly initialised actor.

        Args:
            obs_dim: Observation size.
            action_low: Lower action bound per dimension, in environment units.
            action_high: Upper action bound per dimension, in environment units.
            config: Hyperparameters (defaults when None).
            device: Torch device of the actor and computation.
        """
        self.config = config = config if config is not None else BCConfig()
        self.obs_dim, self.device = int(obs_dim), torch.device(device)
        self.scaler = action_scaler(action_low, action_high, config.action_map)
        self.action_dim = self.scaler.action_dim
        init_seed, sample_seed, act_seed = derive_seeds(config.seed, 3)
        with seeded_initialisation(init_seed):
            self.actor = TanhGaussianActor(
                obs_dim,
                self.action_dim,
                config.hidden_sizes,
                config.log_std_min,
                config.log_std_max,
            )
        self.obs_normalizer = RunningNormalizer(
            obs_dim, clip=config.observation_clip, enabled=config.normalize_observations
        )
        self.actor.to(self.device)
        self.obs_normalizer.to(self.device)
        self.optimizer = torch.optim.Adam(self.actor.parameters(), lr=config.lr)
        self.generator = make_generator(sample_seed, self.device)
        """Minibatch draws of :meth:`fit`."""
        self.act_generator = make_generator(act_seed, self.device)
        """Stochastic actions of :meth:`act`."""
        self.updates = 0

    def act(self, observation: np.ndarray, deterministic: bool = True) -> np.ndarray:
        """Action(s) in environment units for raw observation(s) (O,) or (N, O).

        Deterministic (tanh(mean)) by default; stochastic draws use the act generator.
        """
        generator = None if deterministic else self.act_generator
        return policy_action(self.actor, self.obs_normalizer, self.scaler, observation, generator)

    def observe(self, observation: np.ndarray) -> None:
        """Fold raw observation(s) into the normaliser."""
        self.obs_normalizer.update(observation)

    def update(self, obs: torch.Tensor, action: torch.Tensor) -> dict[str, float]:
        """One gradient step on a minibatch of raw observations and environment actions.

        Returns:
            ``loss`` (the configured one), ``action_mse`` (deterministic action vs the
            demonstration, in [-1, 1] units), ``log_std`` (mean pre-tanh log std) and
            ``updates``.
        """
        x = self.obs_normalizer(obs.to(self.device))
        target = self.scaler.to_unit(action.to(self.device)).clamp(-1.0, 1.0)
        mean, log_std = self.actor(x)
        deterministic = torch.tanh(mean)
        if self.config.loss == "nll":
            bound = 1.0 - self.config.action_epsilon
            loss = -self.actor.log_prob(x, target.clamp(-bound, bound)).mean()
        else:
            loss = (deterministic - target).square().sum(dim=-1).mean()
        optimizer_step(self.optimizer, loss)
        self.updates += 1
        return {
            "loss": loss.item(),
            "action_mse": float((deterministic.detach() - target).square().mean()),
            "log_std": float(log_std.detach().mean()),
            "updates": float(self.updates),
        }

    def fit(self, dataset: Dataset, steps: int) -> dict[str, float]:
        """Normalise on the dataset (before the first update only), then ``steps`` updates.

        Minibatches of ``config.batch_size`` are drawn uniformly with replacement from the
        learner's own generator.

        Returns:
            The last update's statistics (see :meth:`update`).

        Raises:
            ValueError: when the dataset's sizes or action bounds differ from the learner's.
        """
        if dataset.obs.shape[1] != self.obs_dim or dataset.action.shape[1] != self.action_dim:
            raise ValueError("BehaviourCloning.fit: dataset sizes differ from the learner's")
        if not (
            np.allclose(dataset.action_low, self.scaler.low)
            and np.allclose(dataset.action_high, self.scaler.high)
        ):
            raise ValueError("BehaviourCloning.fit: dataset action bounds differ")
        if self.updates == 0:
            self.observe(dataset.obs)
        obs = torch.from_numpy(dataset.obs).to(self.device)
        action = torch.from_numpy(dataset.action).to(self.device)
        stats: dict[str, float] = {}
        for _ in range(steps):
            index = torch.randint(
                dataset.steps,
                (self.config.batch_size,),
                generator=self.generator,
                device=self.device,
            )
            stats = self.update(obs[index], action[index])
        return stats

    def action_error(self, dataset: Dataset) -> float:
        """Mean absolute error of the deterministic action on a dataset, in [-1, 1] units."""
        predicted = self.scaler.to_unit(self.act(dataset.obs).astype(np.float64))
        target = np.clip(self.scaler.to_unit(dataset.action.astype(np.float64)), -1.0, 1.0)
        return float(np.abs(predicted - target).mean())

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume (tensors and plain data only).

        Keys: ``kind``, ``obs_dim``, ``action_low``, ``action_high``, ``config``, ``actor``,
        ``optimizer``, ``obs_normalizer``, ``generator``, ``act_generator``, ``updates``.
        """
        state = checkpoint_header(self.kind, self.obs_dim, self.scaler) | {
            "config": config_to_dict(self.config),
            "actor": self.actor.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "obs_normalizer": self.obs_normalizer.state_dict(),
            "generator": self.generator.get_state(),
            "act_generator": self.act_generator.get_state(),
            "updates": self.updates,
        }
        return copy.deepcopy(state)  # a snapshot: later updates must not change it

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` of a learner with the same sizes and bounds.

        Raises:
            ValueError: for another agent's checkpoint or different sizes or bounds.
        """
        check_checkpoint(state, self.kind, self.obs_dim, self.scaler)
        self.actor.load_state_dict(state["actor"])
        load_optimizer_state(self.optimizer, state["optimizer"])
        self.obs_normalizer.load_state_dict(state["obs_normalizer"])
        self.generator.set_state(state["generator"])
        self.act_generator.set_state(state["act_generator"])
        self.updates = int(state["updates"])

    @classmethod
    def from_state_dict(
        cls, state: Mapping[str, Any], device: torch.device | str = "cpu"
    ) -> BehaviourCloning:
        """A new learner built from a checkpoint's own config, then restored from it."""
        config = config_from_dict(BCConfig, state["config"])
        learner = cls(state["obs_dim"], state["action_low"], state["action_high"], config, device)
        learner.load_state_dict(state)
        return learner
