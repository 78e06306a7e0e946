"""The co-simulation loop: SUMO traffic around an ego driven by our vehicle model.

Each control cycle (50 ms): the ego model steps under the final action, its pose is pushed
into SUMO (``moveToXY`` with ``keepRoute=3``: keep the route, exact pose; SUMO's x, y is the
front bumper and its angle is degrees clockwise from north; ``setPreviousSpeed`` so SUMO
reports the right speed), background demand is inserted, SUMO steps, and the world is read
back: nearby vehicles, the signal ahead, and this step's events.

The records it fills are in :mod:`arcrl_sumo.sim.world`, the give-way of SUMO's traffic to
the ego in :mod:`arcrl_sumo.sim.giveway`, the per-step events in :mod:`arcrl_sumo.sim.events`.
"""

from __future__ import annotations

import contextlib
import math
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from traci import constants as tc

from arcrl_sumo.contract import CONTROL_PERIOD_S
from arcrl_sumo.networks.graph import load_graph
from arcrl_sumo.sim.events import EventDetector, sumo_collisions
from arcrl_sumo.sim.giveway import GiveWay
from arcrl_sumo.sim.kernels import warm_up as warm_up_kernels
from arcrl_sumo.sim.roadmap import (
    PathProjection,
    ReferencePath,
    StopPoint,
    drivable_area,
    field_names,
    load_net,
    new_frozen,
)
from arcrl_sumo.sim.session import SumoError, SumoSession
from arcrl_sumo.sim.traffic import (
    EGO_TYPE,
    MOTORWAY_MIN_SPEED_MPS,
    TrafficManager,
    write_vtypes,
)
from arcrl_sumo.sim.world import (
    CONTEXT_RADIUS_M,
    EGO_ID,
    Agent,
    EpisodeSetup,
    SignalAhead,
    StepEvents,
    World,
)
from arcrl_sumo.vehicle import VehicleModel, VehicleParams, VehicleState

CONTEXT_MARGIN_M = 0.01
"""SUMO measures the context radius from the ego's front bumper to the other's front
bumper: the subscription reaches the radius plus the ego's centre-to-front reach, plus the
farthest a footprint point of the episode's vTypes lies from its centre, plus this [m]."""

INSERTION_CLEAR_UPSTREAM_M = 120.0
"""Background vehicles this close to the end of a motorway edge feeding the ego's first edge
are removed when the ego is inserted [m]."""

ROUTE_WINDOW_M = 400.0
"""SUMO holds the ego's route from its current edge this far ahead (at least 3 edges), and
gets the next window as the ego enters each edge: ``moveToXY`` matches the position against
every lane of the route, so a whole 5 km route costs tens of microseconds per step [m]."""

_POSITION, _ANGLE, _SPEED, _TYPE = tc.VAR_POSITION, tc.VAR_ANGLE, tc.VAR_SPEED, tc.VAR_TYPE
_LANE, _LANE_POSITION = tc.VAR_LANE_ID, tc.VAR_LANEPOSITION
_VARIABLES = (_POSITION, _ANGLE, _SPEED, _TYPE, _LANE, _LANE_POSITION)

_WORLD_FIELDS = field_names(World)
_NO_AGENTS = np.zeros((0, 6))
_SIGNAL_FIELDS = field_names(SignalAhead)


class CoSimulation:
    """One episode at a time of SUMO + ego; one instance per process."""

    def __init__(self, vehicle_params: VehicleParams | None = None, gui: bool = False) -> None:
        """Create the co-simulation (SUMO starts at :meth:`reset`)."""
        self.session = SumoSession(gui=gui)
        warm_up_kernels()  # JIT/cache loading here, not inside the first control cycles
        self.params = vehicle_params or VehicleParams()
        self.model = VehicleModel(self.params)
        self.api = None
        self._tmp = tempfile.TemporaryDirectory(prefix="arcrl_sumo_")
        self._type_dims: dict[str, tuple[float, float]] = {}
        self._lane_split: dict[str, tuple[str, int]] = {}  # lane id -> (edge id, index)
        self._projected: tuple[VehicleState, PathProjection] | None = None
        self.setup: EpisodeSetup | None = None
        self.path: ReferencePath | None = None

    # -- episode ---------------------------------------------------------------------

    def reset(self, setup: EpisodeSetup) -> World:
        """Start SUMO for an episode, warm the traffic up, insert the ego.

        Raises:
            SumoError: if SUMO fails or the ego cannot be inserted.
        """
        self.setup = setup
        net = load_net(setup.network_path)
        self.net = net
        self.graph = load_graph(setup.network_path)
        self.path = ReferencePath(net, setup.route_edges)
        self.area = drivable_area(setup.network_path)
        vtypes = Path(self._tmp.name) / "vtypes.add.xml"
        variants = write_vtypes(vtypes, setup.traffic, setup.vtype_sampler, _ego_vtype(self.params))
        self.api = api = self.session.start(setup.network_path, setup.sumo_seed, [vtypes])
        self.traffic = TrafficManager(
            api, net, self.graph, self.path, setup.traffic, variants, CONTROL_PERIOD_S
        )
        self._type_dims = {}
        self.give_way = GiveWay(api, self.params, self.path, self.traffic, setup.network_path)
        self.traffic.populate_highway()
        for _ in range(round(setup.warmup_s / CONTROL_PERIOD_S)):
            self.traffic.step(None)
            self.session.step()
        # The vTypes of the episode's file (SUMO's built-in DEFAULT_* types, a 135 m rail
        # type among them, carry no vehicle here): a front bumper farther than the radius
        # plus half the longest (and a centimetre for round-off) cannot have its centre in
        # the radius.
        sizes = [
            (api.vehicletype.getLength(t), api.vehicletype.getWidth(t))
            for t in api.vehicletype.getIDList()
            if not t.startswith("DEFAULT_")
        ]
        self._far_front_m2 = (CONTEXT_RADIUS_M + 0.5 * max(size[0] for size in sizes) + 0.01) ** 2
        self._context_reach_m = (
            CONTEXT_RADIUS_M
            + self.params.cg_to_front_m
            + self.params.front_overhang_m
            + max(math.hypot(0.5 * length, 0.5 * width) for length, width in sizes)
            + CONTEXT_MARGIN_M
        )
        self._insert_ego()
        self._t0 = api.simulation.getTime()
        self.detector = EventDetector(api, self.params, self.path, self.area, self._t0)
        self._segment = 0
        self.steps = 0
        self.friction = setup.friction
        self.shifted = False
        return self._observe(self.model.state, StepEvents())

    def _shift(self) -> None:
        """The unannounced mid-episode shift: road friction and traffic change now."""
        setup = self.setup
        self.shifted = True
        if setup.shift_friction is not None:
            self.friction = setup.shift_friction
        if setup.traffic.shift is not None:
            self.traffic.apply_shift()

    def _insert_ego(self) -> None:
        setup, api, path = self.setup, self.api, self.path
        first = setup.route_edges[0]
        lane_id = path.lane_ids[0]
        lane_index = int(lane_id.rsplit("_", 1)[1])
        edge_length = self.graph.length_m[self.graph.index[first]]
        front = min(setup.start_offset_m, max(edge_length - 1.0, self.params.length_m))
        limit = path.speed_limit_at(0)
        speed = 0.5 * limit if setup.start_speed_mps is None else setup.start_speed_mps
        self._window_start, self._window_edge = 0, first
        api.route.add("ego_route", self._route_window(0))
        upstream = [
            (e.getID(), e.getLength())
            for e in self.net.getEdge(first).getIncoming()
            if e.getFunction() != "internal" and e.getSpeed() >= MOTORWAY_MIN_SPEED_MPS
        ]
        for attempt in range(20):
            # Clear the start: insertion must not wait for a gap.
            # Background vehicles still waiting to depart on the first edge would be
            # inserted before the ego (SUMO's queue is per edge): drop them.
            for vid in api.simulation.getPendingVehicles():
                if vid != EGO_ID and api.vehicle.getRoute(vid)[0] == first:
                    api.vehicle.remove(vid)
            for vid in api.edge.getLastStepVehicleIDs(first):
                position = api.vehicle.getLanePosition(vid)
                if abs(position - front) < 25.0 + 2.0 * speed:
                    api.vehicle.remove(vid)
            # Followers arriving from upstream at motorway speed need room to brake to the
            # ego's speed (SUMO refuses an insertion that would force them to brake hard).
            for edge_id, length in upstream:
                for vid in api.edge.getLastStepVehicleIDs(edge_id):
                    if length - api.vehicle.getLanePosition(vid) < INSERTION_CLEAR_UPSTREAM_M:
                        api.vehicle.remove(vid)
            if attempt == 0:
                api.vehicle.add(
                    EGO_ID,
                    "ego_route",
                    typeID=EGO_TYPE,
                    depart="now",
                    departLane=str(lane_index),
                    departPos=f"{front:.2f}",
                    departSpeed=f"{speed:.2f}",
                )
            self.session.step()
            if EGO_ID in api.vehicle.getIDList():
                break
        else:
            raise SumoError("the ego could not be inserted at the route start")
        api.vehicle.setSpeedMode(EGO_ID, 0)
        api.vehicle.setLaneChangeMode(EGO_ID, 0)
        api.vehicle.subscribeContext(
            EGO_ID, tc.CMD_GET_VEHICLE_VARIABLE, self._context_reach_m, _VARIABLES
        )
        cg_s = max(front - self.params.front_overhang_m - self.params.cg_to_front_m, 0.0)
        x, y, yaw = path.point_at(cg_s)
        self.model.reset(VehicleState(x_m=x, y_m=y, yaw_rad=yaw, vx_mps=speed))

    def step(self, action: Sequence[float]) -> World:
        """One control cycle under ``action`` (steering rate [rad/s], acceleration [m/s^2])."""
        setup, api = self.setup, self.api
        previous_front = self._front_s
        grade = self.path.grade_at(self._segment)
        self.steps += 1
        state = self.model.step(action, CONTROL_PERIOD_S, self.friction, grade)
        pushed = False
        try:
            if self.steps == setup.shift_at_step:
                self._shift()
            self._push_ego(state)
            pushed = True
            self.give_way.step(state, self._front_s, self._project_front(state), *self._seen)
            self.traffic.step(previous_front)
            self.session.step()
            pushed = False
            self._advance_route()
            sumo_hits = sumo_collisions(api)
            if EGO_ID in api.simulation.getStartingTeleportIDList():
                raise SumoError("SUMO teleported the ego")
        except SumoError as error:
            self._settle(pushed)
            return self._observe(state, StepEvents(error=str(error)))
        except Exception as error:  # libsumo raises its own TraCIException types
            self._settle(pushed)
            return self._observe(state, StepEvents(error=f"SUMO error: {error}"))
        return self._observe(state, None, previous_front=previous_front, sumo_hits=sumo_hits)

    def close(self) -> None:
        """Stop SUMO."""
        self.session.close()

    def _settle(self, pushed: bool) -> None:
        """After an error between ``moveToXY`` and the SUMO step: step once more.

        libsumo keeps a pending ``moveToXY`` past ``close``; the next simulation of the
        process then crashes in its first step (measured with SUMO 1.28). The extra step
        applies it (its errors are moot: the episode has ended).
        """
        if pushed:
            with contextlib.suppress(Exception):
                self.api.simulationStep()

    # -- ego <-> SUMO ------------------------------------------------------------------

    def _front_xy(self, state: VehicleState) -> tuple[float, float]:
        reach = self.params.cg_to_front_bumper_m
        return (
            state.x_m + reach * math.cos(state.yaw_rad),
            state.y_m + reach * math.sin(state.yaw_rad),
        )

    def _project_front(
        self, state: VehicleState, front: tuple[float, float] | None = None
    ) -> PathProjection:
        """Projection of the ego's front bumper (computed once per state).

        ``front`` is the bumper position when the caller has it already.
        """
        if self._projected is not None and self._projected[0] is state:
            return self._projected[1]
        x, y = front or self._front_xy(state)
        # The front moves under 2 m per cycle: a short window ahead suffices.
        projection = self.path.project(x, y, state.yaw_rad, self._segment, window=12)
        self._projected = (state, projection)
        return projection

    def _push_ego(self, state: VehicleState) -> None:
        api = self.api
        front = x, y = self._front_xy(state)
        projection = self._project_front(state, front)
        lane = self._lane_split.get(projection.lane_id)
        if lane is None:
            edge_id, lane_index = projection.lane_id.rsplit("_", 1)
            lane = self._lane_split[projection.lane_id] = (edge_id, int(lane_index))
        angle = (90.0 - math.degrees(state.yaw_rad)) % 360.0
        api.vehicle.moveToXY(EGO_ID, lane[0], lane[1], x, y, angle, keepRoute=3)
        api.vehicle.setPreviousSpeed(EGO_ID, state.speed_mps)

    def _route_window(self, start: int) -> list[str]:
        """The route edges SUMO holds for the ego with its front on edge ``start``."""
        edges, index, length = self.setup.route_edges, self.graph.index, self.graph.length_m
        end, ahead = start + 1, 0.0
        while end < len(edges) and (ahead < ROUTE_WINDOW_M or end - start < 3):
            ahead += length[index[edges[end]]]
            end += 1
        return list(edges[start:end])

    def _advance_route(self) -> None:
        """Move SUMO's route window on once the ego is on the next edge of its route."""
        edge = self._lane_split[self._projected[1].lane_id][0]
        if edge == self._window_edge or edge[0] == ":":
            return
        self._window_edge = edge  # looked up once per edge entered
        try:
            start = self.setup.route_edges.index(edge, self._window_start + 1)
        except ValueError:
            return  # not ahead on the route (the drivable-area check owns off-route)
        if self.api.vehicle.getRoadID(EGO_ID) == edge:
            self._window_start = start
            self.api.vehicle.setRoute(EGO_ID, self._route_window(start))
        else:
            self._window_edge = ""  # SUMO has not mapped it there yet: look again next step

    def _dims(self, type_id: str) -> tuple[float, float]:
        dims = self._type_dims.get(type_id)
        if dims is None:
            dims = self._type_dims[type_id] = (
                self.api.vehicletype.getLength(type_id),
                self.api.vehicletype.getWidth(type_id),
            )
        return dims

    def _agents(self, ego_x: float, ego_y: float) -> tuple[tuple[Agent, ...], np.ndarray]:
        """The agents within the context radius, as tuples and as an array.

        Returns:
            The agents sorted by id, and their (x, y, yaw, speed, length, width) as an
            (n, 6) array for the compiled geometry (events, Frenet rows).
        """
        results = self.api.vehicle.getContextSubscriptionResults(EGO_ID) or {}
        agents, table = [], []
        limit = CONTEXT_RADIUS_M * CONTEXT_RADIUS_M
        dims = self._type_dims
        # Hot loop (a dozen vehicles per step): sumo_pose_to_centre inlined with its exact
        # operation order, and the tuples built without the NamedTuple's Python __new__.
        cos, sin, radians, new = math.cos, math.sin, math.radians, tuple.__new__
        far = self._far_front_m2
        for vid, values in sorted(results.items()):  # ids are unique: sorted by id
            if vid == EGO_ID:
                continue
            fx, fy = values[_POSITION]
            # A front bumper this far has its centre beyond the radius whatever the vehicle
            # (a third of the context ring): skip the pose arithmetic below.
            dx, dy = fx - ego_x, fy - ego_y
            if dx * dx + dy * dy > far:
                continue
            type_id = values[_TYPE]
            size = dims.get(type_id) or self._dims(type_id)
            yaw = radians(90.0 - values[_ANGLE])
            half = 0.5 * size[0]
            x, y = fx - half * cos(yaw), fy - half * sin(yaw)
            if (x - ego_x) ** 2 + (y - ego_y) ** 2 > limit:
                continue
            speed = values[_SPEED]
            length, width = size
            lane, position = values[_LANE], values[_LANE_POSITION]
            agents.append(
                new(Agent, (vid, x, y, yaw, speed, length, width, type_id, lane, position))
            )
            table += (x, y, yaw, speed, length, width)  # flat: numpy converts it faster
        return tuple(agents), np.array(table, dtype=np.float64).reshape(len(agents), 6)

    # -- world -------------------------------------------------------------------------

    def _observe(
        self,
        state: VehicleState,
        events: StepEvents | None,
        previous_front: float = 0.0,
        sumo_hits: set[str] | None = None,
    ) -> World:
        path = self.path
        projection = self._project_front(state)
        self._segment = projection.segment
        self._front_s = projection.s_m
        now = self.api.simulation.getTime()
        time_s = now - self._t0
        if events is None or not events.error:
            agents, table = self._agents(state.x_m, state.y_m)
        else:
            agents, table = (), _NO_AGENTS
        self._seen = (agents, table)
        stop = path.next_stop(projection.s_m)
        states = self._signal_states(stop, projection.s_m)
        signal_state = _link_char(states, stop) if stop is not None else ""
        signal = new_frozen(
            SignalAhead,
            _SIGNAL_FIELDS,
            ((stop.s_m - projection.s_m) if stop is not None else math.inf, signal_state, stop),
        )
        if events is None:
            events = self.detector.detect(
                state, projection, agents, table, previous_front, sumo_hits or set(), now
            )
        return new_frozen(
            World,
            _WORLD_FIELDS,
            (
                time_s,
                state,
                projection,
                projection.s_m,
                path.speed_limit_at(projection.segment),
                path.grade_at(projection.segment),
                agents,
                signal,
                events,
                self.steps,
                self.friction,
                self.shifted,
                table,
                self.traffic.routes,
                states,
            ),
        )

    def _signal_states(self, stop: StopPoint | None, s: float) -> dict[str, str]:
        """Signal states of the lights at the next stop and the junction the front is in.

        By traffic light id, SUMO's red-yellow-green string (one char a link); a light that
        cannot be read (SUMO gone after an error) is left out.
        """
        states = {}
        for point in (stop, self.path.junction_at(s)):
            if point is not None and point.tls_id and point.tls_id not in states:
                # (SUMO gone after an error: no signal information.)
                with contextlib.suppress(Exception):
                    states[point.tls_id] = self.api.trafficlight.getRedYellowGreenState(
                        point.tls_id
                    )
        return states


def _link_char(states: Mapping[str, str], stop: StopPoint) -> str:
    """The signal state of the route's link at a stop ("" if unsignalised or unknown)."""
    state = states.get(stop.tls_id) if stop.tls_id else None
    return state[stop.link_index] if state else ""


def _ego_vtype(params: VehicleParams) -> Mapping[str, str]:
    return {
        "vClass": "passenger",
        "length": f"{params.length_m}",
        "width": f"{params.width_m}",
        "minGap": "2.5",
        "color": "1,0,0",
        "speedFactor": "1",
    }
