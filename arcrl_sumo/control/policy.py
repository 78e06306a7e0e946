"""Trained policies as controllers: an agent's actor, and a checkpoint's deterministic policy.

``arcrl simulate --controller policy --checkpoint PATH [--shield on] [--gui]`` runs a
training checkpoint (any method) the way ``arcrl eval-shift`` does: the deterministic
action tanh(mean) of its actor, from the observation alone, through the action interface
the run learnt in (``residual``: added to the base driver's command; see
:mod:`arcrl_sumo.control.interface`).
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import torch

from arcrl_sumo.agents.bc import BehaviourCloning
from arcrl_sumo.agents.common import policy_action
from arcrl_sumo.agents.csac import CSAC
from arcrl_sumo.agents.sac import SAC
from arcrl_sumo.contract import StepContext
from arcrl_sumo.control.base import Controller, register
from arcrl_sumo.control.interface import ActionInterface, ComposedController

AGENTS = {"sac": SAC, "drsac": SAC, "csac": CSAC, "bc": BehaviourCloning}
"""Training method -> the agent class of its checkpoints."""


def worker_seed(seed: int, worker: int) -> int:
    """The seed of a stochastic policy's draws on rollout worker ``worker``."""
    return (int(seed) * 1_000_003 + int(worker) * 7919 + 17) % (2**63 - 1)


class ActorPolicy(Controller):
    """An agent's actor, observation normaliser and action scaler, detached for rollouts."""

    def __init__(self, agent, deterministic: bool = False, seed: int = 0) -> None:
        """Snapshot ``agent``'s acting parts (copies: later updates do not leak in)."""
        self.actor = copy.deepcopy(agent.actor).cpu().eval()
        self.normalizer = copy.deepcopy(agent.obs_normalizer).cpu()
        self.scaler = agent.scaler
        self.deterministic = deterministic
        self.seed = seed
        self._generator: torch.Generator | None = None

    def bind(self, worker: int) -> None:
        """Seed the exploration noise for worker ``worker``."""
        if not self.deterministic:
            self._generator = torch.Generator().manual_seed(worker_seed(self.seed, worker))

    def reset(self, episode) -> None:
        """Nothing to reset (the actor is memoryless)."""

    def act(self, observation: np.ndarray, context: StepContext | None = None) -> np.ndarray:
        """The actor's action for one observation (the context is not used)."""
        if not self.deterministic and self._generator is None:
            self.bind(0)
        generator = None if self.deterministic else self._generator
        return policy_action(self.actor, self.normalizer, self.scaler, observation, generator)


def load_agent(checkpoint: str | Path):
    """The agent of a training checkpoint (``checkpoint.pt`` of any method).

    Raises:
        FileNotFoundError: No such file.
        ValueError: The file is not a training checkpoint, naming the file and why.
    """
    return load_policy(checkpoint)[0]


def load_policy(checkpoint: str | Path) -> tuple[object, ActionInterface]:
    """The agent of a training checkpoint and the action interface it learnt in.

    Raises:
        FileNotFoundError: No such file.
        ValueError: The file is not a training checkpoint, naming the file and why.
    """
    path = Path(checkpoint)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such checkpoint")
    try:
        saved = torch.load(path, weights_only=True)
    except Exception as error:  # a truncated, foreign or corrupt file
        raise ValueError(f"{path}: not a training checkpoint ({error})") from None
    if not isinstance(saved, dict) or "method" not in saved or "agent" not in saved:
        raise ValueError(f"{path}: not a training checkpoint (no 'method' and 'agent')")
    cls = AGENTS.get(saved["method"])
    if cls is None:
        raise ValueError(f"{path}: unknown method {saved['method']!r}; known: {sorted(AGENTS)}")
    try:
        interface = ActionInterface.from_dict(saved.get("action"))
    except (TypeError, ValueError) as error:
        raise ValueError(f"{path}: bad action interface ({error})") from None
    return cls.from_state_dict(saved["agent"]), interface


@register("policy")
class PolicyController(Controller):
    """A training checkpoint's deterministic policy (``--controller policy --checkpoint``).

    Attributes:
        policy: The checkpoint's actor (:class:`ActorPolicy`, deterministic).
        interface: The action interface it learnt in (from the checkpoint).
    """

    def __init__(self, checkpoint: str | Path | None = None) -> None:
        """Load ``checkpoint`` (a run's ``checkpoint.pt``).

        Raises:
            ValueError: No checkpoint given, or not a training checkpoint.
            FileNotFoundError: No such file.
        """
        if checkpoint is None:
            raise ValueError("the policy controller needs a checkpoint (--checkpoint PATH)")
        agent, self.interface = load_policy(checkpoint)
        self.demonstrations = agent.kind == "bc" or getattr(agent.config, "init", "") == "bc"
        """Whether the policy learnt from expert demonstrations (BC, or a BC warm start)."""
        self.policy = ActorPolicy(agent, deterministic=True)
        self._composed = ComposedController(self.policy, self.interface)
        self.checkpoint = str(checkpoint)

    def reset(self, episode) -> None:
        """Start an episode (the residual's filter and base driver too)."""
        self._composed.reset(episode)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """The executed action: the actor's, through the checkpoint's action interface."""
        return self._composed.act(observation, context)

    def diagnostics(self) -> dict[str, float]:
        """The base's and the residual's shares under ``residual`` (else empty)."""
        return self._composed.diagnostics()
