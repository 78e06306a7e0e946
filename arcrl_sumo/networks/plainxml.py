"""SUMO plain-XML network sources and their deterministic build with netconvert.

A :class:`NetworkSource` is the committed, human-readable description of one library
network: nodes, edges, explicit connections and roundabouts, written as SUMO's plain XML
(``.nod.xml``, ``.edg.xml``, ``.con.xml``) and built into a ``.net.xml`` by netconvert.

Builds are reproducible: netconvert runs with relative paths from the library root, so the
configuration it records in its header is the same wherever the library lives, and the one
line that differs between runs (the ``generated on <timestamp>`` comment) is normalised.
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

NODE_TYPES = (
    "priority",
    "traffic_light",
    "right_before_left",
    "allway_stop",
    "priority_stop",
    "zipper",
    "dead_end",
)
"""Junction types the library uses (SUMO names)."""

TLS_TYPES = ("static", "actuated")

# netconvert options every library network is built with. U-turns only at dead ends:
# a mid-block U-turn is not a manoeuvre the scenarios want, and dead-end turnarounds keep
# approach-cross-exit networks strongly connected. Corner radius 8 m (netconvert's default
# is 4 m): junction-internal lanes must be drivable by a passenger car, whose smallest
# turning radius is about 5.5 m; urban kerb radii are 6 to 10 m.
BASE_NETCONVERT_OPTIONS: tuple[str, ...] = (
    "--no-turnarounds.except-deadend",
    "true",
    "--default.junctions.radius",
    "8",
    "--junctions.corner-detail",
    "5",
    "--tls.default-type",
    "static",
)

_GENERATED_ON = re.compile(r"<!-- generated on \S+ by (Eclipse SUMO [^\n]*)")

Point = tuple[float, float, float]


@dataclass(frozen=True)
class Node:
    """A junction or geometry node.

    Attributes:
        node_id: Unique node id.
        x: Easting [m].
        y: Northing [m].
        z: Elevation [m].
        node_type: SUMO junction type, one of :data:`NODE_TYPES`.
        tls_type: Signal controller type for ``traffic_light`` nodes (static or actuated).
    """

    node_id: str
    x: float
    y: float
    z: float = 0.0
    node_type: str = "priority"
    tls_type: str | None = None

    def __post_init__(self) -> None:
        if self.node_type not in NODE_TYPES:
            raise ValueError(f"node {self.node_id!r}: unknown node_type {self.node_type!r}")
        if self.tls_type is not None and self.tls_type not in TLS_TYPES:
            raise ValueError(f"node {self.node_id!r}: unknown tls_type {self.tls_type!r}")


@dataclass(frozen=True)
class Edge:
    """A directed road between two nodes.

    Attributes:
        edge_id: Unique edge id.
        from_node: Id of the start node.
        to_node: Id of the end node.
        lanes: Number of lanes.
        speed_mps: Speed limit [m/s].
        priority: Road priority (higher is major).
        shape: Optional intermediate geometry points (x [m], y [m], z [m]) between the nodes.
        spread_type: SUMO spreadType (``right`` or ``center``); None for netconvert's default.
    """

    edge_id: str
    from_node: str
    to_node: str
    lanes: int
    speed_mps: float
    priority: int = 1
    shape: tuple[Point, ...] = ()
    spread_type: str | None = None

    def __post_init__(self) -> None:
        if self.lanes < 1:
            raise ValueError(f"edge {self.edge_id!r}: lanes must be >= 1, got {self.lanes}")
        if not 0.0 < self.speed_mps < 60.0:
            raise ValueError(f"edge {self.edge_id!r}: speed_mps {self.speed_mps} out of range")


@dataclass(frozen=True)
class Connection:
    """An explicit lane-to-lane connection at a junction.

    Attributes:
        from_edge: Incoming edge id.
        to_edge: Outgoing edge id.
        from_lane: Lane index on the incoming edge.
        to_lane: Lane index on the outgoing edge.
        visibility_m: Distance before the junction from which foes are visible [m]; None for
            SUMO's default. Small values model limited sight.
    """

    from_edge: str
    to_edge: str
    from_lane: int
    to_lane: int
    visibility_m: float | None = None


@dataclass(frozen=True)
class Roundabout:
    """An explicit roundabout: its ring nodes and ring edges (counter-clockwise)."""

    nodes: tuple[str, ...]
    edges: tuple[str, ...]


@dataclass
class NetworkSource:
    """Everything needed to build one library network.

    Attributes:
        name: Network name; the built file is ``<category>/<name>.net.xml``.
        category: Library folder (towns, intersections or highways).
        description: One-line human description, written to the sidecar meta file.
        nodes: Nodes by id, in insertion order.
        edges: Edges by id, in insertion order.
        connections: Explicit connections (all other connections are netconvert's guess).
        roundabouts: Explicit roundabouts.
        netconvert_options: Options added to :data:`BASE_NETCONVERT_OPTIONS`.
        meta: Extra facts for the sidecar ``<name>.meta.yaml`` (e.g. sight distance).
    """

    name: str
    category: str
    description: str
    nodes: dict[str, Node] = field(default_factory=dict)
    edges: dict[str, Edge] = field(default_factory=dict)
    connections: list[Connection] = field(default_factory=list)
    roundabouts: list[Roundabout] = field(default_factory=list)
    netconvert_options: tuple[str, ...] = ()
    meta: dict[str, object] = field(default_factory=dict)

    def add_node(self, node: Node) -> Node:
        """Add a node; its id must be new."""
        if node.node_id in self.nodes:
            raise ValueError(f"{self.name}: duplicate node id {node.node_id!r}")
        self.nodes[node.node_id] = node
        return node

    def add_edge(self, edge: Edge) -> Edge:
        """Add an edge between existing nodes; its id must be new."""
        if edge.edge_id in self.edges:
            raise ValueError(f"{self.name}: duplicate edge id {edge.edge_id!r}")
        for end in (edge.from_node, edge.to_node):
            if end not in self.nodes:
                raise ValueError(f"{self.name}: edge {edge.edge_id!r} uses unknown node {end!r}")
        self.edges[edge.edge_id] = edge
        return edge

    def add_road(
        self,
        a: str,
        b: str,
        lanes: int,
        speed_mps: float,
        priority: int = 1,
        *,
        lanes_back: int | None = None,
        shape: Sequence[Point] = (),
        oneway: bool = False,
    ) -> tuple[str, str | None]:
        """Add a road a->b and, unless one-way, its reverse b->a.

        Returns:
            The ids of the forward and (or None) the backward edge.
        """
        forward = self.add_edge(Edge(f"{a}_{b}", a, b, lanes, speed_mps, priority, tuple(shape)))
        if oneway:
            return forward.edge_id, None
        backward = self.add_edge(
            Edge(
                f"{b}_{a}",
                b,
                a,
                lanes if lanes_back is None else lanes_back,
                speed_mps,
                priority,
                tuple(reversed(tuple(shape))),
            )
        )
        return forward.edge_id, backward.edge_id

    # -- plain XML ------------------------------------------------------------------

    def nodes_xml(self) -> str:
        """The ``.nod.xml`` text."""
        lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<nodes>"]
        for node in self.nodes.values():
            attrs = (
                f'id="{node.node_id}" x="{node.x:.2f}" y="{node.y:.2f}" z="{node.z:.2f}" '
                f'type="{node.node_type}"'
            )
            if node.tls_type is not None:
                attrs += f' tlType="{node.tls_type}"'
            lines.append(f"    <node {attrs}/>")
        lines.append("</nodes>")
        return "\n".join(lines) + "\n"

    def edges_xml(self) -> str:
        """The ``.edg.xml`` text (edges and roundabouts)."""
        lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<edges>"]
        for edge in self.edges.values():
            attrs = (
                f'id="{edge.edge_id}" from="{edge.from_node}" to="{edge.to_node}" '
                f'numLanes="{edge.lanes}" speed="{edge.speed_mps:.2f}" priority="{edge.priority}"'
            )
            if edge.shape:
                start, end = self.nodes[edge.from_node], self.nodes[edge.to_node]
                points = [(start.x, start.y, start.z), *edge.shape, (end.x, end.y, end.z)]
                attrs += " shape=" + quoteattr(
                    " ".join(f"{x:.2f},{y:.2f},{z:.2f}" for x, y, z in points)
                )
            if edge.spread_type is not None:
                attrs += f' spreadType="{edge.spread_type}"'
            lines.append(f"    <edge {attrs}/>")
        for ring in self.roundabouts:
            lines.append(
                f'    <roundabout nodes="{" ".join(ring.nodes)}" edges="{" ".join(ring.edges)}"/>'
            )
        lines.append("</edges>")
        return "\n".join(lines) + "\n"

    def connections_xml(self) -> str:
        """The ``.con.xml`` text."""
        lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<connections>"]
        for con in self.connections:
            attrs = (
                f'from="{con.from_edge}" to="{con.to_edge}" '
                f'fromLane="{con.from_lane}" toLane="{con.to_lane}"'
            )
            if con.visibility_m is not None:
                attrs += f' visibility="{con.visibility_m:.2f}"'
            lines.append(f"    <connection {attrs}/>")
        lines.append("</connections>")
        return "\n".join(lines) + "\n"


def source_dir(root: Path, source: NetworkSource) -> Path:
    """Folder of a network's plain-XML sources under a library root."""
    return root / "sources" / source.category / source.name


def net_path(root: Path, source: NetworkSource) -> Path:
    """Path of a network's built ``.net.xml`` under a library root."""
    return root / source.category / f"{source.name}.net.xml"


def normalise_header(text: str) -> str:
    """Replace netconvert's ``generated on <timestamp>`` with a fixed, timestamp-free line."""
    return _GENERATED_ON.sub(r"<!-- generated by \1 (timestamp removed for reproducibility)", text)


def sumo_binary(name: str) -> str:
    """Path of a SUMO executable (``netconvert``, ``sumo-gui``, ...).

    Looked up on $PATH, else in the eclipse-sumo wheel's ``bin/``.

    Raises:
        FileNotFoundError: if the executable cannot be found.
    """
    found = shutil.which(name)
    if found:
        return found
    try:
        import sumo  # the eclipse-sumo wheel

        candidate = Path(sumo.SUMO_HOME) / "bin" / name
        if candidate.exists():
            return str(candidate)
    except ImportError:
        pass
    raise FileNotFoundError(f"{name} not found: install the eclipse-sumo wheel (make venv)")


def netconvert_binary() -> str:
    """Path of the netconvert executable (see :func:`sumo_binary`)."""
    return sumo_binary("netconvert")


def build(source: NetworkSource, root: Path) -> Path:
    """Write a network's plain-XML sources under ``root`` and build its ``.net.xml``.

    Args:
        source: The network to build.
        root: Library root (``networks/`` or a scratch folder with the same layout).

    Returns:
        Path of the built ``.net.xml``.

    Raises:
        RuntimeError: if netconvert fails; the message carries its output.
    """
    src = source_dir(root, source)
    src.mkdir(parents=True, exist_ok=True)
    files = {
        "node-files": (src / f"{source.name}.nod.xml", source.nodes_xml()),
        "edge-files": (src / f"{source.name}.edg.xml", source.edges_xml()),
    }
    if source.connections:
        files["connection-files"] = (src / f"{source.name}.con.xml", source.connections_xml())
    for path in src.iterdir():  # drop stale files of an earlier recipe version
        if path not in {p for p, _ in files.values()}:
            path.unlink()
    for path, text in files.values():
        _write_if_changed(path, text)
    out = net_path(root, source)
    out.parent.mkdir(parents=True, exist_ok=True)
    # netconvert writes to a scratch name; the committed file is replaced atomically only
    # after a successful build, and the scratch name is rewritten in the recorded config.
    scratch = out.with_name(out.name + ".building")
    out_rel, scratch_rel = str(out.relative_to(root)), str(scratch.relative_to(root))
    command = [netconvert_binary()]
    for option, (path, _) in files.items():
        command += [f"--{option}", str(path.relative_to(root))]
    command += [*BASE_NETCONVERT_OPTIONS, *source.netconvert_options]
    command += ["--output-file", scratch_rel, "--no-warnings", "true"]
    proc = subprocess.run(command, cwd=root, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        scratch.unlink(missing_ok=True)
        raise RuntimeError(
            f"netconvert failed for {source.category}/{source.name}:\n{proc.stdout}{proc.stderr}"
        )
    text = normalise_header(scratch.read_text(encoding="utf-8"))
    text = text.replace(
        f'<output-file value="{scratch_rel}"/>', f'<output-file value="{out_rel}"/>', 1
    )
    scratch.unlink()
    _write_if_changed(out, text)
    return out


def _write_if_changed(path: Path, text: str) -> None:
    if path.exists() and path.read_text(encoding="utf-8") == text:
        return
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)


def arc_points(
    cx: float, cy: float, radius: float, start_deg: float, end_deg: float, step_m: float = 25.0
) -> list[tuple[float, float]]:
    """Interior points of a circular arc from start to end angle (counter-clockwise if end > start).

    Args:
        cx: Centre easting [m].
        cy: Centre northing [m].
        radius: Arc radius [m].
        start_deg: Start angle [deg], mathematical convention.
        end_deg: End angle [deg].
        step_m: Target spacing of the points along the arc [m].

    Returns:
        The points strictly between the two ends.
    """
    sweep = math.radians(end_deg - start_deg)
    count = max(1, math.ceil(abs(sweep) * radius / step_m))
    points = []
    for k in range(1, count):
        angle = math.radians(start_deg) + sweep * k / count
        points.append((cx + radius * math.cos(angle), cy + radius * math.sin(angle)))
    return points
