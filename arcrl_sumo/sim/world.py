"""The co-simulation's world types: an episode's setup and what each step reads back.

:class:`EpisodeSetup` describes one episode; :class:`World` is the ground truth after a step
(the ego, its projection on the route, the :class:`Agent` objects around it, the
:class:`SignalAhead` and the step's :class:`StepEvents`). Plain records, no SUMO: the loop
that fills them is :class:`~arcrl_sumo.sim.cosim.CoSimulation`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from arcrl_sumo.sim.roadmap import PathProjection, StopPoint
from arcrl_sumo.sim.traffic import TrafficPlan, VTypeSampler
from arcrl_sumo.vehicle import VehicleState

EGO_ID = "ego"
CONTEXT_RADIUS_M = 70.0
"""Radius of the agents the ego tracks [m]."""


@dataclass(frozen=True)
class EpisodeSetup:
    """Everything the co-simulation needs to run one episode.

    Attributes:
        network_path: The ``.net.xml``.
        route_edges: The ego's route.
        traffic: Background traffic plan.
        vtype_sampler: Draws SUMO vType attributes for (class, profile).
        friction: Tyre-road friction coefficient of the ego [-].
        sumo_seed: SUMO's --seed.
        warmup_s: Background traffic simulated before the ego enters [s].
        time_limit_s: Episode time limit after the ego enters [s].
        start_offset_m: Ego front bumper position on its first edge at the start [m].
        start_speed_mps: Ego speed at the start [m/s]; None for half the speed limit.
        shift_at_step: Control step of the unannounced mid-episode shift, or None; there
            the ego's friction becomes ``shift_friction`` and the traffic applies its
            ``traffic.shift``.
        shift_friction: Tyre-road friction after the shift (None: unchanged) [-].
    """

    network_path: str
    route_edges: tuple[str, ...]
    traffic: TrafficPlan
    vtype_sampler: VTypeSampler
    friction: float = 1.0
    sumo_seed: int = 0
    warmup_s: float = 30.0
    time_limit_s: float = 900.0
    start_offset_m: float = 15.0
    start_speed_mps: float | None = None
    shift_at_step: int | None = None
    shift_friction: float | None = None


class Agent(NamedTuple):
    """A background vehicle near the ego (ground truth; a tuple: cheap to build per step).

    Attributes:
        vehicle_id: SUMO id.
        x: Centre easting [m].
        y: Centre northing [m].
        yaw: Heading [rad].
        speed: Speed [m/s].
        length: Length [m].
        width: Width [m].
        vehicle_type: SUMO vType id.
        lane_id: SUMO lane (or internal lane) it is on; "" where unknown.
        lane_position_m: Its front bumper's position along that lane [m].
    """

    vehicle_id: str
    x: float
    y: float
    yaw: float
    speed: float
    length: float
    width: float
    vehicle_type: str
    lane_id: str = ""
    lane_position_m: float = 0.0


@dataclass(frozen=True)
class StepEvents:
    """What happened in one step.

    Attributes:
        collision_with: Ids of vehicles in contact with the ego (SUMO or box overlap).
        road_departure_m: How far the ego's worst corner is beyond the road edge [m].
        road_departure: The ego left the drivable road.
        red_light: The ego's front crossed a stop line on red.
        completed: The ego reached the end of its route.
        stuck: The ego stood still for too long (not at a red light).
        error: A SUMO error message that ended the episode, or "".
    """

    collision_with: tuple[str, ...] = ()
    road_departure_m: float = 0.0
    road_departure: bool = False
    red_light: bool = False
    completed: bool = False
    stuck: bool = False
    error: str = ""


@dataclass(frozen=True)
class SignalAhead:
    """The next stop line on the route and its control.

    Attributes:
        distance_m: From the ego's front bumper to the stop line [m].
        state: Current link state at a signal (SUMO char: r, y, G, g, ...), "" if none.
        stop: The stop point, or None past the last junction.
    """

    distance_m: float
    state: str
    stop: StopPoint | None


@dataclass(frozen=True)
class World:
    """Ground truth after a step, for observation, reward, costs and metrics.

    Attributes:
        time_s: Time since the ego entered [s].
        ego: The ego vehicle state.
        projection: Ego pose relative to the reference path.
        front_s_m: Arc length of the ego's front bumper along the path [m].
        speed_limit_mps: Speed limit of the ego's lane [m/s].
        grade_rad: Road slope under the ego [rad].
        agents: Vehicles within the context radius.
        signal: The next stop line ahead.
        events: This step's events.
        step: Control steps since the ego entered.
        friction: Tyre-road friction of the ego this step [-].
        shifted: The mid-episode shift has happened (at or before this step).
        agent_table: The agents' (x, y, yaw, speed, length, width) as an (n, 6) array, row
            k for ``agents[k]`` (None where a World is built by hand).
        routes: The route of each background vehicle by id (SUMO edges; None where a World
            is built by hand): ground truth a privileged expert may read.
        signal_states: SUMO's red-yellow-green string, one char a link, of the traffic
            lights at the next stop and at the junction the front is in, by light id (None
            where a World is built by hand).
    """

    time_s: float
    ego: VehicleState
    projection: PathProjection
    front_s_m: float
    speed_limit_mps: float
    grade_rad: float
    agents: tuple[Agent, ...]
    signal: SignalAhead
    events: StepEvents = field(default_factory=StepEvents)
    step: int = 0
    friction: float = 1.0
    shifted: bool = False
    agent_table: np.ndarray | None = field(default=None, compare=False, repr=False)
    routes: Mapping[str, tuple[str, ...]] | None = field(default=None, compare=False, repr=False)
    signal_states: Mapping[str, str] | None = None
