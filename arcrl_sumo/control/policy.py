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

from arcrl_sumo.agents.arcrl import ARCRL, ContextTracker, LatentContextSAC
from arcrl_sumo.agents.bc import BehaviourCloning
from arcrl_sumo.agents.common import policy_action
from arcrl_sumo.agents.csac import CSAC
from arcrl_sumo.agents.ppo import PPO
from arcrl_sumo.agents.sac import SAC
from arcrl_sumo.contract import StepContext
from arcrl_sumo.control.base import Controller, register
from arcrl_sumo.control.interface import ActionInterface, ComposedController

AGENTS = {
    "sac": SAC, "drsac": SAC, "csac": CSAC, "bc": BehaviourCloning, "ppo": PPO,
    "arcrl": ARCRL, "latent": LatentContextSAC,
}  # fmt: skip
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


class ContextActorPolicy(ActorPolicy):
    """ARCRL's gated experts acting on the context of the episode so far.

    Per decision: the observation goes to a :class:`~arcrl_sumo.agents.arcrl.ContextTracker`
    (the window, the context estimate every ``context_update_every`` decisions, the change
    detector), the experts act on (observation, mu, u), and the action is recorded as the
    next step's previous action. Stochastic actions add the detector's exploration boost.
    :meth:`diagnostics` reports the last context, uncertainty, gates and detector state.
    """

    def __init__(self, agent: ARCRL, deterministic: bool = False, seed: int = 0) -> None:
        """Snapshot ``agent``'s actor, normaliser and context estimator."""
        super().__init__(agent, deterministic, seed)
        self.config = agent.config
        self.estimator = copy.deepcopy(agent.context).cpu().eval()
        self.tracker = ContextTracker(self.estimator, agent.config, agent.action_dim)
        self._diagnostics: dict[str, float] = {}
        self.last_input: tuple[torch.Tensor, torch.Tensor, torch.Tensor] | None = None
        """The last decision's normalised observation (O,), context mean (C,) and u (),
        what the actor acted on (the runtime controller stores them for adaptation)."""
        self._clear_summary()

    def reset(self, episode) -> None:
        """A new episode: no history, an empty summary."""
        self.tracker.reset()
        self.last_input = None
        self._clear_summary()

    def _clear_summary(self) -> None:
        self._decisions, self._u, self._firings = 0, 0.0, 0
        self._gates = np.zeros(self.config.num_experts)
        self._gate_max, self._gate_entropy = 0.0, 0.0

    def act(self, observation: np.ndarray, context: StepContext | None = None) -> np.ndarray:
        """The fused action for this decision (the step context is not used)."""
        if not self.deterministic and self._generator is None:
            self.bind(0)
        posterior, state = self.tracker.observe(observation)
        u = posterior.var.mean(dim=-1)
        with torch.no_grad():
            obs = self.normalizer(torch.as_tensor(observation, dtype=torch.float32)[None])
            if self.deterministic:
                out = self.actor(obs, posterior.mean, u)
                unit = torch.tanh(out.mean)
            else:
                unit, _, out = self.actor.sample(
                    obs, posterior.mean, u, self.tracker.exploration, self._generator
                )
        action = self.scaler.from_unit(unit).numpy().astype(np.float32)[0]
        self.last_input = (obs[0], posterior.mean[0], u[0])
        self.tracker.record(action)
        self._decisions += 1
        self._u += float(u[0])
        self._firings += int(state.fired)
        gates = out.gates[0].numpy()
        self._gates += gates
        self._gate_max += float(gates.max())
        self._gate_entropy += float(-(gates * np.log(np.clip(gates, 1e-12, None))).sum())
        self._diagnostics = {
            "context_u": float(u[0]),
            "detector_divergence": state.divergence,
            "detector_fired": float(state.fired),
            "detector_boosting": float(state.boosting),
            **{f"gate_{k}": float(g) for k, g in enumerate(out.gates[0].tolist())},
            **{f"context_{k}": float(c) for k, c in enumerate(posterior.mean[0].tolist())},
            **{f"context_var_{k}": float(v) for k, v in enumerate(posterior.var[0].tolist())},
        }
        return action

    def diagnostics(self) -> dict[str, float]:
        """The last decision's uncertainty, detector state, gates, context mean and variance."""
        return dict(self._diagnostics)

    def summary(self) -> dict[str, float]:
        """The episode's mean uncertainty and gates, and the change detector's firings.

        ``gate_max_mean`` and ``gate_entropy_mean`` (nats) say how confident the gates were.
        """
        if not self._decisions:
            return {}
        n = self._decisions
        gates = {f"gate_{k}_mean": float(g / n) for k, g in enumerate(self._gates)}
        return {"context_u_mean": self._u / n, "detector_firings": self._firings, **gates,
                "gate_max_mean": self._gate_max / n,
                "gate_entropy_mean": self._gate_entropy / n}  # fmt: skip


def rollout_policy(agent, deterministic: bool = False, seed: int = 0) -> ActorPolicy:
    """The acting part of ``agent``: :class:`ContextActorPolicy` for ARCRL, else an actor."""
    if isinstance(agent, ARCRL):
        return ContextActorPolicy(agent, deterministic, seed)
    return ActorPolicy(agent, deterministic, seed)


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
        self.policy = rollout_policy(agent, deterministic=True)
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

    def summary(self) -> dict[str, float]:
        """The policy's episode summary (ARCRL: mean uncertainty, gates, detector firings)."""
        return self._composed.summary()
