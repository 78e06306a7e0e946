"""The runtime controller: ARCRL's policy and the shield in one per-step controller plugin.

``arcrl simulate --controller arcrl --checkpoint PATH [--shield on|off] [--adapt on|off]``
(and ``arcrl eval-shift`` for arcrl checkpoints) run :class:`ARCRLController`. Per 50 ms
cycle it re-estimates the context every ``context_update_every`` decisions, runs the gated
experts, hands the fused action to the shield and records context, u, gates, detector state,
shield status and the adaptation's state for the step log (:meth:`ARCRLController.
diagnostics`). Beside it online adaptation runs on its own thread (``../shared/SPEC.md``,
"Online adaptation"; the paper's Eq. 14):

* **Trigger and schedule.** A change-detector firing (three consecutive exceedances of the
  posterior divergence; the detector's reference starts once the first context window is
  full) opens ``adapt_for_s`` seconds of adaptation (:meth:`ARCRLController.trigger`). In
  them, every 1 / ``rate_hz`` s (2 Hz: every 10 cycles) a candidate is started if none is
  running, the adaptation is neither frozen nor disabled.
* **Batch.** The latest ``window_s`` (20 s) of decisions, every ``holdout_every``-th held out
  for the shadow test, plus matched replay: the decisions of the trip before that window
  whose contexts are nearest the current one.
* **Candidate and shadow test** (:class:`~arcrl_sumo.agents.adaptation.Adapter`): at most
  4 gradient steps on the experts' adapters; committed only if the shadow evaluator predicts
  a higher return and no higher upper-confidence cost in any channel on the current
  neighbourhood and the two nearest adverse contexts. Every decision is logged with its
  reason (:attr:`ARCRLController.decisions`).
* **Snapshots.** The control thread acts on the accepted snapshot
  (:class:`SnapshotStore`: one reference, swapped whole) and never waits for the optimiser
  (but see ``budget_mode``); the previous snapshots stay for rollback.
* **Stability** (:class:`StabilityMonitor`, Eq. 14): S_t = w1 D_KL + w2 rho_shield + w3 e,
  with D_KL the mean KL of the acting policy to the checkpoint's on the latest held-out states,
  rho_shield the share of the last ``stability_horizon_s`` cycles the shield projected or
  replaced, and e the RMS over the same horizon of the ego's lateral tracking residual
  a_y - v_x r [m/s^2] (the kinematic model's error: it grows when the tyres slide). An
  exceedance freezes adaptation for 5 s, two within 30 s roll back to the previous
  snapshot, three rollbacks in a trip disable online updates (the gates keep selecting
  experts by context).
* **Budgets** (per 50 ms cycle): policy + context inference ``inference_ms`` (8 ms), the
  shield its own ``ShieldConfig.budget_s`` (4 ms), adaptation ``adaptation_ms`` (12 ms) of
  each cycle, so a candidate has 12 ms times the 10 cycles of one adaptation period. How an
  overrun acts follows ``budget_mode``, as the shield's does: ``record`` (the default for
  simulation and evaluation) measures and counts every overrun and acts on none, and a
  candidate is adopted or rejected exactly one adaptation period after it started, the
  control thread waiting for it there if the simulation ran ahead of it (counted as
  ``adapt_waits``): an episode is a function of its seed alone. ``cpu`` and ``wall`` (a
  deployment): a candidate whose own time (the adaptation thread's CPU time, or wall time)
  passes its budget is discarded, one not finished one adaptation period of wall time after
  it started is discarded as late (the deadline is never extended), and a decision whose
  inference took longer than its budget (on the same clock: the control thread's CPU time,
  or wall time) is replaced by the shield's emergency action (counted as ``late_policy``).

Each episode (a trip) starts from the checkpoint's own adapters.
"""

from __future__ import annotations

import contextlib
import copy
import math
import sys
import threading
import time
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import NamedTuple

import numpy as np
import torch

from arcrl_sumo.agents.adaptation import (
    AdaptationConfig,
    AdaptationData,
    Adapter,
    ShadowResult,
    Snapshot,
    load_snapshot,
    take_snapshot,
)
from arcrl_sumo.agents.arcrl import ARCRL
from arcrl_sumo.agents.common import _range, check_config
from arcrl_sumo.agents.quantise import PRECISIONS, quantise_
from arcrl_sumo.contract import CONTROL_PERIOD_S, OBSERVATION_LAYOUT, StepContext
from arcrl_sumo.control.base import Controller, register
from arcrl_sumo.control.interface import ComposedController
from arcrl_sumo.control.policy import ContextActorPolicy, load_policy

BUDGET_MODES = ("record", "cpu", "wall")
SWITCH_INTERVAL_S = 0.0005
"""The interpreter's thread switch interval once adaptation runs (Python's default: 5 ms)."""

_EGO = OBSERVATION_LAYOUT["ego"].start
_VX, _YAW_RATE, _AY = _EGO, _EGO + 2, _EGO + 4


@dataclass(frozen=True)
class RuntimeConfig:
    """Settings of the runtime controller (defaults: the paper's).

    Attributes:
        adapt: Online adaptation on (off: the checkpoint's policy, the same logging).
        rate_hz: Candidates per second at most while adaptation is open.
        window_s: The latest seconds of decisions a candidate learns from and is tested on.
        adapt_for_s: Seconds adaptation stays open after a change-detector firing.
        holdout_every: Every n-th decision of the window is held out for the shadow test.
        trip_capacity: Decisions of the trip kept for matched replay.
        inference_ms: Budget of one decision's context and experts [ms].
        adaptation_ms: The adaptation thread's budget per control cycle [ms].
        budget_mode: ``record``, ``cpu`` or ``wall`` (module docstring).
        stability_weights: (w1, w2, w3) of Eq. 14.
        stability_threshold: S_t above this is an exceedance.
        stability_horizon_s: The horizon of rho_shield and the tracking residual [s].
        freeze_s: Adaptation frozen after an exceedance [s].
        rollback_window_s: Two exceedances within this roll back [s].
        max_rollbacks: Rollbacks in a trip that disable online updates.
        detector_threshold: None: the checkpoint's; else the change detector's threshold.
        precision: Weights of the experts and the context estimator: ``fp32``, or rounded
            post-training to ``fp16`` or ``int8`` (:mod:`arcrl_sumo.agents.quantise`).
        compute_scale: The share of the compute this controller had when its budgets were
            set (the compute-stress study: 0.65, 35% less): measured times are divided by it
            before they are compared with the budgets.
        jitter_ms: Scheduling jitter: each cycle starts after a seeded uniform delay of up
            to this, which counts against the cycle's inference budget [ms].
        adaptation: The candidates' settings.
    """

    adapt: bool = True
    rate_hz: float = field(default=2.0, metadata=_range(0.01, 20.0))
    window_s: float = field(default=20.0, metadata=_range(0.5, 3600.0))
    adapt_for_s: float = field(default=10.0, metadata=_range(0.0, 1e6))
    holdout_every: int = field(default=8, metadata=_range(2, 1000))
    trip_capacity: int = field(default=24_000, metadata=_range(100, 1 << 24))
    inference_ms: float = field(default=8.0, metadata=_range(0.0, 1e6))
    adaptation_ms: float = field(default=12.0, metadata=_range(0.0, 1e6))
    budget_mode: str = "record"
    stability_weights: tuple[float, float, float] = field(
        default=(1.0, 1.0, 0.2), metadata=_range(0.0, 1e6)
    )
    stability_threshold: float = field(default=1.0, metadata=_range(0.0, 1e9))
    stability_horizon_s: float = field(default=1.0, metadata=_range(0.05, 60.0))
    freeze_s: float = field(default=5.0, metadata=_range(0.0, 1e6))
    rollback_window_s: float = field(default=30.0, metadata=_range(0.0, 1e6))
    max_rollbacks: int = field(default=3, metadata=_range(1, 1000))
    detector_threshold: float | None = field(default=None, metadata=_range(0.0, 1e9))
    precision: str = "fp32"
    compute_scale: float = field(default=1.0, metadata=_range(0.01, 1.0))
    jitter_ms: float = field(default=0.0, metadata=_range(0.0, 50.0))
    adaptation: AdaptationConfig = field(default_factory=AdaptationConfig)

    def __post_init__(self) -> None:
        check_config(self)
        if self.budget_mode not in BUDGET_MODES:
            raise ValueError(
                f"RuntimeConfig.budget_mode: one of {BUDGET_MODES}, not {self.budget_mode!r}"
            )
        if self.precision not in PRECISIONS:
            raise ValueError(
                f"RuntimeConfig.precision: one of {PRECISIONS}, not {self.precision!r}"
            )
        if len(self.stability_weights) != 3:
            raise ValueError("RuntimeConfig.stability_weights: three weights (w1, w2, w3)")

    @property
    def period_cycles(self) -> int:
        """Control cycles of one adaptation period (10 at 2 Hz)."""
        return max(1, round(1.0 / (self.rate_hz * CONTROL_PERIOD_S)))

    @property
    def candidate_budget_s(self) -> float:
        """A candidate's budget: ``adaptation_ms`` times the cycles of one period [s]."""
        return self.adaptation_ms * 1e-3 * self.period_cycles

    def over(self, measured_s: float, budget_s: float, delay_s: float = 0.0) -> bool:
        """Whether ``measured_s`` of compute (plus ``delay_s`` of waiting) passes a budget."""
        return delay_s + measured_s / self.compute_scale > budget_s


class SnapshotStore:
    """The accepted adapter snapshot, swapped whole, and the ones before it (for rollback).

    :attr:`active` is one reference: a reader gets either the old or the new snapshot,
    never a mix. :meth:`commit` and :meth:`rollback` take a lock against each other.
    """

    def __init__(self, initial: Snapshot) -> None:
        """Start from ``initial`` (the checkpoint's adapters)."""
        self._lock = threading.Lock()
        self.initial = initial
        self.active = initial
        self._history: list[Snapshot] = []

    def commit(self, snapshot: Snapshot) -> None:
        """Make ``snapshot`` the accepted one; the old one becomes the rollback target."""
        with self._lock:
            self._history.append(self.active)
            self.active = snapshot

    def rollback(self) -> Snapshot:
        """Back to the snapshot before the accepted one (the initial one stays); returns it."""
        with self._lock:
            if self._history:
                self.active = self._history.pop()
            return self.active

    def reset(self) -> None:
        """A new trip: the initial snapshot, no history."""
        with self._lock:
            self.active, self._history = self.initial, []


class StabilityMonitor:
    """Eq. 14's actions on a stability signal: freeze, roll back, disable.

    :meth:`update` takes S_t at time t. A value above the threshold while adaptation is not
    frozen is an exceedance: it freezes adaptation for ``freeze_s``; an exceedance within
    ``rollback_window_s`` of the previous one also rolls back (and starts the count anew);
    the ``max_rollbacks``-th rollback of the trip disables online updates.
    """

    def __init__(
        self, threshold: float, freeze_s: float = 5.0, rollback_window_s: float = 30.0,
        max_rollbacks: int = 3,
    ) -> None:  # fmt: skip
        """A monitor with no history."""
        self.threshold, self.freeze_s = float(threshold), float(freeze_s)
        self.rollback_window_s, self.max_rollbacks = float(rollback_window_s), int(max_rollbacks)
        self.reset()

    def reset(self) -> None:
        """A new trip."""
        self.frozen_until = -math.inf
        self.rollbacks = 0
        self.exceedances = 0
        self.disabled = False
        self._last: float | None = None

    def frozen(self, t_s: float) -> bool:
        """Whether adaptation is frozen at time ``t_s``."""
        return t_s < self.frozen_until

    def update(self, t_s: float, value: float) -> str:
        """Take S_t; returns ``""``, ``freeze``, ``rollback`` or ``disable`` (a rollback too)."""
        if self.disabled or not value > self.threshold or self.frozen(t_s):
            return ""
        self.exceedances += 1
        self.frozen_until = t_s + self.freeze_s
        if self._last is not None and t_s - self._last <= self.rollback_window_s:
            self._last = None
            self.rollbacks += 1
            if self.rollbacks >= self.max_rollbacks:
                self.disabled = True
                return "disable"
            return "rollback"
        self._last = t_s
        return "freeze"


class Decision(NamedTuple):
    """The outcome of one adaptation candidate (what the decision log records)."""

    started_s: float
    """Trip time the candidate started [s]."""
    verdict: str
    """``committed``, ``rejected``, ``overrun`` or ``late``."""
    reason: str
    steps: int
    elapsed_ms: float
    """The candidate's measured time (its budget's clock) [ms]."""
    learning_rate: float
    kl: float
    """Mean KL of the candidate to the accepted policy on its batch."""
    shadow: ShadowResult | None
    version: int
    """The accepted snapshot's version after the decision."""
    divergence: float
    """Mean KL of the policy acted on after the decision to the checkpoint's (D_KL)."""

    def as_dict(self) -> dict:
        """Plain data for the results and the step log."""
        out = {
            "t_s": round(self.started_s, 3), "verdict": self.verdict, "reason": self.reason,
            "steps": self.steps, "elapsed_ms": round(self.elapsed_ms, 3),
            "learning_rate": self.learning_rate, "kl": self.kl, "version": self.version,
            "divergence": self.divergence,
        }  # fmt: skip
        if self.shadow is not None:
            out["return_gain"] = self.shadow.return_gain
            out["cost_gain"] = dict(self.shadow.cost_gain)
            out["sets"] = list(self.shadow.sets)
        return out


class _Job(NamedTuple):
    future: Future
    started_s: float
    due_cycle: int
    wall_start: float


class _Trip:
    """The decisions of one trip: normalised observations, contexts, u, firing flags."""

    def __init__(self, capacity: int, obs_dim: int, context_dim: int) -> None:
        self.capacity = capacity
        self.obs = torch.zeros(capacity, obs_dim)
        self.context = torch.zeros(capacity, context_dim)
        self.u = torch.zeros(capacity)
        self.after_fire = torch.zeros(capacity, dtype=torch.bool)
        self.count = 0

    def add(self, obs: torch.Tensor, context: torch.Tensor, u: torch.Tensor, fired: bool):
        i = self.count % self.capacity
        self.obs[i], self.context[i], self.u[i] = obs, context, u
        self.after_fire[i] = fired
        self.count += 1


@register("arcrl")
class ARCRLController(Controller):
    """ARCRL's runtime controller: context, gated experts, shield, online adaptation.

    :attr:`counts` has the episode's steps by shield status and cause (as
    :class:`~arcrl_sumo.control.shielded.ShieldedController`'s; with the shield off, only
    the ``late_policy`` replacements).

    Attributes:
        interface: The checkpoint's action interface.
        last_inference_s: Wall time of the last cycle's policy (context, experts, the
            interface's base driver) [s].
        decisions: The episode's adaptation decisions (:class:`Decision`), in order.
    """

    def __init__(
        self,
        checkpoint: str | Path | None = None,
        shield: bool | str = False,
        adapt: bool | str | None = None,
        config: RuntimeConfig | None = None,
        agent: ARCRL | None = None,
        interface=None,
    ) -> None:
        """Load ``checkpoint`` (an arcrl run's), or take ``agent`` and ``interface`` directly.

        Args:
            checkpoint: The training checkpoint.
            shield: Pass every action through the safety shield (``on``/``off`` or a bool).
            adapt: Online adaptation (``on``/``off``, a bool; None: the config's).
            config: Runtime settings (defaults when None).
            agent: An ARCRL agent instead of a checkpoint (with ``interface``).
            interface: The agent's action interface.

        Raises:
            ValueError: No checkpoint, or one that is not an ARCRL checkpoint.
        """
        config = config or RuntimeConfig()
        if adapt is not None:
            config = replace(config, adapt=_on(adapt, "adapt"))
        self.config = config
        if agent is None:
            if checkpoint is None:
                raise ValueError("the arcrl controller needs a checkpoint (--checkpoint PATH)")
            agent, interface = load_policy(checkpoint)
            if not isinstance(agent, ARCRL):
                raise ValueError(
                    f"{checkpoint}: a {agent.kind} checkpoint; --controller arcrl runs arcrl "
                    "and latent checkpoints (--controller policy runs any)"
                )
        elif interface is None:
            raise ValueError("ARCRLController: an agent needs its action interface")
        elif config.precision != "fp32" or config.detector_threshold is not None:
            agent = copy.deepcopy(agent)  # the caller's agent keeps its weights and config
        self.memory_bytes = _quantise(agent, config.precision)
        """(bytes of the experts' and estimator's weights in float32, in ``precision``)."""
        self.checkpoint = None if checkpoint is None else str(checkpoint)
        self.interface = interface
        self.demonstrations = getattr(agent.config, "init", "") == "bc"
        if config.detector_threshold is not None:
            agent.config = replace(agent.config, detector_threshold=config.detector_threshold)
        self.policy = ContextActorPolicy(agent, deterministic=True)
        self._composed = ComposedController(self.policy, interface)
        from arcrl_sumo.control.shielded import ShieldedController

        self.shield_on = _on(shield, "shield")
        self.shielded = ShieldedController(self._composed)
        self.adapter = Adapter(agent, config.adaptation) if config.adapt else None
        self.store = SnapshotStore(take_snapshot(self.policy.actor, 0))
        self.monitor = StabilityMonitor(
            config.stability_threshold, config.freeze_s, config.rollback_window_s,
            config.max_rollbacks,
        )  # fmt: skip
        self._trip = _Trip(config.trip_capacity, agent.obs_dim, agent.config.context_dim)
        self._executor: ThreadPoolExecutor | None = None
        self._clock = time.thread_time if config.budget_mode == "cpu" else time.perf_counter
        self._episode_seed = 0
        self.last_inference_s = 0.0
        self._reset_trip()

    @property
    def counts(self) -> dict[str, int]:
        """The episode's steps by shield status and cause (see the class docstring)."""
        return self.shielded.counts

    # -- the trip ---------------------------------------------------------------------------

    def _reset_trip(self) -> None:
        self._cancel_job()
        self.store.reset()
        self._loaded = self.store.active.version
        load_snapshot(self.policy.actor, self.store.active)
        self.monitor.reset()
        self._trip.count = 0
        self._cycle = 0
        self._open_until = -math.inf
        self._jobs_started = 0
        self._job: _Job | None = None
        self._divergence = 0.0
        self._stability = 0.0
        horizon = max(1, round(self.config.stability_horizon_s / CONTROL_PERIOD_S))
        self._interventions: deque[int] = deque(maxlen=horizon)
        self._residuals: deque[float] = deque(maxlen=horizon)
        self.decisions: list[Decision] = []
        self._event = ""
        self._latencies: list[float] = []
        self._stats = dict.fromkeys(
            ("triggers", "freezes", "rollbacks", "disabled", "waits", "overruns_recorded"), 0
        )
        self._late = {"inference_overruns": 0, "late_policy": 0}
        self._wait_s = 0.0
        self._jitter = np.random.default_rng(self._episode_seed)

    def reset(self, episode) -> None:
        """A new trip: the checkpoint's adapters, no history, the shield reset."""
        self._episode_seed = int(getattr(episode, "seed", 0) or 0)
        self._reset_trip()
        self.shielded.reset(episode)

    def close(self) -> None:
        """Stop the adaptation thread (a running candidate is abandoned)."""
        self._cancel_job()
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None

    def __del__(self) -> None:
        executor = getattr(self, "_executor", None)
        if executor is not None:
            executor.shutdown(wait=False, cancel_futures=True)

    def _cancel_job(self) -> None:
        job = getattr(self, "_job", None)
        if job is not None:
            job.future.cancel()
            # a running candidate finishes on its thread; its result (or error) is dropped
            with contextlib.suppress(Exception):
                job.future.result()
            self._job = None

    # -- one cycle --------------------------------------------------------------------------

    @property
    def time_s(self) -> float:
        """Trip time of the current cycle [s]."""
        return self._cycle * CONTROL_PERIOD_S

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """This cycle's action: the experts' (through the interface), then the shield."""
        start = time.perf_counter()
        delay = 0.0
        if self.config.jitter_ms > 0:  # the scheduler starts this cycle late
            delay = float(self._jitter.uniform(0.0, self.config.jitter_ms * 1e-3))
            time.sleep(delay)
        self._event = ""
        if self._job is not None and self._cycle >= self._job.due_cycle:
            self._pick_up()
        active = self.store.active  # one read: the whole accepted snapshot
        if active.version != self._loaded:
            load_snapshot(self.policy.actor, active)
            self._loaded = active.version
        inference_start, clock_start = time.perf_counter(), self._clock()
        with torch.inference_mode():  # no autograd bookkeeping on the control path
            proposal = self._composed.act(observation, context)
        self.last_inference_s = time.perf_counter() - inference_start
        inference_s = self._clock() - clock_start  # the budget mode's clock
        late = self._composed.decision and self.config.over(
            inference_s, self.config.inference_ms * 1e-3, delay
        )
        shielded = self.shielded
        if late:
            self._late["inference_overruns"] += 1
        if late and self.config.budget_mode != "record" and context is not None:
            self._late["late_policy"] += 1
            action = shielded.replace(context, "late_policy")
        elif self.shield_on and context is not None:
            action = shielded.filter(proposal, context)
        else:
            action = proposal
        report = shielded.report if self.shield_on or late else None
        self._interventions.append(int(report is not None and report.status != "accepted"))
        self._residuals.append(float(observation[_AY] - observation[_VX] * observation[_YAW_RATE]))
        if self._composed.decision and self.policy.last_input is not None:
            obs, mean, u = self.policy.last_input
            self._trip.add(obs, mean, u, self.time_s < self._open_until)
            tracker = self.policy.tracker
            if self._trip.count == self.policy.config.context_window:
                # the window is full: the detector's reference starts here, not from the
                # padded windows of the first 2.5 s (their posterior moves as the padding
                # fades out, which is no shift)
                tracker.detector.reset()
            elif self._trip.count > self.policy.config.context_window and tracker.state.fired:
                self.trigger()
        if self._cycle % self.config.period_cycles == 0:
            self._tick()
        self._cycle += 1
        self._latencies.append(time.perf_counter() - start - self._last_wait())
        return action

    def trigger(self) -> None:
        """Open adaptation for ``adapt_for_s`` from now, as a change-detector firing does."""
        self._open_until = self.time_s + self.config.adapt_for_s
        self._stats["triggers"] += 1

    def _last_wait(self) -> float:
        wait, self._wait_s = self._wait_s, 0.0
        return wait

    # -- adaptation -------------------------------------------------------------------------

    def _tick(self) -> None:
        """2 Hz: the stability monitor, then perhaps a new candidate."""
        t = self.time_s
        self._stability = self._stability_signal()
        if self.adapter is None:
            return
        action = self.monitor.update(t, self._stability)
        if action:
            self._event = action
            if action == "freeze":
                self._stats["freezes"] += 1
            else:
                self._cancel_job()
                self.store.rollback()
                self._stats["rollbacks"] += 1
                self._stats["disabled"] = int(self.monitor.disabled)
                self._divergence = self._measure_divergence()
        if (
            self._job is None
            and t < self._open_until
            and not self.monitor.disabled
            and not self.monitor.frozen(t)
        ):
            self._start_job()

    def _stability_signal(self) -> float:
        """Eq. 14: S_t = w1 D_KL + w2 rho_shield + w3 e over the last horizon."""
        w1, w2, w3 = self.config.stability_weights
        rho = sum(self._interventions) / max(1, len(self._interventions))
        residual = math.sqrt(sum(r * r for r in self._residuals) / max(1, len(self._residuals)))
        return w1 * self._divergence + w2 * rho + w3 * residual

    def _measure_divergence(self) -> float:
        if self.store.active.version == 0:
            return 0.0
        data = self._held_out()
        if data is None:
            return self._divergence
        return self.adapter.divergence(self.store.active, self.store.initial, data)

    def _window(self) -> tuple[int, int]:
        decisions = round(self.config.window_s * self.interface.policy_hz)
        stop = self._trip.count
        return max(0, stop - decisions), stop

    def _held_out(self) -> AdaptationData | None:
        held, _ = self._split(*self._window())
        return self._data(held) if len(held) else None

    def _split(self, start: int, stop: int) -> tuple[torch.Tensor, torch.Tensor]:
        """Decisions [start, stop) held out for the shadow test, and those to learn from."""
        counts = torch.arange(start, stop)
        held = counts % self.config.holdout_every == 0
        return counts[held], counts[~held]

    def _data(self, counts: torch.Tensor) -> AdaptationData:
        rows = counts % self._trip.capacity
        trip = self._trip
        return AdaptationData(trip.obs[rows].clone(), trip.context[rows].clone(),
                              trip.u[rows].clone())  # fmt: skip

    def _start_job(self) -> None:
        """Post a candidate on the adaptation thread; the control thread copies nothing.

        The thread reads the trip's rows of the window and of the matched replay in place:
        the control thread writes only rows after them until the buffer wraps, which is at
        least 4 periods away from the oldest row read.
        """
        start, stop = self._window()
        if stop - start < self.config.holdout_every + 1:
            return
        oldest = max(0, stop - self._trip.capacity + 4 * self.config.period_cycles)
        current = self.policy.last_input[1].clone()
        u_now = float(self.policy.last_input[2])
        seed = (self._episode_seed * 1_000_003 + self._jobs_started) % (2**63 - 1)
        self._jobs_started += 1
        if self._executor is None:
            # the interpreter hands the lock between threads every 0.5 ms, not 5 ms: the
            # control thread then waits at most that long for the adaptation thread's
            # Python code between two of its torch operations (process-wide setting)
            sys.setswitchinterval(min(sys.getswitchinterval(), SWITCH_INTERVAL_S))
            self._executor = ThreadPoolExecutor(
                1, thread_name_prefix="arcrl-adapt", initializer=_adaptation_thread
            )
        future = self._executor.submit(
            self._candidate, self.store.active, (oldest, start, stop), current, u_now, seed
        )
        self._job = _Job(future, self.time_s, self._cycle + self.config.period_cycles,
                         time.perf_counter())  # fmt: skip

    def _batch(self, rows: tuple[int, int, int], current: torch.Tensor):
        """The adaptation thread's data: training, matched and held-out decisions, D_t."""
        oldest, start, stop = rows
        held, train = self._split(start, stop)
        matched = None
        earlier = torch.arange(oldest, start)
        if len(earlier) and self.config.adaptation.matched:
            contexts = self._trip.context[earlier % self._trip.capacity]
            nearest = torch.argsort((contexts - current).square().sum(dim=-1))
            matched = self._data(earlier[nearest[: self.config.adaptation.matched]])
        shift = float(self._trip.after_fire[train % self._trip.capacity].float().mean())
        return self._data(train), matched, self._data(held), shift

    def _candidate(self, accepted, rows, current, u_now, seed) -> tuple:
        """The adaptation thread's work: a candidate, its shadow test, the divergences."""
        adapter, cfg = self.adapter, self.config
        started = self._clock()  # the candidate's budget covers assembling its batch
        recent, matched, held_out, shift = self._batch(rows, current)
        generator = torch.Generator().manual_seed(seed)
        adapter.generator.manual_seed(seed + 1)
        batches = []
        for _ in range(cfg.adaptation.max_steps):
            pick = torch.randint(0, len(recent), (cfg.adaptation.batch_size,),
                                 generator=generator)  # fmt: skip
            batch = recent.take(pick)
            batches.append(batch if matched is None else AdaptationData.cat(batch, matched))
        budget = self._budget_s() - (self._clock() - started)
        candidate = adapter.candidate(accepted, batches, u_now, shift, budget, clock=self._clock)
        if candidate.snapshot is None:
            return candidate, None, math.nan, self._clock() - started
        shadow = adapter.shadow(accepted, candidate.snapshot, held_out, current)
        elapsed = self._clock() - started
        chosen = candidate.snapshot if shadow.committed else accepted
        divergence = 0.0
        if chosen.version:
            divergence = adapter.divergence(chosen, self.store.initial, held_out)
        return candidate, shadow, divergence, elapsed

    def _budget_s(self) -> float:
        """The candidate's budget in measured time (its compute scaled by compute_scale)."""
        if self.config.budget_mode == "record":
            return math.inf
        return self.config.candidate_budget_s * self.config.compute_scale

    def _pick_up(self) -> None:
        """The candidate's period is over: adopt, reject or discard it."""
        job, cfg = self._job, self.config
        if not job.future.done():
            if cfg.budget_mode == "record":  # simulated time stands still for it
                wait_start = time.perf_counter()
                job.future.result()
                self._wait_s += time.perf_counter() - wait_start
                self._stats["waits"] += 1
            elif time.perf_counter() - job.wall_start > cfg.rate_hz**-1:
                job.future.cancel()
                self._record(job, "late", "not finished within its adaptation period", None)
                self._job = None
                return
            else:
                return  # a faster-than-real-time simulation: look again next cycle
        self._job = None
        candidate, shadow, divergence, elapsed = job.future.result()
        budget = cfg.candidate_budget_s
        over = cfg.over(elapsed, budget)
        if candidate.snapshot is None or (cfg.budget_mode != "record" and over):
            reason = f"over its {budget * 1e3:.0f} ms budget ({elapsed * 1e3:.1f} ms)"
            self._record(job, "overrun", reason, None, candidate, elapsed)
            return
        if over:
            self._stats["overruns_recorded"] += 1
        if shadow.committed:
            self.store.commit(candidate.snapshot)
        self._divergence = divergence if shadow.committed else self._divergence
        verdict = "committed" if shadow.committed else "rejected"
        self._record(job, verdict, shadow.reason, shadow, candidate, elapsed)

    def _record(self, job, verdict, reason, shadow, candidate=None, elapsed=math.nan) -> None:
        decision = Decision(
            job.started_s, verdict, reason,
            0 if candidate is None else candidate.steps, elapsed * 1e3,
            math.nan if candidate is None else candidate.learning_rate,
            math.nan if candidate is None else candidate.kl,
            shadow, self.store.active.version, self._divergence,
        )  # fmt: skip
        self.decisions.append(decision)
        self._event = verdict

    # -- reporting --------------------------------------------------------------------------

    def diagnostics(self) -> dict:
        """The policy's and the shield's diagnostics, plus the adaptation's (``adapt_*``)."""
        out = self.shielded.diagnostics() if self.shield_on else self._composed.diagnostics()
        out.update(
            adapt_version=self.store.active.version,
            adapt_open=float(self.time_s < self._open_until),
            adapt_frozen=float(self.monitor.frozen(self.time_s)),
            adapt_disabled=float(self.monitor.disabled),
            adapt_running=float(self._job is not None),
            adapt_stability=self._stability,
            adapt_divergence=self._divergence,
        )
        if self._event:
            out["adapt_event"] = self._event
            if self.decisions and self._event == self.decisions[-1].verdict:
                out["adapt_reason"] = self.decisions[-1].reason
        if self._latencies:
            out["adapt_cycle_ms"] = self._latencies[-1] * 1e3
        return out

    def summary(self) -> dict[str, float]:
        """The policy's summary plus the adaptation's counts and the budget overruns.

        (The cycle times themselves are :meth:`latencies_ms`: a results row holds what the
        seed decides, and the counts of measured overruns.)
        """
        out = dict(self._composed.summary())
        verdicts = [d.verdict for d in self.decisions]
        out.update(
            {f"adapt_{v}": verdicts.count(v) for v in ("committed", "rejected", "overrun", "late")}
        )
        out["adapt_candidates"] = len(verdicts)
        out.update({f"adapt_{k}": v for k, v in self._stats.items()})
        out.update(self._late)
        return out

    def latencies_ms(self) -> np.ndarray:
        """Every cycle's measured time this trip, without waits for a candidate [ms]."""
        return np.asarray(self._latencies) * 1e3


def _quantise(agent: ARCRL, precision: str) -> tuple[int, int]:
    before, after = quantise_(agent.actor, precision)
    context_before, context_after = quantise_(agent.context, precision)
    return before + context_before, after + context_after


def _adaptation_thread() -> None:
    """The adaptation thread's setup: one intra-op thread.

    OpenMP's thread count is per thread: a new thread would otherwise run its ops on every
    core, beside the control thread.
    """
    torch.set_num_threads(1)


def _on(value: bool | str, name: str) -> bool:
    if isinstance(value, bool):
        return value
    if value in ("on", "off"):
        return value == "on"
    raise ValueError(f"--{name}: on or off, not {value!r}")
