"""Discovery of every network file under ``networks/`` and any extra folder.

A scenario author adds a network by dropping a ``.net.xml`` (or ``.net.xml.gz``) anywhere
under a networks folder: no code change, no list to edit. Its category comes from an
optional sidecar ``<name>.meta.yaml`` (key ``category``), else from the top-level folder
(towns, intersections, highways), else it is inferred from the network itself.
"""

from __future__ import annotations

import gzip
import hashlib
import json
import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import yaml

from arcrl_sumo.networks.library import LIBRARY_ROOT

CATEGORIES = ("towns", "intersections", "highways")
NETWORKS_DIR_ENV = "ARCRL_NETWORKS_DIR"
"""Environment variable with extra network folders (``os.pathsep``-separated)."""

NETWORK_SUFFIXES = (".net.xml", ".net.xml.gz")
_SUFFIXES = NETWORK_SUFFIXES
_SKIP_DIRS = {"sources"}  # plain-XML build sources of the library, not networks


@dataclass(frozen=True)
class NetworkSummary:
    """Size facts of a network, read in one streaming pass.

    Attributes:
        lane_km: Total length of normal (non-internal) lanes [km].
        edges: Normal edges.
        junctions: Nodes where three or more roads meet, or with a traffic light.
        signalised: Junctions controlled by a traffic light.
        max_speed_kmh: Highest lane speed limit [km/h].
        extent_m: Diagonal of the network's bounding box [m].
    """

    lane_km: float
    edges: int
    junctions: int
    signalised: int
    max_speed_kmh: float
    extent_m: float


@dataclass(frozen=True)
class NetworkEntry:
    """One discovered network file.

    Attributes:
        name: Unique name: the file stem, or the qualified name when the stem is taken (a
            library network always keeps its stem).
        category: towns, intersections, highways, an inferred one of these, or
            ``unknown`` for a file that cannot be read.
        path: The file.
        category_source: Where the category came from: meta, folder, inferred or path.
        meta: Contents of the sidecar ``.meta.yaml`` (empty without one).
        qualified: The name qualified by its folder: ``<folder name>/<path below it>``
            without the suffix, e.g. ``networks/towns/grid_regular``, ``mynets/osm``.
        problem: Why the file is unusable, found without parsing it all (not a network,
            empty, truncated, a bad sidecar); empty when none was found.
        note: Why the entry does not have its bare stem as name (a clash), else empty.
        library: Whether the file is part of the built-in library.
    """

    name: str
    category: str
    path: Path
    category_source: str
    meta: dict[str, object] = field(default_factory=dict)
    qualified: str = ""
    problem: str = ""
    note: str = ""
    library: bool = False


class RegistryError(ValueError):
    """A networks folder or sidecar file is unusable; the message names the file."""


def network_stem(path: Path) -> str:
    """File name without ``.net.xml`` / ``.net.xml.gz``."""
    name = path.name
    for suffix in _SUFFIXES:
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return path.stem


def open_network(path: Path):
    """Open a network file for binary reading, transparently un-gzipping."""
    return gzip.open(path, "rb") if path.name.endswith(".gz") else open(path, "rb")


def network_roots(extra: Sequence[Path | str] = ()) -> list[Path]:
    """The library root, then folders from ``$ARCRL_NETWORKS_DIR``, then ``extra``.

    Raises:
        RegistryError: if a named folder does not exist.
    """
    roots = [LIBRARY_ROOT]
    env = os.environ.get(NETWORKS_DIR_ENV, "")
    named = [p for p in env.split(os.pathsep) if p] + [str(p) for p in extra]
    for text in named:
        root = Path(text).expanduser().resolve()
        if not root.is_dir():
            raise RegistryError(f"networks folder {text!r} does not exist")
        if root not in roots:
            roots.append(root)
    return roots


def discover(extra: Sequence[Path | str] = ()) -> list[NetworkEntry]:
    """Every network under the library root and the extra folders, sorted by category, name.

    One bad file never breaks discovery: a file that is not a readable network, or has a
    bad sidecar, is listed with its :attr:`NetworkEntry.problem` (category ``unknown`` when
    it cannot be told). Names are stable: a library network always keeps its bare stem; a
    user file whose stem is a library name, or is shared by another user file, is named by
    its qualified name, with a :attr:`NetworkEntry.note` saying why.

    Raises:
        RegistryError: if a named networks folder does not exist.
    """
    found: list[tuple[Path, Path]] = []
    for root in network_roots(extra):
        for dirpath, dirnames, filenames in os.walk(root):
            rel_parts = Path(dirpath).relative_to(root).parts
            dirnames[:] = sorted(
                d
                for d in dirnames
                if not d.startswith(".") and not (not rel_parts and d in _SKIP_DIRS)
            )
            for filename in sorted(filenames):
                if filename.endswith(_SUFFIXES):
                    found.append((root, Path(dirpath) / filename))
    library_stems = {network_stem(path) for root, path in found if root == LIBRARY_ROOT}
    user_stems: dict[str, int] = {}
    for root, path in found:
        if root != LIBRARY_ROOT:
            user_stems[network_stem(path)] = user_stems.get(network_stem(path), 0) + 1
    entries = []
    qualified_seen: set[str] = set()
    for root, path in found:
        stem, library = network_stem(path), root == LIBRARY_ROOT
        qualified = qualified_name(root, path)
        if qualified in qualified_seen:  # two extra folders of the same name
            qualified = str(path)
        qualified_seen.add(qualified)
        name, note = stem, ""
        if not library and stem in library_stems:
            name = qualified
            note = f"{stem!r} is a library network's name; this file is {qualified!r}"
        elif not library and user_stems[stem] > 1:
            name = qualified
            note = f"{user_stems[stem]} files are called {stem!r}; this one is {qualified!r}"
        problem = "" if library else sniff(path)
        try:
            meta = _read_meta(path)
        except RegistryError as error:
            meta, problem = {}, problem or str(error)
        if not problem:
            try:
                category, how = _category(root, path, meta)
            except (ET.ParseError, ValueError, OSError, EOFError) as error:
                problem = f"{path}: not readable as a network ({error})"
        if problem:
            category, how = _folder_category(root, path) or ("unknown", "unknown")
        entries.append(
            NetworkEntry(name, category, path, how, meta, qualified, problem, note, library)
        )
    order = {c: k for k, c in enumerate(CATEGORIES)}
    entries.sort(key=lambda e: (order.get(e.category, len(order)), e.name))
    return entries


def qualified_name(root: Path, path: Path) -> str:
    """``<root folder name>/<path below root>`` without the network suffix."""
    relative = path.relative_to(root)
    return "/".join((root.name, *relative.parent.parts, network_stem(path)))


def sniff(path: Path) -> str:
    """Why ``path`` is not a readable network, from its first and last bytes; "" if none.

    Catches an empty, binary, not-really-gzip or truncated file without parsing it all (a
    gzip file is decompressed to its end, which a truncated one does not reach).
    """
    try:
        with open_network(path) as stream:
            head = stream.read(4096)
            if not head.strip():
                return f"{path}: empty file"
            if path.name.endswith(".gz"):
                while stream.read(1 << 20):
                    pass
                tail = head
            else:
                stream.seek(0, os.SEEK_END)
                stream.seek(max(0, stream.tell() - 4096))
                tail = stream.read()
    except (OSError, EOFError, gzip.BadGzipFile) as error:
        return f"{path}: cannot read file ({error})"
    if b"<net" not in head:
        return f"{path}: not a SUMO network (no <net> element at the start)"
    if not path.name.endswith(".gz") and b"</net>" not in tail:
        return f"{path}: truncated (the file does not end with </net>)"
    return ""


def find(name: str, extra: Sequence[Path | str] = ()) -> NetworkEntry:
    """The network called ``name``: a name, a qualified name or a path to a network file.

    Raises:
        KeyError: with the closest names when there is no such network.
        RegistryError: when the network's file is unusable (the message says why).
    """
    as_path = Path(name).expanduser()
    if as_path.name.endswith(_SUFFIXES) and as_path.exists():
        problem = sniff(as_path)
        if problem:
            raise RegistryError(problem)
        meta = _read_meta(as_path)
        category = meta.get("category")
        if category not in CATEGORIES:
            category = infer_category(summarise(as_path))
        resolved = as_path.resolve()
        return NetworkEntry(
            network_stem(as_path), str(category), resolved, "path", meta, str(resolved)
        )
    entries = discover(extra)
    for entry in entries:
        if name in (entry.name, entry.qualified):
            if entry.problem:
                raise RegistryError(entry.problem)
            return entry
    close = [e.name for e in entries if name.lower() in e.name.lower()][:5]
    hint = f"; did you mean {', '.join(close)}?" if close else "; see `arcrl networks list`"
    raise KeyError(f"no network named {name!r}{hint}")


def _read_meta(path: Path) -> dict[str, object]:
    sidecar = path.with_name(network_stem(path) + ".meta.yaml")
    if not sidecar.exists():
        return {}
    try:
        meta = yaml.safe_load(sidecar.read_text(encoding="utf-8")) or {}
    except yaml.YAMLError as error:
        raise RegistryError(f"{sidecar}: not valid YAML ({error})") from None
    if not isinstance(meta, dict):
        raise RegistryError(f"{sidecar}: expected a mapping, got {type(meta).__name__}")
    category = meta.get("category")
    if category is not None and category not in CATEGORIES:
        raise RegistryError(
            f"{sidecar}: field 'category' is {category!r}; expected one of {', '.join(CATEGORIES)}"
        )
    return meta


def _category(root: Path, path: Path, meta: dict[str, object]) -> tuple[str, str]:
    if meta.get("category") in CATEGORIES:
        return str(meta["category"]), "meta"
    return _folder_category(root, path) or (infer_category(summarise(path)), "inferred")


def _folder_category(root: Path, path: Path) -> tuple[str, str] | None:
    parts = path.relative_to(root).parts
    if len(parts) > 1 and parts[0] in CATEGORIES:
        return parts[0], "folder"
    return None


def infer_category(summary: NetworkSummary) -> str:
    """Guess a category from size and speed.

    Fast roads with few junctions are a highway, anything within 1.5 km across an
    intersection layout, the rest a town.
    """
    if summary.max_speed_kmh >= 90.0 and summary.junctions <= 12:
        return "highways"
    if summary.extent_m <= 1500.0:
        return "intersections"
    return "towns"


def summarise(path: Path) -> NetworkSummary:
    """Lane length, junction and signal counts, read in one streaming XML pass.

    Raises:
        ET.ParseError: if the file is not well-formed XML.
    """
    lane_m, edges, max_speed, extent = 0.0, 0, 0.0, 0.0
    internal_edge = False
    neighbours: dict[str, set[str]] = {}
    signal_nodes: set[str] = set()
    with open_network(path) as stream:
        for event, element in ET.iterparse(stream, events=("start", "end")):
            tag = element.tag
            if event == "start":
                if tag == "location":
                    x0, y0, x1, y1 = map(float, element.get("convBoundary", "0,0,0,0").split(","))
                    extent = math.hypot(x1 - x0, y1 - y0)
                elif tag == "edge":
                    internal_edge = element.get("function") == "internal"
                    if not internal_edge:
                        edges += 1
                        a, b = element.get("from", ""), element.get("to", "")
                        neighbours.setdefault(a, set()).add(b)
                        neighbours.setdefault(b, set()).add(a)
                continue
            if tag == "lane" and not internal_edge:
                lane_m += float(element.get("length", 0.0))
                max_speed = max(max_speed, float(element.get("speed", 0.0)))
            elif tag == "junction" and element.get("type", "").startswith("traffic_light"):
                signal_nodes.add(element.get("id", ""))
            if tag in ("edge", "junction", "connection", "tlLogic"):
                element.clear()
    # A junction is where three or more roads meet, or a signal: not a dead end or a
    # shape node between two roads (the same rule as the route graph).
    junctions = {n for n, legs in neighbours.items() if len(legs) >= 3} | signal_nodes
    return NetworkSummary(
        lane_m / 1000.0, edges, len(junctions), len(signal_nodes), max_speed * 3.6, extent
    )


def file_digest(path: Path) -> str:
    """SHA-256 of a file's bytes (the key of cached verdicts)."""
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def cache_dir() -> Path:
    """Per-user cache folder (``$ARCRL_CACHE_DIR`` or ``$XDG_CACHE_HOME/arcrl_sumo``)."""
    env = os.environ.get("ARCRL_CACHE_DIR")
    if env:
        return Path(env)
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "arcrl_sumo"


class JsonCache:
    """A small JSON key-value file, written atomically; a corrupt file is treated as empty."""

    def __init__(self, path: Path) -> None:
        """Open (or start) the cache at ``path``."""
        self.path = path
        try:
            self.data: dict[str, object] = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            self.data = {}
        self.dirty = False

    def get(self, key: str) -> object | None:
        """The cached value or None."""
        return self.data.get(key)

    def put(self, key: str, value: object) -> None:
        """Store a value (kept in memory until :meth:`save`)."""
        self.data[key] = value
        self.dirty = True

    def save(self) -> None:
        """Write the cache if it changed; failure to write is not an error (it is a cache)."""
        if not self.dirty:
            return
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            tmp = self.path.with_name(f"{self.path.name}.{os.getpid()}.tmp")
            tmp.write_text(json.dumps(self.data, sort_keys=True), encoding="utf-8")
            tmp.replace(self.path)
            self.dirty = False
        except OSError:
            pass


def entries_as_dicts(entries: Iterable[NetworkEntry]) -> list[dict[str, object]]:
    """JSON-ready form of registry entries (without meta)."""
    rows = []
    for entry in entries:
        row = asdict(entry)
        row["path"] = str(entry.path)
        row.pop("meta")
        rows.append(row)
    return rows
