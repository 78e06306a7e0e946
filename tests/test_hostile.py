"""Scenario authors and hostile input (issue 26): networks nobody here wrote, broken files,
clashing names, hostile controllers, bad arguments, broken checkpoints and stores, killed
workers: each ends in one clear line (or an error row where the run goes on), never a
traceback or a hang, and nothing stored is lost.

Real files (SUMO's own bundled example networks, netconvert and netgenerate builds, a real
plugin package on PYTHONPATH), real SUMO and real ``arcrl`` subprocesses, each with a
timeout. Sections: networks (items 1-7), the CLI-wide rule, controllers and metrics (items
11, 13-15), runs, stores and pools (items 5, 8-10, 12, 14).
"""

from __future__ import annotations

import contextlib
import ctypes
import dataclasses
import gzip
import itertools
import json
import math
import os
import pickle
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import sumo
import torch
from helpers import REPO, copy_net, fixed_source, library_net, netconvert, park_car, quiet_setup

from arcrl_sumo.control.base import ActionError, check_action, make
from arcrl_sumo.env import DriveEnv
from arcrl_sumo.env.metrics import MetricsRecorder
from arcrl_sumo.experiment.episode import run_episode
from arcrl_sumo.networks import registry
from arcrl_sumo.networks.graph import MIN_TURN_RADIUS_M, load_graph
from arcrl_sumo.networks.plainxml import netconvert_binary
from arcrl_sumo.networks.routes import DEFAULT_INTERACTIONS, DEFAULT_LENGTH_KM, sample_routes
from arcrl_sumo.networks.validation import validate
from arcrl_sumo.results.store import EPISODES_FILE, ResultsStore
from arcrl_sumo.sim.world import StepEvents
from arcrl_sumo.vehicle import VehicleParams, VehicleState

TIMEOUT_S = 240
"""Every CLI run here ends well within this (a hang fails the test instead of stalling it)."""


def arcrl(
    *args: str,
    env: dict[str, str] | None = None,
    drop: tuple[str, ...] = (),
    timeout: float = TIMEOUT_S,
    **kwargs,
) -> subprocess.CompletedProcess:
    """The real ``arcrl`` CLI in a subprocess, with a timeout (nothing may hang).

    ``drop``: environment variables to remove.
    """
    full = {k: v for k, v in os.environ.items() if k not in drop}
    full.update(env or {})
    return subprocess.run(
        [sys.executable, "-m", "arcrl_sumo.cli", *args],
        capture_output=True, text=True, env=full, check=False, cwd=REPO, timeout=timeout,
        **kwargs,
    )  # fmt: skip


def error_line(result: subprocess.CompletedProcess, *needles: str, alone: bool = True) -> str:
    """The run's one error line, after checking exit status 2, no traceback and ``needles``.

    ``alone``: the error is all there is on stderr.
    """
    assert result.returncode == 2, (result.returncode, result.stderr[-3000:])
    assert "Traceback" not in result.stderr, result.stderr[-3000:]
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("arcrl: error: ")]
    assert len(errors) == 1, result.stderr[-3000:]
    if alone:
        assert lines == errors, result.stderr[-3000:]
    for needle in needles:
        assert needle in errors[0], errors[0]
    return errors[0]


def error_line_any(result: subprocess.CompletedProcess, *needles: str) -> str:
    """:func:`error_line` where other lines (progress, notes) may be on stderr too."""
    return error_line(result, *needles, alone=False)


# == networks (items 1-7) and the CLI-wide rule ==============================================

SUMO_GAMES = Path(sumo.__file__).parent / "tools" / "game"
"""SUMO's bundled example networks (the ``eclipse-sumo`` wheel's game scenarios)."""


def bad_files(folder: Path) -> dict[str, Path]:
    """A zero-byte, a truncated, a binary and a not-really-gzip network file."""
    folder.mkdir(parents=True, exist_ok=True)
    text = library_net("intersections", "t3_priority").read_bytes()
    files = {
        "zero": folder / "zero.net.xml",
        "truncated": folder / "truncated.net.xml",
        "binary": folder / "binary.net.xml",
        "fakegz": folder / "fakegz.net.xml.gz",
    }
    files["zero"].write_bytes(b"")
    files["truncated"].write_bytes(text[: len(text) // 2])
    files["binary"].write_bytes(bytes(range(256)) * 8)
    files["fakegz"].write_bytes(text[:500])
    return files


# -- 1. source-to-sink networks -------------------------------------------------------


@pytest.mark.parametrize(
    ("game", "category"), [("cross/cross.net.xml", "intersections"), ("ramp/ramp.net.xml", None)]
)
def test_source_to_sink_networks_route_from_entries_to_exits(game, category):
    path = SUMO_GAMES / game
    graph = load_graph(str(path))
    assert graph.core_share() < 0.5  # no strongly connected core: the old "disconnected"
    routing = graph.routing()
    assert routing.mode == "entry-exit" and routing.origins and routing.destinations
    verdict = validate(path, category)
    assert verdict.ok, verdict.line()
    assert verdict.facts["routing"] == "entry-exit"
    category = verdict.facts["category"]
    routes = [
        sample_routes(graph, 1, seed, DEFAULT_LENGTH_KM[category], DEFAULT_INTERACTIONS[category])[
            0
        ]
        for seed in range(3)
    ]
    for route in routes:
        assert graph.index[route.edges[0]] in routing.origins
        assert graph.index[route.edges[-1]] in routing.destinations
        assert route.length_m / 1000.0 in DEFAULT_LENGTH_KM[category]


def test_simulate_drives_sumos_single_crossing(tmp_path):
    shutil.copy(SUMO_GAMES / "cross" / "cross.net.xml", tmp_path / "cross.net.xml")
    result = arcrl("simulate", "--controller", "expert", "--network", "cross",
                   "--networks-dir", str(tmp_path), "--episodes", "2", "--seed", "1",
                   "--json")  # fmt: skip
    assert result.returncode == 0, result.stderr
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert len(rows) == 2 and all(r["outcome"] != "error" for r in rows)
    assert all(r["network"] == "cross" for r in rows)
    assert any(r["completed"] for r in rows)


# -- 2. the validator everywhere -----------------------------------------------------

T_NODES = (
    '<node id="c" x="0" y="0" type="priority"/><node id="w" x="-300" y="0"/>'
    '<node id="e" x="300" y="0"/><node id="n" x="0" y="300"/>'
)
T_EDGES = "".join(
    f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.9"/>'
    for a, b in [("w", "c"), ("c", "w"), ("e", "c"), ("c", "e"), ("n", "c"), ("c", "n")]
)


@pytest.fixture(scope="module")
def unusable_dir(tmp_path_factory) -> Path:
    """A folder with a lefthand, a no-internal-links and a disconnected network, and a
    good one."""
    root = tmp_path_factory.mktemp("unusable")
    for name, options in (("lefty", ("--lefthand",)), ("nolinks", ("--no-internal-links",))):
        build = root / f"build_{name}"
        build.mkdir()
        shutil.move(netconvert(build, T_NODES, T_EDGES, *options), root / f"{name}.net.xml")
        shutil.rmtree(build)
    build = root / "build_apart"
    build.mkdir()
    nodes = "".join(f'<node id="{k}{i}" x="{1000 * k}" y="{300 * i}"/>' for k in range(3)
                    for i in range(2))  # fmt: skip
    edges = "".join(f'<edge id="a{k}" from="{k}0" to="{k}1" numLanes="1" speed="13.9"/>'
                    f'<edge id="b{k}" from="{k}1" to="{k}0" numLanes="1" speed="13.9"/>'
                    for k in range(3))  # fmt: skip
    shutil.move(netconvert(build, nodes, edges), root / "apart.net.xml")
    shutil.rmtree(build)
    copy_net(library_net("intersections", "x4_priority_1x1"), root, "good_cross.net.xml")
    return root


@pytest.mark.parametrize(
    ("name", "reason"),
    [("lefty", "lefthand networks are unsupported"), ("nolinks", "no junction-internal lanes"),
     ("apart", "disconnected")],
)  # fmt: skip
def test_simulate_refuses_an_unusable_network_with_the_validators_reason(
    unusable_dir, name, reason
):
    result = arcrl("simulate", "--network", name, "--networks-dir", str(unusable_dir),
                   "--episodes", "1", "--max-steps", "5", "--json")  # fmt: skip
    error_line_any(result, f"network {name} is unusable", reason, f"{name}.net.xml")
    assert result.stdout == ""


def test_unusable_networks_are_never_drawn_into_a_family(unusable_dir, monkeypatch):
    from arcrl_sumo.scenarios import sampler

    monkeypatch.setenv(registry.NETWORKS_DIR_ENV, str(unusable_dir))
    family = sampler.load_family("nominal-urban")
    names = {e.name for e in sampler._candidates(family)}
    assert "good_cross" in names
    assert not names & {"lefty", "nolinks", "apart"}
    drawn = {sampler.sample_episode(family, "eval", k).network for k in range(40)}
    assert not drawn & {"lefty", "nolinks", "apart"}


# -- 3. one bad file never breaks the rest --------------------------------------------


def test_bad_files_are_listed_invalid_and_the_rest_works(tmp_path):
    files = bad_files(tmp_path / "mine")
    env = {registry.NETWORKS_DIR_ENV: str(tmp_path / "mine")}
    listing = arcrl("networks", "list", "--json", "--no-validate", env=env)
    assert listing.returncode == 0, listing.stderr
    assert "Traceback" not in listing.stderr
    rows = {r["name"]: r for r in json.loads(listing.stdout)}
    for name, path in files.items():
        assert rows[name]["valid"] is False
        assert str(path) in rows[name]["problems"][0]
    assert rows["grid_regular"]["lane_km"] > 0  # the library is all there
    routes = arcrl("networks", "routes", "t3_priority", "--n", "1", env=env)
    assert routes.returncode == 0, routes.stderr
    run = arcrl("simulate", "--network", "x4_priority_1x1", "--episodes", "1",
                "--max-steps", "10", "--json", env=env)  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["network"] == "x4_priority_1x1"
    error_line_any(arcrl("simulate", "--network", "zero", "--episodes", "1", env=env),
                   "zero.net.xml", "empty file")  # fmt: skip
    error_line_any(arcrl("networks", "routes", "truncated", env=env), "truncated.net.xml")


def test_discovery_names_each_kind_of_bad_file(tmp_path):
    files = bad_files(tmp_path)
    entries = {e.name: e for e in registry.discover([tmp_path])}
    assert "empty file" in entries["zero"].problem
    assert "truncated" in entries["truncated"].problem
    assert "not a SUMO network" in entries["binary"].problem
    assert "cannot read file" in entries["fakegz"].problem
    for path in files.values():
        assert path.exists()
    good = tmp_path / "zipped.net.xml.gz"
    with gzip.open(good, "wb") as out:
        out.write(library_net("intersections", "t3_priority").read_bytes())
    assert registry.find("zipped", [tmp_path]).problem == ""


# -- 4. names cannot be taken over ----------------------------------------------------


def test_library_names_are_stable_and_clashes_reported(tmp_path):
    copy_net(library_net("intersections", "t3_priority"), tmp_path, "grid_regular.net.xml")
    copy_net(library_net("intersections", "t3_priority"), tmp_path / "a", "osm.net.xml")
    copy_net(library_net("intersections", "x4_priority_1x1"), tmp_path / "b", "osm.net.xml")
    env = {registry.NETWORKS_DIR_ENV: str(tmp_path)}
    entry = registry.find("grid_regular", [tmp_path])
    assert entry.library and entry.category == "towns"
    mine = registry.find(f"{tmp_path.name}/grid_regular", [tmp_path])
    assert mine.path == tmp_path / "grid_regular.net.xml" and not mine.library
    a = registry.find(f"{tmp_path.name}/a/osm", [tmp_path])
    b = registry.find(f"{tmp_path.name}/b/osm", [tmp_path])
    assert a.path != b.path
    with pytest.raises(KeyError):
        registry.find("osm", [tmp_path])
    listing = arcrl("networks", "list", "--no-validate", env=env)
    assert listing.returncode == 0
    notes = [line for line in listing.stderr.splitlines() if "name clash" in line]
    assert len(notes) == 3, listing.stderr
    assert any("'grid_regular' is a library network's name" in line for line in notes)
    # The smoke profile's town is still the library's.
    run = arcrl("simulate", "--network", f"{tmp_path.name}/a/osm", "--episodes", "1",
                "--max-steps", "5", "--json", env=env)  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert f"{tmp_path.name}/a/osm" in run.stdout


# -- 5. adding a network moves only the episodes it takes ------------------------------


def test_adding_a_network_moves_only_the_episodes_it_wins(tmp_path, monkeypatch):
    from arcrl_sumo.scenarios import sampler

    family = sampler.load_family("nominal-urban")
    seeds = [sampler.episode_seed("eval", k) for k in range(300)]

    def picks() -> list[str]:
        return [sampler._network_order(family, sampler._stream(seed, "network"))[0].name
                for seed in seeds]  # fmt: skip

    before = picks()
    first = sampler.sample_episode(family, "eval", 0)
    copy_net(library_net("intersections", "x4_priority_1x1"), tmp_path, "newcomer.net.xml")
    monkeypatch.setenv(registry.NETWORKS_DIR_ENV, str(tmp_path))
    after = picks()
    moved = [(b, a) for b, a in zip(before, after, strict=True) if b != a]
    assert moved and all(a == "newcomer" for _, a in moved)
    # Half the draws are intersections, 1 in 46 of those the newcomer's: about 3 of 300.
    assert len(moved) <= 10
    # An episode whose network did not move keeps its route too (same seed, same network).
    assert before[0] == after[0] == first.network
    assert sampler.sample_episode(family, "eval", 0).route_edges == first.route_edges


# -- 6. turns the ego cannot make -----------------------------------------------------


@pytest.fixture(scope="module")
def spider(tmp_path_factory) -> Path:
    """netgenerate's spider: its inner rings turn at about 4.3 m, tighter than the ego."""
    out = tmp_path_factory.mktemp("spider") / "spider.net.xml"
    netgenerate = Path(netconvert_binary()).with_name("netgenerate")
    subprocess.run([str(netgenerate), "--spider", "--spider.arm-number", "5", "-o", str(out)],
                   check=True, capture_output=True, timeout=60)  # fmt: skip
    return out


def test_the_turning_radius_matches_the_vehicle():
    import math

    from arcrl_sumo.vehicle.params import VehicleParams

    params = VehicleParams()
    radius = params.wheelbase_m / math.tan(params.max_steer_rad)
    assert radius <= MIN_TURN_RADIUS_M < radius + 0.1


def test_tight_turns_are_flagged_and_avoided(spider):
    verdict = validate(spider)
    assert verdict.ok
    (warning,) = [w for w in verdict.warnings if "tighter than the ego" in w]
    graph = load_graph(str(spider))
    tight = graph.tight_turns()
    assert tight and all(t.radius_m < MIN_TURN_RADIUS_M for t in tight)
    assert tight[0].junction_id in warning
    length, interactions = DEFAULT_LENGTH_KM["intersections"], DEFAULT_INTERACTIONS["intersections"]

    def tight_moves(routes) -> int:
        count = 0
        for route in routes:
            idx = [graph.index[e] for e in route.edges]
            count += sum(graph.transition(a, b).radius_m < MIN_TURN_RADIUS_M
                         for a, b in itertools.pairwise(idx))  # fmt: skip
        return count

    assert tight_moves(sample_routes(graph, 20, 0, length, interactions)) == 0
    assert tight_moves(sample_routes(graph, 20, 0, length, interactions,
                                     min_turn_radius_m=0.0)) > 0  # fmt: skip


# -- 7. naming networks everywhere ------------------------------------------------------


def test_check_takes_names_and_every_run_command_takes_networks_dirs(tmp_path):
    copy_net(library_net("intersections", "t3_priority"), tmp_path, "my_t.net.xml")
    result = arcrl("networks", "check", "my_t", "x4_priority_1x1", "--networks-dir",
                   str(tmp_path))  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert [line.split()[0] for line in result.stdout.splitlines()] == ["PASS", "PASS"]
    assert str(tmp_path / "my_t.net.xml") in result.stdout
    error_line_any(arcrl("networks", "check", "nosuch_net"), "no network named 'nosuch_net'")
    for command in (("train", "--profile", "smoke"), ("eval-shift", "--profile", "smoke"),
                    ("simulate",), ("networks", "routes", "t3_priority")):  # fmt: skip
        error_line_any(arcrl(*command, "--networks-dir", str(tmp_path / "nope")),
                       "networks folder", "does not exist")  # fmt: skip


# -- the CLI-wide rule: no traceback for bad input ----------------------------------------


def test_no_subcommand_prints_a_traceback_for_bad_input(tmp_path):
    empty = tmp_path / "empty.pt"
    empty.write_bytes(b"")
    bad_yaml = tmp_path / "bad.yaml"
    bad_yaml.write_text("agent: [unclosed\n")
    cases = [
        ("networks", "list", "--networks-dir", str(tmp_path / "nope")),
        ("networks", "routes", "nosuch"),
        ("networks", "routes", "t3_priority", "--length", "abc"),
        ("networks", "build", "nosuch"),
        ("simulate", "--network", "nosuch", "--episodes", "1"),
        ("simulate", "--family", "nosuch", "--episodes", "1"),
        ("simulate", "--controller", "nosuch", "--episodes", "1"),
        ("simulate", "--controller", "policy", "--checkpoint", str(empty), "--episodes", "1"),
        ("simulate", "--controller", "policy", "--episodes", "1"),
        ("train", "--profile", "nosuch"),
        ("train", "--profile", str(bad_yaml)),
        ("train", "--profile", "smoke", "--town", "nosuch"),
        ("eval-shift", "--shift", "nosuch", "--profile", "smoke"),
        ("eval-shift", "--runs", str(tmp_path / "nope"), "--profile", "smoke",
         "--references", "nosuch"),
        ("report", str(tmp_path / "nope")),
        ("budgets", "--profile", "nosuch"),
        ("budgets", "--profile", "smoke", "--controller", "nosuch", "--steps", "10"),
        ("probe", "--checkpoint", str(tmp_path / "nope.pt")),
        ("recovery", "--checkpoint", str(empty)),
        ("deploy-study", "--checkpoint", str(empty)),
    ]  # fmt: skip

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(zip(cases, pool.map(lambda args: arcrl(*args), cases), strict=True))
    for args, result in results:
        assert "Traceback" not in result.stderr, (args, result.stderr)
        assert result.returncode in (1, 2), (args, result.returncode, result.stderr)
        last = result.stderr.strip().splitlines()[-1]
        assert last.startswith(("arcrl: error:", "arcrl: ")) or ": error:" in last, (args, last)


# == controllers, simulate and metrics (items 11, 13-15) ======================================

EPISODE = ("--network", "x4_signal_fixed_1x1", "--episodes", "2", "--max-steps", "15", "--json")
STRAIGHT = (library_net("intersections", "x4_priority_2x1"), ("C_L2_C", "C_C_L0"))

PLUGIN = textwrap.dedent(
    """
    import math

    import numpy as np

    from arcrl_sumo.control.base import Controller

    ACTIONS = {
        "none": None,
        "scalar": 0.5,
        "three": [0.0, 0.0, 0.0],
        "nan": [0.0, math.nan],
        "text": "go",
    }


    class Returns(Controller):
        kind = "none"

        def act(self, observation, context):
            return ACTIONS[self.kind]


    ReturnsNone = type("ReturnsNone", (Returns,), {"kind": "none"})
    ReturnsScalar = type("ReturnsScalar", (Returns,), {"kind": "scalar"})
    ReturnsThree = type("ReturnsThree", (Returns,), {"kind": "three"})
    ReturnsNan = type("ReturnsNan", (Returns,), {"kind": "nan"})
    ReturnsText = type("ReturnsText", (Returns,), {"kind": "text"})


    class Raises(Controller):
        def act(self, observation, context):
            raise RuntimeError("boom in act")


    class LateNan(Controller):
        '''Holds its speed; a NaN at the 10th step of its first episode only.'''

        episodes = 0

        def reset(self, episode):
            self.episodes += 1
            self.steps = 0

        def act(self, observation, context):
            self.steps += 1
            bad = self.episodes == 1 and self.steps == 10
            return np.array([0.0, math.nan if bad else 0.0])


    class ResetFails(Controller):
        def reset(self, episode):
            raise ValueError("no map for this town")

        def act(self, observation, context):
            return np.zeros(2)


    class NeedsGain(Controller):
        def __init__(self, gain):
            self.gain = gain

        def act(self, observation, context):
            return np.zeros(2)


    class NotAController:
        pass
    """
)

ENTRY_POINTS = """\
[arcrl_sumo.controllers]
hostile-none = hostile_ctrl:ReturnsNone
hostile-scalar = hostile_ctrl:ReturnsScalar
hostile-three = hostile_ctrl:ReturnsThree
hostile-nan = hostile_ctrl:ReturnsNan
hostile-text = hostile_ctrl:ReturnsText
hostile-raises = hostile_ctrl:Raises
hostile-late = hostile_ctrl:LateNan
hostile-reset = hostile_ctrl:ResetFails
hostile-gain = hostile_ctrl:NeedsGain
hostile-object = hostile_ctrl:NotAController
hostile-missing = hostile_no_such_module:Thing
hostile-typo = hostile_ctrl:NoSuchClass
constant = hostile_ctrl:ReturnsNan
"""


@pytest.fixture
def plugins(tmp_path):
    """A real installed plugin package (module + dist-info) and the env to find it."""
    (tmp_path / "hostile_ctrl.py").write_text(PLUGIN)
    dist = tmp_path / "hostile_ctrl-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: hostile-ctrl\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(ENTRY_POINTS)
    path = os.pathsep.join(p for p in (str(tmp_path), os.environ.get("PYTHONPATH")) if p)
    return {"PYTHONPATH": path}


def rows(result) -> list[dict]:
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    return [json.loads(line) for line in result.stdout.splitlines()]


# -- item 11: actions and plugins ----------------------------------------------------------


@pytest.mark.parametrize(
    ("kind", "what"),
    [
        ("none", "returned None"),
        ("scalar", "returned a scalar"),
        ("three", "returned an action of shape (3,)"),
        ("nan", "returned a non-finite action [0, nan]"),
        ("raises", "failed in act: RuntimeError: boom in act"),
    ],
)
def test_a_bad_action_ends_its_episode_with_an_error_row_and_the_run_goes_on(plugins, kind, what):
    result = arcrl("simulate", "--controller", f"hostile-{kind}", *EPISODE, env=plugins)
    episodes = rows(result)
    assert result.stderr == ""
    assert [r["episode"] for r in episodes] == [0, 1]  # the second episode ran too
    for row in episodes:
        assert row["outcome"] == "error" and not row["completed"] and row["steps"] == 0
        expected = f"episode {row['episode']}, step 1: controller 'hostile-{kind}' {what}"
        assert row["error"].startswith(expected), row["error"]
        assert "\n" not in row["error"]


def test_a_nan_mid_episode_ends_that_episode_only(plugins):
    result = arcrl("simulate", "--controller", "hostile-late", *EPISODE, env=plugins)
    first, second = rows(result)
    assert first["outcome"] == "error" and first["steps"] == 9
    assert first["error"].startswith(
        "episode 0, step 10: controller 'hostile-late' returned a non-finite action"
    )
    assert first["distance_km"] > 0.0  # the row of the steps run
    assert second["outcome"] == "step_limit" and second["steps"] == 15 and second["error"] == ""
    text = arcrl("simulate", "--controller", "hostile-late", *EPISODE[:-1], env=plugins)
    assert text.returncode == 0 and "Traceback" not in text.stderr
    lines = text.stdout.splitlines()
    assert lines[0].startswith("episode 0 x4_signal_fixed_1x1: error after 9 steps: episode 0,")
    assert "hostile-late" in lines[0] and "step_limit" in lines[1]


def test_the_shield_names_the_inner_controller_and_replaces_a_nan(plugins):
    args = ("simulate", "--shield", "on", "--network", "x4_signal_fixed_1x1", "--episodes", "1",
            "--max-steps", "5", "--json")  # fmt: skip
    broken = rows(arcrl(*args, "--controller", "hostile-three", env=plugins))
    assert broken[0]["outcome"] == "error"
    assert "controller 'hostile-three' returned an action of shape (3,)" in broken[0]["error"]
    (nan,) = rows(arcrl(*args, "--controller", "hostile-nan", env=plugins))
    # The shield's job: a non-finite proposal is replaced by its emergency action.
    assert nan["outcome"] == "step_limit" and nan["shield"]["replaced"] == 5
    assert nan["shield"]["reason:non_finite_proposal"] == 5


def test_a_plugin_that_cannot_be_imported_is_one_line_and_breaks_nothing_else(plugins):
    for name, error in (
        ("hostile-missing", "ModuleNotFoundError: No module named 'hostile_no_such_module'"),
        ("hostile-typo", "AttributeError"),
    ):
        result = arcrl("simulate", "--controller", name, *EPISODE, env=plugins)
        line = error_line(result, f"controller plugin {name!r}", "entry point", error)
        assert "hostile-ctrl 0.1" in line and "cannot be loaded" in line
        assert result.stdout == ""
    # the built-ins and the other plugins work on beside the broken ones
    assert rows(arcrl("simulate", "--controller", "expert", *EPISODE, env=plugins))[0]["steps"]
    late = rows(arcrl("simulate", "--controller", "hostile-late", *EPISODE, env=plugins))
    assert late[1]["outcome"] == "step_limit"


def test_a_plugin_that_cannot_be_created_or_is_no_controller_is_one_line(plugins):
    gain = arcrl("simulate", "--controller", "hostile-gain", *EPISODE, env=plugins)
    error_line(gain, "controller plugin 'hostile-gain'", "cannot be created: TypeError")
    thing = arcrl("simulate", "--controller", "hostile-object", *EPISODE, env=plugins)
    error_line(thing, "'hostile-object'", "NotAController", "no act(observation, context)")


def test_a_plugin_named_like_a_builtin_is_reported_and_the_builtin_wins(plugins):
    result = arcrl("simulate", "--controller", "constant", *EPISODE, env=plugins)
    episodes = rows(result)
    # the plugin "constant" returns NaN; the built-in holds the speed
    assert [r["outcome"] for r in episodes] == ["step_limit", "step_limit"]
    (line,) = result.stderr.strip().splitlines()
    assert line == (
        "arcrl: warning: controller plugin 'constant' (entry point 'constant = "
        "hostile_ctrl:ReturnsNan' of hostile-ctrl 0.1) is named like the built-in controller "
        "'constant': the built-in is used"
    )


def test_list_controllers_shows_builtins_plugins_and_their_problems(plugins):
    text = arcrl("simulate", "--list-controllers", env=plugins)
    assert text.returncode == 0 and text.stderr == ""
    lines = {tuple(line.split()[:2]): line for line in text.stdout.splitlines()}
    for name in ("constant", "random", "expert", "base", "policy", "arcrl", "shielded"):
        assert (name, "built-in") in lines
    assert lines[("hostile-late", "plugin")].endswith("hostile_ctrl:LateNan (hostile-ctrl 0.1)")
    assert "cannot be loaded: ModuleNotFoundError" in lines[("hostile-missing", "plugin")]
    assert "not used: the built-in 'constant' wins" in lines[("constant", "plugin")]
    listed = json.loads(arcrl("simulate", "--list-controllers", "--json", env=plugins).stdout)
    by_name = {(r["name"], r["source"]): r for r in listed}
    assert by_name[("hostile-nan", "plugin")]["problem"] == ""
    assert by_name[("hostile-typo", "plugin")]["problem"].startswith(
        "cannot be loaded: AttributeError"
    )
    helptext = arcrl("simulate", "--help").stdout
    assert "--list-controllers" in helptext and "--list " not in helptext


def test_a_failing_reset_ends_its_episode_and_a_good_controller_drives_the_next(
    plugins, monkeypatch
):
    """In process (one SUMO): a failed episode leaves the environment usable."""
    monkeypatch.syspath_prepend(plugins["PYTHONPATH"].split(os.pathsep)[0])
    monkeypatch.delitem(sys.modules, "hostile_ctrl", raising=False)
    failing = make("hostile-reset")
    env = DriveEnv(network="x4_signal_fixed_1x1", split="eval", perception="truth")
    try:
        failed = run_episode(env, failing, 0, max_steps=10)
        nan = run_episode(env, make("hostile-nan"), 1, max_steps=10)
        good = run_episode(env, make("expert"), 2, max_steps=10)
    finally:
        env.close()
        sys.modules.pop("hostile_ctrl", None)
    assert failed.metrics.outcome == "error" and failed.steps == 0
    assert failed.metrics.error == (
        "episode 0: controller 'hostile-reset' failed in reset: ValueError: no map for this town"
    )
    assert nan.metrics.outcome == "error" and "episode 1, step 1" in nan.metrics.error
    assert good.metrics.outcome == "step_limit" and good.steps == 10


def test_an_unreadable_entry_points_file_of_another_package_is_one_warning(plugins, tmp_path):
    bad = tmp_path / "bad_meta-0.1.dist-info"  # beside the plugin package on PYTHONPATH
    bad.mkdir()
    (bad / "METADATA").write_text("Metadata-Version: 2.1\nName: bad-meta\nVersion: 0.1\n")
    (bad / "entry_points.txt").write_text("[console_scripts]\nno equals sign here\n")
    listed = arcrl("simulate", "--list-controllers", env=plugins)
    assert listed.returncode == 0 and "Traceback" not in listed.stderr
    (line,) = listed.stderr.strip().splitlines()
    assert line.startswith("arcrl: warning: the entry points of bad-meta 0.1 cannot be read")
    assert "hostile-late" in listed.stdout and "expert" in listed.stdout
    # (driving an episode is another matter: numba's first compilation reads every
    # installed entry point too, and fails on such a file; main() makes that one line)


@pytest.mark.parametrize(
    ("action", "message"),
    [
        (None, "returned None"),
        (0.5, "returned a scalar"),
        (np.zeros((2, 1)), "shape (2, 1)"),
        ([1.0], "shape (1,)"),
        ([0.0, 0.0, 0.0], "shape (3,)"),
        ([0.0, math.inf], "non-finite action [0, inf]"),
        ("go", "returned a str that is not numeric ('go')"),
        ([None, 1.0], "returned a list that is not numeric"),
        ({"a": 1}, "returned a dict that is not numeric"),
        (np.array([1j, 0]), "returned a ndarray that is not numeric"),
    ],
)
def test_check_action_names_the_controller_and_what_is_wrong(action, message):
    with pytest.raises(ActionError, match=r"^controller 'mine' ") as error:
        check_action(action, "mine")
    assert message in str(error.value)
    assert "expected (steering rate [rad/s], acceleration [m/s^2])" in str(error.value)


def test_check_action_accepts_two_numbers_of_any_real_type():
    for action in ([0.1, -2], (0, 1), np.array([0.5, 1.0], dtype=np.float32), [True, False]):
        checked = check_action(action)
        assert checked.dtype == np.float64 and checked.shape == (2,)
    assert check_action(np.float32([0.1, -2.5])).tolist() == [np.float32(0.1), -2.5]
    assert math.isnan(check_action([0.0, math.nan], finite=False)[1])


# -- item 13: simulate's bad input ---------------------------------------------------------


@pytest.mark.parametrize(
    ("seed", "needles"),
    [
        ("-5", ("--seed -5", "0 or more")),
        ("99999999", ("--seed 99999999 --episodes 2", "99999999")),
    ],
)
def test_a_seed_outside_the_episode_indices_is_one_line(seed, needles):
    result = arcrl("simulate", "--seed", seed, *EPISODE)
    error_line(result, *needles)
    assert result.stdout == ""  # refused before any episode ran


def test_gui_without_a_display_fails_up_front_with_one_line():
    result = arcrl("simulate", "--gui", *EPISODE, drop=("DISPLAY", "WAYLAND_DISPLAY"))
    error_line(result, "--gui", "$DISPLAY", "$WAYLAND_DISPLAY", "xvfb-run")
    assert result.stdout == ""  # nothing in the --json stream


# -- item 15: metrics ----------------------------------------------------------------------


def _braking_env(start_speed_mps: float = 10.0) -> DriveEnv:
    net, edges = STRAIGHT
    setup = quiet_setup(net, edges, start_offset_m=20.0, start_speed_mps=start_speed_mps)
    return DriveEnv(episode_source=fixed_source(setup), perception="truth")


def test_braking_to_a_stop_spends_energy_instead_of_earning_the_start_speed():
    """No traffic: the ego brakes from 10 m/s to a standstill and stands (a stuck-like end).

    The battery regenerates part of the start speed's kinetic energy (net draw < 0), which
    the old count reported as a negative consumption; the energy spent is the draw plus the
    kinetic energy lost, at least the (1 - regen efficiency) share of it that regeneration
    cannot return.
    """
    params = VehicleParams()
    env = _braking_env()
    try:
        result = run_episode(env, make("constant", accel_mps2=-4.0), 0, max_steps=100)
        last = env.world
    finally:
        env.close()
    metrics = result.metrics
    assert result.steps == 100 and metrics.outcome == "step_limit"
    assert last.ego.vx_mps == 0.0 and last.ego.energy_j < 0.0  # stopped; regenerated
    kinetic0 = 0.5 * params.mass_kg * 10.0**2
    spent_j = metrics.energy_kwh_per_km * 3.6e6 * metrics.distance_km
    assert spent_j == pytest.approx(last.ego.energy_j + kinetic0, rel=1e-9)
    assert spent_j >= (1.0 - params.regen_efficiency) * kinetic0
    assert metrics.energy_kwh_per_km > 0.0
    # no leader, no conflict: min TTC "none seen", no exposure
    assert metrics.min_ttc_s == math.inf and metrics.as_dict()["min_ttc_s"] is None
    assert metrics.ttc_exposure_s == 0.0 and metrics.collisions == 0

    # Closed form on the same world records: 10 m/s to rest over 20 m, 60% of the kinetic
    # energy regenerated: (K0 - 0.6 K0) / 20 m, not -0.6 K0 / 20 m.
    recorder = MetricsRecorder("n", "f", 0, params.mass_kg)
    recorder.start(dataclasses.replace(last, ego=VehicleState(vx_mps=10.0, energy_j=0.0)))
    end = VehicleState(vx_mps=0.0, energy_j=-0.6 * kinetic0, distance_m=20.0)
    recorder.finish(dataclasses.replace(last, ego=end, events=StepEvents()), critical=False)
    assert recorder.metrics.energy_kwh_per_km == pytest.approx(0.4 * kinetic0 / 3.6e6 / 0.02)
    # and an ego that ends faster than it started keeps that kinetic energy (not spent)
    recorder = MetricsRecorder("n", "f", 0, params.mass_kg)
    recorder.start(dataclasses.replace(last, ego=VehicleState(vx_mps=0.0, energy_j=0.0)))
    end = VehicleState(vx_mps=10.0, energy_j=1.25 * kinetic0, distance_m=50.0)
    recorder.finish(dataclasses.replace(last, ego=end, events=StepEvents()), critical=False)
    assert recorder.metrics.energy_kwh_per_km == pytest.approx(0.25 * kinetic0 / 3.6e6 / 0.05)


def test_min_ttc_is_finite_only_for_a_closing_leader_and_zero_only_in_contact():
    """A real standing car ahead: finite TTC while closing in, 0 at the collision."""
    env = _braking_env(start_speed_mps=8.0)
    try:
        observation, info = env.reset(seed=0)
        park_car(env.sim.api, 90.0)
        controller = make("constant")  # holds 8 m/s into the car
        ttcs = []
        for _ in range(400):
            action = controller.act(observation, info["context"])
            observation, _, terminated, truncated, info = env.step(action)
            ttcs.append(env.filler.leader_ttc(info["world"], env.sim.path))
            if terminated or truncated:
                break
        metrics = info["metrics"]
        world = info["world"]
    finally:
        env.close()
    assert metrics.outcome == "collision" and metrics.collisions == 1
    assert metrics.min_ttc_s == 0.0 and min(ttcs) == 0.0
    assert 0.0 < ttcs[0] < math.inf  # the car was a closing leader from the start
    assert metrics.ttc_exposure_s > 0.0

    # The rule on the recorder: a zero TTC without contact (an object overlapping the ego
    # along its path but not touching it: beside or across the path) is no leader.
    recorder = MetricsRecorder("n", "f", 0)
    clear = dataclasses.replace(world, events=StepEvents())
    recorder.step(clear, math.inf, (0.0, 0.0))
    assert recorder.metrics.as_dict()["min_ttc_s"] is None  # nothing closing: None, not 0.0
    recorder.step(clear, 0.0, (0.0, 0.0))
    assert recorder.metrics.min_ttc_s == math.inf and recorder.metrics.ttc_exposure_s == 0.0
    recorder.step(clear, 2.5, (0.0, 0.0))
    assert recorder.metrics.min_ttc_s == 2.5
    contact = dataclasses.replace(world, events=StepEvents(collision_with=("parked",)))
    recorder.step(contact, 0.0, (0.0, 0.0))
    assert recorder.metrics.min_ttc_s == 0.0 and recorder.metrics.ttc_exposure_s > 0.0


# == runs, stores and pools (items 5, 8-10, 12, 14) ===========================================

FAMILY = REPO / "scenarios" / "nominal-urban.yaml"
NETWORK = "x4_signal_fixed_1x1"
OTHER_NETWORK = "x4_allway_stop"


def family_file(folder: Path, network: str) -> Path:
    """The nominal-urban family drawing from ``network`` only (a network set of one)."""
    text = FAMILY.read_text(encoding="utf-8")
    lines = [f"networks: [{network}]" if line.startswith("networks:") else line
             for line in text.splitlines()]  # fmt: skip
    assert f"networks: [{network}]" in lines
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "nominal-urban.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def eval_args(family: Path, out: Path, runs: Path, *extra: str) -> tuple[str, ...]:
    return ("eval-shift", "--shift", "combined", "--profile", "smoke", "--families",
            str(family), "--episodes", "1", "--workers", "1", "--references", "constant",
            "--no-progress", "--runs", str(runs), "--out", str(out), *extra)  # fmt: skip


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` and its bytes."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}  # fmt: skip


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    """A real results store: the constant reference on one nominal-urban episode.

    Returns (family file, store folder, runs folder, cache folder); tests copy the store.
    """
    root = tmp_path_factory.mktemp("stored")
    family = family_file(root / "family", NETWORK)
    out, runs = root / "out", root / "no-runs"
    cache = {"ARCRL_CACHE_DIR": str(root / "cache")}
    result = arcrl(*eval_args(family, out, runs), env=cache)
    assert result.returncode == 0, result.stderr[-3000:]
    with ResultsStore(out, readonly=True) as store:
        rows = store.rows()
    assert [(r["method"], r["network"]) for r in rows] == [("constant", NETWORK)]
    assert rows[0]["route_id"]
    return family, out, runs


def copy_store(stored, tmp_path: Path) -> Path:
    out = tmp_path / "results"
    out.mkdir()
    shutil.copyfile(stored[1] / EPISODES_FILE, out / EPISODES_FILE)
    return out


# -- the worker pools ----------------------------------------------------------------------


def test_every_error_a_worker_raises_survives_pickling():
    from arcrl_sumo.env import EpisodeMetrics
    from arcrl_sumo.experiment.episode import EpisodeStartError
    from arcrl_sumo.experiment.evaluate import InstanceMismatchError
    from arcrl_sumo.experiment.pool import RemoteTraceback, WorkerError, portable
    from arcrl_sumo.networks.registry import RegistryError
    from arcrl_sumo.networks.routes import NoRouteError
    from arcrl_sumo.results.store import StoreCorruptError, StoreError, StoreLockedError
    from arcrl_sumo.scenarios.config import FieldProblem, ScenarioConfigError
    from arcrl_sumo.sim.session import SumoError

    errors = [
        ScenarioConfigError("scenarios/x.yaml", "weather.friction", "must be in [0, 1]"),
        FieldProblem("weather.friction", "must be in [0, 1]"),
        EpisodeStartError(3, EpisodeMetrics(outcome="error", error="jammed", network="n")),
        SumoError("libsumo died"), StoreError("s"), StoreCorruptError("s:1: bad"),
        StoreLockedError("s has a writer"), NoRouteError("no route"), RegistryError("r"),
        WorkerError("w"), InstanceMismatchError("m"), RemoteTraceback("Traceback ..."),
    ]  # fmt: skip
    for error in errors:
        clone = pickle.loads(pickle.dumps(error))
        assert type(clone) is type(error) and str(clone) == str(error)
        assert portable(error) is error

    class Odd(Exception):  # rebuilt from its args, __init__ would miss an argument
        def __init__(self, code: int, detail: str) -> None:
            super().__init__(f"odd {code}: {detail}")

    converted = portable(Odd(7, "detail"))
    assert type(converted) is WorkerError and str(converted) == "Odd: odd 7: detail"
    pickle.loads(pickle.dumps(converted))


POOL_SCRIPT = """
import os, sys
from arcrl_sumo.experiment.pool import TaskPool

class Odd(Exception):
    def __init__(self, code, detail):
        super().__init__(f"odd {code}: {detail}")

class Worker:
    def run(self, task):
        if task == "odd":
            raise Odd(7, "detail")
        if task == "die":
            os._exit(9)
        if task == "unsendable":
            return {"lambda": lambda: None}
        return {"task": task}

if __name__ == "__main__":
    with TaskPool(Worker, 1, "test worker") as pool:
        try:
            print(sorted(i for i, _ in pool.imap_unordered(["a", "b", sys.argv[1], "c"])))
        except Exception as error:
            print(f"{type(error).__name__}: {error}")
"""


@pytest.mark.parametrize(
    "task, expected",
    [
        ("odd", "WorkerError: Odd: odd 7: detail"),
        ("die", "WorkerError: test worker 0 died (exit status 9) while running 'die'"),
        ("unsendable", "WorkerError: a task's result could not be sent"),
        ("a", "[0, 1, 2, 3]"),
    ],
)
def test_a_worker_pool_ends_with_the_error_of_a_worker_that_fails_or_dies(tmp_path, task, expected):
    script = tmp_path / "pool_script.py"
    script.write_text(textwrap.dedent(POOL_SCRIPT), encoding="utf-8")
    result = subprocess.run(
        [sys.executable, str(script), task], capture_output=True, text=True, cwd=REPO,
        timeout=120, check=False,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr[-3000:]
    assert result.stdout.strip().startswith(expected), result.stdout + result.stderr[-2000:]
    assert "Traceback" not in result.stderr


def _children(pid: int) -> list[int]:
    """The spawned worker processes of ``pid`` (not multiprocessing's resource tracker)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        ppid = int(stat.rsplit(")", 1)[1].split()[1])
        if ppid == pid and b"spawn_main" in cmdline:
            found.append(int(entry.name))
    return found


def _gone(pid: int) -> bool:
    """``pid`` has exited (gone, or a zombie nobody reaped yet)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return True
    return state in ("Z", "X")


def _start_eval_and_wait_for_rows(tmp_path: Path, rows: int):
    """An eval-shift of the expert on 3 episodes, one worker, running, ``rows`` stored.

    The expert's episodes here take seconds each (the constant driver's, a fraction of
    one), so the worker is caught in the middle of one.
    """
    family = family_file(tmp_path / "family", NETWORK)
    out = tmp_path / "results"
    args = eval_args(family, out, tmp_path / "no-runs", "--episodes", "3", "--references",
                     "expert")  # fmt: skip
    child = subprocess.Popen(
        [sys.executable, "-m", "arcrl_sumo.cli", *args], cwd=REPO, stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, text=True, start_new_session=True,
    )  # fmt: skip
    store = out / EPISODES_FILE
    deadline = time.monotonic() + TIMEOUT_S
    while time.monotonic() < deadline and child.poll() is None:
        if store.exists() and store.read_bytes().count(b"\n") >= rows:
            break
        time.sleep(0.05)
    assert child.poll() is None, child.stderr.read()[-3000:]
    workers = _children(child.pid)
    assert len(workers) == 1
    return child, out, workers[0]


def test_a_killed_evaluation_worker_ends_the_run_with_its_error_and_keeps_the_rows(tmp_path):
    child, out, worker = _start_eval_and_wait_for_rows(tmp_path, 1)
    try:
        before = snapshot(out)[EPISODES_FILE]
        os.kill(worker, signal.SIGKILL)
        _, stderr = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(child.pid, signal.SIGKILL)
            child.wait()
    result = subprocess.CompletedProcess(child.args, child.returncode, "", stderr)
    error_line(result, "evaluation worker 0 died (killed by SIGKILL) while running expert on",
               "nominal-urban.yaml evaluation episode", alone=False)  # fmt: skip
    after = (out / EPISODES_FILE).read_bytes()
    assert after.startswith(before) and before.count(b"\n") >= 1
    with ResultsStore(out, readonly=True) as store:
        assert len(store) == after.count(b"\n")


def _wait_gone(pid: int, limit_s: float = 30.0) -> float:
    """Seconds until ``pid`` exits (``limit_s`` at most)."""
    started = time.monotonic()
    while not _gone(pid) and time.monotonic() - started < limit_s:
        time.sleep(0.05)
    return time.monotonic() - started


ORPHAN_SCRIPT = """
import os, time
from arcrl_sumo.experiment.pool import TaskPool

class Sleeper:
    def run(self, task):
        print(os.getpid(), flush=True)
        time.sleep(task)
        return {}

if __name__ == "__main__":
    with TaskPool(Sleeper, 1) as pool:
        list(pool.imap_unordered([60]))
"""


def test_a_pool_worker_whose_parent_is_killed_exits_at_once(tmp_path):
    script = tmp_path / "orphan_script.py"
    script.write_text(ORPHAN_SCRIPT, encoding="utf-8")
    parent = subprocess.Popen(
        [sys.executable, str(script)], cwd=REPO, stdout=subprocess.PIPE, text=True,
        start_new_session=True,
    )  # fmt: skip
    try:
        worker = int(parent.stdout.readline())  # the worker is in its 60 s task
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=30)
        exited_after_s = _wait_gone(worker)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(parent.pid, signal.SIGKILL)
        parent.stdout.close()
    assert exited_after_s < 3.0, f"worker {worker} ran on {exited_after_s:.1f} s"


def test_an_orphaned_evaluation_worker_exits_at_once(tmp_path):
    child, out, worker = _start_eval_and_wait_for_rows(tmp_path, 2)
    try:
        os.kill(child.pid, signal.SIGKILL)  # the parent only, mid-episode of its worker
        child.wait()
        exited_after_s = _wait_gone(worker)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(child.pid, signal.SIGKILL)  # whatever is left of the group
    assert exited_after_s < 3.0, f"worker {worker} ran on {exited_after_s:.1f} s"
    with ResultsStore(out, readonly=True) as store:  # the rows stored are all there
        assert len(store) >= 2


# -- eval-shift: checked before the results folder is made --------------------------------


@pytest.mark.parametrize(
    "extra, needles",
    [
        (("--families", "nosuch"), ("--families nosuch: no such scenario family",)),
        (("--intensity", "7"), ("--intensity 7.0", "[0, 1]")),
        (("--references", "constant,nosuch"), ("unknown controller 'nosuch'",)),
    ],
)
def test_eval_shift_refuses_a_bad_request_before_making_anything(tmp_path, extra, needles):
    out = tmp_path / "results"
    result = arcrl(*eval_args(FAMILY, out, tmp_path / "no-runs"), *extra)
    error_line(result, *needles)
    assert not out.exists()


def test_eval_shift_refuses_a_family_file_with_a_typo_before_any_worker_starts(tmp_path):
    family = family_file(tmp_path / "family", NETWORK)
    family.write_text(
        family.read_text(encoding="utf-8").replace("time_limit_s", "time_limt_s"),
        encoding="utf-8",
    )
    out = tmp_path / "results"
    result = arcrl(*eval_args(family, out, tmp_path / "no-runs"))
    error_line(result, str(family), "episode.time_limt_s: unknown field")
    assert not out.exists()


def _checkpoint_bytes(kind: str) -> bytes:
    """A checkpoint file's bytes: empty, cut in half, or with a damaged tensor."""
    if kind == "empty":
        return b""
    import io

    buffer = io.BytesIO()
    torch.save({"method": "sac", "agent": {"w": torch.randn(1000, 100)}}, buffer)
    data = bytearray(buffer.getvalue())
    if kind == "truncated":
        return bytes(data[: len(data) // 2])
    middle = len(data) // 2
    data[middle : middle + 64] = bytes(64)
    return bytes(data)


@pytest.mark.parametrize(
    "kind, why",
    [
        ("empty", "the file is empty"),
        ("truncated", "truncated"),
        pytest.param("damaged", "checksum", marks=pytest.mark.slow),
    ],
)
def test_eval_shift_refuses_an_unreadable_checkpoint_before_any_episode(tmp_path, kind, why):
    runs, out = tmp_path / "runs", tmp_path / "results"
    checkpoint = runs / "sac" / "all" / "seed0" / "checkpoint.pt"
    checkpoint.parent.mkdir(parents=True)
    checkpoint.write_bytes(_checkpoint_bytes(kind))
    result = arcrl(*eval_args(FAMILY, out, runs))
    error_line(result, f"{checkpoint}: not a readable checkpoint", why)
    assert not out.exists()


# -- the results store -----------------------------------------------------------------------


def _without_dac_override():
    """preexec_fn: drop CAP_DAC_OVERRIDE (root ignores file modes otherwise)."""
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(24, 1, 0, 0, 0) != 0:  # PR_CAPBSET_DROP, CAP_DAC_OVERRIDE
        raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP)")


def test_a_read_only_results_folder_is_refused_in_one_line_and_loses_nothing(stored, tmp_path):
    family, _, runs = stored
    out = copy_store(stored, tmp_path)
    before = snapshot(out)
    new = tmp_path / "locked" / "results"
    new.parent.mkdir()
    options = {"preexec_fn": _without_dac_override} if os.geteuid() == 0 else {}
    try:
        out.chmod(0o555)
        new.parent.chmod(0o555)
        existing = arcrl(*eval_args(family, out, runs, "--references", "constant,expert"),
                         **options)  # fmt: skip
        missing = arcrl(*eval_args(family, new, runs), **options)
    finally:
        out.chmod(0o755)
        new.parent.chmod(0o755)
    error_line(existing, f"cannot write results to {out}: permission denied")
    error_line(missing, f"cannot write results to {new}: permission denied")
    assert snapshot(out) == before and not new.exists()


def test_a_corrupt_row_is_refused_in_one_line_and_the_store_is_kept(stored, tmp_path):
    family, _, runs = stored
    out = copy_store(stored, tmp_path)
    with (out / EPISODES_FILE).open("ab") as handle:
        handle.write(b'{"method": "expert", "oops"\n')
    before = snapshot(out)
    result = arcrl(*eval_args(family, out, runs, "--references", "constant,expert"))
    error_line(result, f"{out / EPISODES_FILE}:2: not a valid row")
    report = arcrl("report", str(out))
    error_line(report, f"{out / EPISODES_FILE}:2: not a valid row")
    assert snapshot(out) == before


def test_a_second_writer_is_refused_at_once_and_the_first_keeps_its_rows(stored, tmp_path):
    family, _, runs = stored
    out = copy_store(stored, tmp_path)
    before = snapshot(out)
    with ResultsStore(out) as first:  # a real writer holding the lock
        started = time.monotonic()
        result = arcrl(*eval_args(family, out, runs, "--references", "constant,expert"))
        took_s = time.monotonic() - started
        assert len(first) == 1
    error_line(result, f"{out / EPISODES_FILE} already has a writer")
    assert took_s < 60 and snapshot(out) == before


# -- eval-shift resumes on the same instances (item 5) ---------------------------------------


def test_a_resumed_eval_shift_pairs_the_new_rows_with_the_stored_instances(stored, tmp_path):
    family, _, runs = stored
    out = copy_store(stored, tmp_path)
    before = (out / EPISODES_FILE).read_bytes()
    result = arcrl(*eval_args(family, out, runs, "--references", "constant,random"))
    assert result.returncode == 0, result.stderr[-3000:]
    assert (out / EPISODES_FILE).read_bytes().startswith(before)
    with ResultsStore(out, readonly=True) as store:
        rows = store.rows()
    assert [r["method"] for r in rows] == ["constant", "random"]  # constant was not redone
    assert rows[0]["network"] == rows[1]["network"] == NETWORK
    assert rows[0]["route_id"] == rows[1]["route_id"]


def test_eval_shift_refuses_a_store_made_with_another_network_set(stored, tmp_path):
    _, _, runs = stored
    out = copy_store(stored, tmp_path)
    before = snapshot(out)
    family = family_file(tmp_path / "family", OTHER_NETWORK)  # the same family, other networks
    result = arcrl(*eval_args(family, out, runs, "--references", "constant,expert"))
    error_line(result, str(out / EPISODES_FILE), "the network set changed",
               f"stored on {NETWORK} and is drawn now on {OTHER_NETWORK}", "new --out")  # fmt: skip
    assert snapshot(out) == before


# -- train: checked before the run folder is made or changed ---------------------------------

TINY = """\
profile: {name}
description: a profile of the hostile tests
env_steps: 100
workers: 1
steps_per_collect: 100
random_steps: 100
updates_per_step: 0.25
batch_size: 32
replay_capacity: 2000
hidden: [16, 16]
checkpoint_every: 100
families: {families}
towns: {towns}
bc_demo_steps: 100
bc_epochs: 1
"""


def tiny_profile(folder: Path, name: str = "tiny", families: str = "{nominal-urban: 1.0}",
                 towns: str = f"[{NETWORK}]") -> Path:  # fmt: skip
    path = folder / f"{name}.yaml"
    path.write_text(TINY.format(name=name, families=families, towns=towns), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    "families, towns, args, needles",
    [
        ("{nominal-urban: 1.0}", "[nosuch]", (), ("towns[0]: no network named 'nosuch'",)),
        ("{nosuch: 1.0}", f"[{NETWORK}]", (), ("families.nosuch: no such scenario family",)),
        pytest.param("{dense-highway: 1.0}", f"[{NETWORK}]", (),
                     ("towns[0]", "intersections network"), marks=pytest.mark.slow),
        ("{nominal-urban: 1.0}", f"[{NETWORK}]", ("--town", "nosuch"),
         ("--town nosuch: no network named 'nosuch'",)),
    ],
)  # fmt: skip
def test_train_refuses_an_unknown_town_or_family_before_making_a_run_folder(
    tmp_path, families, towns, args, needles
):
    profile = tiny_profile(tmp_path, families=families, towns=towns)
    runs = tmp_path / "runs"
    result = arcrl("train", "--method", "sac", "--profile", str(profile), "--runs-dir",
                   str(runs), "--no-progress", *args)  # fmt: skip
    error_line(result, *needles)
    if not args:
        assert str(profile) in result.stderr
    assert not runs.exists()


@pytest.mark.parametrize("kind", ["empty", "truncated"])
def test_train_refuses_an_unreadable_checkpoint_and_suggests_fresh(tmp_path, kind):
    runs = tmp_path / "runs"
    checkpoint = runs / "csac" / "all" / "seed0" / "checkpoint.pt"
    checkpoint.parent.mkdir(parents=True)
    checkpoint.write_bytes(_checkpoint_bytes(kind))
    before = snapshot(runs)
    result = arcrl("train", "--method", "csac", "--profile", "smoke", "--runs-dir", str(runs),
                   "--no-progress")  # fmt: skip
    error_line(result, f"{checkpoint}: not a readable checkpoint", "--fresh")
    assert snapshot(runs) == before  # no config.json, the checkpoint as it was


@pytest.mark.slow  # two short training runs
def test_train_says_where_it_resumes_and_refuses_a_cut_checkpoint(tmp_path):
    profile = tiny_profile(tmp_path)
    runs = tmp_path / "runs"
    args = ("train", "--method", "sac", "--profile", str(profile), "--runs-dir", str(runs),
            "--no-progress")  # fmt: skip
    first = arcrl(*args)
    assert first.returncode == 0, first.stderr[-3000:]
    assert "resuming" not in first.stderr
    run_dir = runs / "sac" / "all" / "seed0"
    second = arcrl(*args)
    assert second.returncode == 0, second.stderr[-3000:]
    assert f"resuming from step 100 ({run_dir})" in second.stderr
    checkpoint = run_dir / "checkpoint.pt"
    checkpoint.write_bytes(checkpoint.read_bytes()[:-100])
    before = snapshot(runs)
    third = arcrl(*args)
    error_line(third, f"{checkpoint}: not a readable checkpoint", "--fresh")
    assert snapshot(runs) == before


def test_eval_shift_evaluates_on_the_named_networks_only(tmp_path):
    copy_net(library_net("intersections", "t3_priority"), tmp_path / "nets", "my_t.net.xml")
    out = tmp_path / "results"
    args = ("eval-shift", "--shift", "nominal", "--profile", "smoke", "--families",
            "nominal-urban", "--episodes", "2", "--workers", "1", "--references", "constant",
            "--no-progress", "--runs", str(tmp_path / "no-runs"), "--networks-dir",
            str(tmp_path / "nets"))  # fmt: skip
    result = arcrl(*args, "--networks", "my_t", "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    with ResultsStore(out, readonly=True) as store:
        rows = store.rows()
    assert len(rows) == 2 and {r["network"] for r in rows} == {"my_t"}
    error_line(arcrl(*args, "--networks", "onramp_merge", "--out", str(tmp_path / "r2")),
               "family nominal-urban draws", "--families")  # fmt: skip
    error_line(arcrl(*args, "--networks", "nosuch", "--out", str(tmp_path / "r3")),
               "--networks: no network named 'nosuch'")  # fmt: skip
    assert not (tmp_path / "r2").exists() and not (tmp_path / "r3").exists()
