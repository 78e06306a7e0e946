"""Background traffic: vehicle types from behaviour profiles, and demand around the ego.

Urban demand is generated where the ego will interact: on every approach of the route's
junctions from about 600 m before the ego reaches them until it has passed, at the
episode's rate per approach (420 to 1,180 veh/h), so a town of 5 x 5 km costs no more than
its busy corridor. Highway demand places vehicles along every motorway lane at the
episode's density before the start, and feeds the entries at the matching flow.

Behaviour: SUMO's junction-model parameters (accepted gaps, driving after red) cannot be
set per vehicle at runtime, so each (vehicle class, profile) gets a few predefined vType
variants drawn from the profile's distributions, and each vehicle takes one at random.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import sumolib

from arcrl_sumo.networks.graph import RoadGraph
from arcrl_sumo.sim.roadmap import ReferencePath

VARIANTS_PER_PROFILE = 4
"""vType variants drawn per (vehicle class, behaviour profile)."""

LOOKAHEAD_M = 600.0
"""Distance ahead of the ego at which a junction's approaches start receiving traffic [m]."""

LOOKBEHIND_M = 60.0
"""Distance past a junction after which its approaches stop receiving traffic [m]."""

UNSIGNALISED_SHARE = 0.3
"""Share of the demand that an approach of an unsignalised junction receives [-].

An uncontrolled junction (right-before-left, all-way stop, priority) saturates far below a
signalised one: at the full 420 to 1,180 veh/h on all its approaches, SUMO's queues grow
without bound and the corridor gridlocks within minutes (measured on grid_regular; half
the demand still deadlocked right-before-left junctions).
"""

QUEUE_SHARE_MAX = 0.5
"""No new vehicle enters an approach whose halting queue fills this share of it [-]."""

VEHICLE_SPACE_M = 7.5
"""Road length a queued vehicle occupies [m]."""

MOTORWAY_MIN_SPEED_MPS = 25.0
"""Edges this fast or faster are motorway lanes for density placement [m/s]."""

EGO_TYPE = "ego"

VTypeSampler = Callable[[str, str, random.Random], dict[str, str]]
"""(vehicle class, profile, rng) -> SUMO vType attributes."""


def weather_attributes(attributes: dict[str, str], friction: float) -> dict[str, str]:
    """A vType's attributes on a road of tyre-road ``friction`` (1.0: dry, unchanged).

    SUMO's own friction device only lowers top speed, so weather reaches the traffic
    through its vType: braking capability scales with friction (decel, emergencyDecel),
    traction-limited acceleration falls half as fast (0.5 + 0.5 mu), drivers keep longer
    headways (tau x (1 + (1 - mu))) and drive slower (speedFactor x (0.75 + 0.25 mu)):
    the direction of the effects that road-weather studies report (lower speeds, longer
    headways on wet and icy roads); the magnitudes are this platform's choice.

    Raises:
        ValueError: for a friction outside (0, 1.2].
    """
    if not 0.0 < friction <= 1.2:
        raise ValueError(f"friction must be in (0, 1.2], got {friction}")
    mu = min(friction, 1.0)
    if mu >= 1.0:
        return dict(attributes)
    out = dict(attributes)
    scales = {
        "decel": mu,
        "emergencyDecel": mu,
        "accel": 0.5 + 0.5 * mu,
        "tau": 1.0 + (1.0 - mu),
        "speedFactor": 0.75 + 0.25 * mu,
    }
    for key, scale in scales.items():
        if key in out:
            out[key] = f"{float(out[key]) * scale:.4g}"
    return out


@dataclass(frozen=True)
class TrafficPlan:
    """What the background traffic of one episode must look like.

    Attributes:
        urban_rate_veh_h: Demand per junction approach [veh/h] (towns, intersections).
        highway_density_veh_km_lane: Motorway density [veh/km/lane] (highways).
        vehicle_mix: Share of each vehicle class (car, van, truck, bus).
        profile_shares: Probability that a vehicle uses each behaviour profile (aggressive
            drivers included).
        seed: Seed of the traffic's random draws.
        lookahead_m: Distance ahead of the ego at which a junction's approaches start
            receiving urban traffic [m]; larger values populate more of the town.
        friction: Road friction the traffic drives on from the start (see
            :func:`weather_attributes`).
        shift: The traffic's part of a mid-episode shift, or None.
    """

    urban_rate_veh_h: float | None
    highway_density_veh_km_lane: float | None
    vehicle_mix: Mapping[str, float]
    profile_shares: Mapping[str, float]
    seed: int
    lookahead_m: float = LOOKAHEAD_M
    friction: float = 1.0
    shift: TrafficShift | None = None


@dataclass(frozen=True)
class TrafficShift:
    """How the traffic changes at an unannounced mid-episode shift.

    Attributes:
        profile_shares: Behaviour profile mix after the shift (None: unchanged); present
            vehicles switch to a variant of a profile drawn from it, new ones draw from it.
        friction: Road friction after the shift (None: unchanged); present and new vehicles
            switch to the variants of their vType for that friction.
    """

    profile_shares: Mapping[str, float] | None = None
    friction: float | None = None


WET_SUFFIX = "__wet"
"""Suffix of the vType variant for the post-shift road friction."""


def write_vtypes(
    path: Path,
    plan: TrafficPlan,
    sampler: VTypeSampler,
    ego_attrs: Mapping[str, str],
) -> list[tuple[str, str, str]]:
    """Write the episode's vType file; returns (vType id, class, profile) of each variant.

    Variants cover the profiles before and after a shift; with a friction shift every
    variant also gets a ``__wet`` twin for the post-shift friction (SUMO cannot change
    junction-model parameters per vehicle at runtime, so shifts switch vTypes).
    """
    rng = random.Random(plan.seed * 7919 + 17)
    shares = dict(plan.profile_shares)
    if plan.shift is not None and plan.shift.profile_shares:
        for name, share in plan.shift.profile_shares.items():
            shares[name] = max(shares.get(name, 0.0), share)
    profiles = {name for name, share in shares.items() if share > 0.0}
    shift_friction = plan.shift.friction if plan.shift is not None else None
    rows, variants = [], []
    attrs = " ".join(f"{k}={quoteattr(str(v))}" for k, v in ego_attrs.items())
    rows.append(f'    <vType id="{EGO_TYPE}" {attrs}/>')

    def row(type_id: str, values: Mapping[str, str]) -> str:
        attrs = " ".join(f"{key}={quoteattr(str(v))}" for key, v in sorted(values.items()))
        return f'    <vType id="{type_id}" {attrs}/>'

    for vclass in sorted(plan.vehicle_mix):
        for profile in sorted(profiles):
            for k in range(VARIANTS_PER_PROFILE):
                type_id = f"{vclass}__{profile}__{k}"
                values = sampler(vclass, profile, rng)
                rows.append(row(type_id, weather_attributes(values, plan.friction)))
                if shift_friction is not None:
                    wet = weather_attributes(values, shift_friction)
                    rows.append(row(type_id + WET_SUFFIX, wet))
                variants.append((type_id, vclass, profile))
    path.write_text("<additional>\n" + "\n".join(rows) + "\n</additional>\n", encoding="utf-8")
    return variants


class TrafficManager:
    """Spawns background vehicles each step, seeded, reacting only to the ego's progress."""

    def __init__(
        self,
        api,
        net: sumolib.net.Net,
        graph: RoadGraph,
        path: ReferencePath,
        plan: TrafficPlan,
        variants: Sequence[tuple[str, str, str]],
        step_s: float,
    ) -> None:
        """Prepare the demand of one episode (nothing is inserted until :meth:`step`)."""
        self.api = api
        self.graph = graph
        self.plan = plan
        self.rng = random.Random(plan.seed)
        self.step_s = step_s
        self.count = 0
        self.routes: dict[str, tuple[str, ...]] = {}
        """The route of every vehicle inserted, by id (for a privileged expert to read)."""
        self._routes: dict[tuple[str, ...], str] = {}
        self._downstream_cache: dict[str, tuple[str, ...]] = {}
        self._by_class_profile: dict[tuple[str, str], list[str]] = {}
        self._class_of: dict[str, str] = {}
        self._suffix = ""
        for type_id, vclass, profile in variants:
            self._by_class_profile.setdefault((vclass, profile), []).append(type_id)
            self._class_of[type_id] = vclass
        self._classes = sorted(plan.vehicle_mix)
        self._class_weights = [plan.vehicle_mix[c] for c in self._classes]
        self._profiles = sorted(p for p, share in plan.profile_shares.items() if share > 0.0)
        self._profile_weights = [plan.profile_shares[p] for p in self._profiles]
        # Junction approaches along the route: (s of the stop line, approach edge ids).
        # (s of the stop line, share of the demand, approach edges with their queue room)
        self._approaches: list[tuple[float, float, list[tuple[str, float]]]] = []
        self._first_active = 0  # the approaches before it are behind the ego for good
        if plan.urban_rate_veh_h:
            for stop in path.stops:
                node = net.getNode(stop.junction_id)
                incoming = [
                    (e.getID(), e.getLength() * e.getLaneNumber() / VEHICLE_SPACE_M)
                    for e in node.getIncoming()
                    if e.getFunction() == "" and e.getID() in graph.index
                ]
                signalised = node.getType().startswith("traffic_light")
                if len(incoming) >= 2 or signalised:
                    share = 1.0 if signalised else UNSIGNALISED_SHARE
                    self._approaches.append((stop.s_m, share, incoming))
        self._entries: list[tuple[str, float]] = []  # highway entry edge, flow [veh/h]
        if plan.highway_density_veh_km_lane:
            self._plan_highway()

    # -- vehicles --------------------------------------------------------------------

    def _vtype(self, vclass: str | None = None) -> str:
        if vclass is None:
            vclass = self.rng.choices(self._classes, self._class_weights)[0]
        profile = self.rng.choices(self._profiles, self._profile_weights)[0]
        return self.rng.choice(self._by_class_profile[vclass, profile]) + self._suffix

    def apply_shift(self) -> int:
        """Switch the traffic to its post-shift behaviour and road (present and new vehicles).

        Returns:
            How many present vehicles changed vType.

        Raises:
            ValueError: if the plan has no shift.
        """
        shift = self.plan.shift
        if shift is None:
            raise ValueError("the traffic plan has no shift")
        if shift.profile_shares:
            self._profiles = sorted(p for p, w in shift.profile_shares.items() if w > 0.0)
            self._profile_weights = [shift.profile_shares[p] for p in self._profiles]
        if shift.friction is not None:
            self._suffix = WET_SUFFIX
        changed = 0
        for vehicle_id in self.api.vehicle.getIDList():
            if not vehicle_id.startswith("bg"):
                continue
            current = self.api.vehicle.getTypeID(vehicle_id)
            base = current.removesuffix(WET_SUFFIX)
            vclass = self._class_of.get(base)
            if vclass is None:
                continue
            target = self._vtype(vclass) if shift.profile_shares else base + self._suffix
            if target != current:
                self.api.vehicle.setType(vehicle_id, target)
                changed += 1
        return changed

    def _route_id(self, edges: tuple[str, ...]) -> str:
        route_id = self._routes.get(edges)
        if route_id is None:
            route_id = f"bg_r{len(self._routes)}"
            self.api.route.add(route_id, list(edges))
            self._routes[edges] = route_id
        return route_id

    def _add(self, edges: tuple[str, ...], **depart: str) -> None:
        vehicle_id = f"bg{self.count}"
        self.count += 1
        self.routes[vehicle_id] = edges
        self.api.vehicle.add(
            vehicle_id, self._route_id(edges), typeID=self._vtype(), depart="now", **depart
        )

    def _onward(self, start: str, hops: int) -> tuple[str, ...]:
        """A random route from ``start`` through its junction and ``hops`` edges on."""
        edges = [start]
        here = self.graph.index[start]
        for _ in range(hops):
            moves = [m for m in self.graph.transitions[here] if m.direction not in ("t", "T")]
            if not moves:
                break
            straight = [m for m in moves if m.direction == "s"]
            pool = straight if straight and self.rng.random() < 0.6 else moves
            move = self.rng.choice(pool)
            here = move.to_index
            edges.append(self.graph.edge_ids[here])
        return tuple(edges)

    # -- urban -----------------------------------------------------------------------

    def step(self, ego_s: float | None) -> None:
        """Insert this step's arrivals (Poisson per active approach).

        Args:
            ego_s: The ego's progress along its route [m], or None before it enters (the
                first junctions are active then, so the warm-up fills their approaches).
        """
        position = 0.0 if ego_s is None else ego_s
        if self._approaches:
            probability = self.plan.urban_rate_veh_h / 3600.0 * self.step_s
            lookahead = self.plan.lookahead_m
            random = self.rng.random  # one draw per active approach edge: a hot loop
            approaches, first = self._approaches, self._first_active
            while first < len(approaches) and position - approaches[first][0] > LOOKBEHIND_M:
                first += 1  # passed for good (the stop lines are sorted along the route)
            self._first_active = first
            for stop_s, share, incoming in itertools.islice(approaches, first, None):
                if stop_s - position > lookahead:
                    break
                arrival = probability * share
                for edge, room in incoming:
                    if random() >= arrival:
                        continue
                    if self.api.edge.getLastStepHaltingNumber(edge) > QUEUE_SHARE_MAX * room:
                        continue  # upstream metering: the approach is full
                    # Through this junction and one edge on: the traffic of each junction
                    # stays local, so one junction's queue does not jam the next.
                    self._add(self._onward(edge, 1), departLane="best", departSpeed="desired")
        for edge, flow in self._entries:
            if self.rng.random() < flow / 3600.0 * self.step_s:
                self._add(self._downstream(edge), departLane="best", departSpeed="desired")

    # -- highway ---------------------------------------------------------------------

    def _downstream(self, edge: str) -> tuple[str, ...]:
        """The longest fastest route from ``edge`` (to the end of its carriageway), cached."""
        route = self._downstream_cache.get(edge)
        if route is None:
            route = self._downstream_cache[edge] = self._longest_from(edge)
        return route

    def _longest_from(self, edge: str) -> tuple[str, ...]:
        tree = self.graph.shortest_tree(self.graph.index[edge])
        reach = [k for k in range(len(self.graph.edge_ids)) if tree.parent[k] >= 0]
        if not reach:
            return (edge,)
        end = max(reach, key=lambda k: (tree.length_m[k], -k))
        return tuple(self.graph.edge_ids[k] for k in tree.path(end))

    def _plan_highway(self) -> None:
        graph = self.graph
        predecessors: dict[int, list[int]] = {}
        for k, moves in enumerate(graph.transitions):
            for move in moves:
                if move.direction not in ("t", "T"):
                    predecessors.setdefault(move.to_index, []).append(k)
        for k, edge_id in enumerate(graph.edge_ids):
            if k in predecessors:
                continue  # not an entry
            lanes = graph.lanes[k]
            if graph.speed_mps[k] >= MOTORWAY_MIN_SPEED_MPS:
                per_lane = min(
                    self.plan.highway_density_veh_km_lane * graph.speed_mps[k] * 3.6, 1800.0
                )
                self._entries.append((edge_id, per_lane * lanes))
            else:
                self._entries.append((edge_id, 300.0))  # local roads feeding the ramps

    def populate_highway(self) -> int:
        """Place vehicles along every motorway lane at the planned density (before start)."""
        if not self.plan.highway_density_veh_km_lane:
            return 0
        graph = self.graph
        spacing = 1000.0 / self.plan.highway_density_veh_km_lane
        placed = 0
        for k, edge_id in enumerate(graph.edge_ids):
            if graph.speed_mps[k] < MOTORWAY_MIN_SPEED_MPS:
                continue
            route = self._downstream(edge_id)
            length = graph.length_m[k]
            for lane in range(graph.lanes[k]):
                position = self.rng.uniform(0.0, spacing)
                while position < length - 10.0:
                    self._add(
                        route,
                        departLane=str(lane),
                        departPos=f"{position:.1f}",
                        departSpeed="desired",
                    )
                    placed += 1
                    position += max(8.0, self.rng.expovariate(1.0 / spacing))
        return placed


def traffic_parameter_means(api, agents) -> tuple[float | None, float | None, float | None]:
    """Mean SUMO decel, tau and speed factor of ``agents`` (None where none is left).

    A vehicle that left the simulation this step is skipped.
    """
    decel, tau, factor = [], [], []
    for agent in agents:
        try:
            decel.append(api.vehicle.getDecel(agent.vehicle_id))
            tau.append(api.vehicle.getTau(agent.vehicle_id))
            factor.append(api.vehicle.getSpeedFactor(agent.vehicle_id))
        except Exception:  # left the simulation this step
            continue
    means = tuple(float(np.mean(v)) if v else None for v in (decel, tau, factor))
    return means  # type: ignore[return-value]
