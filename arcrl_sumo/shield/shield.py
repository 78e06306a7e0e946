"""The safety shield: the final word over every action.

Each cycle :meth:`Shield.filter` takes the proposed action a_t and a :class:`ShieldInput`:

1. updates the per-track uncertainty multipliers (:class:`~.tubes.MarginAdapter`);
2. predicts the ego's backup footprint for a_t and two finite-difference neighbours, builds
   the tubes of the tracks that can interact, and evaluates the collision, lane and signal
   barriers (:mod:`~.barriers`);
3. **accepted**: a_t within the actuator box satisfies every barrier condition and no
   correction is being released: a_t is returned unchanged;
4. **projected**: otherwise the QP (:mod:`~.qp`) projects a_t onto the linearised barrier
   conditions within the actuator box and the rate limits;
5. **replaced**: a non-finite proposal, a solver failure, a non-finite solution, a slack
   above ``slack_threshold_m`` (infeasible) or a QP cycle over ``budget_s`` hands over to
   the deterministic emergency controller: friction-limited braking with lane keeping.

Rate limits (projected actions only; accepted ones are returned as proposed):

- the correction c = a* - a_t may change by at most ``correction_rate_*`` per cycle, so
  a correction builds up and is released gradually (a released correction keeps the
  status ``projected`` until it reaches zero);
- the projected command may change by at most ``command_rate_*`` per cycle from the last
  final command.

Both are boxes on a inside the QP, intersected with the actuator box in order of priority
(actuator limits always; then the command rate; then the correction rate), and a box whose
intersection would be empty is dropped, so the QP is never made infeasible by smoothness
and the output never leaves the actuator limits. The emergency command is not rate
limited (the brake hydraulics' own lag applies).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np

from arcrl_sumo.shield.barriers import (
    LaneBarrier,
    Linearised,
    candidates_for,
    interacting,
    linearise_rows,
    signal_constrained,
    signal_values,
    violation_of,
)
from arcrl_sumo.shield.config import ShieldConfig, friction_decel
from arcrl_sumo.shield.inputs import LaneGeometry, ShieldInput
from arcrl_sumo.shield.qp import PAD_RHS, ClarabelProjection, CvxpyProjection, QPResult, padded
from arcrl_sumo.shield.tubes import (
    EgoPredictor,
    MarginAdapter,
    TrackArrays,
    TubeSet,
)
from arcrl_sumo.vehicle import VehicleParams

ACCEPTED = "accepted"
PROJECTED = "projected"
REPLACED = "replaced"
STATUSES = (ACCEPTED, PROJECTED, REPLACED)

CAUSES = ("collision", "lane_boundary", "signal", "actuator")
"""Causes of an intervention, in report order."""

VIOLATION_TOLERANCE_M = 1e-9
"""A barrier condition counts as violated above this [m]."""

CORRECTION_ZERO = 1e-6
"""A correction smaller than this (either component) counts as none (solver round-off)."""

BINDING_TOLERANCE = 1e-5
"""A QP row or bound within this of equality at the solution is active."""


@dataclass(frozen=True)
class ActiveConstraint:
    """A constraint that shaped this cycle's action.

    Attributes:
        name: ``collision:<track id>``, ``lane_left``, ``lane_right``, ``signal`` or
            ``actuator:<limit>``.
        cause: One of :data:`CAUSES`.
        barrier_m: h(s) of a barrier [m] (NaN for actuator limits).
        violation_m: (1 - alpha_h) h(s) - h(f(s, a_t)) at the proposal [m] (> 0: violated).
    """

    name: str
    cause: str
    barrier_m: float
    violation_m: float


@dataclass(frozen=True)
class ShieldReport:
    """What the shield did in one cycle.

    Attributes:
        status: ``accepted``, ``projected`` or ``replaced``.
        proposed: The proposed action (steering rate [rad/s], acceleration [m/s^2]).
        action: The final action.
        active: Constraints violated by the proposal or binding at the solution.
        causes: The distinct causes of ``active``, in :data:`CAUSES` order.
        slack_max_m: Largest barrier slack of the QP [m] (0 when no QP ran).
        slack_sum_m: Sum of the slacks [m].
        solve_time_s: Wall time of the QP solve [s] (0 when no QP ran).
        total_time_s: Wall time of the whole cycle: tubes, barriers, QP [s].
        reason: Why the emergency controller took over ("" otherwise): non_finite_proposal,
            solver_failure, non_finite_solution, infeasible or over_budget.
        rate_limited: A rate-limit box bound the projected action.
        tracks: Tracks given to the shield.
        tracks_constrained: Tracks left after the interaction prefilter.
        min_collision_m: Smallest collision barrier h(s) [m] (inf if none).
        min_lane_m: Smallest lane barrier h(s) [m] (inf if none).
        signal_m: Signal barrier h(s) [m] (inf if unconstrained).
        backend: ``fast`` (direct Clarabel) or ``cvxpy``.
    """

    status: str
    proposed: tuple[float, float]
    action: tuple[float, float]
    active: tuple[ActiveConstraint, ...] = ()
    causes: tuple[str, ...] = ()
    slack_max_m: float = 0.0
    slack_sum_m: float = 0.0
    solve_time_s: float = 0.0
    total_time_s: float = 0.0
    reason: str = ""
    rate_limited: bool = False
    tracks: int = 0
    tracks_constrained: int = 0
    min_collision_m: float = math.inf
    min_lane_m: float = math.inf
    signal_m: float = math.inf
    backend: str = "fast"
    extra: dict = field(default_factory=dict, compare=False, repr=False)

    def as_dict(self) -> dict[str, object]:
        """Flat, log-ready form (one value per key; infinities as None)."""
        row: dict[str, object] = {
            "shield_status": self.status,
            "shield_causes": ",".join(self.causes),
            "shield_active": ",".join(c.name for c in self.active),
            "shield_reason": self.reason,
            "shield_slack_max_m": self.slack_max_m,
            "shield_slack_sum_m": self.slack_sum_m,
            "shield_solve_ms": 1e3 * self.solve_time_s,
            "shield_total_ms": 1e3 * self.total_time_s,
            "shield_rate_limited": float(self.rate_limited),
            "shield_tracks": float(self.tracks),
            "shield_tracks_constrained": float(self.tracks_constrained),
            "shield_min_collision_m": self.min_collision_m,
            "shield_min_lane_m": self.min_lane_m,
            "shield_signal_m": self.signal_m,
            "shield_steer_rate_correction": self.action[0] - self.proposed[0],
            "shield_accel_correction": self.action[1] - self.proposed[1],
        }
        for cause in CAUSES:
            row[f"shield_cause_{cause}"] = float(cause in self.causes)
        return {
            k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in row.items()
        }


@dataclass(frozen=True)
class _Box:
    """The actuator box and the name of each of its limits."""

    lower: np.ndarray
    upper: np.ndarray
    names_lower: tuple[str, str]
    names_upper: tuple[str, str]

    def holds(self, action: np.ndarray) -> bool:
        """Whether ``action`` lies within the box."""
        (rate, accel), lower, upper = action.tolist(), self.lower, self.upper
        return bool(lower[0] <= rate <= upper[0] and lower[1] <= accel <= upper[1])


class Shield:
    """Tubes, barriers, QP projection and emergency controller (see the module notes).

    Example:
        >>> shield = Shield()
        >>> action, report = shield.filter(proposal, ShieldInput.from_info(info))
    """

    def __init__(
        self,
        params: VehicleParams | None = None,
        config: ShieldConfig | None = None,
        backend: str = "fast",
    ) -> None:
        """Create the shield and build its QP once.

        Args:
            params: Ego vehicle parameters (limits, geometry, delay).
            config: Shield constants (default: the documented set).
            backend: ``fast`` (persistent direct Clarabel) or ``cvxpy``.
        """
        if backend not in ("fast", "cvxpy"):
            raise ValueError(f"backend must be 'fast' or 'cvxpy', got {backend!r}")
        self.params = params or VehicleParams()
        self.config = config or ShieldConfig()
        self.backend = backend
        cfg = self.config
        weights = (cfg.weight_steer_rate, cfg.weight_accel)
        solver_cls = ClarabelProjection if backend == "fast" else CvxpyProjection
        self.solver = solver_cls(cfg.rows, weights, cfg.slack_penalty)
        self.understeer = self.params.understeer_gradient()
        # Warm up (cvxpy canonicalises on the first solve) so no cycle pays for it.
        g, r = padded(np.zeros((0, 2)), np.zeros(0), cfg.rows)
        self.solver.solve(np.zeros(2), g, r, -np.ones(2), np.ones(2))
        self.margins = MarginAdapter(cfg)
        self.reset()

    def reset(self) -> None:
        """Forget the previous command, the correction and every track's margin."""
        self._previous: np.ndarray | None = None
        self._correction = np.zeros(2)
        self.margins.reset()
        self.last_report: ShieldReport | None = None

    # -- the cycle ---------------------------------------------------------------------

    def filter(self, proposal, shield_input: ShieldInput) -> tuple[np.ndarray, ShieldReport]:
        """The final action for ``proposal`` and the report of this cycle.

        Args:
            proposal: Proposed (steering rate [rad/s], acceleration [m/s^2]).
            shield_input: What the shield sees this cycle.

        Returns:
            The final action (float64, within the actuator limits) and the report.
        """
        start = time.perf_counter()
        cpu_start = time.thread_time()
        cfg, inp = self.config, shield_input
        a_t = np.asarray(proposal, dtype=float).reshape(-1)
        if a_t.shape != (2,):
            raise ValueError(f"proposal must have two entries, got shape {a_t.shape}")
        box = self._actuator_box(inp)
        arrays = TrackArrays.from_tracks(inp.tracks)
        multiplier = self.margins.update(arrays, inp.time_s)
        if not (math.isfinite(a_t[0]) and math.isfinite(a_t[1])):
            summary = {"tracks": len(arrays)}
            return self._emergency(a_t, inp, start, "non_finite_proposal", [], None, summary)

        # Barriers on the backup footprint of the proposal and its neighbours (the batch of
        # the linearisation).
        a0 = np.minimum(np.maximum(a_t, box.lower), box.upper)
        cycle = _Cycle(self, inp, arrays, multiplier)
        releasing = bool(np.any(self._correction != 0.0))
        if releasing:
            # While releasing, last cycle's correction is the better guess of the solution:
            # linearise there, and check the proposal itself in the same batch.
            guess = np.minimum(np.maximum(a_t + self._correction, box.lower), box.upper)
            rows, (h_proposal,) = cycle.linearise(guess, also=a0[None, :])
            violation = violation_of(cycle.h_now, h_proposal, cfg.alpha_h)
        else:
            rows, _ = cycle.linearise(a0)
            violation = rows.violation
        summary = cycle.summary()
        violated = violation > VIOLATION_TOLERANCE_M
        in_box = box.holds(a_t)
        if not violated.any() and in_box and not releasing:
            return self._finish(ACCEPTED, a_t, a_t.copy(), (), start, summary=summary)

        # Projection. Rate limits yield to safety: without them if they cost slack.
        lower, upper = self._rate_box(a_t, box)
        qp = cycle.qp_rows(rows)
        result = self.solver.solve(a_t, qp.gradient, qp.rhs, lower, upper)
        if result.ok and float(result.slack.max()) > cfg.slack_threshold_m:
            lower, upper = box.lower, box.upper
            result = self.solver.solve(a_t, qp.gradient, qp.rhs, lower, upper)
        solve_time = result.solve_time_s
        # SQP steps: check the barrier conditions at the solution (the linearisation there
        # gives them), re-solve with that linearisation while they are violated.
        for _ in range(cfg.sqp_iterations):
            if not (result.ok and _finite(result.action)):
                break
            point = np.minimum(np.maximum(result.action, box.lower), box.upper)
            at_solution, _ = cycle.linearise(point)
            slack = np.zeros(cycle.count)
            slack[qp.keys] = result.slack[qp.slots]
            if float(np.max(at_solution.violation - slack, initial=0.0)) <= cfg.sqp_tolerance_m:
                break
            qp = cycle.qp_rows(at_solution)
            refined = self.solver.solve(a_t, qp.gradient, qp.rhs, lower, upper)
            solve_time += refined.solve_time_s
            if not refined.ok:
                break
            result = refined
        result = result._replace(solve_time_s=solve_time)
        elapsed = (
            time.thread_time() - cpu_start
            if cfg.budget_on_cpu_time
            else time.perf_counter() - start
        )
        reason = ""
        if not result.ok:
            reason = "solver_failure"
        elif not _finite(result.action):
            reason = "non_finite_solution"
        elif float(result.slack.max()) > cfg.slack_threshold_m:
            reason = "infeasible"
        elif elapsed > cfg.budget_s:
            reason = "over_budget"
        if reason:
            violated_names = self._named(np.flatnonzero(violated), cycle, violation)
            return self._emergency(a_t, inp, start, reason, violated_names, result, summary)

        action = np.minimum(np.maximum(result.action, box.lower), box.upper)
        residual = qp.gradient @ action + result.slack - qp.rhs
        binding_rows = (np.abs(residual[qp.slots]) <= BINDING_TOLERANCE) | (
            result.slack[qp.slots] > BINDING_TOLERANCE
        )
        binding = set(qp.keys[binding_rows].tolist()) | set(np.flatnonzero(violated).tolist())
        active = self._named(sorted(binding), cycle, violation)
        active += self._actuator_active(a_t, action, box)
        at_lower = (np.abs(action - lower) <= BINDING_TOLERANCE) & (lower > box.lower + 1e-12)
        at_upper = (np.abs(action - upper) <= BINDING_TOLERANCE) & (upper < box.upper - 1e-12)
        rate_limited = bool(np.any(at_lower | at_upper))
        if not violated.any() and in_box and np.all(np.abs(action - a_t) <= CORRECTION_ZERO):
            return self._finish(ACCEPTED, a_t, a_t.copy(), (), start, result, summary)
        return self._finish(
            PROJECTED, a_t, action, tuple(active), start, result, summary, "", rate_limited
        )

    # -- pieces ------------------------------------------------------------------------

    def _actuator_box(self, inp: ShieldInput) -> _Box:
        """Steering rate and angle limits, acceleration bounds, friction-limited braking."""
        p, cfg = self.params, self.config
        steer = inp.ego.steer_rad
        dt = inp.dt_s
        rate_low = max(-p.max_steer_rate_rad_s, (-p.max_steer_rad - steer) / dt)
        rate_high = min(p.max_steer_rate_rad_s, (p.max_steer_rad - steer) / dt)
        if rate_low > rate_high:  # only if the wheel were beyond its limit
            rate_low = rate_high = 0.0
        friction = friction_decel(cfg.friction_decel_fraction, inp.friction, inp.grade_rad)
        accel_low = max(p.min_accel_mps2, -friction)
        lower = np.array([rate_low, min(accel_low, p.max_accel_mps2)])
        upper = np.array([rate_high, p.max_accel_mps2])
        names_lower = (
            "actuator:steer_rate"
            if rate_low == -p.max_steer_rate_rad_s
            else "actuator:steer_angle",
            "actuator:min_accel" if accel_low == p.min_accel_mps2 else "actuator:friction",
        )
        names_upper = (
            "actuator:steer_rate"
            if rate_high == p.max_steer_rate_rad_s
            else "actuator:steer_angle",
            "actuator:max_accel",
        )
        return _Box(lower, upper, names_lower, names_upper)

    def _rate_box(self, a_t: np.ndarray, box: _Box) -> tuple[np.ndarray, np.ndarray]:
        """Actuator box, then command-rate box, then correction-rate box (each if nonempty)."""
        cfg = self.config
        lower, upper = box.lower.tolist(), box.upper.tolist()
        if self._previous is not None:
            steps = (cfg.command_rate_steer, cfg.command_rate_accel)
            lower, upper = _intersect(lower, upper, self._previous.tolist(), steps)
        steps = (cfg.correction_rate_steer, cfg.correction_rate_accel)
        lower, upper = _intersect(lower, upper, (a_t + self._correction).tolist(), steps)
        return np.array(lower), np.array(upper)

    @staticmethod
    def _actuator_active(a_t: np.ndarray, action: np.ndarray, box: _Box) -> list[ActiveConstraint]:
        """Actuator limits the proposal violates, or that hold the action off it."""
        out = []
        for j in range(2):
            moved = action[j] != a_t[j]
            if a_t[j] < box.lower[j] or (moved and action[j] <= box.lower[j] + BINDING_TOLERANCE):
                out.append(ActiveConstraint(box.names_lower[j], "actuator", math.nan, math.nan))
            elif a_t[j] > box.upper[j] or (moved and action[j] >= box.upper[j] - BINDING_TOLERANCE):
                out.append(ActiveConstraint(box.names_upper[j], "actuator", math.nan, math.nan))
        return out

    @staticmethod
    def _named(indices, cycle: _Cycle, violation: np.ndarray) -> list[ActiveConstraint]:
        """The barriers at ``indices`` with h(s) and the proposal's ``violation``."""
        return [
            ActiveConstraint(
                cycle.names[k], cycle.causes[k], float(cycle.h_now[k]), float(violation[k])
            )
            for k in indices
        ]

    def emergency_action(self, inp: ShieldInput) -> np.ndarray:
        """Deterministic maximum safe braking with lane keeping (within the actuator box).

        Acceleration: ``emergency_decel_fraction`` of the friction limit mu g (ABS holds
        the wheels at the peak). Steering: a Stanley target towards the lane centre at the
        front bumper, delta* = atan(L kappa) - heading error - atan(k e / (v + 0.5)),
        approached at ``emergency_steer_gain``; without a lane the wheel is held.
        """
        p, cfg = self.params, self.config
        box = self._actuator_box(inp)
        accel = -friction_decel(cfg.emergency_decel_fraction, inp.friction, inp.grade_rad)
        rate = 0.0
        if inp.lane is not None:
            ego = inp.ego
            reach = p.cg_to_front_m + cfg.front_overhang_m
            fx = ego.x_m + reach * math.cos(ego.yaw_rad)
            fy = ego.y_m + reach * math.sin(ego.yaw_rad)
            lateral, heading_error, curvature = lane_frame(inp.lane, fx, fy, ego.yaw_rad)
            target = (
                math.atan(p.wheelbase_m * curvature)
                - heading_error
                - math.atan(cfg.emergency_lateral_gain * lateral / (max(ego.vx_mps, 0.0) + 0.5))
            )
            target = min(max(target, -p.max_steer_rad), p.max_steer_rad)
            rate = cfg.emergency_steer_gain * (target - ego.steer_rad)
        return np.clip(np.array([rate, accel]), box.lower, box.upper)

    def _emergency(
        self,
        a_t: np.ndarray,
        inp: ShieldInput,
        start: float,
        reason: str,
        active: list[ActiveConstraint],
        result: QPResult | None,
        summary: dict,
    ) -> tuple[np.ndarray, ShieldReport]:
        action = self.emergency_action(inp)
        return self._finish(REPLACED, a_t, action, tuple(active), start, result, summary, reason)

    def _finish(
        self,
        status: str,
        a_t: np.ndarray,
        action: np.ndarray,
        active: tuple[ActiveConstraint, ...],
        start: float,
        result: QPResult | None = None,
        summary: dict | None = None,
        reason: str = "",
        rate_limited: bool = False,
    ) -> tuple[np.ndarray, ShieldReport]:
        self._previous = action.copy()
        if status != ACCEPTED and _finite(a_t):
            correction = action - a_t
            correction[np.abs(correction) < CORRECTION_ZERO] = 0.0  # solver round-off
        else:
            correction = np.zeros(2)
        self._correction = correction
        slack = result.slack if result is not None and result.ok else np.zeros(0)
        present = {c.cause for c in active}
        report = ShieldReport(
            status=status,
            proposed=(float(a_t[0]), float(a_t[1])),
            action=(float(action[0]), float(action[1])),
            active=tuple(active),
            causes=tuple(c for c in CAUSES if c in present),
            slack_max_m=float(slack.max(initial=0.0)),
            slack_sum_m=float(slack.sum()),
            solve_time_s=result.solve_time_s if result is not None else 0.0,
            total_time_s=time.perf_counter() - start,
            reason=reason,
            rate_limited=rate_limited,
            backend=self.backend,
            **(summary or {}),
        )
        self.last_report = report
        return action, report


class _QPRows(NamedTuple):
    """The padded QP data of one linearisation.

    Attributes:
        gradient: G, shape (rows, 2).
        rhs: r, shape (rows,).
        keys: Barrier index of each kept row.
        slots: QP row of each kept barrier (same order as ``keys``).
    """

    gradient: np.ndarray
    rhs: np.ndarray
    keys: np.ndarray
    slots: np.ndarray


class _Cycle:
    """One cycle's barrier evaluation: the prefiltered tracks and the barrier columns.

    Everything that does not depend on the candidate command is prepared once: the ego
    prediction's shared part (:class:`~.tubes.EgoPredictor`), the tubes' per-track
    constants (:class:`~.tubes.TubeSet`), the lane segments (:class:`~.barriers.
    LaneBarrier`) and, with the first batch, the barriers now, h(s).
    """

    def __init__(
        self, shield: Shield, inp: ShieldInput, arrays: TrackArrays, multiplier: np.ndarray
    ) -> None:
        cfg, params = shield.config, shield.params
        self.config, self.params, self.inp = cfg, params, inp
        self.backup = friction_decel(cfg.ego_backup_decel_fraction, inp.friction, inp.grade_rad)
        self.limit = friction_decel(1.0, inp.friction, inp.grade_rad)
        self.agent_brake = friction_decel(cfg.agent_brake_fraction, inp.friction, 0.0)
        self.full_brake = max(params.min_accel_mps2, -self.limit)
        ego = inp.ego
        speed_bound = max(ego.vx_mps, 0.0) + params.max_accel_mps2 * (inp.dt_s + cfg.delay_s)
        self.index = interacting(
            arrays, ego, speed_bound, self.backup, multiplier, params, cfg, inp.dt_s
        )
        self.track_ids = [arrays.ids[k] for k in self.index.tolist()]
        self.lane = None
        if inp.lane is not None:  # the lane segments the footprint can reach
            lane = inp.lane
            reach = speed_bound * (inp.dt_s + cfg.delay_s + cfg.horizon_s)
            reach += speed_bound * speed_bound / (2.0 * self.backup) + cfg.ego_length_m + 5.0
            near = np.flatnonzero(np.hypot(lane.x - ego.x_m, lane.y - ego.y_m) <= reach)
            lo = max(int(near.min()) - 1, 0) if len(near) else 0
            hi = min(int(near.max()) + 1, len(lane.x) - 1) if len(near) else len(lane.x) - 1
            if hi <= lo:
                lo, hi = 0, len(lane.x) - 1
            self.lane = LaneGeometry(
                lane.x[lo : hi + 1], lane.y[lo : hi + 1], lane.half_width_m[lo:hi]
            )
        self.n_tracks = len(arrays)
        self.predictor = EgoPredictor(
            ego, params, cfg, inp.dt_s, self.backup, understeer=shield.understeer
        )
        self.tubes = TubeSet(
            arrays, multiplier, params, cfg, self.agent_brake, origin=(ego.x_m, ego.y_m)
        ).subset(self.index)
        self.lane_barrier = LaneBarrier(self.lane, params, cfg) if self.lane is not None else None
        self.has_signal = False  # decided with h(s), in the first batch
        self.count = len(self.track_ids) + (2 if self.lane is not None else 0)
        self.h_now: np.ndarray | None = None

    @cached_property
    def names(self) -> list[str]:
        """Barrier names, in column order (known after the first batch)."""
        names = [f"collision:{i}" for i in self.track_ids]
        names += ["lane_left", "lane_right"] if self.lane is not None else []
        return names + (["signal"] if self.has_signal else [])

    @cached_property
    def causes(self) -> list[str]:
        """The cause of each barrier, in column order."""
        causes = ["collision"] * len(self.track_ids)
        causes += ["lane_boundary", "lane_boundary"] if self.lane is not None else []
        return causes + (["signal"] if self.has_signal else [])

    def linearise(self, point: np.ndarray, also=()) -> tuple[Linearised, np.ndarray]:
        """Barrier rows linearised at ``point``, and h(f(s, a)) for each ``a`` in ``also``.

        One batched prediction covers ``also`` and the linearisation batch at ``point``
        (:func:`~.barriers.candidates_for`); the first call adds the state now, h(s).
        """
        candidates = candidates_for(point, self.full_brake)
        extra = len(also)
        if extra:
            candidates = np.concatenate((np.reshape(also, (-1, 2)), candidates))
        h = self._after(candidates)
        rows = linearise_rows(self.h_now, h[extra:], point, self.config.alpha_h, self.full_brake)
        return rows, h[:extra]

    def _after(self, candidates: np.ndarray) -> np.ndarray:
        """Barrier values after each candidate, (C, count); h(s) too on the first call."""
        cfg, inp = self.config, self.inp
        first = self.h_now is None
        prediction = self.predictor.predict(candidates, now=first)
        if first:  # the stop line's constraint is decided on the state now
            self.has_signal = signal_constrained(
                prediction, inp.stop_distance_m, inp.p_red, inp.p_amber, cfg, self.limit
            )
            self.count += int(self.has_signal)
        h = np.empty((prediction.x.shape[0], self.count))
        n = len(self.track_ids)
        if n:
            separation = self.tubes.separation(prediction)
            h[:, :n] = separation - cfg.collision_margin_m
        if self.lane_barrier is not None:
            h[:, n : n + 2] = self.lane_barrier.barriers(prediction)
        if self.has_signal:
            h[:, -1] = signal_values(prediction, inp.stop_distance_m, cfg)
        if first:
            self.h_now = h[0]
            return h[1:]
        return h

    def qp_rows(self, rows: Linearised) -> _QPRows:
        """Padded G, r and the QP slot of each kept row (the most violated tracks)."""
        cfg = self.config
        n = len(self.track_ids)
        order = np.argsort(-rows.violation[:n], kind="stable")[: cfg.max_collision_rows]
        fixed_keys, slots = self._slots
        keys = np.concatenate((order, fixed_keys))
        gradient = np.zeros((cfg.rows, 2))
        rhs = np.full(cfg.rows, -PAD_RHS)
        gradient[slots] = rows.gradient[keys]
        rhs[slots] = rows.rhs[keys]
        return _QPRows(gradient, rhs, keys, slots)

    @cached_property
    def _slots(self) -> tuple[np.ndarray, np.ndarray]:
        """Indices of the lane and signal barriers, and the QP row of every kept barrier.

        The kept collision rows come first (as many as tracks, at most
        ``max_collision_rows``), then the lane edges and the signal in their fixed rows.
        """
        cfg = self.config
        n = len(self.track_ids)
        slots = list(range(min(n, cfg.max_collision_rows)))
        slots += (
            [cfg.max_collision_rows, cfg.max_collision_rows + 1] if self.lane is not None else []
        )
        slots += [cfg.max_collision_rows + 2] if self.has_signal else []
        return np.arange(n, self.count), np.array(slots, dtype=int)

    def summary(self) -> dict:
        """Report fields: track counts and the smallest barrier of each kind."""
        n = len(self.track_ids)
        h_now = self.h_now
        return {
            "tracks": self.n_tracks,
            "tracks_constrained": n,
            "min_collision_m": float(h_now[:n].min()) if n else math.inf,
            "min_lane_m": float(h_now[n : n + 2].min()) if self.lane is not None else math.inf,
            "signal_m": float(h_now[-1]) if self.has_signal else math.inf,
        }


def _intersect(lower, upper, centre, step) -> tuple[list[float], list[float]]:
    """Componentwise intersection of a box with centre +- step, in plain floats.

    A component whose intersection would be empty keeps the first box.
    """
    new_lower, new_upper = [], []
    for lo, hi, c, s in zip(lower, upper, centre, step, strict=True):
        low, high = max(lo, c - s), min(hi, c + s)
        if low > high:
            low, high = lo, hi
        new_lower.append(low)
        new_upper.append(high)
    return new_lower, new_upper


def _finite(action: np.ndarray) -> bool:
    """Both components of an action are finite."""
    return math.isfinite(action[0]) and math.isfinite(action[1])


def lane_frame(lane: LaneGeometry, x: float, y: float, yaw: float) -> tuple[float, float, float]:
    """Lateral offset (left positive), heading error and curvature of the lane at (x, y).

    Returns:
        (lateral [m], heading error [rad], curvature [1/m]) from the nearest segment; the
        curvature is the heading change to the next segment over the mean segment length.
    """
    x0, y0 = lane.x[:-1], lane.y[:-1]
    dx, dy = lane.x[1:] - x0, lane.y[1:] - y0
    norm = np.maximum(dx * dx + dy * dy, 1e-12)
    u = np.clip(((x - x0) * dx + (y - y0) * dy) / norm, 0.0, 1.0)
    ex, ey = x0 + u * dx - x, y0 + u * dy - y
    k = int(np.argmin(ex * ex + ey * ey))
    length = math.sqrt(norm[k])
    lateral = (dx[k] * (y - y0[k]) - dy[k] * (x - x0[k])) / length
    heading = math.atan2(dy[k], dx[k])
    curvature = 0.0
    if k + 1 < len(dx):
        turn = math.remainder(math.atan2(dy[k + 1], dx[k + 1]) - heading, 2.0 * math.pi)
        curvature = turn / max(0.5 * (length + math.sqrt(norm[k + 1])), 0.5)
    return lateral, math.remainder(yaw - heading, 2.0 * math.pi), curvature
