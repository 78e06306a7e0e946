"""The gymnasium environment: observation, reward terms, cost channels, episode metrics.

One step is one 50 ms control cycle of :class:`~arcrl_sumo.sim.cosim.CoSimulation`. The
observation is a flat Box with a named layout (:data:`OBSERVATION_LAYOUT`); reward terms and
cost channels are named dicts in ``info`` (``info["reward_terms"]``, ``info["costs"]``),
never folded together: the reward is the sum of its terms, each cost has its own budget.

``terminated`` on a critical violation (collision, road departure, red-light running) or
route completion; ``truncated`` on the time limit, on standing still too long (stuck) or on
a SUMO error (``info["error"]``), after which the next ``reset`` works.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from functools import lru_cache

import gymnasium as gym
import numpy as np

from arcrl_sumo.contract import (
    AGENT_FIELDS,
    CONTROL_PERIOD_S,
    MAX_AGENTS,
    OBSERVATION_LAYOUT,
    OBSERVATION_SIZE,
    PREVIEW_M,
    STOP_HORIZON_M,
    action_bounds,
)
from arcrl_sumo.contract.observation import SCALAR_HEAD
from arcrl_sumo.perception import (
    NO_SIGNAL,
    NOMINAL,
    FusionStack,
    LaneEstimate,
    Perception,
    SensorSettings,
    SignalEstimate,
    Track,
)
from arcrl_sumo.perception.types import TruthPerception
from arcrl_sumo.sim.cosim import CoSimulation
from arcrl_sumo.sim.kernels import LANE_BAND_M, fill_observation, frenet_rows, leader_ttc
from arcrl_sumo.sim.roadmap import field_names, new_frozen
from arcrl_sumo.sim.world import CONTEXT_RADIUS_M, EpisodeSetup, World
from arcrl_sumo.vehicle import VehicleParams

TTC_RISK_S = 2.0
"""A time to collision below this is collision risk (cost) [s]."""

TTC_EXPOSURE_S = 1.5
"""Time spent below this TTC is TTC exposure (metric) [s]."""

JERK_LIMIT_MPS3 = 8.0
"""Jerk above this (longitudinal or lateral) is excessive (cost) [m/s^3]."""

FRENET_REACH_M = CONTEXT_RADIUS_M + 20.0
"""An agent's Frenet position is searched for along this much of the path on each side of
the ego (beyond the context radius: a path's arc is no shorter than its chord) [m]."""

PERCEPTION_MODES = ("fused", "truth")
"""``fused``: the onboard fusion stack (corruption applies); ``truth``: ground truth through
the same :class:`~arcrl_sumo.perception.Perception` interface (no noise, confidences 1)."""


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
        energy_kwh_per_km: Net traction energy per distance [kWh/km].
        lateral_jerk_p95: 95th percentile of |lateral jerk| [m/s^3].
        longitudinal_jerk_p95: 95th percentile of |longitudinal jerk| [m/s^3].
        min_ttc_s: Smallest time to collision with the leader [s].
        ttc_exposure_s: Time spent with TTC below TTC_EXPOSURE_S [s].
        outcome: completed, collision, road_departure, red_light, time_limit, stuck or error.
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
                :data:`PERCEPTION_MODES`).
        """
        if split not in ("train", "eval"):
            raise ValueError(f"split must be 'train' or 'eval', got {split!r}")
        if perception not in PERCEPTION_MODES:
            raise ValueError(f"perception must be one of {PERCEPTION_MODES}, got {perception!r}")
        self.perception_mode = perception
        self.fusion = FusionStack(NOMINAL) if perception == "fused" else None
        self.perception: Perception | None = None
        name = family if isinstance(family, str) else family.family
        self.family, self.network, self.split = name, network, split
        self.source = episode_source or _scenario_source(family, network)
        self.params = vehicle_params or VehicleParams()
        self.sim = CoSimulation(self.params, gui=gui)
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
        self._preview = np.asarray(PREVIEW_M, dtype=np.float64)
        self._index = 0
        self.episode: EpisodeInfo | None = None
        self.world: World | None = None

    # -- gymnasium ---------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode: ``seed`` (or ``options["index"]``) picks the episode index."""
        super().reset(seed=seed)
        if options and "index" in options:
            self._index = int(options["index"])
        elif seed is not None:
            self._index = int(seed)
        self.episode = self.source(self.split, self._index)
        self._index += 1
        self.metrics = EpisodeMetrics(
            network=self.episode.network, family=self.episode.family, seed=self.episode.seed
        )
        self._contacts: set[str] = set()
        self._departed = False
        self._prev_accel = (0.0, 0.0)
        self._energy0 = 0.0
        self._sensors_before, self._sensors_after, self._sensor_shift_step = _sensor_plan(
            self.episode
        )
        if self.fusion is not None:
            self.fusion.reset(self.episode.seed)
            self.fusion.set_settings(self._sensors_before)
        self.world = self.sim.reset(self.episode.setup)
        self.perception = self._perceive(self.world)
        self._agents_frenet = self._perceived_rows(self.world)
        self._truth_rows = None
        self._energy0 = self.world.ego.energy_j
        self._start_s = self.world.front_s_m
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
        self.perception = self._perceive(world)
        self._agents_frenet = self._perceived_rows(world)
        self._truth_rows = None
        ev = world.events
        costs, ttc = self._costs(world)
        rewards = self._rewards(world)
        self._update_metrics(world, ttc)
        critical = bool(ev.collision_with) or ev.road_departure or ev.red_light
        terminated = critical or ev.completed
        truncated = not terminated and (
            bool(ev.error) or ev.stuck or world.time_s >= self.episode.setup.time_limit_s
        )
        if terminated or truncated:
            self._finish(world, critical)
        reward = float(sum(rewards.values()))
        return (
            self._observation(world),
            reward,
            terminated,
            truncated,
            self._info(world, rewards, costs),
        )

    def close(self) -> None:
        """Stop SUMO."""
        self.sim.close()

    # -- observation -------------------------------------------------------------------

    def _observation(self, world: World) -> np.ndarray:
        ego, proj, path = world.ego, world.projection, self.sim.path
        seen = self.perception
        lane = seen.lane
        signal, light = world.signal, seen.signal
        stop = signal.stop
        # Map facts (from the route): is there a signal, must the route's movement yield
        # (a permissive "g" link is a map fact of the signal program), a stop sign.
        permissive = signal.state == "g"
        remaining = max(path.length_m - world.front_s_m, 0.0)
        limit = self.episode.setup.time_limit_s
        values = np.array(
            (
                ego.vx_mps,
                ego.vy_mps,
                ego.yaw_rate_rps,
                ego.ax_mps2,
                ego.ay_mps2,
                ego.steer_rad,
                world.speed_limit_mps,
                world.grade_rad,
                proj.lateral_m,
                proj.heading_error_rad,
                lane.left_m,
                lane.right_m,
                lane.confidence,
                lane.std_m,
                min(signal.distance_m, STOP_HORIZON_M),
                1.0 if stop is not None and stop.tls_id else 0.0,
                light.p_red,
                light.p_amber,
                light.p_green,
                1.0
                if stop is not None and ((stop.must_yield and not stop.tls_id) or permissive)
                else 0.0,
                1.0 if stop is not None and stop.stop_sign else 0.0,
                (stop.junction_s_m - stop.s_m) if stop is not None else 0.0,
                remaining / 1000.0,
                world.time_s / limit,
                seen.detection_range_m,
                1.0 if seen.camera_frame_lost else 0.0,
                light.confidence,
                # One Frenet row per track: the count without building lazy truth tracks.
                float(len(self._agents_frenet)),
            ),
            dtype=np.float64,
        )
        obs = np.zeros(OBSERVATION_SIZE, dtype=np.float32)
        # One compiled pass over the groups (they are contiguous in the layout): ego and
        # path offsets, preview points, lane to perception, agent rows.
        fill_observation(
            obs,
            values,
            SCALAR_HEAD.stop,
            self._preview,
            path.s_array,
            path.x_array,
            path.y_array,
            world.front_s_m,
            ego.x_m,
            ego.y_m,
            math.cos(ego.yaw_rad),
            math.sin(ego.yaw_rad),
            self._agents_frenet,
            OBSERVATION_LAYOUT["agents"].start,
            len(AGENT_FIELDS),
            MAX_AGENTS,
        )
        return obs

    def _perceive(self, world: World) -> Perception:
        """What the onboard stack reports this cycle (or the truth, in ``truth`` mode)."""
        ego, proj, path = world.ego, world.projection, self.sim.path
        half = 0.5 * path.width_at(proj.segment)
        signal = world.signal
        signal_truth = None
        if signal.stop is not None and signal.stop.tls_id and signal.state not in ("", "o", "O"):
            signal_truth = (signal.state, signal.distance_m)
        if self.fusion is None:
            return _truth_perception(world, half, signal_truth)
        _, _, heading_here = path.point_at(world.front_s_m)
        _, _, heading_ahead = path.point_at(world.front_s_m + 10.0)
        curvature = math.remainder(heading_ahead - heading_here, 2.0 * math.pi) / 10.0
        lane_truth = (half - proj.lateral_m, half + proj.lateral_m, curvature)
        return self.fusion.update(
            world.agents, ego.x_m, ego.y_m, ego.yaw_rad, lane_truth, signal_truth, CONTROL_PERIOD_S
        )

    def step_log(self) -> dict[str, float | int | bool]:
        """This step's record for the per-step log (``arcrl simulate --step-log``).

        One flat row: time, friction, shift flag, perception confidences and the mean SUMO
        vehicle parameters (decel, tau, speed factor) of the traffic around the ego.
        """
        world, seen, api = self.world, self.perception, self.sim.api
        decel, tau, factor = [], [], []
        for agent in world.agents:
            try:
                decel.append(api.vehicle.getDecel(agent.vehicle_id))
                tau.append(api.vehicle.getTau(agent.vehicle_id))
                factor.append(api.vehicle.getSpeedFactor(agent.vehicle_id))
            except Exception:  # left the simulation this step
                continue
        stds = [t.position_std_m for t in seen.tracks]
        return {
            "step": world.step,
            "time_s": round(world.time_s, 2),
            "friction": world.friction,
            "shifted": world.shifted,
            "speed_mps": world.ego.vx_mps,
            "lane_confidence": seen.lane.confidence,
            "signal_confidence": seen.signal.confidence,
            "tracks": len(seen.tracks),
            "track_std_mean_m": float(np.mean(stds)) if stds else 0.0,
            "camera_frame_lost": seen.camera_frame_lost,
            "detection_range_m": seen.detection_range_m,
            "traffic_decel_mean": float(np.mean(decel)) if decel else None,
            "traffic_tau_mean": float(np.mean(tau)) if tau else None,
            "traffic_speed_factor_mean": float(np.mean(factor)) if factor else None,
        }

    def _perceived_rows(self, world: World) -> np.ndarray:
        """Frenet rows of this cycle's perceived tracks (see :meth:`_frenet`).

        In ``truth`` mode the tracks are the agents themselves, so the rows come straight
        from ``world.agents`` (the numbers :func:`~arcrl_sumo.perception.truth_tracks` gives)
        and the lazy truth tracks are not built.
        """
        if self.fusion is None:
            return self._agent_rows(world)
        return self._frenet(world, self.perception.tracks)

    def _frenet(self, world: World, tracks: tuple[Track, ...]) -> np.ndarray:
        """Each track relative to the ego, nearest first, as an (n, 9) array.

        Rows are (s, d, v_s, v_d, heading, length, width, std, p): the first nine agent
        fields of the observation.
        """
        objects = np.array(
            [
                (
                    t.x_m,
                    t.y_m,
                    t.vx_mps,
                    t.vy_mps,
                    t.yaw_rad,
                    t.length_m,
                    t.width_m,
                    t.position_std_m,
                    t.existence,
                )
                for t in tracks
            ],
            dtype=np.float64,
        ).reshape(len(tracks), 9)
        return self._frenet_rows(world, objects, polar=False)

    def _agent_rows(self, world: World) -> np.ndarray:
        """Ground-truth Frenet rows of ``world.agents`` (as tracks with zero uncertainty)."""
        objects = world.agent_table
        if objects is None:  # a World built by hand
            agents = world.agents
            # Agent fields 1..6: x, y, yaw, speed, length, width (the kernel's polar layout).
            objects = np.array([a[1:7] for a in agents], dtype=np.float64).reshape(-1, 6)
        return self._frenet_rows(world, objects, polar=True)

    def _frenet_rows(self, world: World, objects: np.ndarray, polar: bool) -> np.ndarray:
        path, proj = self.sim.path, world.projection
        rows = np.empty((objects.shape[0], 9))
        frenet_rows(
            path.x_array,
            path.y_array,
            path.s_array,
            path.heading_array,
            objects,
            polar,
            FRENET_REACH_M,
            world.front_s_m - 0.5 * self.params.length_m,
            proj.lateral_m,
            world.ego.yaw_rad,
            rows,
        )
        return rows

    def frenet_reference(self, world: World, tracks: tuple[Track, ...]) -> list[tuple]:
        """Plain-Python form of the Frenet rows (the tests' reference for the kernel)."""
        path, proj, ego = self.sim.path, world.projection, world.ego
        rows = []
        origin_s = world.front_s_m - 0.5 * self.params.length_m
        two_pi = 2.0 * math.pi
        for track in tracks:
            s, lateral, segment = path.locate(track.x_m, track.y_m, origin_s, FRENET_REACH_M)
            heading = path.heading[segment]
            cos_h, sin_h = math.cos(heading), math.sin(heading)
            rows.append(
                (
                    s - origin_s,
                    lateral - proj.lateral_m,
                    cos_h * track.vx_mps + sin_h * track.vy_mps,
                    -sin_h * track.vx_mps + cos_h * track.vy_mps,
                    math.remainder(track.yaw_rad - ego.yaw_rad, two_pi),
                    track.length_m,
                    track.width_m,
                    track.position_std_m,
                    track.existence,
                )
            )
        in_lane = [r for r in rows if abs(r[1]) < LANE_BAND_M]
        lead = min((r for r in in_lane if r[0] > 0.0), key=lambda r: r[0], default=None)
        follow = max((r for r in in_lane if r[0] <= 0.0), key=lambda r: r[0], default=None)
        first = {id(lead): -2.0, id(follow): -1.0}
        rows.sort(key=lambda r: first.get(id(r), r[0] * r[0] + r[1] * r[1]))
        return rows

    # -- reward, costs, metrics ----------------------------------------------------------

    def _leader_ttc(self, world: World) -> float:
        return leader_ttc(
            self._truth_frenet(world), world.ego.vx_mps, self.params.length_m, self.params.width_m
        )

    def _truth_frenet(self, world: World) -> np.ndarray:
        """Ground-truth Frenet rows of the agents (for costs; columns as :meth:`_frenet`)."""
        if self.fusion is None:
            return self._agents_frenet
        if self._truth_rows is None:
            self._truth_rows = self._agent_rows(world)
        return self._truth_rows

    def _jerks(self, world: World) -> tuple[float, float]:
        ax, ay = world.ego.ax_mps2, world.ego.ay_mps2
        jerk = (
            (ax - self._prev_accel[0]) / CONTROL_PERIOD_S,
            (ay - self._prev_accel[1]) / CONTROL_PERIOD_S,
        )
        self._prev_accel = (ax, ay)
        return jerk

    def _costs(self, world: World) -> tuple[dict[str, float], float]:
        ev = world.events
        ttc = self._leader_ttc(world)
        self._jerk = self._jerks(world)
        risk = max(0.0, (TTC_RISK_S - ttc) / TTC_RISK_S) if math.isfinite(ttc) else 0.0
        costs = {
            "collision": 1.0 if ev.collision_with else 0.5 * risk,
            "road_departure": 1.0 if ev.road_departure else 0.0,
            "red_light": 1.0 if ev.red_light else 0.0,
            "jerk": 1.0 if max(abs(self._jerk[0]), abs(self._jerk[1])) > JERK_LIMIT_MPS3 else 0.0,
        }
        return costs, ttc

    def _rewards(self, world: World) -> dict[str, float]:
        progress = world.front_s_m - self._prev_s
        self._prev_s = world.front_s_m
        limit = max(world.speed_limit_mps, 1.0)
        speed = world.ego.vx_mps
        return {
            "progress": progress / 10.0,
            "speed": -0.02 * abs(speed - limit) / limit if speed > limit else 0.0,
            "lawful": -0.05 if speed > 1.1 * limit else 0.0,
            "comfort": -0.001 * (self._jerk[0] ** 2 + self._jerk[1] ** 2) / 100.0,
            "completion": 10.0 if world.events.completed else 0.0,
        }

    def _update_metrics(self, world: World, ttc: float) -> None:
        m, ev = self.metrics, world.events
        if ev.collision_with:  # (most steps: nothing to count)
            new = set(ev.collision_with) - self._contacts
            m.collisions += len(new)
            self._contacts |= set(ev.collision_with)
        if ev.road_departure and not self._departed:
            m.road_departures += 1
        self._departed = ev.road_departure
        m.signal_violations += int(ev.red_light)
        m.min_ttc_s = min(m.min_ttc_s, ttc)
        if ttc < TTC_EXPOSURE_S:
            m.ttc_exposure_s += CONTROL_PERIOD_S
        m._lon_jerk.append(abs(self._jerk[0]))
        m._lat_jerk.append(abs(self._jerk[1]))

    def _finish(self, world: World, critical: bool) -> None:
        m, ev = self.metrics, world.events
        m.distance_km = world.ego.distance_m / 1000.0
        m.travel_time_s = world.time_s
        if m.distance_km > 0.0:
            m.energy_kwh_per_km = (world.ego.energy_j - self._energy0) / 3.6e6 / m.distance_km
        if m._lon_jerk:
            m.longitudinal_jerk_p95 = float(np.percentile(m._lon_jerk, 95))
            m.lateral_jerk_p95 = float(np.percentile(m._lat_jerk, 95))
        m.completed = ev.completed and not critical
        if ev.collision_with:
            m.outcome = "collision"
        elif ev.road_departure:
            m.outcome = "road_departure"
        elif ev.red_light:
            m.outcome = "red_light"
        elif ev.completed:
            m.outcome = "completed"
        elif ev.error:
            m.outcome, m.error = "error", ev.error
        elif ev.stuck:
            m.outcome = "stuck"
        else:
            m.outcome = "time_limit"

    def _info(self, world: World, rewards: dict, costs: dict) -> dict:
        return {
            "reward_terms": rewards,
            "costs": costs,
            "events": world.events,
            "world": world,
            "path": self.sim.path,
            "episode": self.episode,
            "perception": self.perception,
            "metrics": self.metrics,
            "error": world.events.error,
        }


def _scenario_source(family, network: str | None) -> EpisodeSource:
    from arcrl_sumo.sim.episode import episode_source

    return episode_source(family, network)


def _truth_perception(world: World, half_width: float, signal_truth) -> Perception:
    """Ground truth through the perception interface (``perception="truth"``)."""
    lateral = world.projection.lateral_m
    signal = NO_SIGNAL if signal_truth is None else _truth_signal(signal_truth[0])
    lane = (half_width - lateral, half_width + lateral, 1.0, 0.0)
    return TruthPerception.of(
        world.agents, new_frozen(LaneEstimate, _LANE_FIELDS, lane), signal, CONTEXT_RADIUS_M
    )


_LANE_FIELDS = field_names(LaneEstimate)


@lru_cache(maxsize=64)
def _truth_signal(state: str) -> SignalEstimate:
    """The certain estimate of a signal state (immutable, so shared between steps)."""
    red = 1.0 if state in ("r", "u", "s") else 0.0
    amber = 1.0 if state in ("y", "Y") else 0.0
    return SignalEstimate(red, amber, 1.0 - red - amber, 1.0, True)


def _sensor_plan(episode: EpisodeInfo) -> tuple[SensorSettings, SensorSettings, int | None]:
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
