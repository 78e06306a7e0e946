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
from typing import Any, NamedTuple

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


CONTEXT_CATEGORIES = ("nominal", "weather", "behaviour", "sensor")
"""The episode categories the context learner balances its minibatches over."""


class Windows(NamedTuple):
    """Chains of consecutive transitions of one episode, ending at sampled transitions.

    Position ``L - 1`` of every chain is the sampled transition itself (the :class:`Batch`
    beside it); earlier positions are its predecessors in its episode, and positions before
    the episode's first stored transition are padding (``valid`` false, zeros).

    Attributes:
        obs: Observations (B, L, O).
        action: The action taken at each observation (B, L, A).
        prev_action: The action that led to each observation (B, L, A); zeros at an
            episode's first transition.
        valid: Which positions hold a transition (B, L).
        category: The sampled transitions' context categories (B,), indices into
            :data:`CONTEXT_CATEGORIES`.
    """

    obs: torch.Tensor
    action: torch.Tensor
    prev_action: torch.Tensor
    valid: torch.Tensor
    category: torch.Tensor


class EpisodeReplay(ReplayBuffer):
    """A replay buffer that links each transition to its predecessor in its episode.

    The context estimator needs the history before a transition, not just the transition:
    :meth:`sample_windows` follows the links back ``length`` transitions (no copy of the
    history is stored; the observations are the buffer's own). Transitions come in per
    rollout worker (``stream``) in order: within one :meth:`add_batch`, ``starts`` marks the
    transitions that begin an episode; the first transition of a call continues the
    stream's last one unless that call ended its episode (``closed``) or ``starts`` says
    otherwise. A link to a transition the ring has overwritten reads as padding.

    Demonstrations (a BC warm start's) are stored the same way, marked, so that a BC term
    can draw them with their history. Every transition also carries a context category (an
    index into
    :data:`CONTEXT_CATEGORIES`) and an ``informative`` flag (a change-detector firing, a
    shift step, a shield intervention). Minibatches put ``informative_share`` of their rows
    on flagged transitions (while there are any) and balance the rest over the categories
    present (``balanced``), so rare conditions are still shown.
    """

    def __init__(
        self,
        capacity: int,
        obs_dim: int,
        action_dim: int,
        cost_names: Sequence[str] = (),
        seed: int = 0,
        informative_share: float = 0.25,
        balanced: bool = True,
    ) -> None:
        """Create an empty buffer (see :class:`ReplayBuffer`; the sampling settings above).

        Raises:
            ValueError: for an informative share outside [0, 1].
        """
        super().__init__(capacity, obs_dim, action_dim, cost_names, seed)
        if not 0.0 <= informative_share <= 1.0:
            raise ValueError(f"EpisodeReplay.informative_share: in [0, 1], not {informative_share}")
        self.informative_share, self.balanced = float(informative_share), bool(balanced)
        self._serial = np.full(self.capacity, -1, dtype=np.int64)
        self._prev = np.full(self.capacity, -1, dtype=np.int64)
        self._category = np.zeros(self.capacity, dtype=np.int8)
        self._informative = np.zeros(self.capacity, dtype=bool)
        self._demonstration = np.zeros(self.capacity, dtype=bool)
        self._added = 0
        self._open: dict[int, int] = {}

    def add(self, *args, **kwargs) -> None:
        """Not offered: transitions come with their episode links (:meth:`add_batch`)."""
        raise TypeError("EpisodeReplay.add: use add_batch (stream, starts) to keep the links")

    def add_batch(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: np.ndarray,
        next_obs: np.ndarray,
        terminated: np.ndarray,
        costs: np.ndarray | None = None,
        horizon: np.ndarray | None = None,
        stream: int = 0,
        starts: np.ndarray | None = None,
        closed: bool = True,
        category: np.ndarray | None = None,
        informative: np.ndarray | None = None,
        demonstration: bool = False,
    ) -> None:
        """Store N consecutive transitions of one stream (see the class for the links).

        Args:
            obs: Observations (N, O), as :meth:`ReplayBuffer.add_batch`.
            action: Actions (N, A).
            reward: Rewards (N,).
            next_obs: Next observations (N, O).
            terminated: Terminal flags (N,).
            costs: Costs (N, K) by column (None: zeros).
            horizon: Steps spanned (N,) (None: one each).
            stream: The rollout worker the transitions come from.
            starts: (N,) bool, true where a transition begins an episode (None: the first
                continues the stream, the rest continue each other).
            closed: The last transition's episode ended (the stream's next transition
                starts a new one).
            category: (N,) context category indices (None: nominal).
            informative: (N,) flags (None: none).
            demonstration: The transitions are demonstrations, their actions the labels
                (drawn by ``sample_index(..., demonstrations=True)``).
        """
        n = len(obs)
        if n == 0:
            return
        starts = np.zeros(n, dtype=bool) if starts is None else np.asarray(starts, dtype=bool)
        category = np.zeros(n, np.int8) if category is None else np.asarray(category, np.int8)
        informative = (
            np.zeros(n, bool) if informative is None else np.asarray(informative, dtype=bool)
        )
        if not len(starts) == len(category) == len(informative) == n:
            raise ValueError("EpisodeReplay.add_batch: arrays of different lengths")
        if category.min() < 0 or category.max() >= len(CONTEXT_CATEGORIES):
            raise ValueError(
                f"EpisodeReplay.add_batch: category indices must be in 0..."
                f"{len(CONTEXT_CATEGORIES) - 1} ({', '.join(CONTEXT_CATEGORIES)})"
            )
        serial = self._added + np.arange(n, dtype=np.int64)
        prev = serial - 1
        prev[0] = self._open.get(stream, -1)
        prev[starts] = -1
        index = (self._position + np.arange(n)) % self.capacity
        keep = slice(max(0, n - self.capacity), n)
        index = index[keep]
        super().add_batch(obs, action, reward, next_obs, terminated, costs, horizon)
        self._serial[index] = serial[keep]
        self._prev[index] = prev[keep]
        self._category[index] = category[keep]
        self._informative[index] = informative[keep]
        self._demonstration[index] = bool(demonstration)
        self._added += n
        if closed:
            self._open.pop(stream, None)
        else:
            self._open[stream] = int(serial[-1])

    def sample_index(self, batch_size: int, demonstrations: bool = False) -> np.ndarray:
        """Storage indices of a minibatch: the informative share, then balanced categories.

        With ``demonstrations``, uniformly among the stored demonstrations instead.

        Raises:
            ValueError: when the buffer is empty (or holds no demonstrations).
        """
        if self._size == 0:
            raise ValueError("EpisodeReplay.sample: the buffer is empty")
        stored = np.arange(self._size)
        if demonstrations:
            shown = stored[self._demonstration[: self._size]]
            if len(shown) == 0:
                raise ValueError("EpisodeReplay.sample: the buffer holds no demonstrations")
            return shown[self._rng.integers(0, len(shown), size=batch_size)]
        flagged = stored[self._informative[: self._size]]
        n_flagged = round(self.informative_share * batch_size) if len(flagged) else 0
        parts = [flagged[self._rng.integers(0, len(flagged), size=n_flagged)]] if n_flagged else []
        rest = batch_size - n_flagged
        if not self.balanced:
            parts.append(self._rng.integers(0, self._size, size=rest))
        else:
            categories = self._category[: self._size]
            present = np.unique(categories)
            counts = np.full(len(present), rest // len(present))
            counts[: rest % len(present)] += 1
            for value, count in zip(present, self._rng.permutation(counts), strict=True):
                members = stored[categories == value]
                parts.append(members[self._rng.integers(0, len(members), size=count)])
        return np.concatenate(parts).astype(np.int64)

    def sample(self, batch_size: int, device: torch.device | str = "cpu") -> Batch:
        """A minibatch by :meth:`sample_index`."""
        return self.batch_at(self.sample_index(batch_size), device)

    def chain(self, index: np.ndarray, length: int) -> tuple[np.ndarray, np.ndarray]:
        """Storage indices (B, length) of each transition's chain, and which are valid."""
        slots = np.zeros((len(index), length), dtype=np.int64)
        valid = np.zeros((len(index), length), dtype=bool)
        slots[:, -1], valid[:, -1] = index, True
        oldest = self._added - self._size
        current = self._prev[index]
        for position in range(length - 2, -1, -1):
            alive = current >= oldest
            slot = np.where(alive, current % self.capacity, 0)
            slots[:, position], valid[:, position] = slot, alive
            current = np.where(alive, self._prev[slot], -1)
        return slots, valid

    def sample_windows(
        self,
        batch_size: int,
        length: int,
        device: torch.device | str = "cpu",
        demonstrations: bool = False,
    ) -> tuple[Batch, Windows, torch.Tensor]:
        """A minibatch, the chains of ``length`` transitions ending at its rows, their flags.

        Returns:
            The :class:`Batch`, the :class:`Windows` and the rows' informative flags (B,).
        """
        index = self.sample_index(batch_size, demonstrations)
        flags = torch.from_numpy(self._informative[index].copy()).to(device)
        return self.batch_at(index, device), self.windows_at(index, length, device), flags

    def windows_at(
        self, index: np.ndarray, length: int, device: torch.device | str = "cpu"
    ) -> Windows:
        """The chains ending at the given storage indices (see :class:`Windows`)."""
        slots, valid = self.chain(index, length)
        keep = valid[..., None]
        obs = np.where(keep, self._obs[slots], 0.0)
        action = np.where(keep, self._action[slots], 0.0)
        first_prev = self._prev[slots[:, 0]]
        has_first = valid[:, 0] & (first_prev >= self._added - self._size)
        prev_action = np.concatenate([np.zeros_like(action[:, :1]), action[:, :-1]], axis=1)
        prev_action[:, 0] = np.where(
            has_first[:, None], self._action[np.where(has_first, first_prev % self.capacity, 0)],
            0.0,
        )  # fmt: skip

        def tensor(array: np.ndarray, dtype=torch.float32) -> torch.Tensor:
            return torch.from_numpy(np.ascontiguousarray(array)).to(device=device, dtype=dtype)

        return Windows(
            tensor(obs), tensor(action), tensor(prev_action), tensor(valid, torch.bool),
            tensor(self._category[index], torch.int64),
        )  # fmt: skip

    def state_dict(self) -> dict[str, Any]:
        """:meth:`ReplayBuffer.state_dict` plus the links, categories and flags."""
        filled = slice(0, self._size)
        return super().state_dict() | {
            "serial": torch.from_numpy(self._serial[filled].copy()),
            "prev": torch.from_numpy(self._prev[filled].copy()),
            "category": torch.from_numpy(self._category[filled].copy()),
            "informative": torch.from_numpy(self._informative[filled].copy()),
            "demonstration": torch.from_numpy(self._demonstration[filled].copy()),
            "added": self._added,
            "open": {str(k): v for k, v in self._open.items()},
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` of an episode replay of the same layout."""
        super().load_state_dict(state)
        size = self._size
        for name in ("serial", "prev", "category", "informative", "demonstration"):
            getattr(self, f"_{name}")[:size] = state[name].numpy()
        self._added = int(state["added"])
        self._open = {int(k): int(v) for k, v in state["open"].items()}
