"""The drivable road graph of a SUMO network, as seen by a passenger car.

Vertices are normal (non-internal) edges that allow passenger cars; an arc is a pair of
edges joined by at least one passenger-car connection. Each arc carries what a route
through it meets: the length of the junction-internal lanes (sumolib's plain edge lengths
omit them, about 10% of a town route), the turn, and the control that the route faces
there (signal, stop, yield, merge).
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import sumolib

PASSENGER = "passenger"

CORE_SHARE_MIN = 0.5
"""Smallest share of passenger lane length a strongly connected core must hold to be the
network's drivable region; below it routes run from entry edges to exit edges."""

MIN_TURN_RADIUS_M = 4.6
"""Tightest turn the default ego can drive [m]: its kinematic turning radius, wheelbase /
tan(max steer) = 2.8 m / tan(0.55 rad) = 4.57 m, rounded up (tests check it against
:class:`~arcrl_sumo.vehicle.params.VehicleParams`). Routes avoid tighter junction turns."""

INTERACTION_KINDS = ("signal", "stop", "allway_stop", "yield", "merge", "lane_drop")
"""Kinds of controlled interaction a route can meet at a junction, in precedence order."""

# SUMO link states (net.xml ``state``): m minor, = equal (right-before-left), s stop,
# w all-way stop, Z zipper merge; O/o are links controlled by a signal.
_STATE_KIND = {"s": "stop", "w": "allway_stop", "m": "yield", "=": "yield", "Z": "merge"}
_STATE_RANK = {"signal": 0, "stop": 1, "allway_stop": 2, "yield": 3, "merge": 4, "lane_drop": 5}


@dataclass(frozen=True)
class Transition:
    """Passing from one edge to the next through a junction.

    Attributes:
        to_index: Index of the next edge in :attr:`RoadGraph.edge_ids`.
        internal_length_m: Length of the junction-internal lanes driven [m].
        direction: SUMO turn direction (s, l, r, L, R, t).
        junction_id: Id of the junction passed.
        is_junction: Whether the node is a real junction (3+ legs), not a shape node.
        interaction: Kind of controlled interaction met (see :data:`INTERACTION_KINDS`), or
            None when the route has right of way and nothing merges.
        radius_m: Mean radius of the turn through the junction [m]: the internal lanes'
            length over the heading change (infinite for a near-straight passage).
    """

    to_index: int
    internal_length_m: float
    direction: str
    junction_id: str
    is_junction: bool
    interaction: str | None
    radius_m: float = math.inf


class RoadGraph:
    """Passenger-car edge graph of one network with junction-aware transitions."""

    def __init__(self, net: sumolib.net.Net, path: Path | None = None) -> None:
        """Build the graph from a sumolib network loaded with internal edges."""
        self.path = path
        self.lefthand = bool(getattr(net, "_lefthand", False))
        edges = [
            e
            for e in net.getEdges(withInternal=False)
            if e.getFunction() == "" and e.allows(PASSENGER)
        ]
        self.edge_ids: list[str] = [e.getID() for e in edges]
        self.index: dict[str, int] = {eid: k for k, eid in enumerate(self.edge_ids)}
        self.length_m: list[float] = [e.getLength() for e in edges]
        self.speed_mps: list[float] = [e.getSpeed() for e in edges]
        self.lanes: list[int] = [e.getLaneNumber() for e in edges]
        self._roundabout_nodes = {n for r in net.getRoundabouts() for n in r.getNodes()}
        self.transitions: list[list[Transition]] = []
        for edge in edges:
            self.transitions.append(self._transitions_of(net, edge))

    def _transitions_of(self, net: sumolib.net.Net, edge) -> list[Transition]:
        node = edge.getToNode()
        real_incoming = [e for e in node.getIncoming() if e.getFunction() == ""]
        real_outgoing = [e for e in node.getOutgoing() if e.getFunction() == ""]
        # Legs are neighbour nodes: a two-way street is one leg, a shape node has two.
        legs = {e.getFromNode().getID() for e in real_incoming}
        legs |= {e.getToNode().getID() for e in real_outgoing}
        is_junction = len(legs) >= 3 or node.getType() == "traffic_light"
        in_roundabout = node.getID() in self._roundabout_nodes
        found: dict[int, Transition] = {}
        for to_edge, connections in edge.getOutgoing().items():
            target = self.index.get(to_edge.getID())
            if target is None:
                continue
            usable = [
                c
                for c in connections
                if c.getFromLane().allows(PASSENGER) and c.getToLane().allows(PASSENGER)
            ]
            if not usable:
                continue
            best = min(usable, key=lambda c: _internal_length(net, c))
            feeders = 0 if in_roundabout else _near_straight_feeders(real_incoming, to_edge)
            kinds = {_interaction(c, feeders, edge, to_edge, is_junction) for c in usable}
            kinds.discard(None)
            interaction = min(kinds, key=_STATE_RANK.__getitem__) if kinds else None
            found[target] = Transition(
                to_index=target,
                internal_length_m=_internal_length(net, best),
                direction=best.getDirection(),
                junction_id=node.getID(),
                is_junction=is_junction,
                interaction=interaction,
                radius_m=max(_turn_radius(net, c) for c in usable),  # the widest lane's
            )
        return [found[k] for k in sorted(found)]

    # -- connectivity ---------------------------------------------------------------

    def components(self) -> list[list[int]]:
        """Strongly connected components (turnarounds included), largest first."""
        count = len(self.edge_ids)
        successors = [[t.to_index for t in ts] for ts in self.transitions]
        order, seen = [], [False] * count
        for root in range(count):  # iterative Kosaraju, pass 1: finishing order
            if seen[root]:
                continue
            seen[root] = True
            stack = [(root, iter(successors[root]))]
            while stack:
                vertex, children = stack[-1]
                advanced = False
                for child in children:
                    if not seen[child]:
                        seen[child] = True
                        stack.append((child, iter(successors[child])))
                        advanced = True
                        break
                if not advanced:
                    stack.pop()
                    order.append(vertex)
        predecessors: list[list[int]] = [[] for _ in range(count)]
        for vertex, children in enumerate(successors):
            for child in children:
                predecessors[child].append(vertex)
        label = [-1] * count
        components: list[list[int]] = []
        for root in reversed(order):
            if label[root] >= 0:
                continue
            members, stack = [], [root]
            label[root] = len(components)
            while stack:
                vertex = stack.pop()
                members.append(vertex)
                for parent in predecessors[vertex]:
                    if label[parent] < 0:
                        label[parent] = len(components)
                        stack.append(parent)
            components.append(sorted(members))
        components.sort(key=lambda c: (-sum(self.length_m[v] for v in c), c[0]))
        return components

    def core(self) -> list[int]:
        """The largest strongly connected component (by lane length): the drivable core."""
        components = self.components()
        return components[0] if components else []

    def core_share(self) -> float:
        """Share of passenger lane length in the core [-]."""
        total = sum(self.length_m)
        return sum(self.length_m[k] for k in self.core()) / total if total else 0.0

    def routing(self) -> Routing:
        """Where routes start and end: within the core, or from entries to exits.

        A network whose strongly connected core holds at least :data:`CORE_SHARE_MIN` of
        its lane length (a town, a grid, a roundabout with turnarounds) is driven within the
        core. A source-to-sink network (a single junction, a motorway stretch or ramp whose
        roads end at the border) has no such core: its routes run from an entry edge (no
        predecessor but a turnaround) to an exit edge (no successor but a turnaround), over
        any edge.
        """
        core = self.core()
        if self.core_share() >= CORE_SHARE_MIN:
            return Routing("core", tuple(core), tuple(core), frozenset(core))
        through = [[t.to_index for t in ts if t.direction not in _TURNAROUND]
                   for ts in self.transitions]  # fmt: skip
        has_predecessor = [False] * len(self.edge_ids)
        for successors in through:
            for child in successors:
                has_predecessor[child] = True
        # A road on its own (entry and exit at once) is not a route: a route passes a junction.
        entries = tuple(k for k, out in enumerate(through) if out and not has_predecessor[k])
        exits = tuple(k for k, out in enumerate(through) if has_predecessor[k] and not out)
        return Routing("entry-exit", entries, exits, None)

    def drivable_share(self, routing: Routing | None = None) -> float:
        """Share of passenger lane length on some route of :meth:`routing` [-]."""
        routing = routing or self.routing()
        total = sum(self.length_m)
        if not total:
            return 0.0
        if routing.allowed is not None:
            return sum(self.length_m[k] for k in routing.allowed) / total
        forward = self._reach(routing.origins, reverse=False)
        backward = self._reach(routing.destinations, reverse=True)
        return sum(self.length_m[k] for k in forward & backward) / total

    def _reach(self, start: Iterable[int], reverse: bool) -> set[int]:
        """Edges reachable from ``start`` (or reaching it, ``reverse``), no turnarounds."""
        links: list[list[int]] = [[] for _ in self.edge_ids]
        for here, moves in enumerate(self.transitions):
            for move in moves:
                if move.direction in _TURNAROUND:
                    continue
                if reverse:
                    links[move.to_index].append(here)
                else:
                    links[here].append(move.to_index)
        seen = set(start)
        stack = list(seen)
        while stack:
            for nxt in links[stack.pop()]:
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append(nxt)
        return seen

    # -- routing --------------------------------------------------------------------

    def shortest_tree(
        self,
        origin: int,
        allowed: set[int] | frozenset[int] | None = None,
        min_radius_m: float = 0.0,
    ) -> ShortestTree:
        """Fastest-route tree from one edge (free-flow travel time, no U-turns).

        Args:
            origin: Index of the start edge.
            allowed: If given, only these edges may be used.
            min_radius_m: Junction turns tighter than this are not taken [m].

        Returns:
            The tree with each reached edge's predecessor, length and interaction count.
        """
        count = len(self.edge_ids)
        cost = [math.inf] * count
        parent = [-1] * count
        length = [0.0] * count
        interactions = [0] * count
        cost[origin] = 0.0
        length[origin] = self.length_m[origin]
        heap = [(0.0, origin)]
        while heap:
            here_cost, here = heapq.heappop(heap)
            if here_cost > cost[here]:
                continue
            for move in self.transitions[here]:
                nxt = move.to_index
                if move.direction in _TURNAROUND or (allowed is not None and nxt not in allowed):
                    continue
                if move.radius_m < min_radius_m:
                    continue
                step = (move.internal_length_m + self.length_m[nxt]) / self.speed_mps[nxt]
                if here_cost + step < cost[nxt]:
                    cost[nxt] = here_cost + step
                    parent[nxt] = here
                    length[nxt] = length[here] + move.internal_length_m + self.length_m[nxt]
                    interactions[nxt] = interactions[here] + (move.interaction is not None)
                    heapq.heappush(heap, (cost[nxt], nxt))
        return ShortestTree(origin, parent, length, interactions, cost)

    def tight_turns(self, min_radius_m: float = MIN_TURN_RADIUS_M) -> list[Transition]:
        """Junction turns tighter than ``min_radius_m``, tightest first."""
        tight = [t for ts in self.transitions for t in ts if t.radius_m < min_radius_m]
        tight = [t for t in tight if t.direction not in _TURNAROUND]
        return sorted(tight, key=lambda t: (t.radius_m, t.junction_id))

    def transition(self, from_index: int, to_index: int) -> Transition:
        """The transition between two consecutive edges.

        Raises:
            KeyError: if the edges are not connected for passenger cars.
        """
        for move in self.transitions[from_index]:
            if move.to_index == to_index:
                return move
        raise KeyError(f"{self.edge_ids[from_index]} -> {self.edge_ids[to_index]}: not connected")

    def describe(self, edge_ids: Iterable[str]) -> tuple[float, int, int, dict[str, int]]:
        """Length [m], junctions, interactions and interaction kinds of an edge sequence.

        Raises:
            KeyError: if an edge is unknown or two consecutive edges are not connected.
        """
        indices = []
        for eid in edge_ids:
            if eid not in self.index:
                raise KeyError(f"edge {eid!r} is not a passenger edge of this network")
            indices.append(self.index[eid])
        length = self.length_m[indices[0]]
        junctions, kinds = 0, {}
        for a, b in itertools.pairwise(indices):
            move = self.transition(a, b)
            length += move.internal_length_m + self.length_m[b]
            junctions += move.is_junction
            if move.interaction is not None:
                kinds[move.interaction] = kinds.get(move.interaction, 0) + 1
        return length, junctions, sum(kinds.values()), kinds


@dataclass(frozen=True)
class Routing:
    """Where a network's routes may start and end.

    Attributes:
        mode: ``core`` (within the strongly connected core) or ``entry-exit``.
        origins: Edge indices a route may start on.
        destinations: Edge indices a route may end on.
        allowed: Edge indices a route may use (None: any).
    """

    mode: str
    origins: tuple[int, ...]
    destinations: tuple[int, ...]
    allowed: frozenset[int] | None


_TURNAROUND = ("t", "T")


@dataclass(frozen=True)
class ShortestTree:
    """Fastest routes from one origin edge to every reachable edge."""

    origin: int
    parent: list[int]
    length_m: list[float]
    interactions: list[int]
    cost_s: list[float]

    def path(self, target: int) -> list[int]:
        """Edge indices from the origin to ``target`` (inclusive)."""
        path = [target]
        while path[-1] != self.origin:
            path.append(self.parent[path[-1]])
            if path[-1] < 0:
                raise KeyError("target not reachable")
        return path[::-1]


def _internal_length(net: sumolib.net.Net, connection) -> float:
    """Length of the internal lane chain of a connection [m] (0 without internal lanes)."""
    total = 0.0
    via = connection.getViaLaneID()
    hops = 0
    while via and hops < 4:
        lane = net.getLane(via)
        total += lane.getLength()
        nxt = lane.getOutgoing()
        via = nxt[0].getViaLaneID() if nxt else ""
        hops += 1
    return total


def _turn_radius(net: sumolib.net.Net, connection) -> float:
    """Mean radius of a connection's turn [m]: internal length over heading change.

    Infinite without internal lanes or for a heading change under about 11 degrees (a
    straight passage or a lane shift, not a turn).
    """
    length = _internal_length(net, connection)
    before = connection.getFromLane().getShape()
    after = connection.getToLane().getShape()
    if length <= 0.0 or len(before) < 2 or len(after) < 2:
        return math.inf
    heading_in = math.atan2(before[-1][1] - before[-2][1], before[-1][0] - before[-2][0])
    heading_out = math.atan2(after[1][1] - after[0][1], after[1][0] - after[0][0])
    change = abs((heading_out - heading_in + math.pi) % (2.0 * math.pi) - math.pi)
    return length / change if change > 0.2 else math.inf


def _near_straight_feeders(incoming, to_edge) -> int:
    """How many incoming edges flow into ``to_edge`` going (nearly) straight: 2+ is a merge."""
    feeders = 0
    for edge in incoming:
        connections = edge.getOutgoing().get(to_edge, [])
        if any(c.getDirection() in _STRAIGHT for c in connections):
            feeders += 1
    return feeders


_STRAIGHT = ("s", "L", "R")


def _interaction(connection, feeders: int, from_edge, to_edge, is_junction: bool) -> str | None:
    """The controlled interaction a connection meets, or None."""
    if connection.getTLSID():
        return "signal"
    kind = _STATE_KIND.get(connection.getState())
    if kind is not None:
        return kind
    if connection.getDirection() not in _STRAIGHT:
        return None
    if feeders >= 2:
        return "merge"
    from_lanes = from_edge.getLaneNumber()
    # A lane that ends mid-road forces a merge; at a junction, fewer lanes ahead is a turn
    # pocket or a narrower street, not a merge.
    if not is_junction and to_edge.getLaneNumber() < from_lanes:
        fed = {c.getFromLane().getIndex() for c in from_edge.getOutgoing().get(to_edge, [])}
        if len(fed) < from_lanes:
            return "lane_drop"
    return None


@lru_cache(maxsize=8)
def load_graph(path: str) -> RoadGraph:
    """Load a network file (``.net.xml`` or ``.net.xml.gz``) into a :class:`RoadGraph`."""
    net = sumolib.net.readNet(path, withInternal=True)
    return RoadGraph(net, Path(path))
