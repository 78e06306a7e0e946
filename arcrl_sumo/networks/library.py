"""The built-in network library: every recipe, and the build behind ``make networks``."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

import yaml
from tqdm import tqdm

from arcrl_sumo.networks import plainxml
from arcrl_sumo.networks.plainxml import NetworkSource
from arcrl_sumo.networks.recipes import highways, intersections, towns

LIBRARY_ROOT = Path(__file__).resolve().parents[2] / "networks"
"""The repository's ``networks/`` folder, where the built library is committed."""

Recipe = Callable[[], NetworkSource]


def recipes() -> dict[str, Recipe]:
    """Every library recipe by network name, towns first, then intersections, highways."""
    merged: dict[str, Recipe] = {}
    for module in (towns, intersections, highways):
        for name, recipe in module.RECIPES.items():
            if name in merged:
                raise ValueError(f"duplicate library network name {name!r}")
            merged[name] = recipe
    return merged


def meta_path(root: Path, source: NetworkSource) -> Path:
    """Path of a library network's sidecar ``<name>.meta.yaml``."""
    return root / source.category / f"{source.name}.meta.yaml"


def meta_text(source: NetworkSource) -> str:
    """The sidecar YAML: category, description and recipe facts."""
    meta: dict[str, object] = {"category": source.category, "description": source.description}
    meta.update(source.meta)
    return yaml.safe_dump(meta, sort_keys=False, width=100)


def build_library(
    root: Path = LIBRARY_ROOT, names: Iterable[str] | None = None, progress: bool = True
) -> list[Path]:
    """Build library networks (plain XML, ``.net.xml`` and sidecar) under ``root``.

    Args:
        root: Library root; the committed library is :data:`LIBRARY_ROOT`.
        names: Networks to build; all when None.
        progress: Show a progress bar.

    Returns:
        The built ``.net.xml`` paths.

    Raises:
        KeyError: for an unknown network name.
    """
    available = recipes()
    selected = list(available) if names is None else list(names)
    unknown = [n for n in selected if n not in available]
    if unknown:
        raise KeyError(f"unknown library network(s): {', '.join(unknown)}")
    built = []
    for name in tqdm(selected, desc="networks", unit="net", disable=not progress):
        source = available[name]()
        built.append(plainxml.build(source, root))
        sidecar = meta_path(root, source)
        text = meta_text(source)
        if not sidecar.exists() or sidecar.read_text(encoding="utf-8") != text:
            tmp = sidecar.with_name(sidecar.name + ".tmp")
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(sidecar)
    return built
