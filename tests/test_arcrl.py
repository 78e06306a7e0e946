"""The ARCRL agent against known answers: a BC warm start makes every expert the cloned
policy, an update trains every part and keeps Eq. 11's trust region, the same seed gives
the same numbers and a checkpoint resumes bitwise, the tracker re-estimates on schedule and
the detector's boost widens exploration. Real torch on the observation layout, one thread."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from arcrl_sumo.agents.arcrl import ARCRL, ContextTracker, window_input
from arcrl_sumo.agents.common import ARCRLConfig
from arcrl_sumo.agents.networks import TanhGaussianActor
from arcrl_sumo.agents.replay import EpisodeReplay
from arcrl_sumo.contract import COST_CHANNELS, OBSERVATION_LAYOUT, OBSERVATION_SIZE
from arcrl_sumo.control.policy import ContextActorPolicy, rollout_policy
from arcrl_sumo.vehicle import VehicleParams

LOW, HIGH = [-0.5, -8.0], [0.5, 3.0]
SMALL = {"hidden_sizes": (32, 32), "batch_size": 16, "context_window": 6, "context_shift": 2,
         "context_hidden": 16, "cost_critic": "heads"}  # fmt: skip


@pytest.fixture(autouse=True)
def _one_thread():
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def _replay(seed: int = 0, steps: int = 120) -> EpisodeReplay:
    """Two streams of random observations, episodes of 40 steps."""
    rng = np.random.default_rng(seed)
    replay = EpisodeReplay(1000, OBSERVATION_SIZE, 2, COST_CHANNELS, seed=seed)
    for stream in (0, 1):
        obs = rng.normal(size=(steps, OBSERVATION_SIZE)).astype(np.float32)
        obs[:, OBSERVATION_LAYOUT["agents"]] = 0.0
        starts = np.arange(steps) % 40 == 0
        replay.add_batch(
            obs, rng.uniform(LOW, HIGH, (steps, 2)).astype(np.float32),
            rng.normal(size=steps).astype(np.float32), np.roll(obs, -1, axis=0),
            np.zeros(steps, bool), rng.uniform(0, 0.1, (steps, 4)).astype(np.float32),
            stream=stream, starts=starts, closed=False,
        )  # fmt: skip
    return replay


def _updates(agent: ARCRL, replay: EpisodeReplay, count: int) -> list[dict]:
    out = []
    for _ in range(count):
        batch, windows, flags = replay.sample_windows(16, agent.chain_length)
        out.append(agent.update(batch, windows=windows, informative=flags))
    return out


def test_a_bc_warm_start_makes_every_expert_the_cloned_policy():
    torch.manual_seed(0)
    agent = ARCRL(OBSERVATION_SIZE, LOW, HIGH, ARCRLConfig(**SMALL))
    cloned = TanhGaussianActor(OBSERVATION_SIZE, 2, (32, 32))
    normalizer = agent.obs_normalizer.__class__(OBSERVATION_SIZE)
    normalizer.update(np.random.default_rng(0).normal(3.0, 2.0, (50, OBSERVATION_SIZE)))
    agent.load_cloned(cloned, normalizer)
    obs = torch.randn(5, OBSERVATION_SIZE)
    mean, log_std = cloned(obs)
    for u in (0.0, 0.7):
        out = agent.actor(obs, 3.0 * torch.randn(5, agent.config.context_dim), torch.full((5,), u))
        assert torch.allclose(out.means, mean.expand(4, -1, -1), atol=1e-5)
        assert torch.allclose(out.mean, mean, atol=1e-5)
        assert torch.allclose(out.log_std, log_std, atol=1e-5)
    assert torch.equal(agent.obs_normalizer.mean, normalizer.mean)
    with pytest.raises(ValueError, match="load_backbone"):
        agent.actor.load_backbone(
            TanhGaussianActor(OBSERVATION_SIZE, 2, (32, 16)), OBSERVATION_SIZE
        )


def test_an_update_trains_estimator_critics_and_actor_within_the_trust_region():
    agent = ARCRL(OBSERVATION_SIZE, LOW, HIGH, ARCRLConfig(**SMALL, trust_region=0.02))
    replay = _replay()
    before = {
        "context": [p.detach().clone() for p in agent.context.parameters()],
        "critic": [p.detach().clone() for p in agent.critic.parameters()],
        "cost": [p.detach().clone() for p in agent.cost_critic.parameters()],
        "adapters": [p.detach().clone() for _, p in agent.actor.adapter_parameters()],
    }
    stats = _updates(agent, replay, 5)
    after = {
        "context": list(agent.context.parameters()),
        "critic": list(agent.critic.parameters()),
        "cost": list(agent.cost_critic.parameters()),
        "adapters": [p for _, p in agent.actor.adapter_parameters()],
    }
    for name in before:
        assert any(not torch.equal(a, b) for a, b in zip(after[name], before[name], strict=True)), (
            name
        )
    for row in stats:
        assert all(np.isfinite(v) for v in row.values())
        assert row["kl"] <= row["trust_bound"] * (1 + 1e-6) or row["trust_scale"] < 1 / 128
        assert 0 < row["uncertainty"] < np.exp(2.0)
        assert row["actor_lr"] <= agent.config.actor_lr
    assert agent.context.step_stats.count > 0

    # A vanishing trust region halves the step until the policy barely moves.
    tight = ARCRL(OBSERVATION_SIZE, LOW, HIGH, ARCRLConfig(**SMALL, trust_region=1e-7))
    rows = _updates(tight, _replay(), 3)
    assert all(r["trust_scale"] < 1.0 for r in rows[1:])
    with pytest.raises(ValueError, match="windows"):
        agent.update(replay.sample(4))
    with pytest.raises(TypeError, match="ContextTracker"):
        agent.act(np.zeros(OBSERVATION_SIZE))


def test_the_same_seed_gives_the_same_numbers_and_a_checkpoint_resumes_bitwise():
    config = ARCRLConfig(**SMALL, seed=3)
    a, b = (ARCRL(OBSERVATION_SIZE, LOW, HIGH, config) for _ in range(2))
    replay_a, replay_b = _replay(1), _replay(1)
    _updates(a, replay_a, 3)
    _updates(b, replay_b, 3)
    state = b.state_dict()
    replay_state = replay_b.state_dict()
    resumed = ARCRL.from_state_dict(state)
    replay_c = EpisodeReplay(1000, OBSERVATION_SIZE, 2, COST_CHANNELS)
    replay_c.load_state_dict(replay_state)
    last_a = _updates(a, replay_a, 2)[-1]
    last_c = _updates(resumed, replay_c, 2)[-1]
    assert last_a == last_c
    for (name, x), y in zip(
        a.actor.state_dict().items(), resumed.actor.state_dict().values(), strict=True
    ):
        assert torch.equal(x, y), name
    for x, y in zip(
        a.context.state_dict().values(), resumed.context.state_dict().values(), strict=True
    ):
        assert torch.equal(x, y)
    other = ARCRL(OBSERVATION_SIZE, LOW, HIGH, ARCRLConfig(**SMALL, seed=4))
    assert not torch.equal(other.actor.layers[0].weight, a.actor.layers[0].weight)


def test_the_tracker_reestimates_on_schedule_and_a_firing_widens_exploration():
    config = ARCRLConfig(**SMALL, context_update_every=3, detector_threshold=0.0,
                         detector_consecutive=2, boost_updates=2)  # fmt: skip
    agent = ARCRL(OBSERVATION_SIZE, LOW, HIGH, config)
    tracker = ContextTracker(agent.context, config, 2)
    rng = np.random.default_rng(0)
    seen, states = [], []
    for _ in range(7):
        posterior, state = tracker.observe(rng.normal(size=OBSERVATION_SIZE).astype(np.float32))
        tracker.record(np.array([0.1, 0.5], np.float32))
        seen.append(posterior)
        states.append(state)
    # estimates at decisions 0, 3, 6; held in between
    assert seen[1] is seen[0] and seen[2] is seen[0] and seen[3] is not seen[0]
    assert seen[4] is seen[3] and seen[6] is not seen[3]
    # any divergence exceeds a zero threshold: the second estimate after the first fires
    assert [s.fired for s in states] == [False, False, False, False, False, False, True]
    assert tracker.exploration == config.exploration_boost
    tracker.reset()
    assert tracker.posterior is None and tracker.exploration == 0.0

    # the rollout policy: deterministic actions repeat; the boost widens stochastic ones
    policy = rollout_policy(agent, deterministic=True)
    assert isinstance(policy, ContextActorPolicy)
    obs = rng.normal(size=OBSERVATION_SIZE).astype(np.float32)
    policy.reset(None)
    first = policy.act(obs)
    policy.reset(None)
    assert np.array_equal(policy.act(obs), first)
    assert {"context_u", "detector_fired", "gate_0", "gate_3"} <= set(policy.diagnostics())
    assert sum(policy.diagnostics()[f"gate_{k}"] for k in range(4)) == pytest.approx(1.0)


def test_the_model_errors_use_the_ego_wheelbase():
    assert ARCRLConfig().wheelbase_m == VehicleParams().wheelbase_m


def test_the_tracker_sees_the_context_the_learner_sees_for_the_same_history():
    """The tracker's cached, step-by-step embedding gives the posterior the learner computes
    from the replay's window of the same episode (padding included)."""
    config = ARCRLConfig(**SMALL, context_update_every=1)
    agent = ARCRL(OBSERVATION_SIZE, LOW, HIGH, config)
    agent.context.update_statistics(torch.randn(50, agent.context.step_stats.mean.numel()))
    rng = np.random.default_rng(2)
    steps = 9
    obs = rng.normal(size=(steps, OBSERVATION_SIZE)).astype(np.float32)
    actions = rng.uniform(LOW, HIGH, (steps, 2)).astype(np.float32)
    replay = EpisodeReplay(100, OBSERVATION_SIZE, 2, COST_CHANNELS)
    replay.add_batch(obs, actions, np.zeros(steps, np.float32), obs, np.zeros(steps, bool),
                     starts=np.arange(steps) == 0, closed=False)  # fmt: skip
    tracker = ContextTracker(agent.context, config, 2)
    for k in range(steps):
        posterior, _ = tracker.observe(obs[k])
        tracker.record(actions[k])
        if k in (2, steps - 1):  # a padded window, then a full one
            windows = replay.windows_at(np.array([k]), config.context_window)
            expected = agent.encode(
                window_input(windows.obs, windows.prev_action, windows.valid, config.wheelbase_m)
            )
            assert torch.allclose(posterior.mean, expected.mean, atol=1e-5)
            assert torch.allclose(posterior.var, expected.var, atol=1e-5)


def test_transitions_are_labelled_by_the_context_they_were_driven_in():
    from arcrl_sumo.agents.replay import CONTEXT_CATEGORIES
    from arcrl_sumo.experiment.rollout import context_category
    from arcrl_sumo.scenarios.config import ShiftConfig

    def name(shift, step):
        return CONTEXT_CATEGORIES[context_category(shift, step)]

    assert name(None, 5) == name(ShiftConfig(name="nominal"), 5) == "nominal"
    assert name(ShiftConfig(name="sensor"), 0) == "sensor"
    mid = ShiftConfig(name="behaviour", at_step=400)
    assert [name(mid, s) for s in (0, 399, 400, 900)] == ["nominal"] * 2 + ["behaviour"] * 2
    assert name(ShiftConfig(name="combined"), 3) == "weather"


def test_the_latent_baseline_is_one_actor_on_the_context_without_uncertainty_scaling():
    from arcrl_sumo.agents import LatentConfig, LatentContextSAC

    agent = LatentContextSAC(OBSERVATION_SIZE, LOW, HIGH, LatentConfig(**SMALL))
    assert agent.kind == "latent" and agent.actor.num_experts == 1
    rows = _updates(agent, _replay(), 3)
    for row in rows:
        assert row["actor_lr"] == agent.config.actor_lr  # Eq. 7 off
        assert row["trust_scale"] == 1.0 and row["usage/0"] == 1.0
    with pytest.raises(TypeError, match="LatentConfig"):
        LatentContextSAC(OBSERVATION_SIZE, LOW, HIGH, ARCRLConfig(**SMALL))


def test_the_default_agent_adapts_its_heads_adapters_and_encoder_norms_only():
    agent = ARCRL(OBSERVATION_SIZE, LOW, HIGH, ARCRLConfig())
    adaptable, total = agent.adaptable_share()
    # 4 experts x rank 1 x (256 in + 2 out) on the mean and log-std heads, and the two
    # LayerNorms (weight and bias) of the 32-wide encoder
    assert adaptable == 4 * 1 * (256 + 2) * 2 + 2 * 2 * 32 == 2192
    assert total == sum(p.numel() for p in agent.actor.parameters()) + sum(
        p.numel() for p in agent.context.parameters()
    )
    assert 0.015 < adaptable / total < 0.02


def test_the_gates_roles_loss_is_the_cross_entropy_against_each_category_s_expert():
    from arcrl_sumo.agents.experts import EXPERTS, role_loss, role_targets
    from arcrl_sumo.agents.replay import CONTEXT_CATEGORIES

    category = torch.arange(len(CONTEXT_CATEGORIES))
    names = [EXPERTS[k] for k in role_targets(category).tolist()]
    assert names == ["free_flow", "low_friction", "dense_interaction", "degraded_perception"]
    uniform = torch.full((4, 4), 0.25)
    assert role_loss(uniform, category).item() == pytest.approx(np.log(4.0))
    sure = torch.eye(4)[role_targets(category)] * 0.97 + 0.01
    assert role_loss(sure, category).item() == pytest.approx(-np.log(0.98), rel=1e-5)
    with pytest.raises(ValueError, match="gate_roles"):
        ARCRLConfig(num_experts=2)
