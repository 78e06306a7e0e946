"""The runtime controller (issue 25): snapshots, shadow tests, stability actions, budgets.

Real parts throughout: a seeded ARCRL agent (torch), real SUMO episodes for the
observations, the emergency action and the live friction shift. The injected faults are a
scripted stability signal, a slow optimiser and a slow inference (faults this machine does
not cause on demand).
"""

from __future__ import annotations

import json
import math
import time
from typing import ClassVar, NamedTuple

import numpy as np
import pytest
import torch
from helpers import run_cli

from arcrl_sumo.agents.adaptation import (
    AdaptationConfig,
    AdaptationData,
    Adapter,
    context_prototypes,
    load_snapshot,
    take_snapshot,
)
from arcrl_sumo.agents.arcrl import ARCRL
from arcrl_sumo.agents.common import ARCRLConfig
from arcrl_sumo.agents.replay import CONTEXT_CATEGORIES
from arcrl_sumo.agents.sac import SAC
from arcrl_sumo.contract.observation import OBSERVATION_SIZE
from arcrl_sumo.control.interface import ActionInterface
from arcrl_sumo.control.runtime import (
    ARCRLController,
    RuntimeConfig,
    SnapshotStore,
    StabilityMonitor,
)

INTERFACE = ActionInterface(kind="residual", time_constant_s=0.5, policy_hz=10)


def make_agent(seed: int = 3) -> ARCRL:
    low, high = INTERFACE.policy_bounds()
    config = ARCRLConfig(hidden_sizes=(64, 64), context_hidden=16, seed=seed)
    return ARCRL(OBSERVATION_SIZE, low, high, config)


def controller(**config) -> ARCRLController:
    adapt = config.pop("adapt", True)
    shield = config.pop("shield", False)
    return ARCRLController(
        agent=make_agent(), interface=INTERFACE, adapt=adapt, shield=shield,
        config=RuntimeConfig(**config),
    )  # fmt: skip


class Recorded(NamedTuple):
    observations: np.ndarray
    episode: object


@pytest.fixture(scope="module")
def observations() -> Recorded:
    """600 observations of a real town episode driven by the base driver, and its info."""
    from arcrl_sumo.control.base import make
    from arcrl_sumo.env import DriveEnv
    from arcrl_sumo.experiment.episode import run_episode

    env = DriveEnv(family="nominal-urban", split="eval")
    seen = []
    try:
        run_episode(env, make("base"), 0, lambda step: seen.append(step.observation), 600)
        episode = env.episode
    finally:
        env.close()
    return Recorded(np.asarray(seen, dtype=np.float32), episode)


def drive(ctrl: ARCRLController, recorded: Recorded, cycles: int, on_cycle=None) -> list[float]:
    """Replay ``cycles`` recorded observations through ``ctrl`` (context None: no shield)."""
    ctrl.reset(recorded.episode)
    observations = recorded.observations
    took = []
    for k in range(cycles):
        start = time.perf_counter()
        ctrl.act(observations[k % len(observations)], None)
        took.append(time.perf_counter() - start)
        if on_cycle is not None:
            on_cycle(k)
    return took


# -- the stability monitor and the snapshots -------------------------------------------------


def test_the_stability_monitor_freezes_rolls_back_and_disables_on_a_scripted_signal():
    monitor = StabilityMonitor(1.0, freeze_s=5.0, rollback_window_s=30.0, max_rollbacks=3)
    assert monitor.update(0.0, 0.5) == ""
    assert monitor.update(10.0, 2.0) == "freeze"
    assert monitor.frozen(14.9) and not monitor.frozen(15.0)
    assert monitor.update(12.0, 9.0) == ""  # frozen: not an exceedance
    assert monitor.update(50.0, 2.0) == "freeze"  # 40 s after the last one: no rollback
    assert monitor.update(60.0, 2.0) == "rollback"  # 10 s after it
    assert monitor.update(70.0, 2.0) == "freeze"  # the count starts anew after a rollback
    assert monitor.update(75.0, 2.0) == "rollback"
    assert monitor.update(80.0, 2.0) == "freeze"
    assert monitor.update(85.0, 2.0) == "disable"
    assert monitor.disabled and monitor.rollbacks == 3
    assert monitor.update(200.0, 50.0) == ""


def test_a_rollback_restores_the_previous_snapshot_bit_for_bit():
    actor = make_agent().actor
    store = SnapshotStore(take_snapshot(actor, 0))
    original = take_snapshot(actor, 0)
    versions = [store.active]
    for version in (1, 2):
        with torch.no_grad():
            for _, param in actor.adapter_parameters():
                param.add_(0.01 * version * torch.randn_like(param))
        store.commit(take_snapshot(actor, version))
        versions.append(store.active)
    assert not versions[2].equal(versions[1])
    assert store.rollback() is versions[1]
    load_snapshot(actor, store.active)
    assert take_snapshot(actor, 1).equal(versions[1])
    assert store.rollback() is versions[0] and store.rollback() is versions[0]
    load_snapshot(actor, store.active)
    assert take_snapshot(actor, 0).equal(original)


class Scripted(ARCRLController):
    """The runtime controller under a scripted stability signal: {trip time: S_t}."""

    script: ClassVar[dict[float, float]] = {}

    def _stability_signal(self) -> float:
        return self.script.get(round(self.time_s, 2), 0.0)


def test_the_controller_freezes_rolls_back_and_disables_under_a_scripted_signal(observations):
    config = RuntimeConfig(stability_threshold=1.0, detector_threshold=1e9)
    ctrl = Scripted(agent=make_agent(), interface=INTERFACE, config=config)
    ctrl.script = {1.0: 2.0, 7.0: 2.0, 13.0: 2.0, 19.0: 2.0, 25.0: 2.0, 31.0: 2.0}
    committed, events, acting = [], {}, {}

    def look(k):
        if k == 0:  # two accepted snapshots, as two commits would leave them
            for version in (1, 2):
                with torch.no_grad():
                    tensors = {n: v + 0.01 * version for n, v in ctrl.store.active.tensors.items()}
                ctrl.store.commit(type(ctrl.store.initial)(version, tensors))
                committed.append(ctrl.store.active)
        t = round(k * 0.05, 2)
        event = ctrl.diagnostics().get("adapt_event")
        if event:
            events[t] = event
        acting[t] = take_snapshot(ctrl.policy.actor, ctrl.store.active.version)

    drive(ctrl, observations, 700, look)
    ctrl.close()
    # one exceedance freezes; a second within 30 s rolls back; the third rollback disables
    assert events == {1.0: "freeze", 7.0: "rollback", 13.0: "freeze", 19.0: "rollback",
                      25.0: "freeze", 31.0: "disable"}  # fmt: skip
    # the policy acts on the restored weights, bit for bit, from the next decision on
    initial = ctrl.store.initial
    assert acting[6.95].equal(committed[1]) and acting[7.05].equal(committed[0])
    assert acting[19.05].equal(initial) and acting[31.05].equal(initial)
    summary = ctrl.summary()
    assert summary["adapt_rollbacks"] == 3 and summary["adapt_freezes"] == 3
    assert summary["adapt_disabled"] == 1 and ctrl.monitor.disabled
    # disabled: a firing no longer starts a candidate, the gates still act on the context
    ctrl.trigger()
    assert ctrl._job is None


# -- the learning side -----------------------------------------------------------------------


def test_the_context_prototypes_are_the_categories_map_points():
    estimator = make_agent().context
    head = estimator.category_head
    with torch.no_grad():  # a head that reads category c from context dimension c
        head.weight.zero_()
        head.bias.zero_()
        for c in range(len(CONTEXT_CATEGORIES)):
            head.weight[c, c] = 3.0
    prototypes = context_prototypes(estimator, steps=400)
    assert prototypes.shape == (len(CONTEXT_CATEGORIES), head.in_features)
    with torch.no_grad():
        read = head(prototypes)
    assert read.argmax(dim=-1).tolist() == list(range(len(CONTEXT_CATEGORIES)))
    # the stationary point of CE + |z|^2 / 2: z = W^T (onehot - softmax(W z + b))
    onehot = torch.eye(len(CONTEXT_CATEGORIES))
    expected = (onehot - torch.softmax(read, dim=-1)) @ head.weight.detach()
    torch.testing.assert_close(prototypes, expected, atol=2e-3, rtol=0)


def _data(agent: ARCRL, n: int, seed: int) -> AdaptationData:
    g = torch.Generator().manual_seed(seed)
    return AdaptationData(
        torch.randn(n, agent.obs_dim, generator=g),
        0.5 * torch.randn(n, agent.config.context_dim, generator=g),
        0.3 * torch.rand(n, generator=g),
    )


def test_a_candidate_changes_only_the_adapters_within_the_trust_region():
    agent = make_agent()
    adapter = Adapter(agent, AdaptationConfig(learning_rate=0.05))
    accepted = take_snapshot(adapter.actor, 0)
    before = {n: p.detach().clone() for n, p in adapter.actor.named_parameters()}
    batches = [_data(agent, 64, k) for k in range(6)]
    candidate = adapter.candidate(accepted, batches, u=0.2, shift=0.5)
    assert candidate.steps == 4  # at most max_steps, whatever the batches
    assert candidate.snapshot is not None and candidate.snapshot.version == 1
    assert not candidate.snapshot.equal(accepted)
    for name, param in adapter.actor.named_parameters():
        if ".lora_" not in name:
            assert torch.equal(param, before[name]), name
    bound = agent.config.trust_region * math.exp(-agent.config.beta_u * 0.2)
    assert candidate.kl <= bound + 1e-9
    # Eq. 7: eta_0 exp(-beta_u u) / (1 + beta_d D)
    assert candidate.learning_rate == pytest.approx(0.05 * math.exp(-0.2) / 1.5)
    # the agent itself is untouched (the adapter works on copies)
    assert take_snapshot(agent.actor, 0).equal(accepted)


def test_a_candidate_over_its_budget_is_no_candidate():
    agent = make_agent()
    adapter = Adapter(agent)
    ticks = iter(range(1000))
    clock = lambda: 0.03 * next(ticks)  # noqa: E731 - every reading 30 ms later
    candidate = adapter.candidate(take_snapshot(adapter.actor, 0),
                                  [_data(agent, 32, k) for k in range(4)], 0.1, 0.0,
                                  budget_s=0.05, clock=clock)  # fmt: skip
    assert candidate.snapshot is None and candidate.overrun and candidate.steps == 2


def test_a_candidate_that_raises_an_upper_confidence_cost_is_never_committed(observations):
    ctrl = controller(adapt_for_s=60.0)
    # the candidates' loss now rewards every cost channel: gradient steps raise the risk
    ctrl.adapter.lambdas = torch.full_like(ctrl.adapter.lambdas, -50.0)
    ctrl.adapter.alpha = 0.0

    def open_at_start(k):
        if k == 0:
            ctrl.trigger()

    drive(ctrl, observations, 400, open_at_start)
    ctrl.close()
    decisions = ctrl.decisions
    assert len(decisions) >= 10
    assert all(d.verdict == "rejected" for d in decisions)
    assert all(d.reason.startswith("higher ") and "risk" in d.reason for d in decisions)
    assert all(max(d.shadow.cost_gain.values()) > 0 for d in decisions)
    assert ctrl.store.active.version == 0
    assert take_snapshot(ctrl.policy.actor, 0).equal(ctrl.store.initial)


def test_adaptation_is_deterministic_by_seed_in_record_mode(observations):
    runs = []
    for _ in range(2):
        ctrl = controller(adapt_for_s=60.0)

        def open_at_start(k, ctrl=ctrl):
            if k == 0:
                ctrl.trigger()

        drive(ctrl, observations, 200, open_at_start)
        ctrl.close()
        runs.append(([(d.verdict, d.reason, d.kl) for d in ctrl.decisions],
                     take_snapshot(ctrl.policy.actor, 0)))  # fmt: skip
    assert runs[0][0] and runs[0][0] == runs[1][0]
    assert runs[0][1].equal(runs[1][1])


# -- budgets ---------------------------------------------------------------------------------


def _slow_loss(ctrl: ARCRLController, seconds: float) -> None:
    loss = ctrl.adapter.actor_loss

    def slow(data):
        time.sleep(seconds)
        return loss(data)

    ctrl.adapter.actor_loss = slow


@pytest.mark.parametrize(
    ("sleep_s", "verdict"), [(0.3, "overrun"), (0.7, "late")], ids=["overrun", "late"]
)
def test_a_slow_optimiser_is_discarded_and_never_delays_a_cycle(observations, sleep_s, verdict):
    ctrl = controller(budget_mode="wall", adapt_for_s=600.0)
    _slow_loss(ctrl, sleep_s)

    def open_and_pace(k):
        if k == 0:
            ctrl.trigger()
        time.sleep(0.004)  # a simulation step's worth of time between cycles

    took = drive(ctrl, observations, 400, open_and_pace)
    ctrl.close()
    verdicts = [d.verdict for d in ctrl.decisions]
    assert verdicts and set(verdicts) == {verdict}
    assert ctrl.store.active.version == 0
    # the optimiser took >= 300 ms per step; no cycle waited for it (a loaded machine may
    # stall a cycle for tens of milliseconds, never for a whole step)
    assert max(took) < 0.2, max(took)
    assert ctrl.summary()["adapt_waits"] == 0


@pytest.fixture(scope="module")
def town_env():
    """One environment (libsumo: one SUMO per process) whose episode source a test sets."""
    from arcrl_sumo.env import DriveEnv
    from arcrl_sumo.env.episode import episode_source
    from arcrl_sumo.scenarios.sampler import load_family

    sources = {"now": episode_source(load_family("nominal-urban"))}
    env = DriveEnv(episode_source=lambda split, index: sources["now"](split, index), split="eval")
    env.sources = sources
    yield env
    env.close()


@pytest.mark.parametrize("mode", ["wall", "record"])
def test_a_late_inference_is_replaced_by_the_emergency_action_and_counted(town_env, mode):
    from arcrl_sumo.experiment.episode import run_episode

    ctrl = controller(budget_mode=mode, adapt=False)
    act = ctrl.policy.act
    calls = {"n": 0, "slow": 0}

    def slow_act(observation, context=None):
        calls["n"] += 1
        if calls["n"] % 7 == 0:
            calls["slow"] += 1
            time.sleep(0.012)  # over the 8 ms inference budget
        return act(observation, context)

    ctrl.policy.act = slow_act
    replaced = []

    def on_step(step):
        report = ctrl.shielded.report
        if report is not None and report.reason == "late_policy":
            replaced.append((np.asarray(step.action, float), np.asarray(report.action, float)))
            ctrl.shielded.report = None

    run_episode(town_env, ctrl, 0, on_step, 120)
    summary = ctrl.summary()
    assert calls["slow"] >= 5
    assert summary["inference_overruns"] >= calls["slow"]
    if mode == "wall":
        assert summary["late_policy"] == summary["inference_overruns"]
        assert ctrl.counts["reason:late_policy"] == summary["late_policy"]
        assert len(replaced) == summary["late_policy"]
        # the executed action is the emergency one (as float32)
        assert all(np.allclose(a, b, rtol=0, atol=1e-5) for a, b in replaced)
        assert all(b[1] < 0 for _, b in replaced)  # which brakes
    else:  # record: measured and counted, never acted on
        assert summary["late_policy"] == 0 and not replaced


# -- live ------------------------------------------------------------------------------------


def test_live_friction_shift_episode_fires_the_detector_and_logs_every_decision(town_env):
    """An unannounced friction shift at step 400; the detector's threshold sits inside
    this (untrained, seeded) estimator's divergence range so that it fires."""
    from arcrl_sumo.env.episode import episode_source
    from arcrl_sumo.experiment.episode import run_episode
    from arcrl_sumo.experiment.probe import probe_family

    env = town_env
    env.sources["now"] = episode_source(probe_family("weather", "mid"))
    ctrl = controller(detector_threshold=8.0, shield=True)
    logged = []

    def on_step(step):
        diagnostics = ctrl.diagnostics()
        if "adapt_event" in diagnostics:
            logged.append((diagnostics["adapt_event"], diagnostics.get("adapt_reason")))

    try:
        result = run_episode(env, ctrl, 0, on_step, 640)
    finally:
        ctrl.close()
    assert result.steps == 640
    assert env.episode.spec.shift is not None and env.episode.spec.shift.at_step == 400
    summary = ctrl.summary()
    assert summary["adapt_triggers"] >= 1 and summary["detector_firings"] >= 1
    assert ctrl.decisions, "no candidate was evaluated"
    assert {d.verdict for d in ctrl.decisions} <= {"committed", "rejected"}
    assert all(d.reason and d.steps >= 1 for d in ctrl.decisions)
    assert [e for e, _ in logged if e in ("committed", "rejected")] == [
        d.verdict for d in ctrl.decisions
    ]
    assert all(reason for event, reason in logged if event in ("committed", "rejected"))
    assert sum(ctrl.counts[s] for s in ("accepted", "projected", "replaced")) == 640


# -- the commands ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    """A training checkpoint of a seeded, untrained ARCRL agent (the fields load_policy reads)."""
    path = tmp_path_factory.mktemp("arcrl") / "checkpoint.pt"
    torch.save(
        {"method": "arcrl", "agent": make_agent().state_dict(), "action": INTERFACE.as_dict()},
        path,
    )
    return path


def test_simulate_runs_the_runtime_controller_with_its_step_log(checkpoint, tmp_path):
    log = tmp_path / "steps.jsonl"
    done = run_cli(
        "simulate", "--controller", "arcrl", "--checkpoint", str(checkpoint), "--episodes", "1",
        "--max-steps", "80", "--shield", "on", "--adapt", "on", "--json", "--step-log", str(log),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    row = json.loads(done.stdout.strip().splitlines()[-1])
    assert row["controller"] == "arcrl" and row["steps"] == 80
    assert sum(row["shield"][k] for k in ("accepted", "projected", "replaced")) == 80
    assert {"adapt_candidates", "adapt_rollbacks", "late_policy", "gate_0_mean"} <= set(
        row["policy"]
    )
    steps = [json.loads(line) for line in log.read_text().splitlines()]
    assert len(steps) == 80
    assert {"adapt_version", "adapt_stability", "context_u", "gate_3", "shield_status"} <= set(
        steps[-1]
    )


def test_the_runtime_controller_refuses_what_it_cannot_run(checkpoint, tmp_path):
    missing = run_cli("simulate", "--controller", "arcrl", "--episodes", "1")
    assert missing.returncode != 0 and "--checkpoint" in missing.stderr
    low, high = INTERFACE.policy_bounds()
    other = tmp_path / "sac.pt"
    sac = SAC(OBSERVATION_SIZE, low, high)
    torch.save({"method": "sac", "agent": sac.state_dict(), "action": INTERFACE.as_dict()}, other)
    with pytest.raises(ValueError, match=r"sac\.pt: a sac checkpoint"):
        ARCRLController(other)
    with pytest.raises(ValueError, match="--adapt: on or off"):
        ARCRLController(checkpoint, adapt="maybe")
    with pytest.raises(ValueError, match="budget_mode"):
        RuntimeConfig(budget_mode="soon")


def test_eval_shift_runs_arcrl_checkpoints_through_the_runtime_controller(checkpoint, tmp_path):
    from arcrl_sumo.experiment.evaluate import EvalRequest, EvalWorker, plan

    run = tmp_path / "runs" / "arcrl" / "all" / "seed0"
    run.mkdir(parents=True)
    (run / "checkpoint.pt").write_bytes(checkpoint.read_bytes())
    for adapt, label in ((True, "arcrl"), (False, "arcrl-frozen")):
        request = EvalRequest(shift="nominal", runs_dir=tmp_path / "runs", references=(),
                              families=("nominal-urban",), adapt=adapt)  # fmt: skip
        tasks = plan(request, episodes=2)
        assert [t.method for t in tasks] == [label, label]
        worker = EvalWorker()  # SUMO starts with a first episode; none runs here
        ctrl = worker._controller(tasks[0])
        assert isinstance(ctrl, ARCRLController) and ctrl.config.adapt is adapt
        assert (ctrl.adapter is not None) is adapt


def test_recovery_time_counts_from_the_trough_to_95_percent_of_the_asymptote():
    from arcrl_sumo.analysis.recovery import bins, recovery_time

    # per second: 1.0 carried in, a dip to 0.2 at 3 s, back to 1.0 from 8 s (0.96 at 7 s)
    per_second = [1.0, 0.8, 0.5, 0.2, 0.4, 0.6, 0.9, 0.96, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    rewards = [v / 20.0 for v in per_second for _ in range(20)]
    np.testing.assert_allclose(bins(rewards), per_second)
    assert recovery_time(rewards, horizon_s=15, tail_s=5) == 7.0  # 0.96 >= 0.95 * 1.0
    assert recovery_time(rewards, horizon_s=15, tail_s=5, share=0.99) == 8.0
    assert math.isnan(recovery_time(rewards[:-25], horizon_s=15))  # cut short
    assert math.isnan(recovery_time([0.0] * 300, horizon_s=15))  # no positive asymptote


@pytest.mark.slow
def test_recovery_runs_paired_episodes_with_adaptation_on_and_off(checkpoint, tmp_path):
    out = tmp_path / "recovery.json"
    done = run_cli("recovery", "--checkpoint", str(checkpoint), "--episodes", "1",
                   "--workers", "1", "--json", "--no-progress", "--out", str(out))  # fmt: skip
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["settings"]["on"]["episodes"] == 1 and result["settings"]["off"]["episodes"] == 1
    assert result["paired"]["pairs"] == 1
    traces = json.loads(out.read_text())["traces"]
    assert [t["adapt"] for t in traces] == [True, False]
    assert all(len(t["rewards"]) == 400 or t["outcome"] != "step_limit" for t in traces)
    assert traces[1]["decisions"] == []  # off: no candidate


# -- deployment ------------------------------------------------------------------------------


def test_quantisation_rounds_onto_each_grid_and_counts_the_bytes():
    from arcrl_sumo.agents.quantise import quantise_

    torch.manual_seed(0)
    layer = torch.nn.Linear(4, 3)
    original = {k: v.clone() for k, v in layer.state_dict().items()}
    assert quantise_(layer, "fp32") == (60, 60)
    assert quantise_(layer, "fp16") == (60, 30)
    assert torch.equal(layer.weight, original["weight"].half().float())
    layer.load_state_dict(original)
    # int8: 12 one-byte codes + 3 row scales + 3 float32 biases
    assert quantise_(layer, "int8") == (60, 12 + 12 + 12)
    scale = original["weight"].abs().amax(dim=1, keepdim=True) / 127.0
    codes = layer.weight.detach() / scale
    torch.testing.assert_close(codes, codes.round(), atol=1e-4, rtol=0)  # on the grid
    error = (layer.weight.detach() - original["weight"]).abs().max()
    assert float(error) <= float(scale.max()) / 2 + 1e-7
    assert torch.equal(layer.bias, original["bias"])  # vectors stay float32
    with pytest.raises(ValueError, match="precision"):
        quantise_(layer, "int4")


def test_a_quantised_controller_leaves_the_agent_it_was_given_untouched():
    agent = make_agent()
    before = {k: v.clone() for k, v in agent.actor.state_dict().items()}
    ctrl = ARCRLController(agent=agent, interface=INTERFACE,
                           config=RuntimeConfig(adapt=False, precision="int8"))  # fmt: skip
    full, quantised = ctrl.memory_bytes
    assert 0.25 * full < quantised < 0.5 * full
    assert all(torch.equal(v, agent.actor.state_dict()[k]) for k, v in before.items())
    weight = ctrl.policy.actor.mean_head.base.weight
    assert not torch.equal(weight, agent.actor.mean_head.base.weight)
    assert ARCRLController(agent=agent, interface=INTERFACE).memory_bytes == (full, full)
    other = ARCRLController(agent=agent, interface=INTERFACE,
                            config=RuntimeConfig(detector_threshold=0.5))  # fmt: skip
    assert other.policy.config.detector_threshold == 0.5
    assert agent.config.detector_threshold == ARCRLConfig().detector_threshold


def test_a_study_worker_that_could_not_start_fails_its_first_task_with_the_reason():
    from arcrl_sumo.experiment import pool

    def no_sumo():
        raise OSError("no SUMO")

    threads = torch.get_num_threads()
    try:
        pool._init_worker(no_sumo)  # as a spawned worker would run it
    finally:
        torch.set_num_threads(threads)
    with pytest.raises(RuntimeError, match=r"could not start \(OSError: no SUMO\)"):
        pool._run(object())
