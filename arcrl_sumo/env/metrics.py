"""Per-episode endpoints: what an episode is judged by, filled during it and final at its end."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from arcrl_sumo.contract import CONTROL_PERIOD_S

TTC_EXPOSURE_S = 1.5
"""Time spent below this TTC is TTC exposure (metric) [s]."""


@dataclass
class EpisodeMetrics:
    """Per-episode endpoints (filled during the episode, final at its end).

    Attributes:
        completed: Route completed without a critical violation.
        distance_km: Distance driven [km].
        travel_time_s: Time from start to the end of the episode [s].
        collisions: Collision events (vehicles newly in contact).
        road_departures: Steps that started a road departure.
        signal_violations: Red lights run.
        energy_kwh_per_km: Traction energy spent per distance [kWh/km]: the battery's net
            draw plus the ego's loss of kinetic energy over the episode (the speed it starts
            with is not free: braking it away regenerates nothing it paid for, so a short or
            stuck episode does not come out negative; downhill regeneration still can).
        lateral_jerk_p95: 95th percentile of |lateral jerk| [m/s^3].
        longitudinal_jerk_p95: 95th percentile of |longitudinal jerk| [m/s^3].
        min_ttc_s: Smallest time to collision with the leader [s]; inf (``None`` in
            :meth:`as_dict`) when no closing leader was ever seen. A TTC of 0 (an object
            overlapping the ego along its path) counts only in contact: without one the
            object is beside or across the path (its footprint along the path is not its
            length), not a leader the ego is running into.
        ttc_exposure_s: Time spent with TTC below TTC_EXPOSURE_S [s].
        costs: Each cost channel summed over the episode (the constrained learner's
            undiscounted episode cost J_k; empty before the first step).
        outcome: completed, collision, road_departure, red_light, time_limit, stuck or error
            (step_limit: ended by a caller's step cap, ``arcrl simulate --max-steps``).
        error: SUMO error message, if any.
        network: Network name.
        family: Scenario family.
        seed: Episode seed.
    """

    completed: bool = False
    distance_km: float = 0.0
    travel_time_s: float = 0.0
    collisions: int = 0
    road_departures: int = 0
    signal_violations: int = 0
    energy_kwh_per_km: float = 0.0
    lateral_jerk_p95: float = 0.0
    longitudinal_jerk_p95: float = 0.0
    min_ttc_s: float = math.inf
    ttc_exposure_s: float = 0.0
    costs: dict[str, float] = field(default_factory=dict)
    outcome: str = ""
    error: str = ""
    network: str = ""
    family: str = ""
    seed: int = 0
    _lat_jerk: list[float] = field(default_factory=list, repr=False)
    _lon_jerk: list[float] = field(default_factory=list, repr=False)

    def as_dict(self) -> dict[str, object]:
        """JSON-ready form (private accumulators dropped, infinities as None)."""
        row = {k: v for k, v in asdict(self).items() if not k.startswith("_")}
        return {k: (None if isinstance(v, float) and math.isinf(v) else v) for k, v in row.items()}


class MetricsRecorder:
    """Fills one episode's :class:`EpisodeMetrics` from the world, step by step.

    Attributes:
        metrics: The episode's metrics (final after :meth:`finish`).
    """

    def __init__(self, network: str, family: str, seed: int, mass_kg: float | None = None) -> None:
        """Start an episode's record.

        ``mass_kg`` is the ego's, for its kinetic energy (None: the documented mid-size car's).
        """
        if mass_kg is None:
            from arcrl_sumo.vehicle import VehicleParams

            mass_kg = VehicleParams().mass_kg
        self.metrics = EpisodeMetrics(network=network, family=family, seed=seed)
        self.mass_kg = float(mass_kg)
        self._contacts: set[str] = set()
        self._departed = False
        self._energy0 = 0.0
        self._kinetic0 = 0.0

    def start(self, world) -> None:
        """The episode's first world: the energy count starts here."""
        self._energy0 = world.ego.energy_j
        self._kinetic0 = self.kinetic_j(world.ego)

    def kinetic_j(self, ego) -> float:
        """The ego's kinetic energy (translation) [J]."""
        return 0.5 * self.mass_kg * (ego.vx_mps * ego.vx_mps + ego.vy_mps * ego.vy_mps)

    def step(
        self, world, ttc: float, jerk: tuple[float, float], costs: dict[str, float] | None = None
    ) -> None:
        """Count this step's events, TTC, jerk and cost channels."""
        m, ev = self.metrics, world.events
        for name, value in (costs or {}).items():
            m.costs[name] = m.costs.get(name, 0.0) + float(value)
        if ev.collision_with:  # (most steps: nothing to count)
            new = set(ev.collision_with) - self._contacts
            m.collisions += len(new)
            self._contacts |= set(ev.collision_with)
        if ev.road_departure and not self._departed:
            m.road_departures += 1
        self._departed = ev.road_departure
        m.signal_violations += int(ev.red_light)
        if ttc > 0.0 or ev.collision_with:  # 0 without contact: beside or across, no leader
            m.min_ttc_s = min(m.min_ttc_s, ttc)
            if ttc < TTC_EXPOSURE_S:
                m.ttc_exposure_s += CONTROL_PERIOD_S
        m._lon_jerk.append(abs(jerk[0]))
        m._lat_jerk.append(abs(jerk[1]))

    def finish(self, world, critical: bool) -> None:
        """The episode's last world: distance, time, energy, jerk percentiles, outcome."""
        m, ev = self.metrics, world.events
        m.distance_km = world.ego.distance_m / 1000.0
        m.travel_time_s = world.time_s
        if m.distance_km > 0.0:
            drawn = world.ego.energy_j - self._energy0
            spent = drawn + self._kinetic0 - self.kinetic_j(world.ego)
            m.energy_kwh_per_km = spent / 3.6e6 / m.distance_km
        if m._lon_jerk:
            m.longitudinal_jerk_p95 = float(np.percentile(m._lon_jerk, 95))
            m.lateral_jerk_p95 = float(np.percentile(m._lat_jerk, 95))
        m.completed = ev.completed and not critical
        m.outcome = _outcome(ev)
        if m.outcome == "error":
            m.error = ev.error


def _outcome(ev) -> str:
    """How the episode ended, the critical events first."""
    if ev.collision_with:
        return "collision"
    if ev.road_departure:
        return "road_departure"
    if ev.red_light:
        return "red_light"
    if ev.completed:
        return "completed"
    if ev.error:
        return "error"
    if ev.stuck:
        return "stuck"
    return "time_limit"
