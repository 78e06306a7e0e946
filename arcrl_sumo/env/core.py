"""The gymnasium environment: one step is one 50 ms control cycle of the co-simulation.

The observation is a flat Box with a named layout
(:data:`~arcrl_sumo.contract.OBSERVATION_LAYOUT`, filled by :mod:`.observation`); reward
terms and cost channels are named dicts in ``info`` (``info["reward_terms"]``,
``info["costs"]``, from :mod:`.rewards`), never folded together: the reward is the sum of
its terms, each cost has its own budget. ``info["context"]`` is the typed
:class:`~arcrl_sumo.contract.StepContext` that the runner hands to the controller.

``terminated`` on a critical violation (collision, road departure, red-light running) or
route completion; ``truncated`` on the time limit, on standing still too long (stuck) or on
a SUMO error (``info["error"]``), after which the next ``reset`` works.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from arcrl_sumo.contract import OBSERVATION_SIZE, StepContext, action_bounds
from arcrl_sumo.env.episode import EpisodeInfo, EpisodeSource, sensor_plan
from arcrl_sumo.env.metrics import MetricsRecorder
from arcrl_sumo.env.observation import PERCEPTION_MODES, ObservationFiller
from arcrl_sumo.env.rewards import JerkMeter, costs, rewards
from arcrl_sumo.perception import NOMINAL, FusionStack, Perception
from arcrl_sumo.sim.cosim import CoSimulation
from arcrl_sumo.sim.traffic import traffic_parameter_means
from arcrl_sumo.sim.world import World
from arcrl_sumo.vehicle import VehicleParams


class DriveEnv(gym.Env):
    """Drive a sampled route through SUMO traffic (gymnasium API)."""

    metadata = {"render_modes": []}  # noqa: RUF012 - gymnasium's convention

    def __init__(
        self,
        family="nominal-urban",
        network: str | None = None,
        split: str = "train",
        episode_source: EpisodeSource | None = None,
        vehicle_params: VehicleParams | None = None,
        gui: bool = False,
        perception: str = "fused",
    ) -> None:
        """Create the environment.

        Args:
            family: Scenario family (``scenarios/<family>.yaml``), or a loaded (possibly
                shifted) ``FamilyConfig``.
            network: Network name; None samples networks of the family.
            split: ``train`` or ``eval`` (disjoint seed ranges).
            episode_source: Overrides the scenario sampler (tests, custom setups).
            vehicle_params: Ego parameters (default: the documented mid-size car).
            gui: Run sumo-gui through traci (same code path).
            perception: ``fused`` (the onboard fusion stack) or ``truth`` (see
                :data:`~arcrl_sumo.env.observation.PERCEPTION_MODES`).
        """
        if split not in ("train", "eval"):
            raise ValueError(f"split must be 'train' or 'eval', got {split!r}")
        if perception not in PERCEPTION_MODES:
            raise ValueError(f"perception must be one of {PERCEPTION_MODES}, got {perception!r}")
        self.perception_mode = perception
        self.fusion = FusionStack(NOMINAL) if perception == "fused" else None
        name = family if isinstance(family, str) else family.family
        self.family, self.network, self.split = name, network, split
        self.source = episode_source or _scenario_source(family, network)
        self.params = vehicle_params or VehicleParams()
        self.sim = CoSimulation(self.params, gui=gui)
        self.filler = ObservationFiller(self.params, self.fusion)
        low, high = action_bounds(self.params)
        self.action_space = gym.spaces.Box(
            low=np.array(low, dtype=np.float32),
            high=np.array(high, dtype=np.float32),
            dtype=np.float32,
        )
        self._action_low = tuple(float(v) for v in self.action_space.low)
        self._action_high = tuple(float(v) for v in self.action_space.high)
        self.observation_space = gym.spaces.Box(
            -np.inf, np.inf, shape=(OBSERVATION_SIZE,), dtype=np.float32
        )
        self._index = 0
        self.episode: EpisodeInfo | None = None
        self.world: World | None = None

    @property
    def perception(self) -> Perception | None:
        """What perception reported this cycle."""
        return self.filler.perception

    @property
    def metrics(self):
        """The current episode's :class:`~arcrl_sumo.env.metrics.EpisodeMetrics`."""
        return self.recorder.metrics

    # -- gymnasium ---------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode: ``seed`` (or ``options["index"]``) picks the episode index."""
        super().reset(seed=seed)
        if options and "index" in options:
            self._index = int(options["index"])
        elif seed is not None:
            self._index = int(seed)
        self.episode = episode = self.source(self.split, self._index)
        self._index += 1
        self.recorder = MetricsRecorder(
            episode.network, episode.family, episode.seed, self.params.mass_kg
        )
        self.jerk = JerkMeter()
        self._sensors_before, self._sensors_after, self._sensor_shift_step = sensor_plan(episode)
        if self.fusion is not None:
            self.fusion.reset(episode.seed)
            self.fusion.set_settings(self._sensors_before)
        self.world = self.sim.reset(episode.setup)
        self.filler.update(self.world, self.sim.path)
        self.recorder.start(self.world)
        self._prev_s = self.world.front_s_m
        return self._observation(self.world), self._info(self.world, {}, {})

    def step(self, action):
        """One 50 ms control cycle."""
        steer_rate, accel = float(action[0]), float(action[1])
        if not (math.isfinite(steer_rate) and math.isfinite(accel)):
            raise ValueError(f"action must be finite, got {tuple(action)}")
        low, high = self._action_low, self._action_high
        world = self.sim.step(
            (min(max(steer_rate, low[0]), high[0]), min(max(accel, low[1]), high[1]))
        )
        self.world = world
        if self.fusion is not None and world.step == self._sensor_shift_step:
            self.fusion.set_settings(self._sensors_after)
        self.filler.update(world, self.sim.path)
        ev = world.events
        ttc = self.filler.leader_ttc(world, self.sim.path)
        jerk = self.jerk(world.ego)
        step_costs = costs(ev, ttc, jerk)
        terms = rewards(world, world.front_s_m - self._prev_s, jerk)
        self._prev_s = world.front_s_m
        self.recorder.step(world, ttc, jerk, step_costs)
        critical = bool(ev.collision_with) or ev.road_departure or ev.red_light
        terminated = critical or ev.completed
        truncated = not terminated and (
            bool(ev.error) or ev.stuck or world.time_s >= self.episode.setup.time_limit_s
        )
        if terminated or truncated:
            self.recorder.finish(world, critical)
        reward = float(sum(terms.values()))
        return (
            self._observation(world),
            reward,
            terminated,
            truncated,
            self._info(world, terms, step_costs),
        )

    def close(self) -> None:
        """Stop SUMO."""
        self.sim.close()

    # -- observation, info, step log ---------------------------------------------------

    def _observation(self, world: World) -> np.ndarray:
        return self.filler.observation(world, self.sim.path, self.episode.setup.time_limit_s)

    def _info(self, world: World, terms: dict, step_costs: dict) -> dict:
        perception = self.filler.perception
        return {
            "context": StepContext(world, self.sim.path, perception, self.episode),
            "reward_terms": terms,
            "costs": step_costs,
            "events": world.events,
            "world": world,
            "path": self.sim.path,
            "episode": self.episode,
            "perception": perception,
            "metrics": self.recorder.metrics,
            "error": world.events.error,
        }

    def step_log(self) -> dict[str, float | int | bool]:
        """This step's record for the per-step log (``arcrl simulate --step-log``).

        One flat row: time, friction, shift flag, speed and steering angle, perception
        confidences and the mean SUMO vehicle parameters (decel, tau, speed factor) of the
        traffic around the ego.
        """
        world, seen = self.world, self.filler.perception
        decel, tau, factor = traffic_parameter_means(self.sim.api, world.agents)
        stds = [t.position_std_m for t in seen.tracks]
        return {
            "step": world.step,
            "time_s": round(world.time_s, 2),
            "friction": world.friction,
            "shifted": world.shifted,
            "speed_mps": world.ego.vx_mps,
            "steer_rad": world.ego.steer_rad,
            "lane_confidence": seen.lane.confidence,
            "signal_confidence": seen.signal.confidence,
            "tracks": len(seen.tracks),
            "track_std_mean_m": float(np.mean(stds)) if stds else 0.0,
            "camera_frame_lost": seen.camera_frame_lost,
            "detection_range_m": seen.detection_range_m,
            "traffic_decel_mean": decel,
            "traffic_tau_mean": tau,
            "traffic_speed_factor_mean": factor,
        }


def _scenario_source(family, network: str | None) -> EpisodeSource:
    from arcrl_sumo.env.episode import episode_source

    return episode_source(family, network)
