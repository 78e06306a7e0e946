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

import numpy as np

from arcrl_sumo.shield.barriers import (
    Linearised,
    candidates_for,
    collision_barriers,
    interacting,
    lane_barriers,
    linearise,
    signal_barrier,
)
from arcrl_sumo.shield.config import ShieldConfig, friction_decel
from arcrl_sumo.shield.inputs import LaneGeometry, ShieldInput
from arcrl_sumo.shield.qp import PAD_RHS, ClarabelProjection, CvxpyProjection, QPResult, padded
from arcrl_sumo.shield.tubes import MarginAdapter, TrackArrays, predict_ego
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
    lower: np.ndarray
    upper: np.ndarray
    names_lower: tuple[str, str]
    names_upper: tuple[str, str]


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
        if not np.all(np.isfinite(a_t)):
            summary = {"tracks": len(arrays)}
            return self._emergency(a_t, inp, start, "non_finite_proposal", [], None, summary)

        # Barriers on the backup footprint of the proposal and its two neighbours.
        a0 = np.clip(a_t, box.lower, box.upper)
        cycle = _Cycle(self, inp, arrays, multiplier)
        releasing = bool(np.any(self._correction != 0.0))
        # While releasing, last cycle's correction is the better guess of the solution:
        # linearise there too, in the same batch.
        guess = np.clip(a_t + self._correction, box.lower, box.upper)
        points = [a0, guess] if releasing else [a0]
        linearised = cycle.linearise_many(points)
        first = rows = linearised[0]
        summary = cycle.summary(rows)
        violated = rows.violation > VIOLATION_TOLERANCE_M
        in_box = bool(np.all(a_t >= box.lower) and np.all(a_t <= box.upper))
        if not violated.any() and in_box and not releasing:
            return self._finish(ACCEPTED, a_t, a_t.copy(), (), start, summary=summary)
        violated_names = self._named(np.flatnonzero(violated), cycle, first)

        # Projection. Rate limits yield to safety: without them if they cost slack.
        lower, upper = self._rate_box(a_t, box)
        rows = linearised[-1]
        gradient, rhs, row_of = cycle.qp_rows(rows)
        result = self.solver.solve(a_t, gradient, rhs, lower, upper)
        if result.ok and float(result.slack.max()) > cfg.slack_threshold_m:
            lower, upper = box.lower, box.upper
            result = self.solver.solve(a_t, gradient, rhs, lower, upper)
        solve_time = result.solve_time_s
        # SQP steps: check the barrier conditions at the solution (the linearisation there
        # gives them), re-solve with that linearisation while they are violated.
        for _ in range(cfg.sqp_iterations):
            if not (result.ok and np.all(np.isfinite(result.action))):
                break
            point = np.clip(result.action, box.lower, box.upper)
            at_solution = cycle.linearise(point)
            slack = np.zeros(len(cycle.names))
            kept = np.fromiter(row_of.keys(), dtype=int, count=len(row_of))
            slack[kept] = result.slack[np.fromiter(row_of.values(), dtype=int, count=len(row_of))]
            if float(np.max(at_solution.violation - slack, initial=0.0)) <= cfg.sqp_tolerance_m:
                break
            gradient, rhs, row_of = cycle.qp_rows(at_solution)
            refined = self.solver.solve(a_t, gradient, rhs, lower, upper)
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
        elif not np.all(np.isfinite(result.action)):
            reason = "non_finite_solution"
        elif float(result.slack.max()) > cfg.slack_threshold_m:
            reason = "infeasible"
        elif elapsed > cfg.budget_s:
            reason = "over_budget"
        if reason:
            return self._emergency(a_t, inp, start, reason, violated_names, result, summary)

        action = np.clip(result.action, box.lower, box.upper)
        residual = gradient @ action + result.slack - rhs
        binding = {
            k
            for k, slot in row_of.items()
            if abs(residual[slot]) <= BINDING_TOLERANCE or result.slack[slot] > BINDING_TOLERANCE
        }
        binding |= set(np.flatnonzero(violated).tolist())
        active = self._named(sorted(binding), cycle, first)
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
        lower, upper = box.lower.copy(), box.upper.copy()
        if self._previous is not None:
            step = np.array([cfg.command_rate_steer, cfg.command_rate_accel])
            lower, upper = _intersect(lower, upper, self._previous - step, self._previous + step)
        step = np.array([cfg.correction_rate_steer, cfg.correction_rate_accel])
        centre = a_t + self._correction
        return _intersect(lower, upper, centre - step, centre + step)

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
    def _named(indices, cycle: _Cycle, rows: Linearised) -> list[ActiveConstraint]:
        return [
            ActiveConstraint(
                cycle.names[k], cycle.causes[k], float(rows.h_now[k]), float(rows.violation[k])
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
        finite = bool(np.all(np.isfinite(a_t)))
        correction = (action - a_t) if finite and status != ACCEPTED else np.zeros(2)
        correction[np.abs(correction) < CORRECTION_ZERO] = 0.0  # solver round-off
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


class _Cycle:
    """One cycle's barrier evaluation: the prefiltered tracks and the barrier columns."""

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
        self.tracks = arrays.subset(self.index)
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
        self.multiplier = multiplier[self.index]
        self.n_tracks = len(arrays)
        n = len(self.tracks)
        self.names = [f"collision:{i}" for i in self.tracks.ids]
        self.causes = ["collision"] * n
        self.slots = list(range(n))
        if inp.lane is not None:
            self.names += ["lane_left", "lane_right"]
            self.causes += ["lane_boundary", "lane_boundary"]
            self.slots += [cfg.max_collision_rows, cfg.max_collision_rows + 1]
        self.signal_slot = len(self.names)
        self.has_signal = False

    def linearise(self, point: np.ndarray) -> Linearised:
        """Barrier rows linearised at ``point`` (h(s) does not depend on it)."""
        return self.linearise_many([point])[0]

    def linearise_many(self, points: list[np.ndarray]) -> list[Linearised]:
        """Barrier rows linearised at each of ``points``, from one batched prediction."""
        cfg, params, inp = self.config, self.params, self.inp
        candidates = np.concatenate([candidates_for(p, self.full_brake) for p in points])
        prediction = predict_ego(inp.ego, params, cfg, candidates, inp.dt_s, self.backup)
        columns = [
            collision_barriers(
                prediction, self.tracks, self.multiplier, params, cfg, self.agent_brake
            )
        ]
        if self.lane is not None:
            columns.append(lane_barriers(prediction, self.lane, params, cfg))
        signal = signal_barrier(
            prediction, inp.stop_distance_m, inp.p_red, inp.p_amber, cfg, self.limit
        )
        if signal is not None:
            columns.append(signal[:, None])
        if (signal is not None) != self.has_signal:  # first call, or the level changed
            self.has_signal = signal is not None
            del self.names[self.signal_slot :], self.causes[self.signal_slot :]
            del self.slots[self.signal_slot :]
            if self.has_signal:
                self.names.append("signal")
                self.causes.append("signal")
                self.slots.append(cfg.max_collision_rows + 2)
        h = np.concatenate(columns, axis=1)
        return [
            linearise(h[[0, *range(1 + 4 * i, 5 + 4 * i)]], p, cfg.alpha_h, self.full_brake)
            for i, p in enumerate(points)
        ]

    def qp_rows(self, rows: Linearised) -> tuple[np.ndarray, np.ndarray, dict[int, int]]:
        """Padded G, r and the QP slot of each kept row (the most violated tracks)."""
        cfg = self.config
        n = len(self.tracks)
        gradient = np.zeros((cfg.rows, 2))
        rhs = np.full(cfg.rows, -PAD_RHS)
        order = np.argsort(-rows.violation[:n], kind="stable")[: cfg.max_collision_rows]
        row_of = {int(k): slot for slot, k in enumerate(order)}
        for k in range(n, len(self.names)):
            row_of[k] = self.slots[k]
        keys = np.fromiter(row_of.keys(), dtype=int, count=len(row_of))
        slots = np.fromiter(row_of.values(), dtype=int, count=len(row_of))
        gradient[slots] = rows.gradient[keys]
        rhs[slots] = rows.rhs[keys]
        return gradient, rhs, row_of

    def summary(self, rows: Linearised) -> dict:
        """Report fields: track counts and the smallest barrier of each kind."""
        n = len(self.tracks)
        lane = self.inp.lane is not None
        return {
            "tracks": self.n_tracks,
            "tracks_constrained": n,
            "min_collision_m": float(rows.h_now[:n].min()) if n else math.inf,
            "min_lane_m": float(rows.h_now[n : n + 2].min()) if lane else math.inf,
            "signal_m": float(rows.h_now[-1]) if self.has_signal else math.inf,
        }


def _intersect(lower, upper, low, high):
    """Componentwise intersection of two boxes (an empty component keeps the first box)."""
    new_lower, new_upper = np.maximum(lower, low), np.minimum(upper, high)
    empty = new_lower > new_upper
    return np.where(empty, lower, new_lower), np.where(empty, upper, new_upper)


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
