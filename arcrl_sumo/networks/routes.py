"""Seeded route sampling: fastest routes of a target length and interaction count.

A route is an edge sequence that SUMO accepts as is (every consecutive pair is joined by a
passenger-car connection through its junction). Its length is SUMO's driving distance from
the start of the first edge to the end of the last, junction-internal lanes included.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from pathlib import Path

from arcrl_sumo.networks.graph import MIN_TURN_RADIUS_M, RoadGraph, load_graph


@dataclass(frozen=True)
class Range:
    """A closed interval [low, high]; ``high`` may be infinite.

    Attributes:
        low: Lower bound.
        high: Upper bound.
    """

    low: float
    high: float

    def __post_init__(self) -> None:
        if self.low < 0 or self.high < self.low:
            raise ValueError(f"invalid range {self.low}-{self.high}")

    def __contains__(self, value: float) -> bool:
        return self.low <= value <= self.high

    @classmethod
    def parse(cls, text: str) -> Range:
        """Parse ``"1.8-7.4"``, ``"6-"`` (no upper bound) or ``"12"`` (exactly).

        Raises:
            ValueError: naming the text when it is not a range.
        """
        try:
            if "-" in text:
                low, high = text.split("-", 1)
                return cls(float(low), float(high) if high.strip() else float("inf"))
            return cls(float(text), float(text))
        except ValueError as error:
            raise ValueError(f"{text!r} is not a range like 1.8-7.4 ({error})") from None

    def __str__(self) -> str:
        high = "" if self.high == float("inf") else f"{self.high:g}"
        return f"{self.low:g}-{high}"


DEFAULT_LENGTH_KM = {
    "towns": Range(1.8, 7.4),
    "highways": Range(1.8, 3.2),
    "intersections": Range(0.35, 0.65),
}
"""Default route length range [km] per network category: the evaluation ranges of the
scenario families that draw it (``scenarios/*.yaml``; their training ranges contain them),
so a network that passes ``networks check`` has episodes to drive."""

DEFAULT_INTERACTIONS = {
    "towns": Range(6, 31),
    "highways": Range(0, float("inf")),
    "intersections": Range(1, float("inf")),
}
"""Default controlled-interaction range per network category."""


@dataclass(frozen=True)
class Route:
    """One sampled route.

    Attributes:
        edges: Edge ids in driving order.
        length_m: SUMO driving distance [m], junction-internal lanes included.
        junctions: Junctions passed (nodes with 3+ legs or a signal).
        interactions: Controlled interactions met (signals, stops, yields, merges).
        interaction_kinds: Interactions by kind.
    """

    edges: tuple[str, ...]
    length_m: float
    junctions: int
    interactions: int
    interaction_kinds: dict[str, int] = field(default_factory=dict)

    def as_dict(self) -> dict[str, object]:
        """Plain-data form for JSON output."""
        return {
            "length_km": round(self.length_m / 1000.0, 3),
            "junctions": self.junctions,
            "interactions": self.interactions,
            "interaction_kinds": dict(sorted(self.interaction_kinds.items())),
            "edges": list(self.edges),
        }


class NoRouteError(ValueError):
    """No route of the requested length and interaction count exists (or was found)."""


def describe(graph: RoadGraph, edges: tuple[str, ...]) -> Route:
    """Measure an edge sequence as a :class:`Route` (raises KeyError if not drivable)."""
    length, junctions, interactions, kinds = graph.describe(edges)
    return Route(tuple(edges), length, junctions, interactions, kinds)


def sample_routes(
    network: Path | str | RoadGraph,
    count: int,
    seed: int,
    length_km: Range,
    interactions: Range,
    max_origins: int = 400,
    min_turn_radius_m: float = MIN_TURN_RADIUS_M,
) -> list[Route]:
    """Sample distinct fastest routes whose length and interaction count lie in range.

    For each route a target length is drawn uniformly in ``length_km``, so lengths spread
    over the whole range; an origin edge is drawn from the network's origins (its strongly
    connected core, or its entry edges when it has no core: :meth:`RoadGraph.routing`), and
    among the fastest routes from it to a destination (free-flow travel time, no U-turns)
    the one closest to the target with an admissible interaction count is taken.

    Args:
        network: A ``.net.xml`` path or a loaded graph.
        count: Number of routes.
        seed: Seed; the same seed gives the same routes.
        length_km: Admissible route length [km].
        interactions: Admissible number of controlled interactions.
        max_origins: Origins tried in all before giving up.
        min_turn_radius_m: Junction turns tighter than this are avoided (default: the
            default ego's turning radius; 0 allows every turn) [m].

    Returns:
        ``count`` distinct routes, in sampling order.

    Raises:
        NoRouteError: if fewer than ``count`` routes were found; the message gives the
            longest route seen, so the caller can tell whether the range is reachable.
    """
    graph = network if isinstance(network, RoadGraph) else load_graph(str(network))
    rng = random.Random(seed)
    routing = graph.routing()
    origins, destinations = routing.origins, routing.destinations
    low_m, high_m = length_km.low * 1000.0, length_km.high * 1000.0
    routes: list[Route] = []
    seen: set[tuple[int, int]] = set()
    longest, shortest, most = 0.0, float("inf"), -1
    tolerance = max(0.05 * (high_m - low_m), 50.0)
    for _ in range(max_origins):
        if len(routes) >= count or not origins or not destinations:
            break
        target_m = rng.uniform(low_m, high_m) if high_m < float("inf") else low_m * 1.2
        origin = origins[rng.randrange(len(origins))]
        tree = graph.shortest_tree(origin, routing.allowed, min_turn_radius_m)
        best, best_gap = -1, float("inf")
        for candidate in destinations:
            if tree.parent[candidate] < 0 or (origin, candidate) in seen:
                continue
            length = tree.length_m[candidate]
            longest, shortest = max(longest, length), min(shortest, length)
            if not low_m <= length <= high_m:
                continue
            most = max(most, tree.interactions[candidate])
            if tree.interactions[candidate] not in interactions:
                continue
            gap = abs(length - target_m)
            if gap < best_gap:
                best, best_gap = candidate, gap
        if best < 0 or best_gap > tolerance:
            continue
        seen.add((origin, best))
        edges = tuple(graph.edge_ids[k] for k in tree.path(best))
        routes.append(describe(graph, edges))
    if len(routes) < count:
        raise NoRouteError(
            f"{graph.path}: found {len(routes)} of {count} routes with length {length_km} km "
            f"and {interactions} interactions (longest fastest route seen: "
            f"{longest / 1000.0:.2f} km{_shortest(shortest, low_m)}{_most(most)})"
        )
    return routes


def _most(most: int) -> str:
    """The most interactions seen on a route of the right length, for the error message."""
    return "" if most < 0 else f"; at most {most} interactions on one of the right length"


def _shortest(shortest: float, low_m: float) -> str:
    """The shortest route seen, for the error message, when even it is too long."""
    return (
        f", shortest {shortest / 1000.0:.2f} km"
        if shortest > low_m + 1e-9 and shortest < float("inf")
        else ""
    )
