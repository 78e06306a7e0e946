"""Episode wiring: from a scenario's episode spec to a co-simulation setup and its sensors.

This is the one place where the scenario layer (typed specs, the seeded sampler) meets the
simulation layer (:class:`~arcrl_sumo.sim.world.EpisodeSetup`, traffic plans): neither
imports the other. :class:`EpisodeInfo` is what a controller and the metrics know about
the episode being run.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from arcrl_sumo.perception import NOMINAL, SensorSettings
from arcrl_sumo.scenarios.behaviour import (
    BEHAVIOURS_PATH,
    load_behaviours,
    profile_shares,
    vtype_attributes,
)
from arcrl_sumo.scenarios.config import FamilyConfig
from arcrl_sumo.scenarios.sampler import (  # INDICES_PER_SPLIT, family_for_network: for the CLI
    INDICES_PER_SPLIT,  # noqa: F401
    EpisodeSpec,
    family_for_network,  # noqa: F401
    load_family,
    sample_episode,
)
from arcrl_sumo.sim.traffic import TrafficPlan, TrafficShift
from arcrl_sumo.sim.world import EpisodeSetup


@dataclass(frozen=True)
class EpisodeInfo:
    """What a controller and the metrics know about the episode being run.

    Attributes:
        setup: The co-simulation setup.
        network: Network name.
        family: Scenario family.
        split: train or eval.
        seed: Episode seed.
        spec: The scenario's full episode spec (None for hand-made setups).
    """

    setup: EpisodeSetup
    network: str
    family: str
    split: str
    seed: int
    spec: object | None = None


EpisodeSource = Callable[[str, int], EpisodeInfo]
"""(split, episode index) -> the episode to run."""


@dataclass(frozen=True)
class ProfileSampler:
    """Draws SUMO vType attributes for (vehicle class, behaviour profile) from the library."""

    behaviours_path: str = str(BEHAVIOURS_PATH)

    def __call__(self, vehicle_class: str, profile: str, rng) -> dict[str, str]:
        """One vType draw."""
        profiles = load_behaviours(self.behaviours_path)
        return vtype_attributes(vehicle_class, profiles[profile].sample(rng))


PRE_SHIFT_AGGRESSIVE_PROBABILITY = 0.05
"""Aggressive share of the traffic before a behaviour shift (the low end of the grid)."""


def setup_from_spec(spec: EpisodeSpec) -> EpisodeSetup:
    """The co-simulation setup of a sampled episode.

    Without a mid-episode shift the sampled conditions hold from the start. With one
    (``spec.shift.at_step``) the episode starts nominal in what the shift changes (dry road
    for a weather shift; the family's training profiles with 5 % aggressive drivers for a
    behaviour shift) and switches to the sampled conditions at that control step.
    """
    sampler = ProfileSampler()
    shift = spec.shift
    live = shift.at_step is not None
    shares = dict(spec.behaviour.profile_shares)
    friction = spec.weather.friction
    traffic_shift = None
    shift_friction = None
    if live and (shift.changes_behaviour or shift.changes_weather):
        if shift.changes_behaviour:
            family = load_family(spec.family)
            before = profile_shares(
                dict(family.behaviour.train_profiles), PRE_SHIFT_AGGRESSIVE_PROBABILITY
            )
            traffic_shift = TrafficShift(profile_shares=shares)
            shares = before
        if shift.changes_weather:
            shift_friction = friction
            traffic_shift = TrafficShift(
                profile_shares=traffic_shift.profile_shares if traffic_shift else None,
                friction=friction,
            )
            friction = 1.0
    traffic = TrafficPlan(
        urban_rate_veh_h=spec.demand.urban_veh_per_h_per_approach,
        highway_density_veh_km_lane=spec.demand.highway_density_veh_per_km_per_lane,
        vehicle_mix=dict(spec.demand.vehicle_mix),
        profile_shares=shares,
        seed=spec.seed,
        friction=friction,
        shift=traffic_shift,
    )
    return EpisodeSetup(
        network_path=spec.network_path,
        route_edges=tuple(spec.route_edges),
        traffic=traffic,
        vtype_sampler=sampler,
        friction=friction,
        sumo_seed=spec.sumo_seed,
        warmup_s=spec.warmup_s,
        time_limit_s=spec.time_limit_s,
        shift_at_step=shift.at_step if live else None,
        shift_friction=shift_friction,
    )


def episode_source(family: str | FamilyConfig, network: str | None = None) -> EpisodeSource:
    """Episodes of a scenario family: ``(split, index) -> EpisodeInfo``.

    ``family`` is a family name, or a loaded (possibly shifted, see
    :func:`~arcrl_sumo.scenarios.shifts.apply_shift`) :class:`FamilyConfig`.
    """
    config = family if isinstance(family, FamilyConfig) else load_family(family)

    def source(split: str, index: int) -> EpisodeInfo:
        spec = sample_episode(config, split, index, network)
        return EpisodeInfo(
            setup=setup_from_spec(spec),
            network=spec.network,
            family=spec.family,
            split=spec.split,
            seed=spec.seed,
            spec=spec,
        )

    return source


def sensor_plan(episode: EpisodeInfo) -> tuple[SensorSettings, SensorSettings, int | None]:
    """Sensor settings before and after the episode's shift, and its control step.

    Weather (visibility, rain) acts on the sensors too. Without a mid-episode shift the
    sampled settings hold throughout; with one, nominal sensors until the shift step.
    """
    spec = episode.spec
    if spec is None:
        return NOMINAL, NOMINAL, None
    sampled = SensorSettings.from_samples(spec.sensors, spec.weather)
    shift = spec.shift
    if shift.at_step is None or not (shift.changes_sensors or shift.changes_weather):
        return sampled, sampled, None
    return NOMINAL, sampled, shift.at_step
