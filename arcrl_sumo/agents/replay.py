"""Replay buffer of transitions with named cost channels, seeded sampling and checkpoints.

Stored per transition: observation, the action executed in environment units (after any
shield projection: what the environment actually received), reward, next observation,
``terminated``, one value per named cost channel and the ``horizon``: how many environment
steps lie between the observation and the next observation (1 for a one-step transition;
n for an n-step return, whose reward and costs are then discounted sums and whose target
bootstraps with gamma^n). ``truncated`` is not stored: a time-limit or stuck truncation is
not a terminal state, so targets bootstrap through it (gymnasium's terminated / truncated
contract).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch


@dataclass(frozen=True)
class Batch:
    """A minibatch of transitions, as tensors.

    Attributes:
        obs: Observations (B, O), raw (the agent normalises them).
        action: Executed actions (B, A) in environment units.
        reward: Rewards (B,).
        next_obs: Next observations (B, O), raw.
        done: 1.0 where the transition terminated the episode, else 0.0 (B,); truncation is
            not termination.
        costs: Cost per channel (B, K), columns in the order of ``cost_names``.
        cost_names: Names of the K cost channels.
        horizon: Environment steps from ``obs`` to ``next_obs`` (B,), float; None means 1
            for every transition.
    """

    obs: torch.Tensor
    action: torch.Tensor
    reward: torch.Tensor
    next_obs: torch.Tensor
    done: torch.Tensor
    costs: torch.Tensor
    cost_names: tuple[str, ...] = ()
    horizon: torch.Tensor | None = None

    def __post_init__(self) -> None:
        size = self.obs.shape[0]
        expected = {
            "obs": (size, self.obs.shape[-1]),
            "action": (size, self.action.shape[-1]),
            "reward": (size,),
            "next_obs": tuple(self.obs.shape),
            "done": (size,),
            "costs": (size, len(self.cost_names)),
        }
        if self.horizon is not None:
            expected["horizon"] = (size,)
        for name, shape in expected.items():
            actual = tuple(getattr(self, name).shape)
            if actual != shape:
                raise ValueError(f"Batch.{name}: shape {actual}, expected {shape}")
        object.__setattr__(self, "cost_names", tuple(self.cost_names))

    def __len__(self) -> int:
        return int(self.obs.shape[0])

    def cost(self, name: str) -> torch.Tensor:
        """One channel's costs (B,).

        Raises:
            KeyError: for a channel the batch does not have.
        """
        if name not in self.cost_names:
            raise KeyError(f"no cost channel {name!r}; the batch has {list(self.cost_names)}")
        return self.costs[:, self.cost_names.index(name)]

    def cost_dict(self) -> dict[str, torch.Tensor]:
        """All channels as name -> (B,) tensor."""
        return {name: self.costs[:, k] for k, name in enumerate(self.cost_names)}

    def select_costs(self, names: Sequence[str]) -> torch.Tensor:
        """Columns of the named channels, in the order given: (B, len(names)).

        Raises:
            KeyError: for a channel the batch does not have.
        """
        missing = [n for n in names if n not in self.cost_names]
        if missing:
            raise KeyError(f"no cost channel(s) {missing}; the batch has {list(self.cost_names)}")
        if tuple(names) == self.cost_names:
            return self.costs
        return self.costs[:, [self.cost_names.index(n) for n in names]]

    def discount(self, gamma: float) -> torch.Tensor | float:
        """The bootstrap discount of each transition: gamma^horizon (B,), or ``gamma``."""
        if self.horizon is None:
            return gamma
        return torch.pow(torch.as_tensor(gamma, dtype=self.reward.dtype), self.horizon)

    def to(self, device: torch.device | str) -> Batch:
        """The batch on ``device``."""
        moved = {
            f.name: getattr(self, f.name).to(device)
            for f in dataclasses.fields(self)
            if f.name != "cost_names" and getattr(self, f.name) is not None
        }
        return Batch(**moved, cost_names=self.cost_names)


class ReplayBuffer:
    """Ring buffer of transitions; the oldest are overwritten once ``capacity`` is reached.

    Sampling is uniform with replacement from a NumPy generator seeded at construction; its
    state is part of :meth:`state_dict`, so a resumed run draws the same minibatches.
    """

    def __init__(
        self,
        capacity: int,
        obs_dim: int,
        action_dim: int,
        cost_names: Sequence[str] = (),
        seed: int = 0,
    ) -> None:
        """Create an empty buffer.

        Args:
            capacity: Maximum number of transitions held.
            obs_dim: Observation size.
            action_dim: Action size.
            cost_names: Cost channels stored with every transition, in column order.
            seed: Seed of the sampling generator.

        Raises:
            ValueError: for a non-positive capacity or repeated cost names.
        """
        if capacity < 1:
            raise ValueError(f"ReplayBuffer: capacity {capacity} must be positive")
        if len(set(cost_names)) != len(cost_names):
            raise ValueError(f"ReplayBuffer: repeated cost channel in {list(cost_names)}")
        self.capacity, self.obs_dim, self.action_dim = int(capacity), int(obs_dim), int(action_dim)
        self.cost_names = tuple(cost_names)
        self._obs = np.zeros((self.capacity, self.obs_dim), dtype=np.float32)
        self._next_obs = np.zeros((self.capacity, self.obs_dim), dtype=np.float32)
        self._action = np.zeros((self.capacity, self.action_dim), dtype=np.float32)
        self._reward = np.zeros(self.capacity, dtype=np.float32)
        self._done = np.zeros(self.capacity, dtype=bool)
        self._costs = np.zeros((self.capacity, len(self.cost_names)), dtype=np.float32)
        self._horizon = np.ones(self.capacity, dtype=np.float32)
        self._position = 0
        self._size = 0
        self._rng = np.random.default_rng(seed)

    def __len__(self) -> int:
        return self._size

    def add(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        costs: Mapping[str, float] | None = None,
        horizon: int = 1,
    ) -> None:
        """Store one transition.

        Args:
            obs: Observation (O,).
            action: Executed action (A,) in environment units.
            reward: Reward of the step.
            next_obs: Observation after the step (O,).
            terminated: The step ended the episode in a terminal state (not truncation).
            costs: ``info["costs"]``: a value for every channel of the buffer (extra
                channels are ignored).
            horizon: Environment steps from ``obs`` to ``next_obs``.

        Raises:
            KeyError: when a channel of the buffer is missing from ``costs``.
        """
        costs = costs or {}
        missing = [n for n in self.cost_names if n not in costs]
        if missing:
            raise KeyError(f"ReplayBuffer.add: costs lack channel(s) {missing}")
        k = self._position
        self._obs[k] = obs
        self._action[k] = action
        self._reward[k] = reward
        self._next_obs[k] = next_obs
        self._done[k] = bool(terminated)
        self._costs[k] = [costs[n] for n in self.cost_names]
        self._horizon[k] = horizon
        self._position = (k + 1) % self.capacity
        self._size = min(self._size + 1, self.capacity)

    def add_batch(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: np.ndarray,
        next_obs: np.ndarray,
        terminated: np.ndarray,
        costs: np.ndarray | None = None,
        horizon: np.ndarray | None = None,
    ) -> None:
        """Store N transitions at once.

        Arrays have a leading N; costs are (N, K) by column; ``horizon`` (N,) is None for
        one-step transitions.

        Raises:
            ValueError: when the arrays disagree in length.
        """
        n = len(obs)
        costs = np.zeros((n, len(self.cost_names)), np.float32) if costs is None else costs
        horizon = np.ones(n, np.float32) if horizon is None else horizon
        arrays = (action, reward, next_obs, terminated, costs, horizon)
        if any(len(a) != n for a in arrays):
            raise ValueError("ReplayBuffer.add_batch: arrays of different lengths")
        index = (self._position + np.arange(n)) % self.capacity
        if n > self.capacity:  # only the newest capacity transitions survive
            index, keep = index[-self.capacity :], slice(n - self.capacity, n)
        else:
            keep = slice(0, n)
        self._obs[index] = obs[keep]
        self._action[index] = action[keep]
        self._reward[index] = reward[keep]
        self._next_obs[index] = next_obs[keep]
        self._done[index] = terminated[keep]
        self._costs[index] = costs[keep]
        self._horizon[index] = horizon[keep]
        self._position = int((self._position + n) % self.capacity)
        self._size = min(self._size + n, self.capacity)

    def sample(self, batch_size: int, device: torch.device | str = "cpu") -> Batch:
        """A minibatch drawn uniformly with replacement.

        Raises:
            ValueError: when the buffer is empty.
        """
        if self._size == 0:
            raise ValueError("ReplayBuffer.sample: the buffer is empty")
        index = self._rng.integers(0, self._size, size=batch_size)
        return self.batch_at(index, device)

    def batch_at(self, index: np.ndarray, device: torch.device | str = "cpu") -> Batch:
        """The transitions at the given storage indices as a :class:`Batch`."""

        def tensor(array: np.ndarray) -> torch.Tensor:
            return torch.from_numpy(array[index]).to(device)

        return Batch(
            obs=tensor(self._obs),
            action=tensor(self._action),
            reward=tensor(self._reward),
            next_obs=tensor(self._next_obs),
            done=tensor(self._done.astype(np.float32)),
            costs=tensor(self._costs),
            cost_names=self.cost_names,
            horizon=tensor(self._horizon),
        )

    def state_dict(self) -> dict[str, Any]:
        """Contents, write position and sampler state (tensors and plain data only)."""
        filled = slice(0, self._size)
        return {
            "capacity": self.capacity,
            "obs_dim": self.obs_dim,
            "action_dim": self.action_dim,
            "cost_names": list(self.cost_names),
            "position": self._position,
            "size": self._size,
            "obs": torch.from_numpy(self._obs[filled].copy()),
            "action": torch.from_numpy(self._action[filled].copy()),
            "reward": torch.from_numpy(self._reward[filled].copy()),
            "next_obs": torch.from_numpy(self._next_obs[filled].copy()),
            "done": torch.from_numpy(self._done[filled].copy()),
            "costs": torch.from_numpy(self._costs[filled].copy()),
            "horizon": torch.from_numpy(self._horizon[filled].copy()),
            "rng": self._rng.bit_generator.state,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` into a buffer of the same layout.

        Raises:
            ValueError: when capacity, sizes or cost channels differ.
        """
        layout = (self.capacity, self.obs_dim, self.action_dim, list(self.cost_names))
        saved = (state["capacity"], state["obs_dim"], state["action_dim"], state["cost_names"])
        if tuple(saved) != layout:
            raise ValueError(f"ReplayBuffer.load_state_dict: layout {saved} is not {layout}")
        size = int(state["size"])
        for name in ("obs", "action", "reward", "next_obs", "done", "costs"):
            getattr(self, f"_{name}")[:size] = state[name].numpy()
        self._horizon[:] = 1.0  # checkpoints before n-step returns hold one-step transitions
        if "horizon" in state:
            self._horizon[:size] = state["horizon"].numpy()
        self._size, self._position = size, int(state["position"])
        self._rng.bit_generator.state = state["rng"]


class DemonstrationSampler:
    """Seeded minibatches of demonstrated (observation, action) pairs for a BC term.

    The arrays are the run's demonstrations (kept in their own file); :meth:`state_dict`
    holds only the sampler's generator state, so a resumed run draws the same minibatches.
    """

    def __init__(self, obs: np.ndarray, action: np.ndarray, seed: int = 0) -> None:
        """Sample from ``obs`` (N, O) and ``action`` (N, A), environment units.

        Raises:
            ValueError: for no demonstrations or arrays of different lengths.
        """
        if len(obs) == 0 or len(obs) != len(action):
            raise ValueError(
                f"DemonstrationSampler: {len(obs)} observations and {len(action)} actions"
            )
        self._obs = torch.from_numpy(np.ascontiguousarray(obs, dtype=np.float32))
        self._action = torch.from_numpy(np.ascontiguousarray(action, dtype=np.float32))
        self._rng = np.random.default_rng(seed)

    def __len__(self) -> int:
        return int(self._obs.shape[0])

    def sample(
        self, batch_size: int, device: torch.device | str = "cpu"
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Raw observations (B, O) and actions (B, A), drawn uniformly with replacement."""
        index = torch.from_numpy(self._rng.integers(0, len(self), size=batch_size))
        return self._obs[index].to(device), self._action[index].to(device)

    def state_dict(self) -> dict[str, Any]:
        """The generator state (plain data)."""
        return {"steps": len(self), "rng": self._rng.bit_generator.state}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore the generator state of a sampler over the same demonstrations.

        Raises:
            ValueError: when the number of demonstrations differs.
        """
        if int(state["steps"]) != len(self):
            raise ValueError(
                f"DemonstrationSampler: the state is for {state['steps']} demonstrations, "
                f"this sampler has {len(self)}"
            )
        self._rng.bit_generator.state = state["rng"]
