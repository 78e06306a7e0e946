"""From a scenario's episode spec to a co-simulation setup."""

from __future__ import annotations

from dataclasses import dataclass

from arcrl_sumo.env import EpisodeInfo, EpisodeSource
from arcrl_sumo.scenarios.behaviour import BEHAVIOURS_PATH, load_behaviours, vtype_attributes
from arcrl_sumo.scenarios.sampler import EpisodeSpec, load_family, sample_episode
from arcrl_sumo.sim.cosim import EpisodeSetup
from arcrl_sumo.sim.traffic import TrafficPlan


@dataclass(frozen=True)
class ProfileSampler:
    """Draws SUMO vType attributes for (vehicle class, behaviour profile) from the library."""

    behaviours_path: str = str(BEHAVIOURS_PATH)

    def __call__(self, vehicle_class: str, profile: str, rng) -> dict[str, str]:
        """One vType draw."""
        profiles = load_behaviours(self.behaviours_path)
        return vtype_attributes(vehicle_class, profiles[profile].sample(rng))


def setup_from_spec(spec: EpisodeSpec) -> EpisodeSetup:
    """The co-simulation setup of a sampled episode."""
    sampler = ProfileSampler()

    traffic = TrafficPlan(
        urban_rate_veh_h=spec.demand.urban_veh_per_h_per_approach,
        highway_density_veh_km_lane=spec.demand.highway_density_veh_per_km_per_lane,
        vehicle_mix=dict(spec.demand.vehicle_mix),
        profile_shares=dict(spec.behaviour.profile_shares),
        seed=spec.seed,
    )
    return EpisodeSetup(
        network_path=spec.network_path,
        route_edges=tuple(spec.route_edges),
        traffic=traffic,
        vtype_sampler=sampler,
        friction=spec.weather.friction,
        sumo_seed=spec.sumo_seed,
        warmup_s=spec.warmup_s,
        time_limit_s=spec.time_limit_s,
    )


def episode_source(family: str, network: str | None = None) -> EpisodeSource:
    """Episodes of a scenario family: ``(split, index) -> EpisodeInfo``."""
    config = load_family(family)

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
