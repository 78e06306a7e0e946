"""The expert driver: IDM with signal and yield handling, Stanley path tracking.

Longitudinal: the intelligent driver model behind the leader or a virtual leader at the
stop line (red, amber it can stop for, a stop sign not yet served, a yield with conflicting
traffic, no room beyond the junction). Lateral: a Stanley controller at the front with a
curvature feed-forward, tracking a line shifted outwards in tight turns so that the rear
does not cut the corner.

Gap acceptance knows each vehicle's way through the junction: from its lane and route, the
movement it takes and where that meets the ego's path (:mod:`arcrl_sumo.sim.conflicts`),
and so when it gets there; a red light for that movement keeps it away. A vehicle whose
lane is not known is extrapolated along its heading (or its circle when turning). Gap
acceptance goes on inside a junction until the ego could no longer stop before the
conflict (vehicles too far away to see from the stop line arrive while it crosses); at a
permissive signal it drives in to SUMO's own waiting point for the turn (an internal
junction) where the conflict lies beyond it, as drivers turning left do, and clears the
junction when its signal ends. With right of way it still brakes for a vehicle that is not
giving way (one that cannot stop before the conflict point, or is not slowing down on its
way there). Already in the way of a vehicle crossing from the side inside a junction, it
clears it briskly; in the way of one coming head-on or crossing ahead of its front, it
stays where it is.

For the route's lane changes the expert keeps to the entry lane until the target lane has a
gap, then moves across within a few seconds; without a gap it waits before the end of the
edge, or behind the tail of a queue standing in the target lane (beside the queue no gap
opens while it moves a few metres a cycle; behind it, the room to the tail is the move's).
A gap is room behind for a vehicle of the target lane to brake to the ego's speed once the
ego reaches into its lane (from then on the co-simulation has it follow the ego; while the
ego is slow and not yet across, it has one stop behind the ego to let it in). Inside a
junction it stops short of a standing vehicle's footprint even while it clears the way of
one crossing from the side.

It tracks the path, follows leaders and obeys signals from the observation (through
:func:`arcrl_sumo.contract.decode`); its gap acceptance (yield points, lane changes) reads the
tracked agents' positions from ``context.world`` (a privileged demonstrator, as is usual
for behavioural cloning). It is the sanity check that scenarios are solvable.
"""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.contract import CONTROL_PERIOD_S, StepContext, decode
from arcrl_sumo.control.base import Controller, register
from arcrl_sumo.control.expert.gaps import GapAcceptance
from arcrl_sumo.control.expert.lane_change import LaneChanges
from arcrl_sumo.control.expert.lateral import PathTracking
from arcrl_sumo.control.expert.longitudinal import LongitudinalControl
from arcrl_sumo.control.expert.state import EpisodeState
from arcrl_sumo.vehicle import VehicleParams


@register("expert")
class ExpertController(
    LongitudinalControl, PathTracking, GapAcceptance, LaneChanges, EpisodeState, Controller
):
    """IDM + stop lines + gap acceptance + pure pursuit.

    Attributes:
        time_headway_s: IDM desired time headway [s].
        min_gap_m: IDM standstill gap [m].
        max_accel_mps2: IDM maximum acceleration [m/s^2].
        comfort_decel_mps2: IDM comfortable deceleration [m/s^2].
        lateral_accel_mps2: Speed in curves keeps lateral acceleration below this [m/s^2].
        accepted_gap_s: Margin between the ego clearing a conflict point and a conflicting
            vehicle reaching it [s].
        lead_s: Steering feed-forward looks this far ahead in time [s].
        window_m: Path length over which the feed-forward curvature is measured [m].
        lateral_gain: Stanley gain on the lateral error [-].
    """

    def __init__(
        self,
        time_headway_s: float = 1.5,
        min_gap_m: float = 3.0,
        max_accel_mps2: float = 1.5,
        comfort_decel_mps2: float = 2.5,
        lateral_accel_mps2: float = 1.6,
        accepted_gap_s: float = 1.5,
        lead_s: float = 0.0,
        window_m: float = 1.5,
        lateral_gain: float = 1.5,
        params: VehicleParams | None = None,
    ) -> None:
        """Set the driver's parameters."""
        self.lead_s = lead_s
        self.window_m = window_m
        self.lateral_gain = lateral_gain
        self.params = params or VehicleParams()
        self.time_headway_s = time_headway_s
        self.min_gap_m = min_gap_m
        self.max_accel_mps2 = max_accel_mps2
        self.comfort_decel_mps2 = comfort_decel_mps2
        self.lateral_accel_mps2 = lateral_accel_mps2
        self.accepted_gap_s = accepted_gap_s
        self._diag: dict[str, float] = {}
        self._reset_state()
        self._network: str | None = None

    def reset(self, episode) -> None:
        """Forget the previous episode's waiting state."""
        self._reset_state()
        setup = getattr(episode, "setup", None)
        self._network = getattr(setup, "network_path", None)

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """IDM acceleration and pure-pursuit steering rate."""
        obs = decode(observation)
        if context is not None:
            self._path = context.path
        ego, path, stop, agents = obs["ego"], obs["path"], obs["stop"], obs["agents"]
        v = float(ego[0])
        steer = float(ego[5])
        limit = float(ego[6])
        points = path[2:].reshape(-1, 2)
        world = context.world if context is not None else None
        self._odometer += v * CONTROL_PERIOD_S

        # The route's lane changes: the expert stays in the entry lane until the target lane
        # has a gap, then moves across over a few seconds (not over the path's blend).
        change_offset, change_slope, change_hold = 0.0, 0.0, math.inf
        if world is not None and self._path is not None:
            change_offset, change_slope, change_hold = self._lane_change(world, v, agents)

        offset, alongside_v = self._tracked_offset(agents, points, change_offset)
        target, rate, heading_error = self._steering(path, points, v, steer, offset, change_slope)
        desired = self._desired_speed(points, v, limit, heading_error, alongside_v)
        gap, leader_v = self._leader(agents, v)
        leader_gap = gap

        stop_distance, junction_length, signalised, hold_at, yielding = self._line_hold(stop, v)
        if world is not None:
            self._track_accelerations(world)
        hold_at = self._approach_hold(
            world, stop_distance, signalised, yielding, hold_at, v, desired
        )
        in_junction_hold, hurry = self._inside_hold(world, v, desired)
        hold_at = self._box_hold(hold_at, stop_distance, junction_length, gap, leader_v)
        gap, leader_v, hold_at = self._virtual_leader(
            gap, leader_v, hold_at, stop_distance, change_hold, in_junction_hold
        )
        self._count_wait(v, hold_at)
        accel = self._acceleration(v, desired, gap, leader_v, hurry, in_junction_hold, leader_gap)
        finite = _finite_or_minus_one
        self._diag = {
            "desired_speed": desired,
            "gap": finite(gap),
            "hold": float(math.isfinite(hold_at)),
            "steer_target": target,
            "leader_gap": finite(leader_gap),
            "line_hold": finite(hold_at),
            "junction_hold": finite(in_junction_hold),
            "change_hold": finite(change_hold),
            "change_offset": change_offset,
        }
        return np.array([rate, accel], dtype=np.float32)

    def diagnostics(self) -> dict[str, float]:
        """Why the expert does what it does this step.

        Desired speed [m/s]; gap to the (virtual) leader [m]; hold flag; steering target
        [rad]; the gap to the vehicle ahead alone [m]; the distances ahead it holds at, for
        a stop line (or gap acceptance before it), for a conflict inside the junction, and
        for a gap before the route's lane change [m]; the lane-change offset of the tracked
        line [m]. Distances are -1 where there is none.
        """
        return dict(self._diag)


def _finite_or_minus_one(value: float) -> float:
    return value if math.isfinite(value) else -1.0
