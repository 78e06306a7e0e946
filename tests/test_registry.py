"""Discovery: dropped-in networks appear with no code change; sidecars are strict."""

from __future__ import annotations

import gzip
import shutil

import pytest
from helpers import copy_net, library_net

from arcrl_sumo.networks import registry
from arcrl_sumo.networks.library import LIBRARY_ROOT
from arcrl_sumo.networks.registry import RegistryError, discover, find
from arcrl_sumo.networks.routes import DEFAULT_INTERACTIONS, DEFAULT_LENGTH_KM, sample_routes
from arcrl_sumo.networks.validation import validate


@pytest.fixture
def new_library_folder():
    """A new folder inside the repository's networks/, removed afterwards."""
    folder = LIBRARY_ROOT / "_pytest_dropin"
    shutil.rmtree(folder, ignore_errors=True)
    yield folder
    shutil.rmtree(folder, ignore_errors=True)


def test_network_dropped_into_a_new_folder_is_listed_checked_and_routable(new_library_folder):
    copy_net(library_net("intersections", "t3_priority"), new_library_folder, "my_t.net.xml")
    entry = find("my_t")
    assert entry.path == new_library_folder / "my_t.net.xml"
    assert (entry.category, entry.category_source) == ("intersections", "inferred")
    assert validate(entry.path, entry.category).ok
    routes = sample_routes(
        entry.path, 2, 0, DEFAULT_LENGTH_KM["intersections"], DEFAULT_INTERACTIONS["intersections"]
    )
    assert len(routes) == 2


def test_town_copied_elsewhere_is_inferred_as_town(tmp_path):
    copy_net(library_net("towns", "grid_irregular"), tmp_path / "city", "copy_city.net.xml")
    copy_net(library_net("highways", "onramp_merge"), tmp_path / "misc", "copy_ramp.net.xml")
    entries = {e.name: e for e in discover([tmp_path])}
    assert entries["copy_city"].category == "towns"
    assert entries["copy_ramp"].category == "highways"


def test_extra_folder_from_environment_and_gzip(tmp_path, monkeypatch):
    src = library_net("intersections", "x4_allway_stop")
    target = tmp_path / "intersections" / "zipped_stop.net.xml.gz"
    target.parent.mkdir()
    with gzip.open(target, "wb") as out:
        out.write(src.read_bytes())
    monkeypatch.setenv(registry.NETWORKS_DIR_ENV, str(tmp_path))
    entry = find("zipped_stop")
    assert (entry.category, entry.category_source) == ("intersections", "folder")
    verdict = validate(entry.path, entry.category)
    assert verdict.ok, verdict.line()
    assert registry.summarise(entry.path) == registry.summarise(src)


def test_sidecar_sets_the_category_and_is_strict(tmp_path):
    net = copy_net(library_net("intersections", "t3_priority"), tmp_path / "odd", "side.net.xml")
    meta = tmp_path / "odd" / "side.meta.yaml"
    meta.write_text("category: towns\n")
    assert find("side", [tmp_path]).category_source == "meta"
    # A bad sidecar makes its network invalid (named by discovery and by find), not the rest.
    meta.write_text("category: suburbs\n")
    (entry,) = [e for e in discover([tmp_path]) if e.name == "side"]
    assert "side.meta.yaml: field 'category' is 'suburbs'" in entry.problem
    with pytest.raises(RegistryError, match=r"side\.meta\.yaml: field 'category' is 'suburbs'"):
        find("side", [tmp_path])
    meta.write_text("category: [unclosed\n")
    with pytest.raises(RegistryError, match=r"side\.meta\.yaml: not valid YAML"):
        find("side", [tmp_path])
    assert find("grid_regular", [tmp_path]).library
    assert net.exists()


def test_clashing_names_are_qualified_by_folder(tmp_path):
    copy_net(library_net("intersections", "t3_priority"), tmp_path / "a", "same.net.xml")
    copy_net(library_net("intersections", "t3_priority"), tmp_path / "b", "same.net.xml")
    entries = {e.name: e for e in discover([tmp_path])}
    root = tmp_path.name
    assert {f"{root}/a/same", f"{root}/b/same"} <= set(entries)
    assert "same" not in entries
    assert (
        entries[f"{root}/a/same"].note == f"2 files are called 'same'; this one is '{root}/a/same'"
    )
    assert find(f"{root}/b/same", [tmp_path]).path == tmp_path / "b" / "same.net.xml"


def test_missing_extra_folder_and_unknown_name_are_clear(tmp_path):
    with pytest.raises(RegistryError, match="does not exist"):
        discover([tmp_path / "nope"])
    with pytest.raises(KeyError, match=r"did you mean .*grid_regular"):
        find("grid_reg")


def test_plain_xml_sources_are_not_networks():
    assert not any("sources" in e.path.relative_to(LIBRARY_ROOT).parts for e in discover())


def test_summary_counts_match_sumolib():
    import sumolib

    path = library_net("intersections", "x4_signal_fixed_3x2_pockets")
    summary = registry.summarise(path)
    net = sumolib.net.readNet(str(path))
    lanes = sum(lane.getLength() for e in net.getEdges() for lane in e.getLanes())
    assert summary.lane_km == pytest.approx(lanes / 1000.0, rel=1e-6)
    assert (summary.junctions, summary.signalised) == (1, 1)
