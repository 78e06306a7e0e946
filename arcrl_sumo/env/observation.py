"""Observation filling: from the world and what perception reports to the flat vector.

The layout is :data:`~arcrl_sumo.contract.OBSERVATION_LAYOUT`. Its scalar entries are
packed by name (:data:`~arcrl_sumo.contract.observation.SCALAR_NAMES`), the preview points
and the agents' Frenet rows by one compiled pass (:func:`~arcrl_sumo.sim.kernels.
fill_observation`).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from arcrl_sumo.contract import (
    AGENT_FIELDS,
    CONTROL_PERIOD_S,
    MAX_AGENTS,
    OBSERVATION_LAYOUT,
    OBSERVATION_SIZE,
    PREVIEW_M,
    STOP_HORIZON_M,
)
from arcrl_sumo.contract.observation import SCALAR_HEAD, SCALAR_NAMES
from arcrl_sumo.perception import NO_SIGNAL, LaneEstimate, Perception, SignalEstimate, Track
from arcrl_sumo.perception.types import FusedPerception, TruthPerception
from arcrl_sumo.sim.kernels import fill_observation, frenet_rows, leader_ttc
from arcrl_sumo.sim.roadmap import field_names, new_frozen
from arcrl_sumo.sim.world import CONTEXT_RADIUS_M, World

FRENET_REACH_M = CONTEXT_RADIUS_M + 20.0
"""An agent's Frenet position is searched for along this much of the path on each side of
the ego (beyond the context radius: a path's arc is no shorter than its chord) [m]."""

_BOX_COLUMNS = np.array([0, 1, 2, 4, 5])
"""The agent table's x, y, yaw, length and width: the boxes the sensor models take."""

PERCEPTION_MODES = ("fused", "truth")
"""``fused``: the onboard fusion stack (corruption applies); ``truth``: ground truth through
the same :class:`~arcrl_sumo.perception.Perception` interface (no noise, confidences 1)."""


def scalar_values(world: World, path, seen: Perception, tracks: int, time_limit_s: float):
    """The observation's scalar entries by name (:data:`SCALAR_NAMES` order).

    Args:
        world: This cycle's world.
        path: The reference path.
        seen: What perception reports.
        tracks: Number of perceived tracks.
        time_limit_s: The episode's time limit [s].
    """
    ego, proj = world.ego, world.projection
    lane, signal, light = seen.lane, world.signal, seen.signal
    stop = signal.stop
    # Map facts (from the route): is there a signal, must the route's movement yield
    # (a permissive "g" link is a map fact of the signal program), a stop sign.
    permissive = signal.state == "g"
    remaining = max(path.length_m - world.front_s_m, 0.0)
    return {
        "ego.vx_mps": ego.vx_mps,
        "ego.vy_mps": ego.vy_mps,
        "ego.yaw_rate_rps": ego.yaw_rate_rps,
        "ego.ax_mps2": ego.ax_mps2,
        "ego.ay_mps2": ego.ay_mps2,
        "ego.steer_rad": ego.steer_rad,
        "ego.speed_limit_mps": world.speed_limit_mps,
        "ego.grade_rad": world.grade_rad,
        "path.lateral_m": proj.lateral_m,
        "path.heading_error_rad": proj.heading_error_rad,
        "lane.left_boundary_m": lane.left_m,
        "lane.right_boundary_m": lane.right_m,
        "lane.lane_confidence": lane.confidence,
        "lane.lane_std_m": lane.std_m,
        "stop.distance_m": min(signal.distance_m, STOP_HORIZON_M),
        "stop.is_signal": 1.0 if stop is not None and stop.tls_id else 0.0,
        "stop.p_red": light.p_red,
        "stop.p_amber": light.p_amber,
        "stop.p_green": light.p_green,
        "stop.must_yield": 1.0
        if stop is not None and ((stop.must_yield and not stop.tls_id) or permissive)
        else 0.0,
        "stop.stop_sign": 1.0 if stop is not None and stop.stop_sign else 0.0,
        "stop.junction_length_m": (stop.junction_s_m - stop.s_m) if stop is not None else 0.0,
        "route.remaining_km": remaining / 1000.0,
        "route.time_fraction": world.time_s / time_limit_s,
        "perception.detection_range_m": seen.detection_range_m,
        "perception.camera_frame_lost": 1.0 if seen.camera_frame_lost else 0.0,
        "perception.signal_confidence": light.confidence,
        # One Frenet row per track: the count without building lazy truth tracks.
        "perception.tracks": float(tracks),
    }


class ObservationFiller:
    """Perception, Frenet rows of the tracks and the observation vector of one episode.

    Attributes:
        fusion: The onboard fusion stack (None in ``truth`` mode).
        perception: What perception reported this cycle.
        rows: This cycle's Frenet rows of the perceived tracks (n, 9).
    """

    def __init__(self, params, fusion) -> None:
        """For the ego ``params``, with the fusion stack (or None: ground truth)."""
        self.params = params
        self.fusion = fusion
        self.perception: Perception | None = None
        self.rows = np.empty((0, 9))
        self._truth_rows: np.ndarray | None = None
        self._preview = np.asarray(PREVIEW_M, dtype=np.float64)

    def update(self, world: World, path) -> None:
        """This cycle's perception and track rows."""
        self.perception = self._perceive(world, path)
        self.rows = self._perceived_rows(world, path)
        self._truth_rows = None

    def observation(self, world: World, path, time_limit_s: float) -> np.ndarray:
        """The observation vector of this cycle."""
        ego = world.ego
        named = scalar_values(world, path, self.perception, len(self.rows), time_limit_s)
        values = np.array([named[name] for name in SCALAR_NAMES], dtype=np.float64)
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
            self.rows,
            OBSERVATION_LAYOUT["agents"].start,
            len(AGENT_FIELDS),
            MAX_AGENTS,
        )
        return obs

    def leader_ttc(self, world: World, path) -> float:
        """Ground-truth time to collision with the leader (for costs and metrics) [s]."""
        rows = self.rows if self.fusion is None else self._truth(world, path)
        return leader_ttc(rows, world.ego.vx_mps, self.params.length_m, self.params.width_m)

    def _truth(self, world: World, path) -> np.ndarray:
        """Ground-truth Frenet rows of the agents (built once a cycle, when asked for)."""
        if self._truth_rows is None:
            self._truth_rows = self._agent_rows(world, path)
        return self._truth_rows

    def _perceive(self, world: World, path) -> Perception:
        """What the onboard stack reports this cycle (or the truth, in ``truth`` mode)."""
        ego, proj = world.ego, world.projection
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
        table = world.agent_table
        boxes = None if table is None else table.take(_BOX_COLUMNS, axis=1)  # C order
        return self.fusion.update(
            world.agents,
            ego.x_m,
            ego.y_m,
            ego.yaw_rad,
            lane_truth,
            signal_truth,
            CONTROL_PERIOD_S,
            boxes=boxes,
        )

    def _perceived_rows(self, world: World, path) -> np.ndarray:
        """Frenet rows of this cycle's perceived tracks (see :meth:`_frenet`).

        In ``truth`` mode the tracks are the agents themselves, so the rows come straight
        from ``world.agents`` (the numbers :func:`~arcrl_sumo.perception.truth_tracks` gives)
        and the lazy truth tracks are not built.
        """
        if self.fusion is None:
            return self._agent_rows(world, path)
        seen = self.perception
        if isinstance(seen, FusedPerception):  # the tracker's arrays, no Track objects
            return self._frenet_rows(world, path, seen.track_rows, polar=False)
        return self._frenet(world, path, seen.tracks)

    def _frenet(self, world: World, path, tracks: tuple[Track, ...]) -> np.ndarray:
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
        return self._frenet_rows(world, path, objects, polar=False)

    def _agent_rows(self, world: World, path) -> np.ndarray:
        """Ground-truth Frenet rows of ``world.agents`` (as tracks with zero uncertainty)."""
        objects = world.agent_table
        if objects is None:  # a World built by hand
            agents = world.agents
            # Agent fields 1..6: x, y, yaw, speed, length, width (the kernel's polar layout).
            objects = np.array([a[1:7] for a in agents], dtype=np.float64).reshape(-1, 6)
        return self._frenet_rows(world, path, objects, polar=True)

    def _frenet_rows(self, world: World, path, objects: np.ndarray, polar: bool) -> np.ndarray:
        proj = world.projection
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
