"""The library builds reproducibly from its committed sources."""

from __future__ import annotations

import filecmp
from pathlib import Path

import pytest

from arcrl_sumo.networks import plainxml
from arcrl_sumo.networks.library import LIBRARY_ROOT, build_library, recipes
from arcrl_sumo.networks.plainxml import Edge, NetworkSource, Node


def _tree(root: Path) -> dict[str, Path]:
    return {
        str(p.relative_to(root)): p
        for p in root.rglob("*")
        if p.is_file() and (p.name.endswith((".net.xml", ".meta.yaml")) or "sources" in p.parts)
    }


def test_rebuild_is_byte_identical_to_committed_library(tmp_path):
    build_library(tmp_path, progress=False)
    built, committed = _tree(tmp_path), _tree(LIBRARY_ROOT)
    assert set(built) == set(committed), set(built) ^ set(committed)
    differing = [
        name for name in built if not filecmp.cmp(built[name], committed[name], shallow=False)
    ]
    assert differing == []


def test_header_has_no_timestamp_and_relative_paths(tmp_path):
    net = build_library(tmp_path, ["t3_priority"], progress=False)[0]
    head = net.read_text(encoding="utf-8")[:2000]
    assert "generated on" not in head
    assert "timestamp removed" in head
    assert str(tmp_path) not in head
    assert '<output-file value="intersections/t3_priority.net.xml"/>' in head


def test_normalise_header_replaces_only_the_timestamp():
    text = "<!-- generated on 2026-01-02T03:04:05.678+00:00 by Eclipse SUMO netconvert 1.28.0\n<a/>"
    out = plainxml.normalise_header(text)
    assert "2026-01-02" not in out
    assert out.endswith(
        "Eclipse SUMO netconvert 1.28.0 (timestamp removed for reproducibility)\n<a/>"
    )


def test_failed_build_keeps_the_previous_file(tmp_path):
    good = NetworkSource("pair", "intersections", "two nodes")
    good.add_node(Node("a", 0, 0))
    good.add_node(Node("b", 300, 0))
    good.add_road("a", "b", 1, 13.9)
    out = plainxml.build(good, tmp_path)
    before = out.read_bytes()
    bad = NetworkSource("pair", "intersections", "broken", netconvert_options=("--no-such-option",))
    bad.nodes, bad.edges = good.nodes, good.edges
    with pytest.raises(RuntimeError, match="netconvert failed for intersections/pair"):
        plainxml.build(bad, tmp_path)
    assert out.read_bytes() == before
    assert not list(out.parent.glob("*.building"))


def test_plain_xml_rejects_bad_elements():
    with pytest.raises(ValueError, match="unknown node_type"):
        Node("a", 0, 0, node_type="roundabout")
    with pytest.raises(ValueError, match="lanes must be >= 1"):
        Edge("e", "a", "b", 0, 10.0)
    source = NetworkSource("x", "towns", "")
    source.add_node(Node("a", 0, 0))
    with pytest.raises(ValueError, match="unknown node 'b'"):
        source.add_edge(Edge("e", "a", "b", 1, 10.0))
    with pytest.raises(ValueError, match="duplicate node id"):
        source.add_node(Node("a", 1, 1))


def test_recipe_names_are_unique_and_match_categories():
    names = recipes()
    assert len(names) == 55
    for name, recipe in names.items():
        if name.startswith(("x4", "x5", "t3", "y3", "roundabout")):
            assert recipe().category == "intersections", name
