"""The safety shield: the final word over every action.

Each cycle :meth:`Shield.filter` takes the proposed action a_t and a :class:`ShieldInput`:

1. updates the per-track uncertainty multipliers (:class:`~.tubes.MarginAdapter`);
2. predicts the ego's backup footprint for a_t and two finite-difference neighbours, builds
   the tubes of the tracks that can interact, and evaluates the collision, lane and signal
   barriers (:mod:`~.barriers`);
3. **accepted**: a_t, clipped to the actuator box (the actuators' own limits: the plant
   saturates there with or without a shield; the report then names the limit, cause
   ``actuator``), satisfies every barrier condition and no correction is being released:
   it is returned unchanged but for that clip;
4. **projected**: otherwise the QP (:mod:`~.qp`) projects a_t onto the linearised barrier
   conditions within the actuator box and the rate limits;
5. **replaced**: a non-finite proposal, a solver failure, a non-finite solution, a slack
   above ``slack_threshold_m`` (infeasible), a projected action that leaves a hard
   barrier negative and falling where the emergency command does better (not_recovering)
   or a QP cycle over its budget hands over to the deterministic emergency controller:
   friction-limited braking with lane keeping.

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

Implementation: a cycle's arithmetic (the ego prediction, the tubes, the barriers, their
linearisation, the QP rows) runs in compiled kernels (:mod:`~.kernels`, numba, cached on
disk) over arrays prepared once per cycle (:class:`_Cycle`), with two-component vectors
handled in plain floats: numpy's per-call overhead, not the arithmetic, was most of a
cycle. The kernels are compiled (or loaded from the cache) when the shield is built, so
no cycle pays for it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from arcrl_sumo.contract.packs import pack
from arcrl_sumo.perception.types import Track
from arcrl_sumo.shield import kernels
from arcrl_sumo.shield.barriers import (
    FD_STEP,
    LaneBarrier,
    Linearised,
    interaction_constants,
    interaction_setup,
    signal_constrained_row,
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
    ego_circle_geometry,
    ego_corner_geometry,
    tube_constants,
)
from arcrl_sumo.vehicle import VehicleParams, VehicleState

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


def _constraint(name: str, cause: str, barrier_m: float, violation_m: float) -> ActiveConstraint:
    """``ActiveConstraint(name, cause, barrier_m, violation_m)``, built faster.

    The frozen dataclass's ``__init__`` sets each field through ``object.__setattr__``
    (about a microsecond per instance, and a cycle may report two dozen); filling the
    instance's ``__dict__`` gives the same object.
    """
    out = object.__new__(ActiveConstraint)
    fields = out.__dict__
    fields["name"], fields["cause"] = name, cause
    fields["barrier_m"], fields["violation_m"] = barrier_m, violation_m
    return out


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
            solver_failure, non_finite_solution, infeasible, not_recovering (a hard
            barrier left negative and falling, replaced by the better fallback of
            :meth:`Shield._fallback`), over_budget, or a caller's reason given to
            :meth:`Shield.replace` (late_policy: the runtime controller's policy output
            came after its budget).
        rate_limited: A rate-limit box bound the projected action.
        tracks: Tracks given to the shield.
        tracks_constrained: Tracks left after the interaction prefilter.
        min_collision_m: Smallest collision barrier h(s) [m] (inf if none).
        min_lane_m: Smallest lane barrier h(s) [m] (inf if none).
        signal_m: Signal barrier h(s) [m] (inf if unconstrained).
        backend: ``fast`` (direct Clarabel) or ``cvxpy``.
        overrun: The cycle took longer than ``budget_s`` of wall time (recorded whatever
            the ``budget_mode``; acted on only in the ``cpu`` and ``wall`` modes).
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
    overrun: bool = False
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
            "shield_overrun": float(self.overrun),
            "shield_rate_limited": float(self.rate_limited),
            "shield_tracks": float(self.tracks),
            "shield_tracks_constrained": float(self.tracks_constrained),
            "shield_min_collision_m": self.min_collision_m,
            "shield_min_lane_m": self.min_lane_m,
            "shield_signal_m": self.signal_m,
            "shield_proposed_steer_rate": self.proposed[0],
            "shield_proposed_accel": self.proposed[1],
            "shield_action_steer_rate": self.action[0],
            "shield_action_accel": self.action[1],
            "shield_steer_rate_correction": self.action[0] - self.proposed[0],
            "shield_accel_correction": self.action[1] - self.proposed[1],
        }
        for cause in CAUSES:
            row[f"shield_cause_{cause}"] = float(cause in self.causes)
        return {
            k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in row.items()
        }


class _Box(NamedTuple):
    """The actuator box and the name of each of its limits (a tuple: built every cycle)."""

    lower: np.ndarray
    upper: np.ndarray
    names_lower: tuple[str, str]
    names_upper: tuple[str, str]
    bounds: tuple[float, float, float, float]  # lower and upper as floats

    def holds(self, action: np.ndarray) -> bool:
        """Whether ``action`` lies within the box."""
        (rate, accel), (lo0, lo1, hi0, hi1) = action.tolist(), self.bounds
        return bool(lo0 <= rate <= hi0 and lo1 <= accel <= hi1)

    def clip(self, action: np.ndarray) -> np.ndarray:
        """``action`` clipped to the box, in plain floats (finite values)."""
        (rate, accel), (lo0, lo1, hi0, hi1) = action.tolist(), self.bounds
        return np.array((min(max(rate, lo0), hi0), min(max(accel, lo1), hi1)))


class Shield:
    """Tubes, barriers, QP projection and emergency controller (see the module notes).

    Example:
        >>> shield = Shield()
        >>> action, report = shield.filter(proposal, ShieldInput.from_context(context, friction))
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
        # Per-shield constants of the cycle's compiled calls.
        self.corners = ego_corner_geometry(self.params, cfg)
        self.circles = ego_circle_geometry(self.params, cfg)
        self.interaction = interaction_constants(cfg)
        # Warm up (cvxpy canonicalises on the first solve) so no cycle pays for it.
        g, r = padded(np.zeros((0, 2)), np.zeros(0), cfg.rows)
        self.solver.solve(np.zeros(2), g, r, -np.ones(2), np.ones(2))
        self.margins = MarginAdapter(cfg)
        self.reset()
        self._warm_up()
        self.reset()

    def _warm_up(self) -> None:
        """Run the compiled kernels (:mod:`~.kernels`) with the types a cycle uses.

        Each kernel is compiled on its first call (or loaded from numba's on-disk cache,
        still tens of milliseconds in all): here, rather than in a measured cycle or an
        environment step. A synthetic cycle (a car ahead, a red light, a lane, a strong
        proposal) runs every kernel through the same calls as :meth:`filter`, with the same
        argument types; the shield is reset afterwards.
        """
        kernels.warm_up()
        ego = VehicleState(vx_mps=10.0)
        lane = LaneGeometry.from_frenet(ego, self.params, 0.0, 0.0, 1.75)
        ahead = Track("warm_up", 20.0, 0.0, 0.0, 0.0, 0.0, 4.5, 1.8, covariance=np.eye(4) * 0.05)
        inp = ShieldInput(ego=ego, tracks=(ahead,), lane=lane, stop_distance_m=30.0, p_red=1.0)
        self.filter((0.0, 3.0), inp)
        self.filter((0.0, -1.0), inp)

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
        inp = shield_input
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
        # the linearisation). Two-component vectors are clipped in plain floats (numpy's
        # per-call overhead exceeds the arithmetic).
        a0 = box.clip(a_t)
        cycle = _Cycle(self, inp, arrays, multiplier)
        rows, violation, releasing = self._linearise_proposal(cycle, box, a_t, a0)
        summary = cycle.summary()
        violated = violation > VIOLATION_TOLERANCE_M
        any_violated = bool(violated.any())
        in_box = box.holds(a_t)
        if not any_violated and not releasing:
            # Accepted: the proposal, clipped to the actuators' own limits (the plant
            # saturates there with or without a shield), meets every barrier condition.
            clip = () if in_box else tuple(self._actuator_active(a_t, a0, box))
            return self._finish(
                ACCEPTED, a_t, a0 if clip else a_t.copy(), clip, start, summary=summary
            )

        # Projection. Rate limits yield to safety: without them if they cost slack.
        result, qp, lower, upper = self._project(a_t, box, cycle, rows)
        reason = self._failure_reason(result, start, cpu_start)
        if reason:
            violated_names = self._named(np.flatnonzero(violated), cycle, violation)
            fallback = self._fallback(cycle, None, inp, box)
            return self._finish(
                REPLACED, a_t, fallback, tuple(violated_names), start, result, summary, reason
            )

        action = box.clip(result.action)
        fallback = self._fallback(cycle, action, inp, box)
        if fallback is not action:
            violated_names = self._named(np.flatnonzero(violated), cycle, violation)
            return self._finish(
                REPLACED, a_t, fallback, tuple(violated_names), start, result, summary,
                "not_recovering",
            )  # fmt: skip
        active = self._active(a_t, action, box, cycle, qp, result, violated, violation)
        rate_limited = _rate_limited(action, lower, upper, box)
        if not any_violated and _unchanged(action, a0):  # a released correction is gone
            clip = () if in_box else tuple(self._actuator_active(a_t, a0, box))
            final = a_t.copy() if in_box else a0
            return self._finish(ACCEPTED, a_t, final, clip, start, result, summary)
        return self._finish(
            PROJECTED, a_t, action, tuple(active), start, result, summary, "", rate_limited
        )

    def replace(
        self, proposal, shield_input: ShieldInput, reason: str
    ) -> tuple[np.ndarray, ShieldReport]:
        """The emergency action in place of ``proposal`` without a QP, for ``reason``.

        For a caller that cannot use the proposal at all (the runtime controller's late
        policy output): the cycle is reported ``replaced`` with that reason.
        """
        start = time.perf_counter()
        a_t = np.asarray(proposal, dtype=float).reshape(-1)
        action = self.emergency_action(shield_input)
        return self._finish(REPLACED, a_t, action, (), start, reason=reason)

    # -- steps of the cycle ------------------------------------------------------------

    def _linearise_proposal(
        self, cycle: _Cycle, box: _Box, a_t: np.ndarray, a0: np.ndarray
    ) -> tuple[Linearised, np.ndarray, bool]:
        """The linearised barrier rows, the proposal's violation and whether releasing."""
        c_rate, c_accel = self._correction.tolist()
        releasing = c_rate != 0.0 or c_accel != 0.0
        if releasing:
            # While releasing, last cycle's correction is the better guess of the solution:
            # linearise there, and check the proposal itself in the same batch.
            guess = box.clip(a_t + self._correction)
            also = np.array([a0, (a0[0], cycle.full_brake)])
            rows, (h_proposal, h_brake) = cycle.linearise(guess, also=also)
            cfg = self.config
            floor = h_brake if cycle.standing else None
            violation = violation_of(cycle.h_now, h_proposal, cfg.alpha_h, cfg.barrier_cap_m, floor)
        else:
            rows, _ = cycle.linearise(a0)
            violation = rows.violation
        return rows, violation, releasing

    def _project(
        self, a_t: np.ndarray, box: _Box, cycle: _Cycle, rows: Linearised
    ) -> tuple[QPResult, _QPRows, np.ndarray, np.ndarray]:
        """The QP solution (with SQP refinement), its rows and the bounds it was solved in."""
        cfg = self.config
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
            at_solution, _ = cycle.linearise(box.clip(result.action))
            excess = kernels.excess_violation(
                at_solution.violation, result.slack, qp.keys, qp.slots
            )
            if excess <= cfg.sqp_tolerance_m:
                break
            qp = cycle.qp_rows(at_solution)
            refined = self.solver.solve(a_t, qp.gradient, qp.rhs, lower, upper)
            solve_time += refined.solve_time_s
            if not refined.ok:
                break
            result = refined
        result = QPResult(result.action, result.slack, result.ok, result.status, solve_time)
        return result, qp, lower, upper

    def _fallback(
        self, cycle: _Cycle, action: np.ndarray | None, inp: ShieldInput, box: _Box
    ) -> np.ndarray:
        """``action``, or the fallback command that replaces it (always one if None).

        The QP's slack lets a barrier condition fail by up to ``slack_threshold_m``, and
        its linearisation may miss the nonlinear barrier; on a hard barrier (collision,
        lane) that is a violation that may persist or deepen. So the projected action is
        checked on the nonlinear barriers, in one batch with the two fallbacks: the
        emergency command and the backup itself (full braking, the wheel turning to the
        lane-keeping angle, which the barriers assume from the next cycle on). Where some
        hard barrier ends below ``-handover_tolerance_m`` and below its value now, the
        fallback that leaves the least total deficit (the sum of the negative parts) on
        the hard barriers takes over, if it leaves less than the projected action does.
        When the QP itself failed (``action`` None) the fallback with the least deficit is
        returned, the emergency command on ties and without hard barriers.
        """
        hard = len(cycle.track_ids) + (2 if cycle.has_lane else 0)
        tolerance = self.config.handover_tolerance_m
        h_action = None
        if action is not None:
            if hard == 0:
                return action
            if cycle.last_point == (float(action[0]), float(action[1])):
                h_action = cycle.last_h[:hard]  # the SQP check evaluated the action
            else:
                (h_action,) = cycle._after(action[None, :])[:, :hard]
            falling = (h_action < -tolerance) & (h_action < cycle.h_now[:hard] - 1e-4)
            if not bool(falling.any()):
                return action
        emergency = self.emergency_action(inp, box)
        if hard == 0:
            return emergency
        options = np.array([emergency, cycle.backup_command(box)])
        deficit = np.maximum(-cycle._after(options)[:, :hard], 0.0).sum(axis=1)
        best = 1 if deficit[1] < deficit[0] - 1e-3 else 0
        if h_action is None:
            return options[best]
        if deficit[best] < float(np.maximum(-h_action, 0.0).sum()) - 1e-3:
            return options[best]
        return action

    def _failure_reason(self, result: QPResult, start: float, cpu_start: float) -> str:
        """Why the solution must be replaced (the cycle's time is taken now), or ""."""
        cfg = self.config
        elapsed = math.inf
        if cfg.budget_mode == "cpu":
            elapsed = time.thread_time() - cpu_start
        elif cfg.budget_mode == "wall":
            elapsed = time.perf_counter() - start
        reason = ""
        if not result.ok:
            reason = "solver_failure"
        elif not _finite(result.action):
            reason = "non_finite_solution"
        elif float(result.slack.max()) > cfg.slack_threshold_m:
            reason = "infeasible"
        elif elapsed != math.inf and elapsed > cfg.budget_s:
            reason = "over_budget"
        return reason

    def _active(
        self,
        a_t: np.ndarray,
        action: np.ndarray,
        box: _Box,
        cycle: _Cycle,
        qp: _QPRows,
        result: QPResult,
        violated: np.ndarray,
        violation: np.ndarray,
    ) -> list[ActiveConstraint]:
        """The barriers and actuator limits active at the projected ``action``."""
        # Barriers binding at the solution (row within the tolerance of equality, or on its
        # slack) or violated by the proposal, in barrier order.
        indices = np.empty(cycle.count, dtype=np.int64)
        count = kernels.binding_barriers(
            qp.gradient,
            qp.rhs,
            result.slack,
            float(action[0]),
            float(action[1]),
            qp.keys,
            qp.slots,
            violated,
            BINDING_TOLERANCE,
            indices,
        )
        active = self._named(indices[:count], cycle, violation)
        active += self._actuator_active(a_t, action, box)
        return active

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
        bounds = (rate_low, min(accel_low, p.max_accel_mps2), rate_high, p.max_accel_mps2)
        lower, upper = np.array(bounds[:2]), np.array(bounds[2:])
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
        return _Box(lower, upper, names_lower, names_upper, bounds)

    def _rate_box(self, a_t: np.ndarray, box: _Box) -> tuple[np.ndarray, np.ndarray]:
        """Actuator box, then command-rate box, then correction-rate box (each if nonempty)."""
        cfg = self.config
        lower, upper = list(box.bounds[:2]), list(box.bounds[2:])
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
        lower, upper = box.bounds[:2], box.bounds[2:]
        for j, (a, proposed) in enumerate(zip(action.tolist(), a_t.tolist(), strict=True)):
            moved = a != proposed
            if proposed < lower[j] or (moved and a <= lower[j] + BINDING_TOLERANCE):
                out.append(ActiveConstraint(box.names_lower[j], "actuator", math.nan, math.nan))
            elif proposed > upper[j] or (moved and a >= upper[j] - BINDING_TOLERANCE):
                out.append(ActiveConstraint(box.names_upper[j], "actuator", math.nan, math.nan))
        return out

    @staticmethod
    def _named(indices, cycle: _Cycle, violation: np.ndarray) -> list[ActiveConstraint]:
        """The barriers at ``indices`` with h(s) and the proposal's ``violation``."""
        names, causes = cycle.names, cycle.causes
        h_now, violation = cycle.h_now.tolist(), violation.tolist()
        return [_constraint(names[k], causes[k], h_now[k], violation[k]) for k in indices.tolist()]

    def emergency_action(self, inp: ShieldInput, box: _Box | None = None) -> np.ndarray:
        """Deterministic maximum safe braking with lane keeping (within the actuator box).

        Acceleration: ``emergency_decel_fraction`` of the friction limit mu g (ABS holds
        the wheels at the peak). Steering: a Stanley target towards the lane centre at the
        front bumper, delta* = atan(L kappa) - heading error - atan(k e / (v + 0.5)),
        approached at ``emergency_steer_gain``; without a lane the wheel is held.
        """
        p, cfg = self.params, self.config
        box = self._actuator_box(inp) if box is None else box
        accel = -friction_decel(cfg.emergency_decel_fraction, inp.friction, inp.grade_rad)
        rate = 0.0
        if inp.lane is not None:
            ego = inp.ego
            reach = p.cg_to_front_bumper_m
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
        return box.clip(np.array([rate, accel]))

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
        (a0, a1), (p0, p1) = action.tolist(), a_t.tolist()
        # After a replacement no correction is released (the command-rate box alone
        # smooths the return): releasing the emergency's braking over the next cycles
        # would brake on as "projected" for no barrier.
        if status == PROJECTED and math.isfinite(p0) and math.isfinite(p1):
            c0, c1 = a0 - p0, a1 - p1
            # Solver round-off is no correction.
            correction = np.array(
                (0.0 if abs(c0) < CORRECTION_ZERO else c0, 0.0 if abs(c1) < CORRECTION_ZERO else c1)
            )
        else:
            correction = np.zeros(2)
        self._correction = correction
        slack = result.slack if result is not None and result.ok else np.zeros(0)
        elapsed = time.perf_counter() - start
        present = {c.cause for c in active}
        report = ShieldReport(
            status=status,
            proposed=(p0, p1),
            action=(a0, a1),
            active=tuple(active),
            causes=tuple(c for c in CAUSES if c in present),
            slack_max_m=float(slack.max(initial=0.0)),
            slack_sum_m=float(slack.sum()),
            solve_time_s=result.solve_time_s if result is not None else 0.0,
            total_time_s=elapsed,
            overrun=elapsed > self.config.budget_s,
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
    prediction's shared part and the current row (:class:`~.tubes.EgoPredictor`), the
    tubes' per-track constants (:class:`~.tubes.TubeSet`), the lane window
    (:class:`~.barriers.LaneBarrier`) and whether the stop line is constrained (decided on
    the current row). Each linearisation is then one compiled call
    (:func:`~.kernels.linearised_batch`): the candidate batch, its prediction rows, the
    collision, lane and signal columns and the linearised rows; the first batch adds the
    state now, h(s).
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
        dt = float(inp.dt_s)
        speed_bound = max(ego.vx_mps, 0.0) + params.max_accel_mps2 * (dt + cfg.delay_s)
        origin = (float(ego.x_m), float(ego.y_m))
        rows, kept = self._keep_tracks(shield, arrays, multiplier, speed_bound, dt, origin)
        self._window_lane(shield, speed_bound, dt)
        self.n_tracks = len(arrays)
        self.standing = max(ego.vx_mps, 0.0) <= kernels.REST_SPEED_MPS
        self.keep_steer = self._keep_steer()
        self.predictor = EgoPredictor(
            ego,
            params,
            cfg,
            dt,
            self.backup,
            understeer=shield.understeer,
            keep_steer=self.keep_steer,
        )
        self.tubes = TubeSet.from_rows(
            rows[:kept], origin, shield.circles, tube_constants(cfg, self.agent_brake)
        )
        # The stop line's constraint is decided on the state now.
        self.has_signal = signal_constrained_row(
            self.predictor.now_row,
            inp.stop_distance_m,
            inp.p_red,
            inp.p_amber,
            cfg,
            self.limit,
            self.backup,
        )
        self.has_lane = self.lane_barrier is not None
        self.corners = shield.corners
        self.stop_distance = float(inp.stop_distance_m)
        n = len(self.track_ids)
        self.count = n + (2 if self.has_lane else 0) + int(self.has_signal)
        self.h_now: np.ndarray | None = None
        lane = self.lane_barrier
        self._lane_arrays = (
            (lane.x, lane.y, lane.edge, lane.edge_right) if lane is not None else _NO_LANE
        )
        self._scalars = self._pack_scalars()
        self._names: list[str] | None = None
        self._causes: list[str] | None = None
        self.last_point: tuple[float, float] | None = None
        self.last_h: np.ndarray | None = None
        self._slots_after: np.ndarray | None = None

    def _keep_tracks(
        self,
        shield: Shield,
        arrays: TrackArrays,
        multiplier: np.ndarray,
        speed_bound: float,
        dt: float,
        origin: tuple[float, float],
    ) -> tuple[np.ndarray, int]:
        """Prefilter the tracks: sets ``index`` and ``track_ids``; the tube rows, kept count."""
        cfg, params, ego = self.config, self.params, self.inp.ego
        # The prefilter and the tubes of the tracks it keeps, in one compiled call.
        setup = interaction_setup(
            ego,
            speed_bound,
            self.backup,
            params,
            cfg,
            dt,
            shield.interaction,
            (*origin, self.agent_brake),
        )
        index = np.empty(len(arrays), dtype=np.int64)
        rows = np.empty((len(arrays), len(kernels.TUBE_FIELDS)))
        kept = kernels.cycle_tracks(arrays.matrix(), multiplier, setup, index, rows)
        self.index = index[:kept]
        self.track_ids = [arrays.ids[k] for k in self.index.tolist()]
        return rows, kept

    def _window_lane(self, shield: Shield, speed_bound: float, dt: float) -> None:
        """Set the lane window and its barrier (both None without a lane)."""
        cfg, inp, ego = self.config, self.inp, self.inp.ego
        self._lane_window: tuple[int, int] | None = None
        self.lane_barrier = None
        if inp.lane is not None:  # the lane segments the footprint can reach
            lane = inp.lane
            reach = speed_bound * (dt + cfg.delay_s + cfg.horizon_s)
            reach += speed_bound * speed_bound / (2.0 * self.backup) + self.params.length_m + 5.0
            lo, hi = kernels.lane_window(
                np.asarray(lane.x, dtype=float),
                np.asarray(lane.y, dtype=float),
                float(ego.x_m),
                float(ego.y_m),
                float(reach),
            )
            self._lane_window = (lo, hi)
            self.lane_barrier = LaneBarrier.of_window(
                lane, lo, hi, shield.corners, cfg.lane_allowance_m
            )

    def _keep_steer(self) -> float | None:
        """The lane's curvature-keeping angle atan(L kappa) at the front bumper (None: no lane)."""
        if self._lane_window is None:
            return None
        lo, hi = self._lane_window
        lane, ego, p = self.inp.lane, self.inp.ego, self.params
        reach = p.cg_to_front_bumper_m
        fx = ego.x_m + reach * math.cos(ego.yaw_rad)
        fy = ego.y_m + reach * math.sin(ego.yaw_rad)
        x = np.asarray(lane.x[lo : hi + 1], dtype=float)
        y = np.asarray(lane.y[lo : hi + 1], dtype=float)
        _, _, curvature = polyline_frame(x, y, fx, fy, ego.yaw_rad)
        return min(max(math.atan(p.wheelbase_m * curvature), -p.max_steer_rad), p.max_steer_rad)

    def backup_command(self, box: _Box) -> np.ndarray:
        """The backup as a command: full braking, the wheel turning as the backup turns it."""
        rate = 0.0
        if self.keep_steer is not None:
            cfg = self.config
            gap = self.keep_steer - self.inp.ego.steer_rad
            limit = cfg.backup_steer_rate_rps
            rate = min(max(gap / cfg.delay_s, -limit), limit)
        return box.clip(np.array((rate, self.full_brake)))

    def _pack_scalars(self) -> np.ndarray:
        """The scalar pack of :func:`~.kernels.linearised_batch` for this cycle."""
        cfg = self.config
        _, _, candidate_start, delay, _, _ = self.predictor.kernel_state
        return pack(
            kernels.SCALARS,
            {
                "candidate_start": candidate_start,
                "delay": delay,
                "origin_x": self.tubes.origin[0],
                "origin_y": self.tubes.origin[1],
                "circle_radius": self.tubes.circle_radius,
                "shift": -cfg.collision_margin_m,
                "stop": self.stop_distance,
                "signal_margin": cfg.signal_margin_m,
                "signal_column": self.count - 1 if self.has_signal else -1,
                "full_brake": self.full_brake,
                "alpha_h": cfg.alpha_h,
                "barrier_cap": cfg.barrier_cap_m,
                "standing": float(self.standing),
            },
        )

    @property
    def lane(self) -> LaneGeometry | None:
        """The lane window the footprint can reach (None without a lane)."""
        if self._lane_window is None:
            return None
        lo, hi = self._lane_window
        lane = self.inp.lane
        return LaneGeometry(
            lane.x[lo : hi + 1],
            lane.y[lo : hi + 1],
            lane.half_width_m[lo:hi],
            lane.left[lo:hi],
            lane.right[lo:hi],
        )

    # Plain properties over attributes set once (functools.cached_property takes a lock on
    # every access in Python < 3.12, a few microseconds each).

    @property
    def names(self) -> list[str]:
        """Barrier names, in column order."""
        if self._names is None:
            names = [f"collision:{i}" for i in self.track_ids]
            names += ["lane_left", "lane_right"] if self.has_lane else []
            self._names = names + (["signal"] if self.has_signal else [])
        return self._names

    @property
    def causes(self) -> list[str]:
        """The cause of each barrier, in column order."""
        if self._causes is None:
            causes = ["collision"] * len(self.track_ids)
            causes += ["lane_boundary", "lane_boundary"] if self.has_lane else []
            self._causes = causes + (["signal"] if self.has_signal else [])
        return self._causes

    def linearise(self, point: np.ndarray, also=()) -> tuple[Linearised, np.ndarray]:
        """Barrier rows linearised at ``point``, and h(f(s, a)) for each ``a`` in ``also``.

        One batched prediction covers ``also`` and the linearisation batch at ``point``
        (:func:`~.barriers.candidates_for`); the first call adds the state now, h(s). The
        batch, its barriers (as :meth:`_after`) and the rows are one compiled call
        (:func:`~.kernels.linearised_batch`).
        """
        rate, accel = float(point[0]), float(point[1])
        extra = len(also)
        also = np.ascontiguousarray(also, dtype=float).reshape(-1, 2) if extra else _NO_CANDIDATES
        first = self.h_now is None
        now, pipe, _, _, ego, fractions = self.predictor.kernel_state
        table = np.empty((extra + 4 + int(first), len(now)))
        h = np.empty((len(table), self.count))
        rows = np.empty((self.count, 4))
        tubes = self.tubes
        lane_x, lane_y, edge, edge_right = self._lane_arrays
        kernels.linearised_batch(
            rate,
            accel,
            also,
            first,
            self._scalars,
            now,
            pipe,
            ego,
            fractions,
            tubes.tubes,
            tubes.offsets,
            tubes.consts,
            lane_x,
            lane_y,
            edge,
            edge_right,
            *self.corners,
            FD_STEP,
            _NO_ROW if first else self.h_now,
            table,
            h,
            rows,
        )
        if first:
            self.h_now, h = h[0], h[1:]
        # h(f(s, point)): the last linearisation point's barriers (the fallback check).
        self.last_point, self.last_h = (rate, accel), h[extra]
        return Linearised(rows[:, :2], rows[:, 2], rows[:, 3], self.h_now), h[:extra]

    def _after(self, candidates: np.ndarray) -> np.ndarray:
        """Barrier values after each candidate, (C, count); h(s) too on the first call."""
        cfg = self.config
        first = self.h_now is None
        now, pipe, start, delay, ego, fractions = self.predictor.kernel_state
        candidates = np.ascontiguousarray(candidates, dtype=float)
        table = np.empty((len(candidates) + int(first), len(now)))
        h = np.empty((len(table), self.count))
        tubes = self.tubes
        lane_x, lane_y, edge, edge_right = self._lane_arrays
        along, across = self.corners
        kernels.barrier_batch(
            now,
            pipe,
            start,
            delay,
            candidates,
            first,
            ego,
            fractions,
            tubes.origin[0],
            tubes.origin[1],
            tubes.tubes,
            tubes.offsets,
            tubes.circle_radius,
            tubes.consts,
            -cfg.collision_margin_m,
            lane_x,
            lane_y,
            edge,
            edge_right,
            along,
            across,
            self.count - 1 if self.has_signal else -1,
            self.stop_distance,
            cfg.signal_margin_m,
            table,
            h,
        )
        if first:
            self.h_now = h[0]
            return h[1:]
        return h

    def qp_rows(self, rows: Linearised) -> _QPRows:
        """Padded G, r and the QP slot of each kept row (the most violated tracks)."""
        cfg = self.config
        gradient, rhs = np.empty((cfg.rows, 2)), np.empty(cfg.rows)
        keys, slots = np.empty(self.count, dtype=np.int64), np.empty(self.count, dtype=np.int64)
        kept = kernels.qp_rows(
            rows.gradient,
            rows.rhs,
            rows.violation,
            len(self.track_ids),
            self._fixed_slots,
            cfg.max_collision_rows,
            PAD_RHS,
            gradient,
            rhs,
            keys,
            slots,
        )
        return _QPRows(gradient, rhs, keys[:kept], slots[:kept])

    @property
    def _fixed_slots(self) -> np.ndarray:
        """The QP row of the lane edges and the signal, after the collision rows."""
        if self._slots_after is None:
            cfg = self.config
            slots = [cfg.max_collision_rows, cfg.max_collision_rows + 1] if self.has_lane else []
            slots += [cfg.max_collision_rows + 2] if self.has_signal else []
            self._slots_after = np.array(slots, dtype=np.int64)
        return self._slots_after

    def summary(self) -> dict:
        """Report fields: track counts and the smallest barrier of each kind."""
        n = len(self.track_ids)
        collision, lane = kernels.barrier_minima(self.h_now, n, self.has_lane)
        return {
            "tracks": self.n_tracks,
            "tracks_constrained": n,
            "min_collision_m": collision,
            "min_lane_m": lane,
            "signal_m": float(self.h_now[-1]) if self.has_signal else math.inf,
        }


_NO_LANE = (np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0))
"""Lane arrays of a cycle without a lane (no lane columns)."""

_NO_CANDIDATES = np.zeros((0, 2))
"""No further candidates in a linearisation batch."""

_NO_ROW = np.zeros(0)
"""Stands for h(s) in the first batch (which computes it)."""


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


def _rate_limited(action: np.ndarray, lower: np.ndarray, upper: np.ndarray, box: _Box) -> bool:
    """Whether a rate-limit bound (one tighter than the actuator box) binds the action."""
    for a, lo, hi, box_lo, box_hi in zip(
        action.tolist(), lower.tolist(), upper.tolist(), box.bounds[:2], box.bounds[2:], strict=True
    ):
        if abs(a - lo) <= BINDING_TOLERANCE and lo > box_lo + 1e-12:
            return True
        if abs(a - hi) <= BINDING_TOLERANCE and hi < box_hi - 1e-12:
            return True
    return False


def _unchanged(action: np.ndarray, a_t: np.ndarray) -> bool:
    """Whether ``action`` is within the round-off of a correction of ``a_t``."""
    (a0, a1), (p0, p1) = action.tolist(), a_t.tolist()
    return abs(a0 - p0) <= CORRECTION_ZERO and abs(a1 - p1) <= CORRECTION_ZERO


def _finite(action: np.ndarray) -> bool:
    """Both components of an action are finite."""
    return math.isfinite(action[0]) and math.isfinite(action[1])


def lane_frame(lane: LaneGeometry, x: float, y: float, yaw: float) -> tuple[float, float, float]:
    """Lateral offset (left positive), heading error and curvature of the lane at (x, y).

    Returns:
        (lateral [m], heading error [rad], curvature [1/m]) from the nearest segment; the
        curvature is the heading change to the next segment over the mean segment length.
    """
    return polyline_frame(np.asarray(lane.x), np.asarray(lane.y), x, y, yaw)


def polyline_frame(
    lane_x: np.ndarray, lane_y: np.ndarray, x: float, y: float, yaw: float
) -> tuple[float, float, float]:
    """:func:`lane_frame` of the polyline (``lane_x``, ``lane_y``) (compiled)."""
    return kernels.lane_frame(
        np.ascontiguousarray(lane_x, dtype=float),
        np.ascontiguousarray(lane_y, dtype=float),
        float(x),
        float(y),
        float(yaw),
    )
