"""Training runs end to end on real SUMO: every method, resume after kill -9, the Ray backend."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from helpers import REPO, run_cli

from arcrl_sumo.experiment.metrics_log import read_metrics
from arcrl_sumo.experiment.profiles import load_profile
from arcrl_sumo.scenarios.config import ScenarioConfigError

TINY = """\
profile: {name}
description: test profile
env_steps: {steps}
workers: 1
steps_per_collect: 100
random_steps: 200
updates_per_step: 0.25
batch_size: 32
replay_capacity: 5000
hidden: [32, 32]
checkpoint_every: 300
families: {{nominal-urban: 1.0}}
towns: [x4_signal_fixed_1x1]
bc_demo_steps: 200
bc_epochs: 2
"""


def _train(*args: str) -> dict:
    result = run_cli("train", "--no-progress", *args)
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads(result.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    "method",
    # the latent baseline runs ARCRL's code path with other defaults: make test-slow
    ["sac", "csac", "drsac", "bc", "ppo", "arcrl", pytest.param("latent", marks=pytest.mark.slow)],
)
def test_smoke_profile_trains_every_method(tmp_path, method):
    out = _train("--method", method, "--profile", "smoke", "--runs-dir", str(tmp_path))
    run_dir = Path(out["run_dir"])
    assert out["updates"] > 0 and out["env_steps"] > 0
    checkpoint = torch.load(run_dir / "checkpoint.pt", weights_only=True)
    assert checkpoint["method"] == method and checkpoint["agent"]
    rows = read_metrics(run_dir)
    assert rows
    losses = [float(v) for row in rows for k, v in row.items() if "loss" in k and v not in ("",)]
    assert losses and all(math.isfinite(v) for v in losses)
    if method in ("csac", "arcrl", "latent"):
        assert any(k.startswith("lambda_") for k in rows[-1])
    if method == "arcrl":  # the context learns and the gates are logged, then it drives
        learnt = [r for r in rows if r.get("context_loss") not in (None, "")]
        assert learnt and all(float(r["uncertainty"]) > 0 for r in learnt)
        assert all(f"usage/{k}" in rows[-1] for k in range(4))
        # randomised contexts under the smoke profile's context curriculum (from 0.5)
        levels = [float(r["context_level"]) for r in rows]
        assert levels[0] == 0.5 and set(levels) <= {0.25, 0.5, 0.75, 1.0}
        _arcrl_checkpoint_drives_and_logs_its_context_and_gates(out["checkpoint"], tmp_path)
    if method != "bc":  # where each round's time went, and how busy the cores were
        previous = 0
        for row in rows:
            steps, previous = int(row["env_steps"]) - previous, int(row["env_steps"])
            collect, update = float(row["collect_s"]), float(row["update_s"])
            assert collect > 0 and update >= 0
            assert steps / (collect + update) == pytest.approx(float(row["steps_per_s"]), rel=0.05)
            assert 0 < float(row["cpu_utilisation"]) <= 1.05
    if method == "bc":
        assert float(rows[-1]["driving_hours"]) == pytest.approx(
            int(rows[-1]["demo_steps"]) * 0.05 / 3600
        )


def _tensors(state, prefix=""):
    if isinstance(state, torch.Tensor):
        yield prefix, state
    elif isinstance(state, dict):
        for key in sorted(state, key=str):
            yield from _tensors(state[key], f"{prefix}.{key}")
    elif isinstance(state, (list, tuple)):
        for k, item in enumerate(state):
            yield from _tensors(item, f"{prefix}[{k}]")


WARM_START = "agent: {csac: {init: bc, bc_weight: 0.4, bc_decay_updates: 500, n_step: 3}}\n"
ARCRL_START = (
    "agent: {arcrl: {init: bc, bc_weight: 0.4, bc_decay_updates: 500, n_step: 3,\n"
    "                context_window: 6, context_hidden: 16}}\n"
    "context_curriculum: {start: 0.5, step: 0.25, window: 1, trials: 1, completion: 0.0}\n"
)

CURRICULUM = """\
curriculum:
  window: 1
  stages:
    - {name: short, categories: [intersections],
       train_length_km: {intersections: {low: 0.42, high: 0.435}},
       advance: {completion: 0.0, violations: 1.0}}
    - {name: whole, categories: [intersections]}
"""


@pytest.mark.parametrize("method", ["csac", pytest.param("arcrl", marks=pytest.mark.slow)])
def test_resume_after_kill_matches_an_uninterrupted_run(tmp_path, method):
    # A warm-started run with n-step returns and a curriculum: the demonstrations' sampler,
    # the cloned start, the n-step replay and the curriculum's stage must all resume exactly
    # (for ARCRL also the episode links of its replay, its context estimator and gates).
    profile = tmp_path / "resume.yaml"
    start = WARM_START if method == "csac" else ARCRL_START
    text = TINY.format(name="resume", steps=900) + start + CURRICULUM
    profile.write_text(text, encoding="utf-8")
    common = ("--method", method, "--profile", str(profile))
    _train(*common, "--runs-dir", str(tmp_path / "a"))
    run_a = tmp_path / "a" / method / "all" / "seed0"
    first = read_metrics(run_a)[0]
    # No random warm-up: the cloned policy acts and learns from the first round on.
    assert int(first["env_steps"]) == 100 and int(first["updates"]) == 25
    assert float(first["bc_weight"]) > 0 and (run_a / "demonstrations.npz").exists()
    # The same run, killed with SIGKILL after its first checkpoint, then resumed.
    runs_b = tmp_path / "b"
    checkpoint = runs_b / method / "all" / "seed0" / "checkpoint.pt"
    child = subprocess.Popen(
        [sys.executable, "-m", "arcrl_sumo.cli", "train", "--no-progress", *common,
         "--runs-dir", str(runs_b)],
        cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )  # fmt: skip
    deadline = time.monotonic() + 300
    while not checkpoint.exists() and time.monotonic() < deadline and child.poll() is None:
        time.sleep(0.05)
    os.killpg(child.pid, signal.SIGKILL)
    child.wait()
    assert checkpoint.exists()
    killed_at = torch.load(checkpoint, weights_only=True)["counters"]["env_steps"]
    assert killed_at < 900
    _train(*common, "--runs-dir", str(runs_b))  # resumes automatically
    a = torch.load(run_a / "checkpoint.pt", weights_only=True)
    b = torch.load(checkpoint, weights_only=True)
    assert a["counters"] == b["counters"]
    # The first finished episode passed the first stage's (empty) test.
    assert a["counters"]["curriculum"]["stage"] == 1
    stages = [int(float(r["curriculum_stage"])) for r in read_metrics(run_a)]
    assert stages[0] == 0 and stages[-1] == 1 and stages == sorted(stages)
    # The replay holds the demonstrations and the run's steps, as 1- to 3-step returns.
    assert a["replay"]["size"] == a["counters"]["demo_steps"] + 900
    assert set(a["replay"]["horizon"].tolist()) == {1.0, 2.0, 3.0}
    pairs = list(zip(_tensors(a["agent"]), _tensors(b["agent"]), strict=True))
    assert pairs
    for (name, x), (_, y) in pairs:
        assert torch.equal(x, y), name
    rows_a = read_metrics(tmp_path / "a" / method / "all" / "seed0")
    rows_b = read_metrics(runs_b / method / "all" / "seed0")
    steps = [int(r["env_steps"]) for r in rows_b]
    assert steps == sorted(set(steps)) == [int(r["env_steps"]) for r in rows_a]
    timings = {"steps_per_s", "collect_s", "update_s", "cpu_utilisation"}  # wall-clock
    for ra, rb in zip(rows_a, rows_b, strict=True):
        assert {k: v for k, v in ra.items() if k not in timings} == {
            k: v for k, v in rb.items() if k not in timings
        }


@pytest.mark.slow  # Ray's start-up is most of its minute; Ray is an optional extra
def test_ray_workers_collect_the_same_steps_as_the_local_pool():
    # The fast case of the Ray backend (the whole training run on Ray is the slow test
    # below): same spec, seed and worker count, the same transitions bit for bit.
    pytest.importorskip("ray")
    import numpy as np

    from arcrl_sumo.experiment.policies import RandomPolicy
    from arcrl_sumo.experiment.rollout import EnvSpec, flatten, make_pool
    from arcrl_sumo.experiment.train import action_bounds

    spec = EnvSpec(families={"nominal-urban": 1.0}, networks=("x4_signal_fixed_1x1",))
    low, high = action_bounds()
    collected = {}
    for backend in ("local", "ray"):
        pool = make_pool(spec, 1, seed=3, backend=backend)
        try:
            collected[backend], _ = flatten(pool.collect(RandomPolicy(low, high, seed=5), 60))
        finally:
            pool.close()
    local, ray = collected["local"], collected["ray"]
    assert len(local) == len(ray) == 60
    for a, b in zip(local, ray, strict=True):
        assert np.array_equal(a.obs, b.obs) and np.array_equal(a.action, b.action)
        assert (a.reward, a.costs, a.terminated) == (b.reward, b.costs, b.terminated)


def test_collected_transitions_carry_the_context_their_episode_runs_in():
    # The replay balances its minibatches over these labels: they must come from the
    # episode actually drawn (the adverse-weather family is a weather context from the
    # start), not default to nominal.
    from arcrl_sumo.agents.replay import CONTEXT_CATEGORIES
    from arcrl_sumo.experiment.policies import RandomPolicy
    from arcrl_sumo.experiment.rollout import EnvSpec, flatten, make_pool
    from arcrl_sumo.experiment.train import action_bounds

    low, high = action_bounds()
    for family, expected in (("adverse-weather", "weather"), ("nominal-urban", "nominal")):
        network = "curved_varying_radius" if family == "adverse-weather" else "x4_signal_fixed_1x1"
        pool = make_pool(EnvSpec(families={family: 1.0}, networks=(network,)), 1, seed=3)
        try:
            transitions, _ = flatten(pool.collect(RandomPolicy(low, high, seed=5), 30))
        finally:
            pool.close()
        assert {CONTEXT_CATEGORIES[t.category] for t in transitions} == {expected}


@pytest.mark.slow
def test_ray_backend_trains_like_the_local_pool(tmp_path):
    pytest.importorskip("ray")
    local = _train("--method", "csac", "--profile", "smoke", "--runs-dir", str(tmp_path / "l"))
    ray = _train(
        "--method", "csac", "--profile", "smoke", "--backend", "ray",
        "--runs-dir", str(tmp_path / "r"),
    )  # fmt: skip
    assert ray["env_steps"] == local["env_steps"] and ray["updates"] == local["updates"] > 0
    a = torch.load(Path(local["checkpoint"]), weights_only=True)
    b = torch.load(Path(ray["checkpoint"]), weights_only=True)
    # Same seed, same worker count: the Ray workers collect the same episodes.
    for (name, x), (_, y) in zip(_tensors(a["agent"]), _tensors(b["agent"]), strict=True):
        assert torch.equal(x, y), name


def test_bad_profile_is_a_clear_error(tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text(TINY.format(name="broken", steps=0), encoding="utf-8")
    with pytest.raises(ScenarioConfigError, match="env_steps"):
        load_profile(bad)
    result = run_cli("train", "--profile", "nonexistent", "--runs-dir", str(tmp_path))
    assert result.returncode == 2 and "no such profile" in result.stderr


def test_the_profile_sets_agent_hyperparameters_checked_by_name_and_recorded(tmp_path):
    from arcrl_sumo.experiment.profiles import agent_config
    from arcrl_sumo.experiment.train import make_agent

    good = tmp_path / "tuned.yaml"
    agent = (
        "agent:\n"
        "  csac: {gamma: 0.995, cost_critic: heads, cost_budgets: {collision: 2.0, jerk: 50.0}}\n"
        "  sac: {initial_alpha: 0.05}\n"
    )
    good.write_text(TINY.format(name="tuned", steps=300) + agent, encoding="utf-8")
    profile = load_profile(good)
    config = agent_config(profile, "csac")
    assert (config.gamma, config.cost_critic, config.cost_budgets) == (
        0.995,
        "heads",
        {"collision": 2.0, "jerk": 50.0},
    )
    assert config.hidden_sizes == (32, 32) and config.learning_starts == 200  # the profile's
    assert agent_config(profile, "sac").initial_alpha == 0.05
    assert agent_config(profile, "drsac").initial_alpha == 1.0  # its own section: none
    assert make_agent("csac", profile, 3, 10).config.cost_critic == "heads"
    for section, field in (
        ("agent: {csac: {gama: 0.9}}", "agent.csac.gama"),  # a typo
        ("agent: {csac: {gamma: 1.5}}", "agent.csac.gamma"),  # out of range
        ("agent: {csac: {cost_critic: shared}}", "agent.csac.cost_critic"),
        ("agent: {csac: {hidden_sizes: [8]}}", "agent.csac.hidden_sizes"),  # the profile's
        ("agent: {dqn: {gamma: 0.9}}", "agent.dqn"),
    ):
        bad = tmp_path / "broken.yaml"
        bad.write_text(TINY.format(name="broken", steps=300) + section + "\n", encoding="utf-8")
        with pytest.raises(ScenarioConfigError, match=r"broken\.yaml") as error:
            load_profile(bad)
        assert error.value.field == field, error.value
    # A run records the resolved agent config beside the profile.
    out = _train("--method", "csac", "--profile", str(good), "--runs-dir", str(tmp_path / "r"))
    recorded = json.loads((Path(out["run_dir"]) / "config.json").read_text(encoding="utf-8"))
    assert recorded["agent"]["gamma"] == 0.995 and recorded["agent"]["cost_critic"] == "heads"
    assert recorded["profile"]["agent"]["sac"] == {"initial_alpha": 0.05}


def test_csac_multipliers_do_not_move_on_the_random_warm_up(tmp_path):
    # Budgets of zero: any cost is a violation. The two warm-up rounds (200 random steps)
    # leave every multiplier at 0; the first round of the learnt policy moves them.
    profile = tmp_path / "strict.yaml"
    agent = (
        "agent: {csac: {lambda_lr: 0.01, cost_budgets: "
        "{collision: 0.0, road_departure: 0.0, red_light: 0.0, jerk: 0.0}}}\n"
    )
    profile.write_text(TINY.format(name="strict", steps=400) + agent, encoding="utf-8")
    out = _train("--method", "csac", "--profile", str(profile), "--runs-dir", str(tmp_path))
    rows = read_metrics(Path(out["run_dir"]))
    lambdas = [sum(float(v) for k, v in row.items() if k.startswith("lambda_")) for row in rows]
    steps = [int(float(row["env_steps"])) for row in rows]
    assert steps == [100, 200, 300, 400]
    assert lambdas[:2] == [0.0, 0.0] and lambdas[2] > 0.0 and lambdas[3] >= lambdas[2]


def test_a_trained_checkpoint_drives_in_simulate_with_and_without_the_shield(tmp_path):
    # The policy as a controller plugin: the same deterministic actor eval-shift runs.
    from arcrl_sumo.control.base import make
    from arcrl_sumo.env import DriveEnv
    from arcrl_sumo.experiment.episode import run_episode

    out = _train("--method", "sac", "--profile", "smoke", "--runs-dir", str(tmp_path))
    checkpoint = out["checkpoint"]
    args = (
        "simulate", "--controller", "policy", "--checkpoint", checkpoint,
        "--network", "x4_signal_fixed_1x1", "--episodes", "1", "--seed", "4", "--json",
    )  # fmt: skip
    rows = {}
    for shield in ("off", "on"):
        result = run_cli(*args, "--shield", shield)
        assert result.returncode == 0, result.stderr[-2000:]
        (line,) = result.stdout.splitlines()
        rows[shield] = json.loads(line)
        assert rows[shield]["controller"] == "policy" and rows[shield]["steps"] > 0
    # every cycle is accepted, projected or replaced; overruns of the time budget (a loaded
    # machine) are counted beside them
    outcomes = {k: v for k, v in rows["on"]["shield"].items() if k != "overrun"}
    assert sum(outcomes.values()) == rows["on"]["steps"]
    # The CLI's episode is the one the loop gives in-process with the same controller.
    env = DriveEnv(family="nominal-urban", network="x4_signal_fixed_1x1", split="eval")
    try:
        result = run_episode(env, make("policy", checkpoint=checkpoint), 4)
    finally:
        env.close()
    assert result.steps == rows["off"]["steps"]
    assert result.metrics.as_dict()["distance_km"] == rows["off"]["distance_km"]


def _arcrl_checkpoint_drives_and_logs_its_context_and_gates(checkpoint: str, tmp_path) -> None:
    """An ARCRL checkpoint in simulate: its row's policy summary, the step log's context
    and gates, and the same numbers for the same seed (called by the smoke test)."""
    log = tmp_path / "steps.jsonl"
    args = (
        "simulate", "--controller", "policy", "--checkpoint", checkpoint,
        "--network", "x4_signal_fixed_1x1", "--episodes", "1", "--seed", "4", "--json",
        "--max-steps", "200",
    )  # fmt: skip
    first = run_cli(*args, "--step-log", str(log))
    assert first.returncode == 0, first.stderr[-2000:]
    row = json.loads(first.stdout.strip().splitlines()[-1])
    summary = row["policy"]
    assert sum(summary[f"gate_{k}_mean"] for k in range(4)) == pytest.approx(1.0, abs=1e-5)
    assert summary["context_u_mean"] > 0 and summary["detector_firings"] >= 0
    steps = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    assert len(steps) == row["steps"]
    keys = {"context_u", "context_var_0", "gate_0", "gate_3", "detector_divergence", "cost_jerk"}
    assert all(keys <= set(s) for s in steps)
    # deterministic by seed: the same episode, the same numbers
    again = run_cli(*args)
    assert json.loads(again.stdout.strip().splitlines()[-1]) == row
    _probe_trace_of(checkpoint)


def _probe_trace_of(checkpoint: str) -> None:
    """One `arcrl probe` episode of the checkpoint: a sensor shift at step 400, cut 12 s later."""
    from arcrl_sumo.experiment import probe

    worker = probe.ProbeWorker()
    try:
        trace = worker.run(probe.ProbeTask(checkpoint, "sensor", "mid", 1))
    finally:
        worker.close()
    assert trace["onset_step"] == probe.MID_STEP
    steps = trace["step"]
    assert steps[0] == 0 and max(steps) < probe.MID_STEP + 12 * 20
    if trace["outcome"] == "step_limit":  # the cut, not an early end: the whole window
        assert max(steps) >= probe.MID_STEP + 11 * 20
    assert len(trace["mean"][0]) == 8 and len(trace["gates"][0]) == 4  # context_dim, experts
    assert all(abs(sum(g) - 1.0) < 1e-5 for g in trace["gates"])
    assert all(u > 0 for u in trace["u"])


def test_the_policy_controller_refuses_a_missing_or_foreign_checkpoint(tmp_path):
    foreign = tmp_path / "notes.pt"
    foreign.write_text("not a checkpoint", encoding="utf-8")
    for args, message in (
        (("--controller", "policy"), "go together"),
        (("--controller", "policy", "--checkpoint", str(tmp_path / "none.pt")), "no such"),
        (("--controller", "policy", "--checkpoint", str(foreign)), "not a training checkpoint"),
        (("--controller", "expert", "--checkpoint", str(foreign)), "go together"),
    ):
        result = run_cli("simulate", *args, "--network", "x4_signal_fixed_1x1", "--episodes", "1")
        assert result.returncode == 2, result.stderr
        assert message in result.stderr and "Traceback" not in result.stderr


def test_a_residual_run_records_its_interface_and_drives_through_the_base(tmp_path):
    import numpy as np

    from arcrl_sumo import contract
    from arcrl_sumo.control.base import make
    from arcrl_sumo.env import DriveEnv
    from arcrl_sumo.experiment.episode import start, step
    from arcrl_sumo.vehicle import VehicleParams

    residual = tmp_path / "residual.yaml"
    interface = "action: {kind: residual, steer_rate_radps: 0.1, accel_mps2: 1.0}\n"
    residual.write_text(TINY.format(name="residual", steps=300) + interface, encoding="utf-8")
    out = _train("--method", "sac", "--profile", str(residual), "--runs-dir", str(tmp_path))
    run_dir = Path(out["run_dir"])
    recorded = json.loads((run_dir / "config.json").read_text(encoding="utf-8"))
    assert recorded["profile"]["action"]["kind"] == "residual"
    saved = torch.load(run_dir / "checkpoint.pt", weights_only=True)
    assert saved["action"]["kind"] == "residual" and saved["action"]["accel_mps2"] == 1.0
    # The agent learnt in the correction's box; the replay holds corrections only.
    assert saved["agent"]["action_low"] == pytest.approx([-0.1, -1.0])
    stored = saved["replay"]["action"].abs().amax(dim=0)
    assert float(stored[0]) <= 0.1 + 1e-6 and float(stored[1]) <= 1.0 + 1e-6
    # The checkpoint's controller executes base + filtered correction.
    policy = make("policy", checkpoint=str(run_dir / "checkpoint.pt"))
    base = make("base")
    low, high = contract.action_bounds(VehicleParams())
    env = DriveEnv(family="nominal-urban", network="x4_signal_fixed_1x1", split="eval")
    try:
        observation, info = start(env, policy, 3)
        base.reset(info["episode"])
        for _ in range(40):
            expected_base = base.act(observation, None)
            record = step(env, policy, observation, info)
            diagnostics = policy.diagnostics()
            assert diagnostics["base_accel"] == pytest.approx(float(expected_base[1]))
            residual = [diagnostics["residual_steer_rate"], diagnostics["residual_accel"]]
            executed = np.clip(expected_base + np.asarray(residual), low, high)
            assert record.action == pytest.approx(executed, abs=1e-5)
            assert abs(diagnostics["residual_accel"]) <= 1.0
            observation, info = record.next_observation, record.info
    finally:
        env.close()
    # Resuming the run under another interface is refused, naming both.
    raw = tmp_path / "raw" / "residual.yaml"
    raw.parent.mkdir()
    raw.write_text(TINY.format(name="residual", steps=600), encoding="utf-8")
    result = run_cli(
        "train", "--no-progress", "--method", "sac", "--profile", str(raw),
        "--runs-dir", str(tmp_path), "--resume",
    )  # fmt: skip
    assert result.returncode == 2 and "action interface" in result.stderr, result.stderr[-800:]


def test_budgets_are_calibrated_from_the_reference_drivers_measured_costs():
    import numpy as np

    from arcrl_sumo import contract
    from arcrl_sumo.experiment.budgets import MIN_BUDGET, calibrate, summarise

    # Known answer: 2 steps of jerk in 4, at 2 m a step, margin 2, episodes of 10 steps.
    costs = np.array([[0, 0, 0, 1], [0.25, 0, 0, 0], [0, 0, 0, 1], [0.25, 0, 0, 0]])
    result = summarise(costs, 0.008, "expert", [], 10, 2.0)
    assert result.per_step["jerk"] == 0.5 and result.per_episode["jerk"] == 5.0
    assert result.per_1000_km["jerk"] == pytest.approx(2 * 1000 / 0.008)
    assert result.budgets == {
        "collision": 2.5, "road_departure": MIN_BUDGET, "red_light": MIN_BUDGET, "jerk": 10.0
    }  # fmt: skip
    with pytest.raises(ValueError, match="margin"):
        summarise(costs, 0.008, "expert", [], 10, 0.0)
    standing = summarise(costs, 0.0, "expert", [], 10, 2.0)  # no distance: no rate per km
    assert set(standing.per_1000_km.values()) == {None}
    # On real episodes (the seeded random driver, which does incur costs): the rates are
    # those of its own episodes stepped here (worker 0 of seed 0 starts at training episode
    # 0 and goes on with 1, 2, ...), and the CLI gives the same numbers.
    from arcrl_sumo.control.base import make
    from arcrl_sumo.env import DriveEnv
    from arcrl_sumo.experiment.episode import start, step
    from arcrl_sumo.experiment.profiles import load_profile
    from arcrl_sumo.experiment.rollout import EnvSpec, mixed_source

    first = calibrate("smoke", "random", steps=1000, workers=1)
    cli = run_cli(
        "budgets", "--profile", "smoke", "--controller", "random", "--steps", "1000",
        "--workers", "1", "--json",
    )  # fmt: skip
    assert cli.returncode == 0, cli.stderr[-2000:]
    assert json.loads(cli.stdout) == first.as_dict()  # the same seed, the same numbers
    bad = run_cli("budgets", "--profile", "smoke", "--controller", "nobody", "--steps", "10")
    assert bad.returncode == 2 and "unknown controller 'nobody'" in bad.stderr
    profile = load_profile("smoke")
    spec = EnvSpec(families=dict(profile.families), networks=tuple(profile.towns))
    env = DriveEnv(episode_source=mixed_source(spec), split="train")
    base = make("random")
    totals = dict.fromkeys(contract.COST_CHANNELS, 0.0)
    try:
        observation, info = start(env, base, 0)
        index = 0
        for _ in range(1000):
            record = step(env, base, observation, info)
            for name in totals:
                totals[name] += record.info["costs"][name]
            observation, info = record.next_observation, record.info
            if record.done:  # the worker goes on with its next episode
                index += 1
                observation, info = start(env, base, index)
    finally:
        env.close()
    assert first.steps == 1000 and first.km > 0.0 and first.expected_episode_steps == 6000
    assert sum(totals.values()) > 0.0
    for name, total in totals.items():
        assert first.per_step[name] == pytest.approx(total / 1000)
        assert first.per_episode[name] == pytest.approx(total / 1000 * 6000)
        assert first.budgets[name] == pytest.approx(
            max(1.5 * total / 1000 * 6000, MIN_BUDGET), abs=1e-4
        )


def test_the_learner_device_is_checked_before_anything_runs(tmp_path):
    if torch.cuda.is_available():
        pytest.skip("this machine has CUDA; the refusal is for machines without")
    result = run_cli("train", "--profile", "smoke", "--device", "cuda", "--runs-dir", str(tmp_path))
    assert result.returncode == 2 and "--device cuda: no CUDA device here" in result.stderr
    assert not any(tmp_path.iterdir())  # nothing written
    result = run_cli(
        "train", "--profile", "smoke", "--device", "abacus", "--runs-dir", str(tmp_path)
    )
    assert result.returncode == 2 and "not a torch device" in result.stderr


def test_the_terminal_penalty_marks_critical_ends_only(tmp_path):
    import numpy as np

    from arcrl_sumo import contract
    from arcrl_sumo.agents.replay import ReplayBuffer
    from arcrl_sumo.experiment.rollout import Collected, Transition
    from arcrl_sumo.experiment.train import _store, critical_ends, make_agent

    def transition(reward, terminated, **costs):
        full = dict.fromkeys(contract.COST_CHANNELS, 0.0) | costs
        obs = np.zeros(contract.OBSERVATION_SIZE, np.float32)
        return Transition(obs, np.zeros(2, np.float32), reward, obs, terminated, False, full)

    steps = [
        transition(0.3, True, collision=1.0),  # contact: critical
        transition(0.3, True, collision=0.5),  # TTC risk at completion: not critical
        transition(0.3, False, road_departure=1.0),  # not the end (cannot happen, but)
        transition(0.3, True, red_light=1.0),  # critical
        transition(10.3, True),  # completed
    ]
    assert critical_ends(steps).tolist() == [1.0, 0.0, 0.0, 1.0, 0.0]
    profile = tmp_path / "penal.yaml"
    profile.write_text(
        TINY.format(name="penal", steps=300) + "agent: {sac: {terminal_penalty: 20.0}}\n",
        encoding="utf-8",
    )
    for penalty, path in ((20.0, profile), (0.0, "smoke")):
        agent = make_agent("sac", load_profile(path), 0, contract.OBSERVATION_SIZE)
        assert agent.config.terminal_penalty == penalty
        replay = ReplayBuffer(10, contract.OBSERVATION_SIZE, 2, contract.COST_CHANNELS, seed=0)
        _store(agent, replay, [Collected(steps, [], 0)])
        stored = replay.state_dict()["reward"][:5].tolist()
        expected = [0.3 - penalty, 0.3, 0.3, 0.3 - penalty, 10.3]
        assert stored == pytest.approx(expected)


def test_recorded_demonstrations_are_not_reused_for_another_action_box(tmp_path):
    raw = tmp_path / "raw" / "demo.yaml"
    residual = tmp_path / "residual" / "demo.yaml"
    for path, extra in ((raw, ""), (residual, "action: {kind: residual}\n")):
        path.parent.mkdir()
        path.write_text(TINY.format(name="demo", steps=300) + extra, encoding="utf-8")
    runs = str(tmp_path / "runs")
    _train("--method", "bc", "--profile", str(raw), "--runs-dir", runs)
    result = run_cli(
        "train", "--no-progress", "--method", "bc", "--profile", str(residual), "--runs-dir", runs
    )
    assert result.returncode == 2 and "demonstrations.npz" in result.stderr
    assert "delete the file" in result.stderr


def test_n_step_returns_sum_discounted_steps_and_stop_at_episode_ends():
    import numpy as np

    from arcrl_sumo.experiment.train import n_step_returns

    reward = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0], np.float32)
    costs = np.stack([reward, 10 * reward], axis=1)
    terminated = np.array([0, 0, 0, 0, 0, 1], bool)
    ends = terminated | np.array([0, 0, 1, 0, 0, 0], bool)  # step 2 is truncated
    total, cost_total, last, horizon = n_step_returns(reward, costs, terminated, ends, 3, 0.5)
    assert total.tolist() == [2.75, 3.5, 3.0, 8.0, 8.0, 6.0]
    assert cost_total[:, 1].tolist() == [27.5, 35.0, 30.0, 80.0, 80.0, 60.0]
    assert last.tolist() == [2, 2, 2, 5, 5, 5] and horizon.tolist() == [3, 2, 1, 3, 2, 1]
    # Against a step-by-step loop on random episodes, and n = 1 is the identity.
    rng = np.random.default_rng(0)
    reward = rng.normal(size=200).astype(np.float32)
    ends = rng.random(200) < 0.1
    terminated = ends & (rng.random(200) < 0.5)
    costs = rng.random((200, 2)).astype(np.float32)
    total, cost_total, last, horizon = n_step_returns(reward, costs, terminated, ends, 5, 0.9)
    for t in range(200):
        expected, k = 0.0, t
        while True:
            expected += 0.9 ** (k - t) * reward[k]
            if ends[k] or k - t == 4 or k == 199:
                break
            k += 1
        assert total[t] == pytest.approx(expected, rel=1e-5, abs=1e-6)
        assert last[t] == k and horizon[t] == k - t + 1
    one = n_step_returns(reward, costs, terminated, ends, 1, 0.9)
    assert np.array_equal(one[0], reward) and np.array_equal(one[1], costs)
    assert np.array_equal(one[2], np.arange(200)) and set(one[3].tolist()) == {1.0}


def test_a_held_policy_stores_decision_transitions_spanning_n_decisions():
    import numpy as np

    from arcrl_sumo import contract
    from arcrl_sumo.agents.common import SACConfig
    from arcrl_sumo.agents.replay import ReplayBuffer
    from arcrl_sumo.agents.sac import SAC
    from arcrl_sumo.experiment.rollout import Collected, Transition
    from arcrl_sumo.experiment.train import _store

    size = contract.OBSERVATION_SIZE
    zero = dict.fromkeys(contract.COST_CHANNELS, 0.0)

    def steps(count, end_at=None, first=0):
        # Plant step t: obs filled with t, reward t; a decision every other step from the
        # episode's first step, the action that decision's index.
        out = []
        for t in range(first, first + count):
            out.append(
                Transition(
                    np.full(size, t, np.float32), np.full(2, t // 2, np.float32), float(t),
                    np.full(size, t + 1, np.float32), t == end_at, False, dict(zero),
                    decision=t % 2 == 0,
                )
            )  # fmt: skip
        return out

    gamma = 0.9
    agent = SAC(size, np.array([-1, -1]), np.array([1, 1]), SACConfig(gamma=gamma, n_step=2))
    replay = ReplayBuffer(100, size, 2, contract.COST_CHANNELS, seed=0)
    # An episode terminating at step 8, then 3 steps of the next one when the call ends:
    # their windows (0 -> 3, 2 -> 3) end between two decisions and are dropped.
    transitions = steps(9, end_at=8) + steps(3)
    _store(agent, replay, [Collected(transitions, [], 0)], observe=False, hold=2)
    stored = replay.state_dict()
    count = len(replay)
    obs = np.asarray(stored["obs"])[:count, 0]
    assert obs.tolist() == [0, 2, 4, 6, 8]
    # Each spans 2 decisions = 4 plant steps, never past the terminal step 8, and
    # bootstraps from the state of the next decision but one.
    horizon = np.asarray(stored["horizon"])[:count]
    assert horizon.tolist() == [4, 4, 4, 3, 1]
    next_obs = np.asarray(stored["next_obs"])[:count, 0]
    assert next_obs.tolist() == [4, 6, 8, 9, 9]
    reward = np.asarray(stored["reward"])[:count]
    expected = [sum(gamma**i * (t + i) for i in range(k)) for t, k in ((0, 4), (2, 4), (4, 4))]
    np.testing.assert_allclose(reward[:3], expected, rtol=1e-6)
    assert np.asarray(stored["done"])[:count].tolist() == [0, 0, 0, 1, 1]
    assert np.asarray(stored["action"])[:count, 0].tolist() == [0, 1, 2, 3, 4]
    # At 20 Hz (hold 1) every step is stored, 2-step.
    replay = ReplayBuffer(100, size, 2, contract.COST_CHANNELS, seed=0)
    _store(agent, replay, [Collected(transitions, [], 0)], observe=False)
    assert len(replay) == len(transitions)
