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
    """

    to_index: int
    internal_length_m: float
    direction: str
    junction_id: str
    is_junction: bool
    interaction: str | None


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

    # -- routing --------------------------------------------------------------------

    def shortest_tree(self, origin: int, allowed: set[int] | None = None) -> ShortestTree:
        """Fastest-route tree from one edge (free-flow travel time, no U-turns).

        Args:
            origin: Index of the start edge.
            allowed: If given, only these edges may be used.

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
                if move.direction in ("t", "T") or (allowed is not None and nxt not in allowed):
                    continue
                step = (move.internal_length_m + self.length_m[nxt]) / self.speed_mps[nxt]
                if here_cost + step < cost[nxt]:
                    cost[nxt] = here_cost + step
                    parent[nxt] = here
                    length[nxt] = length[here] + move.internal_length_m + self.length_m[nxt]
                    interactions[nxt] = interactions[here] + (move.interaction is not None)
                    heapq.heappush(heap, (cost[nxt], nxt))
        return ShortestTree(origin, parent, length, interactions, cost)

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
