"""Validation of network files, with one clear verdict per file and no tracebacks.

A network is usable when it is well-formed SUMO XML, right-hand, built with internal links,
has passenger-car lanes, most of whose length can be driven (within a strongly connected
core, or from entry edges at the border to exit edges), and at least one route of the
requested length and interaction count.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import sumolib

from arcrl_sumo.networks.graph import CORE_SHARE_MIN, MIN_TURN_RADIUS_M, RoadGraph
from arcrl_sumo.networks.registry import (
    CATEGORIES,
    JsonCache,
    NetworkEntry,
    NetworkSummary,
    cache_dir,
    file_digest,
    infer_category,
    open_network,
    summarise,
)
from arcrl_sumo.networks.routes import (
    DEFAULT_INTERACTIONS,
    DEFAULT_LENGTH_KM,
    NoRouteError,
    Range,
    sample_routes,
)

DRIVABLE_SHARE_MIN = CORE_SHARE_MIN
"""Smallest share of passenger lane length that routes must be able to drive."""

VALIDATOR_VERSION = 3
"""Bumped whenever the checks change, so cached verdicts are recomputed."""


@dataclass(frozen=True)
class Verdict:
    """Outcome of validating one file.

    Attributes:
        path: The file.
        ok: True when there are no problems.
        problems: What makes the file unusable (empty when ok).
        warnings: What is odd but usable.
        facts: Measured facts (edges, core share, route found, ...).
    """

    path: Path
    ok: bool
    problems: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    facts: dict[str, object] = field(default_factory=dict)

    def line(self) -> str:
        """One line: ``PASS path (facts)`` or ``FAIL path: problem; problem``."""
        if self.ok:
            facts = self.facts
            text = (
                f"PASS {self.path}: {facts.get('category')}, {facts.get('passenger_edges')} "
                f"passenger edges, {_region(facts)}, route {facts.get('route_km')} km"
            )
            if self.warnings:
                text += " (warning: " + "; ".join(self.warnings) + ")"
            return text
        return f"FAIL {self.path}: " + "; ".join(self.problems)

    def as_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {
            "path": str(self.path),
            "ok": self.ok,
            "problems": list(self.problems),
            "warnings": list(self.warnings),
            "facts": self.facts,
        }


def validate(
    path: Path,
    category: str | None = None,
    length_km: Range | None = None,
    interactions: Range | None = None,
) -> Verdict:
    """Check one network file; never raises for a bad file.

    Args:
        path: A ``.net.xml`` or ``.net.xml.gz`` file.
        category: Category for the default route ranges; inferred when None.
        length_km: Route length that must be possible [km]; category default when None.
        interactions: Interaction count that must be possible; category default when None.
    """
    path = Path(path)
    opened = _read_network(path)
    if isinstance(opened, Verdict):
        return opened
    net, summary = opened
    inferred = category is None
    category = category or infer_category(summary)
    graph = RoadGraph(net, path)
    problems: list[str] = []
    warnings: list[str] = []
    facts: dict[str, object] = {"category": category, "passenger_edges": len(graph.edge_ids)}
    if not graph.edge_ids:
        problems.append("no lane allows passenger cars")
        return Verdict(path, False, tuple(problems), facts=facts)
    if not any(e.getFunction() == "internal" for e in net.getEdges(withInternal=True)):
        problems.append(
            "no junction-internal lanes (built with --no-internal-links?): the ego inside a "
            "junction would be off-road; rebuild with internal links"
        )
    _check_core(graph, problems, warnings, facts)
    _check_turns(graph, warnings, facts)
    if not problems:
        _check_route(graph, category, length_km, interactions, problems, facts)
        if problems and inferred and length_km is None and interactions is None:
            sidecar = path.name.split(".net.xml")[0] + ".meta.yaml"
            problems[-1] += (
                f" (the category {category} was inferred; if the network is another kind, "
                f"say so in a sidecar {sidecar}: "
                + " or ".join(f"'category: {c}'" for c in CATEGORIES if c != category)
                + ")"
            )
    return Verdict(path, not problems, tuple(problems), tuple(warnings), facts)


def _read_network(path: Path) -> tuple[sumolib.net.Net, NetworkSummary] | Verdict:
    """The network and its summary, or the failing verdict of a file that is not one."""
    if not path.is_file():
        return Verdict(path, False, ("file not found",))
    try:
        root_tag, lefthand = _root_element(path)
        summary = summarise(path)
    except ET.ParseError as error:
        line, column = getattr(error, "position", (0, 0))
        return Verdict(
            path, False, (f"malformed XML at line {line}, column {column}: {_reason(error)}",)
        )
    except (OSError, EOFError) as error:
        return Verdict(path, False, (f"cannot read file: {error}",))
    if root_tag != "net":
        return Verdict(
            path, False, (f"not a SUMO network: root element is <{root_tag}>, not <net>",)
        )
    if lefthand:
        return Verdict(
            path,
            False,
            (
                "lefthand networks are unsupported (the ego model, shield and scenarios assume "
                "right-hand traffic)",
            ),
        )
    try:
        net = sumolib.net.readNet(str(path), withInternal=True)
    except Exception as error:  # sumolib raises many kinds on a broken net
        return Verdict(path, False, (f"sumolib cannot read the network: {error}",))
    return net, summary


def _check_core(
    graph: RoadGraph, problems: list[str], warnings: list[str], facts: dict[str, object]
) -> None:
    """Check that routes can drive most passenger lane length (records the facts)."""
    components = graph.components()
    routing = graph.routing()
    drivable = graph.drivable_share(routing)
    facts["core_share"] = round(graph.core_share(), 4)
    facts["components"] = len(components)
    facts["routing"] = routing.mode
    facts["drivable_share"] = round(drivable, 4)
    if routing.mode == "entry-exit":
        facts["entries"], facts["exits"] = len(routing.origins), len(routing.destinations)
    if drivable < DRIVABLE_SHARE_MIN:  # only without a core: a core mode network drives it
        problems.append(
            f"disconnected: no strongly connected core (the largest of "
            f"{len(components)} pieces holds {100 * graph.core_share():.0f}% of passenger "
            f"lane length) and only "
            f"{100 * drivable:.0f}% lies on a route from one of {len(routing.origins)} "
            f"entry edges to one of {len(routing.destinations)} exit edges"
        )
    elif drivable < 0.999:
        outside = len(graph.edge_ids) - len(components[0]) if routing.mode == "core" else None
        what = (
            f"{outside} passenger edges"
            if outside is not None
            else (f"{100 * (1 - drivable):.0f}% of passenger lane length")
        )
        warnings.append(f"{what} outside the drivable region")


def _check_turns(graph: RoadGraph, warnings: list[str], facts: dict[str, object]) -> None:
    """Warn of junction turns tighter than the ego can drive (routes avoid them)."""
    tight = graph.tight_turns(MIN_TURN_RADIUS_M)
    facts["tight_turns"] = len(tight)
    if tight:
        junctions = sorted({t.junction_id for t in tight})
        named = ", ".join(
            f"{t.junction_id} ({t.radius_m:.1f} m)"
            for t in sorted({t.junction_id: t for t in reversed(tight)}.values(),
                            key=lambda t: t.radius_m)[:3]
        )  # fmt: skip
        more = f" and {len(junctions) - 3} more" if len(junctions) > 3 else ""
        warnings.append(
            f"{len(tight)} junction turns tighter than the ego's {MIN_TURN_RADIUS_M} m turning "
            f"radius, at {named}{more}; routes avoid them"
        )


def _region(facts: dict[str, object]) -> str:
    """The drivable region in words, for a verdict's line."""
    if facts.get("routing") == "entry-exit":
        return (
            f"entry-to-exit routes over {100 * float(facts.get('drivable_share', 0)):.0f}% "
            f"of lanes ({facts.get('entries')} entries, {facts.get('exits')} exits)"
        )
    return f"core {100 * float(facts.get('core_share', 0)):.0f}% of lanes"


def _check_route(
    graph: RoadGraph,
    category: str,
    length_km: Range | None,
    interactions: Range | None,
    problems: list[str],
    facts: dict[str, object],
) -> None:
    """Check that a route of the requested length and interaction count exists."""
    length_km = length_km or DEFAULT_LENGTH_KM.get(category, DEFAULT_LENGTH_KM["towns"])
    interactions = interactions or DEFAULT_INTERACTIONS.get(category, DEFAULT_INTERACTIONS["towns"])
    try:
        route = sample_routes(graph, 1, 0, length_km, interactions)[0]
        facts["route_km"] = round(route.length_m / 1000.0, 3)
    except NoRouteError as error:
        detail = str(error).split(": ", 1)[-1]
        tight = facts.get("tight_turns", 0)
        if tight:
            detail += (
                f" (routes avoid the {tight} junction turns tighter than the ego's "
                f"{MIN_TURN_RADIUS_M} m turning radius)"
            )
        problems.append(f"no route of the requested length: {detail}")


def validate_cached(
    path: Path, category: str | None = None, cache: JsonCache | None = None
) -> Verdict:
    """:func:`validate` with default ranges, cached by file content and validator version."""
    own = cache is None
    cache = cache or JsonCache(cache_dir() / "verdicts.json")
    key = f"v{VALIDATOR_VERSION}:{category}:{file_digest(path)}"
    hit = cache.get(key)
    if isinstance(hit, dict):
        return Verdict(
            Path(path),
            bool(hit["ok"]),
            tuple(hit["problems"]),
            tuple(hit["warnings"]),
            dict(hit["facts"]),
        )
    verdict = validate(path, category)
    record = verdict.as_dict()
    record.pop("path")
    cache.put(key, record)
    if own:
        cache.save()
    return verdict


_VERDICTS: dict[tuple[str, str, int, int], Verdict] = {}


def entry_verdict(entry: NetworkEntry) -> Verdict | None:
    """The verdict on a discovered network that must pass before episodes are drawn on it.

    Library networks are trusted (every one is validated by the test suite), so this is
    None for them unless discovery found a problem; a user's network is validated once per
    file content (cached on disk, and in this process by modification time and size).
    """
    if entry.problem:
        return Verdict(entry.path, False, (entry.problem,))
    if entry.library:
        return None
    stat = entry.path.stat()
    key = (str(entry.path), entry.category, stat.st_mtime_ns, stat.st_size)
    if key not in _VERDICTS:
        _VERDICTS[key] = validate_cached(entry.path, entry.category)
    return _VERDICTS[key]


def usable(entry: NetworkEntry) -> bool:
    """Whether episodes may be drawn on a discovered network (see :func:`entry_verdict`)."""
    verdict = entry_verdict(entry)
    return verdict is None or verdict.ok


def _root_element(path: Path) -> tuple[str, bool]:
    """Tag of the root element and whether the network is lefthand (reads only the start)."""
    with open_network(path) as stream:
        for _, element in ET.iterparse(stream, events=("start",)):
            return element.tag, element.get("lefthand", "false").lower() == "true"
    raise ET.ParseError("empty document")


def _reason(error: ET.ParseError) -> str:
    """The parser's message without its trailing position."""
    return str(error).split(": line")[0]
