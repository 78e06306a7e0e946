"""The arcrl CLI as a user runs it (real subprocesses)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from collections import Counter

import pytest
from helpers import REPO, run_cli


def test_list_json_shows_the_whole_library_valid():
    result = run_cli("networks", "list", "--json")
    assert result.returncode == 0, result.stderr
    rows = json.loads(result.stdout)
    assert Counter(r["category"] for r in rows) == {"towns": 8, "intersections": 42, "highways": 5}
    assert [r["name"] for r in rows if not r["valid"]] == []
    town = next(r for r in rows if r["name"] == "grid_regular")
    assert town["lane_km"] > 100 and town["junctions"] > 100 and town["signalised_junctions"] > 0
    assert set(town) >= {"name", "category", "path", "lane_km", "junctions", "signalised_junctions"}


def test_list_table_ends_with_category_counts():
    result = run_cli("networks", "list", "--no-validate")
    assert result.returncode == 0
    lines = result.stdout.strip().splitlines()
    assert lines[0].split()[:3] == ["name", "category", "lane"]
    assert lines[-1] == "8 towns, 42 intersections, 5 highways"


def test_routes_json_is_seeded_and_in_range():
    args = ("networks", "routes", "old_town", "--length", "1.8-7.4", "--n", "5", "--seed", "0")
    first = run_cli(*args, "--json")
    second = run_cli(*args, "--json")
    assert first.returncode == 0, first.stderr
    assert first.stdout == second.stdout
    payload = json.loads(first.stdout)
    assert payload["network"] == "old_town" and len(payload["routes"]) == 5
    for route in payload["routes"]:
        assert 1.8 <= route["length_km"] <= 7.4
        assert 6 <= route["interactions"] <= 31
        assert route["interactions"] == sum(route["interaction_kinds"].values())


def test_routes_text_output_and_errors():
    text = run_cli("networks", "routes", "t3_signal_fixed", "--n", "2")
    assert text.returncode == 0 and text.stdout.startswith(
        "t3_signal_fixed (intersections), seed 0:"
    )
    assert "1 signal" in text.stdout
    unknown = run_cli("networks", "routes", "grid_reg")
    assert unknown.returncode == 2 and "did you mean" in unknown.stderr
    impossible = run_cli("networks", "routes", "t3_priority", "--length", "5-6")
    assert impossible.returncode == 1 and "longest fastest route seen" in impossible.stderr
    assert "Traceback" not in unknown.stderr + impossible.stderr


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs xvfb-run (apt install xvfb)")
def test_gui_path_through_traci_gives_the_libsumo_episode():
    args = ("simulate", "--controller", "expert", "--family", "nominal-urban", "--network",
            "x4_signal_fixed_1x1", "--episodes", "1", "--seed", "0", "--json",
            "--perception", "truth")  # fmt: skip
    plain = run_cli(*args)
    gui = subprocess.run(
        ["xvfb-run", "-a", sys.executable, "-m", "arcrl_sumo.cli", *args, "--gui"],
        capture_output=True, text=True, check=False, cwd=REPO, timeout=300,
    )  # fmt: skip
    assert plain.returncode == 0 and gui.returncode == 0, gui.stderr[-2000:]
    row_plain = json.loads(plain.stdout.strip().splitlines()[-1])
    row_gui = json.loads(gui.stdout.strip().splitlines()[-1])
    assert row_plain["completed"] and row_gui["steps"] == row_plain["steps"]
    assert row_gui["distance_km"] == pytest.approx(row_plain["distance_km"], abs=1e-9)


def test_simulate_can_sample_one_category_of_a_family():
    from arcrl_sumo.networks.registry import find

    args = ("simulate", "--controller", "base", "--family", "nominal-urban", "--json")
    result = run_cli(*args, "--category", "intersections", "--episodes", "2", "--seed", "5")
    assert result.returncode == 0, result.stderr[-2000:]
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [r["episode"] for r in rows] == [5, 6]
    assert all(find(r["network"]).category == "intersections" for r in rows)
    clash = run_cli(*args, "--category", "towns", "--network", "old_town")
    assert clash.returncode == 2 and "give one" in clash.stderr
    empty = run_cli("simulate", "--family", "dense-highway", "--category", "towns")
    assert empty.returncode == 2 and "fits none" in empty.stderr
