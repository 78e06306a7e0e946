"""Validation of network files, with one clear verdict per file and no tracebacks.

A network is usable when it is well-formed SUMO XML, right-hand, built with internal links,
has passenger-car lanes, a strongly connected drivable core holding most of them, and at
least one route of the requested length and interaction count.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import sumolib

from arcrl_sumo.networks.graph import RoadGraph
from arcrl_sumo.networks.registry import (
    JsonCache,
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

CORE_SHARE_MIN = 0.5
"""Smallest share of passenger lane length the drivable core must hold."""

VALIDATOR_VERSION = 1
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
                f"passenger edges, core {100 * float(facts.get('core_share', 0)):.0f}% of lanes, "
                f"route {facts.get('route_km')} km"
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
    if not problems:
        _check_route(graph, category, length_km, interactions, problems, facts)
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
    """Check that the drivable core holds most passenger lane length (records its facts)."""
    components = graph.components()
    total = sum(graph.length_m)
    core_share = sum(graph.length_m[k] for k in components[0]) / total if total else 0.0
    facts["core_share"] = round(core_share, 4)
    facts["components"] = len(components)
    if core_share < CORE_SHARE_MIN:
        problems.append(
            f"disconnected: the largest strongly connected piece holds only "
            f"{100 * core_share:.0f}% of passenger lane length ({len(components)} pieces)"
        )
    elif len(components) > 1:
        outside = len(graph.edge_ids) - len(components[0])
        warnings.append(f"{outside} passenger edges outside the drivable core")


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


def _root_element(path: Path) -> tuple[str, bool]:
    """Tag of the root element and whether the network is lefthand (reads only the start)."""
    with open_network(path) as stream:
        for _, element in ET.iterparse(stream, events=("start",)):
            return element.tag, element.get("lefthand", "false").lower() == "true"
    raise ET.ParseError("empty document")


def _reason(error: ET.ParseError) -> str:
    """The parser's message without its trailing position."""
    return str(error).split(": line")[0]
