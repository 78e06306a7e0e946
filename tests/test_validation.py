"""Validation: a one-line verdict per file, naming what is wrong, never a traceback."""

from __future__ import annotations

import pytest
from helpers import copy_net, library_net, netconvert, run_cli

from arcrl_sumo.networks.routes import Range
from arcrl_sumo.networks.validation import validate

T_NODES = (
    '<node id="c" x="0" y="0" type="priority"/><node id="w" x="-300" y="0"/>'
    '<node id="e" x="300" y="0"/><node id="n" x="0" y="300"/>'
)


def _t_edges(attrs: str = "") -> str:
    pairs = [("w", "c"), ("c", "w"), ("e", "c"), ("c", "e"), ("n", "c"), ("c", "n")]
    return "".join(
        f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.9" {attrs}/>'
        for a, b in pairs
    )


def test_truncated_network_gets_a_one_line_verdict_with_line_number(tmp_path):
    text = library_net("intersections", "t3_priority").read_text()
    bad = tmp_path / "truncated.net.xml"
    bad.write_text(text[: len(text) // 2])
    verdict = validate(bad)
    assert not verdict.ok
    assert "\n" not in verdict.line()
    assert verdict.problems[0].startswith("malformed XML at line ")
    result = run_cli("networks", "check", str(bad))
    assert result.returncode == 1
    assert result.stdout.strip().startswith(f"FAIL {bad}: malformed XML at line")
    assert len(result.stdout.strip().splitlines()) == 1
    assert "Traceback" not in result.stderr


def test_garbage_and_wrong_xml_are_named(tmp_path):
    garbage = tmp_path / "garbage.net.xml"
    garbage.write_bytes(bytes(range(256)) * 4)
    assert validate(garbage).problems[0].startswith("malformed XML at line 1")
    routes = tmp_path / "routes.net.xml"
    routes.write_text("<routes><vehicle id='a' depart='0'/></routes>")
    assert "root element is <routes>" in validate(routes).problems[0]
    empty = tmp_path / "empty.net.xml"
    empty.write_text("")
    assert validate(empty).problems[0].startswith("malformed XML")
    assert validate(tmp_path / "missing.net.xml").problems == ("file not found",)


def test_lefthand_network_is_rejected(tmp_path):
    net = netconvert(tmp_path, T_NODES, _t_edges(), "--lefthand")
    verdict = validate(net)
    assert not verdict.ok and "lefthand" in verdict.problems[0]


def test_network_without_passenger_lanes(tmp_path):
    net = netconvert(tmp_path, T_NODES, _t_edges('allow="bicycle pedestrian"'))
    assert validate(net).problems == ("no lane allows passenger cars",)


def test_disconnected_pieces_are_reported(tmp_path):
    nodes = "".join(
        f'<node id="{k}{i}" x="{1000 * k}" y="{300 * i}"/>' for k in range(3) for i in range(2)
    )
    edges = "".join(
        f'<edge id="a{k}" from="{k}0" to="{k}1" numLanes="1" speed="13.9"/>'
        f'<edge id="b{k}" from="{k}1" to="{k}0" numLanes="1" speed="13.9"/>'
        for k in range(3)
    )
    verdict = validate(netconvert(tmp_path, nodes, edges))
    assert not verdict.ok
    # Three separate two-way roads: no core, and no road leads to another.
    assert verdict.problems[0].startswith(
        "disconnected: no strongly connected core (the largest of 3 pieces holds 33%"
    )
    assert "only 0% lies on a route from one of 0 entry edges" in verdict.problems[0]


def test_network_without_internal_links_is_rejected(tmp_path):
    net = netconvert(tmp_path, T_NODES, _t_edges(), "--no-internal-links")
    assert any("no junction-internal lanes" in p for p in validate(net).problems)


def test_no_route_of_requested_length(tmp_path):
    net = library_net("intersections", "x4_priority_1x1")
    verdict = validate(net, length_km=Range(3.0, 4.0))
    assert not verdict.ok
    assert verdict.problems[0].startswith("no route of the requested length: found 0 of 1 routes")
    result = run_cli("networks", "check", str(net), "--length", "3-4")
    assert result.returncode == 1 and "no route of the requested length" in result.stdout


def test_check_passes_good_files_and_fails_if_any_is_bad(tmp_path):
    good = copy_net(library_net("intersections", "roundabout_2lane_4leg"), tmp_path)
    bad = tmp_path / "bad.net.xml"
    bad.write_text("<net><edge")
    ok = run_cli("networks", "check", str(good))
    assert ok.returncode == 0 and ok.stdout.startswith(f"PASS {good}: intersections")
    mixed = run_cli("networks", "check", str(good), str(bad), "--json")
    assert mixed.returncode == 1
    import json

    verdicts = json.loads(mixed.stdout)
    assert [v["ok"] for v in verdicts] == [True, False]


@pytest.mark.parametrize("garbage", ["--length", "--interactions"])
def test_bad_range_argument_is_a_usage_error(garbage):
    result = run_cli(
        "networks", "check", str(library_net("intersections", "t3_priority")), garbage, "x-y"
    )
    assert result.returncode == 2 and "not a range" in result.stderr
