"""The eight towns: urban layouts large enough for 1.8 to 7.4 km routes.

Each town spans about 5 x 5 km or more (a 7.4 km shortest route needs that much room) and
mixes street classes, so that routes of equal length cross different numbers of controlled
interactions. Every recipe is seeded and pure: the same code gives the same plain XML.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from dataclasses import dataclass, field

from arcrl_sumo.networks.plainxml import NetworkSource, Node
from arcrl_sumo.networks.recipes.common import (
    Elevation,
    RoadClass,
    RoundaboutLeg,
    add_roundabout,
    add_turn_pocket,
    arc_points,
    connect_pockets,
    flat,
)

CATEGORY = "towns"

LOCAL = RoadClass(lanes=1, speed_kmh=30, priority=1)
COLLECTOR = RoadClass(lanes=1, speed_kmh=40, priority=2)
ARTERIAL = RoadClass(lanes=2, speed_kmh=50, priority=3)
FAST_ARTERIAL = RoadClass(lanes=2, speed_kmh=60, priority=4)
BOULEVARD = RoadClass(lanes=3, speed_kmh=60, priority=4)
RING_ROAD = RoadClass(lanes=2, speed_kmh=70, priority=5)

# A control rule maps (horizontal street class, vertical street class, rng) to a SUMO
# junction type and, for signals, the controller type.
Control = Callable[[RoadClass, RoadClass, random.Random], tuple[str, str | None]]


def hills(amplitude_m: float, wavelength_m: float) -> Elevation:
    """Smooth rolling terrain: z = A sin(2 pi x / L) cos(2 pi y / 1.3 L) [m]."""

    def elevation(x: float, y: float) -> float:
        k = 2.0 * math.pi / wavelength_m
        return amplitude_m * math.sin(k * x) * math.cos(k * y / 1.3)

    return elevation


@dataclass
class GridPlan:
    """Parameters of a grid-like town.

    Attributes:
        xs: Easting of each north-south street [m].
        ys: Northing of each east-west street [m].
        street_class: Class of street ``index`` along ``axis`` ("x" for north-south).
        control: Junction control rule.
        oneway: Direction (+1 / -1) of one-way street ``index`` on ``axis``, 0 if two-way.
        jitter_m: Random displacement of each junction [m].
        removed_fraction: Share of local street segments to remove (kept strongly connected).
        elevation: Terrain [m].
        pockets: Give signalised approaches of 2+ lane streets a left-turn pocket.
        roundabout_radius: Radius [m] of a roundabout at junction (i, j), or None.
        seed: Seed of the recipe's random draws.
    """

    xs: list[float]
    ys: list[float]
    street_class: Callable[[str, int], RoadClass]
    control: Control
    oneway: Callable[[str, int], int] = lambda _axis, _index: 0
    jitter_m: float = 0.0
    removed_fraction: float = 0.0
    elevation: Elevation = flat
    pockets: bool = False
    roundabout_radius: Callable[[int, int], float | None] = lambda _i, _j: None
    seed: int = 0
    extra_options: tuple[str, ...] = field(default_factory=tuple)


def _strongly_connected(nodes: set[str], arcs: set[tuple[str, str]]) -> bool:
    if not nodes:
        return True
    forward: dict[str, list[str]] = {n: [] for n in nodes}
    backward: dict[str, list[str]] = {n: [] for n in nodes}
    for a, b in arcs:
        forward[a].append(b)
        backward[b].append(a)
    start = next(iter(sorted(nodes)))
    for adjacency in (forward, backward):
        seen, stack = {start}, [start]
        while stack:
            for nxt in adjacency[stack.pop()]:
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append(nxt)
        if seen != nodes:
            return False
    return True


def grid_town(name: str, description: str, plan: GridPlan) -> NetworkSource:
    """Build a grid-like town from a :class:`GridPlan`."""
    rng = random.Random(plan.seed)
    source = NetworkSource(name, CATEGORY, description, netconvert_options=plan.extra_options)
    positions = _grid_positions(plan, rng)
    segments = _grid_segments(len(plan.xs), len(plan.ys))
    kept = _thin_out(plan, rng, segments, positions)
    roundabouts = _add_junctions(source, plan, rng, kept, positions)
    ring_legs, plain_segments = _attach_legs(name, plan, kept, positions, roundabouts)
    _add_streets(source, plan, plain_segments)
    _add_roundabouts(source, plan, ring_legs, roundabouts, positions)
    if plan.pockets:
        _add_pockets(source)
    return source


def _grid_positions(
    plan: GridPlan, rng: random.Random
) -> dict[tuple[int, int], tuple[float, float]]:
    """Junction positions, inner ones jittered by up to ``plan.jitter_m``."""
    nx, ny = len(plan.xs), len(plan.ys)
    positions: dict[tuple[int, int], tuple[float, float]] = {}
    for i in range(nx):
        for j in range(ny):
            border = i in (0, nx - 1) or j in (0, ny - 1)
            jx = 0.0 if border else rng.uniform(-plan.jitter_m, plan.jitter_m)
            jy = 0.0 if border else rng.uniform(-plan.jitter_m, plan.jitter_m)
            positions[i, j] = (plan.xs[i] + jx, plan.ys[j] + jy)
    return positions


def _grid_segments(nx: int, ny: int) -> list[tuple[tuple[int, int], tuple[int, int], str, int]]:
    """Every street segment between neighbouring junctions, east-west streets first."""
    # Segments: ((i, j), (i2, j2), axis-of-street, street-index).
    segments = []
    for j in range(ny):
        for i in range(nx - 1):
            segments.append(((i, j), (i + 1, j), "y", j))
    for i in range(nx):
        for j in range(ny - 1):
            segments.append(((i, j), (i, j + 1), "x", i))
    return segments


def _thin_out(plan: GridPlan, rng: random.Random, segments, positions) -> list:
    """Remove ``plan.removed_fraction`` of the local segments, keeping the town connected."""

    def arcs_of(segment):
        a, b, axis, index = segment
        direction = plan.oneway(axis, index)
        if direction > 0:
            return {(a, b)}
        if direction < 0:
            return {(b, a)}
        return {(a, b), (b, a)}

    kept = list(segments)
    removable = [s for s in segments if plan.street_class(s[2], s[3]).priority <= 1]
    rng.shuffle(removable)
    target = int(plan.removed_fraction * len(removable))
    all_nodes = {f"{i},{j}" for i, j in positions}

    def arc_set(segs):
        return {(f"{a[0]},{a[1]}", f"{b[0]},{b[1]}") for s in segs for a, b in arcs_of(s)}

    removed = 0
    for segment in removable:
        if removed >= target:
            break
        trial = [s for s in kept if s is not segment]
        degree: dict[tuple[int, int], int] = {}
        for a, b, _, _ in trial:
            degree[a] = degree.get(a, 0) + 1
            degree[b] = degree.get(b, 0) + 1
        if min(degree.get(segment[0], 0), degree.get(segment[1], 0)) < 3:
            continue  # no dead ends or two-leg kinks
        if _strongly_connected(all_nodes, arc_set(trial)):
            kept = trial
            removed += 1
    return kept


def _add_junctions(source: NetworkSource, plan: GridPlan, rng: random.Random, kept, positions):
    """Add the junction nodes; returns the radius of each roundabout junction (not added)."""
    # Junction control from the classes of the streets that actually meet there.
    meeting: dict[tuple[int, int], list[RoadClass]] = {p: [] for p in positions}
    for a, b, axis, index in kept:
        cls = plan.street_class(axis, index)
        meeting[a].append(cls)
        meeting[b].append(cls)
    roundabouts: dict[tuple[int, int], float] = {}
    for (i, j), classes in meeting.items():
        radius = plan.roundabout_radius(i, j)
        if radius is not None and len(classes) >= 3:
            roundabouts[i, j] = radius
            continue
        x, y = positions[i, j]
        node_type, tls = "priority", None
        if len(classes) >= 3:
            node_type, tls = plan.control(plan.street_class("y", j), plan.street_class("x", i), rng)
        source.add_node(Node(f"n{i}_{j}", x, y, plan.elevation(x, y), node_type, tls))
    return roundabouts


def _attach_legs(name: str, plan: GridPlan, kept, positions, roundabouts):
    """The roundabout legs of each roundabout junction, and the segments between plain ones."""
    # Roundabout junctions: their legs attach to ring nodes, not to the centre.
    ring_legs: dict[tuple[int, int], list[tuple[float, tuple[int, int], RoadClass]]] = {}
    plain_segments = []
    for a, b, axis, index in kept:
        cls = plan.street_class(axis, index)
        if a in roundabouts or b in roundabouts:
            for centre, other in ((a, b), (b, a)):
                if centre in roundabouts:
                    (cx, cy), (ox, oy) = positions[centre], positions[other]
                    angle = math.degrees(math.atan2(oy - cy, ox - cx))
                    ring_legs.setdefault(centre, []).append((angle, other, cls))
            if a in roundabouts and b in roundabouts:
                raise ValueError(f"{name}: adjacent roundabouts at {a} and {b}")
            continue
        plain_segments.append((a, b, axis, index, cls))
    return ring_legs, plain_segments


def _add_streets(source: NetworkSource, plan: GridPlan, plain_segments) -> None:
    """Add the roads between plain junctions (one-way ones in their direction)."""
    for a, b, axis, index, cls in plain_segments:
        direction = plan.oneway(axis, index)
        na, nb = f"n{a[0]}_{a[1]}", f"n{b[0]}_{b[1]}"
        if direction < 0:
            na, nb = nb, na
        source.add_road(na, nb, cls.lanes, cls.speed_mps, cls.priority, oneway=direction != 0)


def _add_roundabouts(source: NetworkSource, plan: GridPlan, ring_legs, roundabouts, positions):
    """Add each roundabout with its legs (two ring lanes for big ones on 2+ lane streets)."""
    for (i, j), legs in sorted(ring_legs.items()):
        radius = roundabouts[i, j]
        ring_lanes = 2 if max(c.lanes for _, _, c in legs) >= 2 and radius >= 25 else 1
        add_roundabout(
            source,
            f"n{i}_{j}",
            positions[i, j],
            radius,
            [RoundaboutLeg(angle, f"n{o[0]}_{o[1]}", cls) for angle, o, cls in legs],
            ring_lanes=ring_lanes,
            ring_speed_kmh=30,
            elevation=plan.elevation,
        )


def _add_pockets(source: NetworkSource) -> None:
    """Give signalised approaches of 2+ lane streets a left-turn pocket."""
    pockets = []
    for edge in list(source.edges.values()):
        end = source.nodes[edge.to_node]
        if end.node_type == "traffic_light" and edge.lanes >= 2 and not edge.shape:
            pockets.append(add_turn_pocket(source, edge.edge_id, 50.0))
    connect_pockets(source, pockets)


def _spacing(total_m: float, step_m: float) -> list[float]:
    count = round(total_m / step_m)
    return [k * total_m / count for k in range(count + 1)]


def _variable_spacing(rng: random.Random, total_m: float, low: float, high: float) -> list[float]:
    coords = [0.0]
    while coords[-1] < total_m - high:
        coords.append(coords[-1] + rng.uniform(low, high))
    coords.append(total_m)
    return coords


def _every(n: int, major: RoadClass, minor: RoadClass) -> Callable[[str, int], RoadClass]:
    return lambda _axis, index: major if index % n == 0 else minor


def _signal_major_crossings(
    signal_priority: int, tls: str = "static", minor: str = "priority"
) -> Control:
    """Signals where two streets of rank >= signal_priority cross; otherwise ``minor``."""

    def control(h: RoadClass, v: RoadClass, _rng: random.Random) -> tuple[str, str | None]:
        if min(h.priority, v.priority) >= signal_priority:
            return "traffic_light", tls
        if max(h.priority, v.priority) <= 1 and minor == "priority":
            return "right_before_left", None
        return minor, None

    return control


def grid_regular() -> NetworkSource:
    """Regular 250 m grid, arterials every 1 km."""
    return grid_town(
        "grid_regular",
        "Regular 250 m street grid over 5 x 5 km; 2-lane 50 km/h arterials every 1 km with "
        "fixed-time signals where they cross; 30 km/h local streets, right-before-left "
        "among themselves and yielding to arterials.",
        GridPlan(
            xs=_spacing(5000, 250),
            ys=_spacing(5000, 250),
            street_class=_every(4, ARTERIAL, LOCAL),
            control=_signal_major_crossings(3),
        ),
    )


def grid_irregular() -> NetworkSource:
    """Irregular block sizes, jittered junctions, missing local links."""
    rng = random.Random(11)
    return grid_town(
        "grid_irregular",
        "Irregular grid over 5.4 x 5 km: block sides 180 to 420 m, jittered junctions, "
        "8% of local links missing; 60 km/h arterials with actuated signals, 40 km/h "
        "collectors with priority junctions, 30 km/h local streets.",
        GridPlan(
            xs=_variable_spacing(rng, 5400, 180, 420),
            ys=_variable_spacing(rng, 5000, 180, 420),
            street_class=lambda axis, index: (
                FAST_ARTERIAL if index % 4 == 1 else COLLECTOR if index % 2 == 0 else LOCAL
            ),
            control=_signal_major_crossings(2, tls="actuated"),
            jitter_m=40.0,
            removed_fraction=0.08,
            seed=12,
        ),
    )


def old_town() -> NetworkSource:
    """Dense old core with short blocks on hilly ground, in a coarser outer grid."""
    core = [1800 + 110 * k for k in range(19)]  # 1.8 .. 3.78 km, 110 m blocks
    outer_low = [0, 400, 800, 1200, 1550]
    outer_high = [4100, 4450, 4850, 5250, 5600]
    coords = outer_low + core + outer_high

    def street_class(_axis: str, index: int) -> RoadClass:
        if index in (len(outer_low) - 1, len(outer_low) + len(core)):
            return ARTERIAL  # the boulevards ringing the old core
        if len(outer_low) <= index < len(outer_low) + len(core):
            return LOCAL
        return COLLECTOR

    return grid_town(
        "old_town",
        "Old town: a 2 x 2 km core of 110 m blocks (30 km/h, one lane, right-before-left, "
        "several one-way streets) on hills up to 18 m, ringed by 50 km/h signalised "
        "boulevards, inside a 400 m grid of 40 km/h collectors; 5.6 x 5.6 km.",
        GridPlan(
            xs=list(map(float, coords)),
            ys=list(map(float, coords)),
            street_class=street_class,
            control=_signal_major_crossings(2, minor="priority"),
            oneway=lambda _axis, index: (
                (1 if index % 4 == 0 else -1)
                if len(outer_low) < index < len(outer_low) + len(core) - 1 and index % 2 == 0
                else 0
            ),
            jitter_m=22.0,
            elevation=hills(18.0, 2600.0),
            seed=21,
        ),
    )


def suburban_roundabouts() -> NetworkSource:
    """Suburban 70 km/h arterials meeting at roundabouts, with collector streets between."""

    def street_class(_axis: str, index: int) -> RoadClass:
        return RoadClass(2, 70, 4) if index % 4 == 0 else COLLECTOR

    def control(h: RoadClass, v: RoadClass, _rng: random.Random) -> tuple[str, str | None]:
        return ("allway_stop", None) if h.priority == v.priority else ("priority_stop", None)

    return grid_town(
        "suburban_roundabouts",
        "Suburbs over 6 x 6 km: 2-lane 70 km/h arterials on a 1.2 km grid meeting at "
        "roundabouts (two-lane where both arterials are), 40 km/h collectors every 300 m "
        "with stop signs at arterials and all-way stops among themselves.",
        GridPlan(
            xs=_spacing(6000, 300),
            ys=_spacing(6000, 300),
            street_class=street_class,
            control=control,
            roundabout_radius=lambda i, j: 28.0 if i % 4 == 0 and j % 4 == 0 else None,
            elevation=hills(10.0, 4000.0),
            seed=31,
        ),
    )


def mixed_control() -> NetworkSource:
    """Every kind of junction control drawn at random on a 270 m grid."""
    kinds = [
        ("traffic_light", "static"),
        ("traffic_light", "actuated"),
        ("priority", None),
        ("priority_stop", None),
        ("allway_stop", None),
        ("right_before_left", None),
    ]

    def control(h: RoadClass, v: RoadClass, rng: random.Random) -> tuple[str, str | None]:
        if min(h.priority, v.priority) >= 3:
            return kinds[rng.randrange(2)]
        if max(h.priority, v.priority) <= 1:
            return kinds[2 + rng.randrange(4)]
        return kinds[rng.randrange(4)]

    return grid_town(
        "mixed_control",
        "Mixed control over 5.4 x 5.4 km: 270 m grid where each junction is drawn from "
        "fixed-time signal, actuated signal, priority, priority-stop, all-way stop and "
        "right-before-left; 50 km/h arterials every 4 blocks, 40 km/h collectors between.",
        GridPlan(
            xs=_spacing(5400, 270),
            ys=_spacing(5400, 270),
            street_class=lambda axis, index: ARTERIAL if index % 4 == 2 else COLLECTOR,
            control=control,
            jitter_m=15.0,
            seed=41,
        ),
    )


def one_way_pairs() -> NetworkSource:
    """Downtown of one-way couplets with signals at every crossing of two couplets."""
    one_way = RoadClass(lanes=2, speed_kmh=50, priority=3)

    def oneway(axis: str, index: int) -> int:
        if index % 6 == 0:
            return 0  # two-way arterials bound the one-way districts
        return 1 if index % 2 == 0 else -1

    return grid_town(
        "one_way_pairs",
        "One-way pairs over 5.2 x 5.2 km: a 200 m grid of alternating one-way 2-lane "
        "50 km/h streets, signalised where two cross (fixed-time), bounded every 1.2 km by "
        "two-way 3-lane 60 km/h avenues with signals.",
        GridPlan(
            xs=_spacing(5200, 200),
            ys=_spacing(5200, 200),
            street_class=lambda axis, index: BOULEVARD if index % 6 == 0 else one_way,
            control=lambda h, v, rng: (
                ("traffic_light", "static")
                if h.priority >= 4 or v.priority >= 4 or rng.random() < 0.5
                else ("priority", None)
            ),
            oneway=oneway,
            seed=51,
        ),
    )


def multilane_arterials() -> NetworkSource:
    """3-lane arterials with protected left-turn pockets, local streets in between."""
    arterial = RoadClass(lanes=3, speed_kmh=70, priority=5)

    def control(h: RoadClass, v: RoadClass, _rng: random.Random) -> tuple[str, str | None]:
        if min(h.priority, v.priority) >= 5:
            return "traffic_light", "actuated"
        if max(h.priority, v.priority) >= 5:
            return "priority_stop", None
        return "right_before_left", None

    return grid_town(
        "multilane_arterials",
        "Multi-lane arterials over 6 x 6 km: 3-lane 70 km/h arterials every 750 m with "
        "actuated signals and exclusive left-turn pockets (protected left phases); 30 km/h "
        "local streets every 250 m stop at the arterials.",
        GridPlan(
            xs=_spacing(6000, 250),
            ys=_spacing(6000, 250),
            street_class=_every(3, arterial, LOCAL),
            control=control,
            pockets=True,
            elevation=hills(6.0, 5000.0),
            seed=61,
        ),
    )


def radial_ring() -> NetworkSource:
    """Concentric rings and radial spokes, denser towards the centre, on a central hill."""
    source = NetworkSource(
        "radial_ring",
        CATEGORY,
        "Radial-ring city 8.4 km across: 8 concentric ring roads (radius 0.3 to 4.2 km, "
        "70 km/h outer ring) and radial spokes that multiply outwards; fixed-time "
        "signals where spokes cross rings, priority T-junctions where new spokes start; "
        "a 35 m hill at the centre.",
    )

    def elevation(x: float, y: float) -> float:
        return 35.0 * math.exp(-(x * x + y * y) / (2.0 * 1600.0**2))

    rings = [
        (300, 8),
        (600, 16),
        (950, 16),
        (1350, 32),
        (1800, 32),
        (2400, 32),
        (3200, 64),
        (4200, 64),
    ]
    spoke_class = RoadClass(2, 50, 3)
    minor_spoke = RoadClass(1, 40, 2)
    node_ids: dict[tuple[int, int], str] = {}
    for k, (radius, count) in enumerate(rings):
        for m in range(count):
            angle = 2.0 * math.pi * m / count
            x, y = radius * math.cos(angle), radius * math.sin(angle)
            signal = k > 0 and m % (count // rings[k - 1][1]) == 0
            node = Node(
                f"r{k}_{m}",
                x,
                y,
                elevation(x, y),
                "traffic_light" if signal else "priority",
                "static" if signal else None,
            )
            node_ids[k, m] = source.add_node(node).node_id
    for k, (radius, count) in enumerate(rings):
        ring_class = RING_ROAD if k == len(rings) - 1 else ARTERIAL
        for m in range(count):
            a, b = node_ids[k, m], node_ids[k, (m + 1) % count]
            start, end = 360.0 * m / count, 360.0 * (m + 1) / count
            shape = [(x, y, elevation(x, y)) for x, y in arc_points(0, 0, radius, start, end)]
            source.add_road(
                a, b, ring_class.lanes, ring_class.speed_mps, ring_class.priority, shape=shape
            )
        if k + 1 < len(rings):
            ratio = rings[k + 1][1] // count
            for m in range(count):
                main = (m % 2 == 0) if k > 0 else True
                cls = spoke_class if main else minor_spoke
                source.add_road(
                    node_ids[k, m],
                    node_ids[k + 1, m * ratio],
                    cls.lanes,
                    cls.speed_mps,
                    cls.priority,
                )
    return source


RECIPES = {
    "grid_regular": grid_regular,
    "grid_irregular": grid_irregular,
    "radial_ring": radial_ring,
    "old_town": old_town,
    "suburban_roundabouts": suburban_roundabouts,
    "mixed_control": mixed_control,
    "one_way_pairs": one_way_pairs,
    "multilane_arterials": multilane_arterials,
}
