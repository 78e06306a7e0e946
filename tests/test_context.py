"""ARCRL's context estimator and actor parts against known answers: the agent attention's
permutation invariance and masking, InfoNCE and KL in closed form, the gates' spread with
uncertainty, the change detector's three exceedances, Eq. 7 and 11, the adapters and the
adaptable parameter count, the gate-usage schedule, and a context learnt from synthetic
episodes whose hidden gain a linear probe recovers. Real torch, small networks, one thread."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import torch
from torch.distributions import Normal, kl_divergence

from arcrl_sumo.agents.context import (
    AgentAttention,
    ChangeDetector,
    ContextBatch,
    ContextConfig,
    ContextEstimator,
    DetectorConfig,
    Posterior,
    adaptation_rate,
    agent_mask,
    context_loss,
    gaussian_kl,
    info_nce,
    kl_to_standard_normal,
    trust_region,
    uncertainty,
)
from arcrl_sumo.agents.experts import (
    EXPERTS,
    GateUsage,
    LoRALinear,
    MixtureActor,
    adaptable_parameters,
    adaptable_share,
    gate_entropy,
)
from arcrl_sumo.agents.networks import TanhGaussianActor
from arcrl_sumo.agents.replay import EpisodeReplay
from arcrl_sumo.contract.observation import AGENT_FIELDS, MAX_AGENTS

F = len(AGENT_FIELDS)


@pytest.fixture(autouse=True)
def _one_thread():
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def _agents(generator: torch.Generator, *shape: int, present: int) -> torch.Tensor:
    """Random agent rows; the first ``present`` slots within 40 m and unmasked."""
    rows = torch.randn(*shape, MAX_AGENTS, F, generator=generator)
    rows[..., AGENT_FIELDS.index("s_m")] *= 20.0
    rows[..., AGENT_FIELDS.index("d_m")] *= 5.0
    rows[..., AGENT_FIELDS.index("mask")] = 0.0
    rows[..., :present, AGENT_FIELDS.index("mask")] = 1.0
    rows[..., :present, AGENT_FIELDS.index("s_m")] = rows[..., :present, 0].clamp(-30, 30)
    return rows


def test_agent_attention_is_permutation_invariant_and_ignores_padding():
    torch.manual_seed(0)
    gen = torch.Generator().manual_seed(1)
    attention = AgentAttention(16, F, 32, 4)
    query = torch.randn(5, 16, generator=gen)
    agents = _agents(gen, 5, present=7)
    mask = agent_mask(agents, 70.0)
    assert mask[:, :7].all() and not mask[:, 7:].any()
    out = attention(query, agents, mask)

    order = torch.randperm(MAX_AGENTS, generator=gen)
    permuted = attention(query, agents[:, order], mask[:, order])
    assert torch.allclose(out, permuted, atol=1e-6)

    garbage = agents.clone()
    garbage[:, 7:, :] = 1e3 * torch.randn(5, MAX_AGENTS - 7, F, generator=gen)
    garbage[:, 7:, AGENT_FIELDS.index("mask")] = 0.0
    assert torch.equal(attention(query, garbage, agent_mask(garbage, 70.0)), out)

    # an agent beyond the radius is not attended to; no agent at all is a zero message
    far = agents.clone()
    far[:, 0, AGENT_FIELDS.index("s_m")] = 90.0
    assert not agent_mask(far, 70.0)[:, 0].any()
    dropped = attention(query, agents[:, 1:], mask[:, 1:])
    assert torch.allclose(attention(query, far, agent_mask(far, 70.0)), dropped, atol=1e-6)
    empty = torch.zeros(5, MAX_AGENTS, dtype=torch.bool)
    assert torch.equal(attention(query, agents, empty), torch.zeros(5, 32))
    # and the message does depend on the agents that are there
    moved = agents.clone()
    moved[:, 0, AGENT_FIELDS.index("d_m")] += 3.0
    assert not torch.allclose(attention(query, moved, mask), out, atol=1e-4)


def test_the_estimator_is_invariant_to_the_agent_slot_order_over_a_window():
    torch.manual_seed(0)
    gen = torch.Generator().manual_seed(2)
    estimator = ContextEstimator(6, F, 2, 6, ContextConfig(hidden_size=32))
    steps = torch.randn(3, 10, 6, generator=gen)
    agents = _agents(gen, 3, 10, present=5)
    order = torch.randperm(MAX_AGENTS, generator=gen)
    a = estimator(steps, agents).posterior
    b = estimator(steps, agents[:, :, order]).posterior
    assert torch.allclose(a.mean, b.mean, atol=1e-5) and torch.allclose(a.var, b.var, atol=1e-5)
    low, high = math.exp(estimator.config.log_var_min), math.exp(estimator.config.log_var_max)
    assert ((a.var > low) & (a.var < high)).all()


def test_info_nce_matches_its_closed_form_and_is_lower_for_matched_pairs():
    # two unit vectors at angle theta: logits [[1, c], [c, 1]] / t, loss log(1 + e^((c-1)/t))
    theta, t = 0.7, 0.5
    anchors = torch.tensor([[1.0, 0.0], [math.cos(theta), math.sin(theta)]])
    expected = math.log1p(math.exp((math.cos(theta) - 1.0) / t))
    assert info_nce(anchors, 3.0 * anchors, t).item() == pytest.approx(expected, rel=1e-6)

    gen = torch.Generator().manual_seed(3)
    anchors = torch.randn(64, 8, generator=gen)
    matched = anchors + 0.1 * torch.randn(64, 8, generator=gen)
    random_pairs = torch.randn(64, 8, generator=gen)
    assert info_nce(anchors, matched, 0.1) < 0.1 * info_nce(anchors, random_pairs, 0.1)
    assert info_nce(anchors, random_pairs, 0.1).item() > 0.5 * math.log(64)


def test_kl_terms_match_the_closed_form_of_torch_distributions():
    gen = torch.Generator().manual_seed(4)
    p = Posterior(torch.randn(5, 3, generator=gen), torch.rand(5, 3, generator=gen) + 0.1)
    q = Posterior(torch.randn(5, 3, generator=gen), torch.rand(5, 3, generator=gen) + 0.1)
    reference = kl_divergence(Normal(p.mean, p.var.sqrt()), Normal(q.mean, q.var.sqrt()))
    assert torch.allclose(gaussian_kl(p, q), reference.sum(-1), atol=1e-5)
    standard = Posterior(torch.zeros(5, 3), torch.ones(5, 3))
    assert torch.allclose(kl_to_standard_normal(p), gaussian_kl(p, standard), atol=1e-6)
    assert torch.equal(kl_to_standard_normal(standard), torch.zeros(5))
    assert torch.allclose(uncertainty(p), p.var.mean(-1))


def test_the_adaptation_rate_and_trust_region_follow_eq_7_and_11():
    assert adaptation_rate(1e-3, 2.0, 0.5, 0.5, 2.0) == pytest.approx(1e-3 * math.exp(-1.0) / 2)
    assert adaptation_rate(1e-3, 2.0, 0.5, 0.0, 0.0) == 1e-3
    assert trust_region(0.02, 3.0, 0.25) == pytest.approx(0.02 * math.exp(-0.75))
    assert trust_region(0.02, 3.0, 1.0) < trust_region(0.02, 3.0, 0.1) < 0.02


def test_gates_sum_to_one_and_spread_as_the_uncertainty_grows():
    torch.manual_seed(0)
    actor = MixtureActor(10, 4, 2, hidden_sizes=(32, 32))
    gen = torch.Generator().manual_seed(5)
    context = 3.0 * torch.randn(16, 4, generator=gen)
    entropies = []
    for u in (0.0, 0.1, 0.5, 1.0, 3.0):
        gates = actor.gates(context, torch.full((16,), u))
        assert gates.shape == (16, len(EXPERTS))
        assert torch.allclose(gates.sum(-1), torch.ones(16), atol=1e-6)
        entropies.append(gate_entropy(gates))
    for lower, higher in itertools.pairwise(entropies):
        assert (higher > lower).all()
    assert (entropies[-1] <= math.log(len(EXPERTS)) + 1e-6).all()


def test_adapters_start_as_the_backbone_and_each_expert_is_its_low_rank_weight():
    torch.manual_seed(0)
    layer = LoRALinear(6, 3, num_experts=4, rank=2, alpha=4.0)
    x = torch.randn(7, 6).expand(4, -1, -1)
    out = layer(x)
    assert torch.allclose(out, layer.base(x[0]).expand(4, -1, -1), atol=1e-6)
    with torch.no_grad():
        layer.lora_b.normal_()
    for i in range(4):
        dense = layer.base.weight.T + (4.0 / 2) * layer.lora_a[i] @ layer.lora_b[i]
        assert torch.allclose(layer(x)[i], x[0] @ dense + layer.base.bias, atol=1e-5)
        delta = (layer.lora_a[i] @ layer.lora_b[i]).detach()
        assert torch.linalg.matrix_rank(delta) == 2


def test_only_adapters_and_encoder_normalisation_are_adaptable():
    torch.manual_seed(0)
    obs_dim, context_dim, action_dim, rank, experts = 206, 8, 2, 1, 4
    hidden = (256, 256)
    actor = MixtureActor(obs_dim, context_dim, action_dim, hidden, experts, rank)
    config = ContextConfig(context_dim=context_dim)
    encoder = ContextEstimator(40, F, action_dim, 40, config)
    heads = [(256, action_dim), (256, action_dim)]  # the default: adapters on the heads
    lora = sum(experts * rank * (a + b) for a, b in heads)
    norms = 2 * 2 * config.hidden_size  # the embedding's and the state's LayerNorm
    adaptable, total = adaptable_share(actor, encoder)
    assert adaptable == lora + norms
    assert total == sum(p.numel() for p in actor.parameters()) + sum(
        p.numel() for p in encoder.parameters()
    )
    assert 0.01 < adaptable / total < 0.02
    # on the last two hidden layers too, at rank 1: the count follows the widths
    deeper = MixtureActor(obs_dim, context_dim, action_dim, hidden, experts, 1, adapted_layers=2)
    layers = [(obs_dim + context_dim, 256), (256, 256), *heads]
    assert adaptable_share(deeper, encoder)[0] == sum(experts * (a + b) for a, b in layers) + norms
    names = [n for n, _ in adaptable_parameters(actor, encoder)]
    assert all(".lora_" in n or "_norm." in n for n in names)

    # a step on the adaptable parameters leaves every other one bit-identical
    frozen = {n: p.detach().clone() for n, p in actor.named_parameters() if ".lora_" not in n}
    optimiser = torch.optim.SGD([p for _, p in adaptable_parameters(actor, encoder)], lr=0.1)
    obs, context = torch.randn(8, obs_dim), torch.randn(8, context_dim)
    for _ in range(2):
        loss = actor(obs, context, torch.full((8,), 0.3)).mean.square().sum()
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
    assert all(torch.equal(p, frozen[n]) for n, p in actor.named_parameters() if n in frozen)
    assert any(p.abs().sum() > 0 for n, p in actor.named_parameters() if "lora_b" in n)


def test_one_expert_is_sacs_tanh_gaussian_and_its_log_density_is_exact():
    torch.manual_seed(0)
    actor = MixtureActor(5, 2, 2, hidden_sizes=(16, 16), num_experts=1)
    obs, context, u = torch.randn(9, 5), torch.randn(9, 2), torch.rand(9)
    action, log_prob, out = actor.sample(obs, context, u, generator=torch.Generator())
    assert torch.equal(out.gates, torch.ones(9, 1))
    # density of tanh(N(mean, std)) by change of variables
    base = Normal(out.mean, out.log_std.exp())
    pre = torch.atanh(action.clamp(-1 + 1e-6, 1 - 1e-6))
    expected = (base.log_prob(pre) - torch.log1p(-action.square())).sum(-1)
    assert torch.allclose(log_prob, expected, atol=1e-3)
    # the squashing is the one SAC's actor uses
    assert TanhGaussianActor(5, 2).log_std_min == actor.log_std_min


def test_the_fused_action_is_the_gate_weighted_expert_mean():
    torch.manual_seed(0)
    actor = MixtureActor(5, 3, 2, hidden_sizes=(16,))
    with torch.no_grad():
        for p in actor.parameters():
            if p.ndim == 3:
                p.normal_()
    out = actor(torch.randn(4, 5), torch.randn(4, 3), torch.zeros(4))
    expected = torch.einsum("bm,mba->ba", out.gates, out.means)
    assert torch.allclose(out.mean, expected, atol=1e-6)
    assert out.means.std(dim=0).min() > 1e-3  # the experts differ once the adapters do


def test_the_change_detector_fires_after_exactly_three_exceedances_not_on_a_spike():
    detector = ChangeDetector(DetectorConfig(threshold=1.0, consecutive=3, boost_updates=4))
    calm = Posterior(torch.zeros(4), torch.full((4,), 0.1))
    shifted = Posterior(torch.full((4,), 2.0), torch.full((4,), 0.1))
    states = [detector.update(calm) for _ in range(10)]
    assert not any(s.fired or s.boosting for s in states)
    spike = detector.update(shifted)
    assert spike.exceedances == 1 and not spike.fired
    states = [detector.update(calm) for _ in range(3)]
    assert [s.exceedances for s in states] == [0, 0, 0]
    assert not any(s.fired for s in states)
    two = [detector.update(shifted) for _ in range(2)]
    assert [s.fired for s in two] == [False, False]
    third = detector.update(shifted)
    assert third.fired and third.boosting and third.exceedances == 3
    assert detector.firings == 1
    after = [detector.update(shifted) for _ in range(5)]
    assert not any(s.fired for s in after)  # once per run of exceedances
    assert [s.boosting for s in after] == [True, True, True, False, False]
    # the reference follows a lasting shift, so the exceedances end
    for _ in range(200):
        state = detector.update(shifted)
    assert state.exceedances == 0 and state.divergence < 1.0

    restored = ChangeDetector(detector.config)
    restored.load_state_dict(detector.state_dict())
    assert restored.update(calm) == detector.update(calm)


def test_gate_entropy_bonus_decays_only_after_every_expert_is_used():
    usage = GateUsage(4, min_usage=0.1, rate=0.5, initial=0.02, final=0.0, decay_updates=10)
    starved = torch.tensor([[0.5, 0.3, 0.2, 0.0]])
    for _ in range(20):
        assert usage.update(starved) == 0.02
    assert usage.reached_at is None and usage.usage[3] < 0.1
    even = torch.full((1, 4), 0.25)
    weights = [usage.update(even) for _ in range(14)]
    reached = usage.reached_at
    assert reached is not None
    assert weights[: reached - 20] == [0.02] * (reached - 20)
    assert weights[-1] == 0.0
    assert all(b <= a for a, b in itertools.pairwise(weights))
    clone = GateUsage(4, min_usage=0.1, rate=0.5, initial=0.02, final=0.0, decay_updates=10)
    clone.load_state_dict(usage.state_dict())
    assert clone.weight() == usage.weight()
    with pytest.raises(ValueError, match="min_usage"):
        GateUsage(4, min_usage=0.5)


def _episode(gen: torch.Generator, gain: float, length: int) -> tuple[torch.Tensor, ...]:
    """A 1-D plant x' = x + gain a + noise under random actions: steps (x, a, error)."""
    x = torch.zeros(length + 1)
    a = torch.randn(length, generator=gen)
    for t in range(length):
        x[t + 1] = x[t] + gain * a[t] + 0.02 * torch.randn(1, generator=gen).item()
    error = x[1:] - x[:-1] - a  # the one-step error of a unit-gain model
    steps = torch.stack([x[:-1], a, torch.cat([torch.zeros(1), error[:-1]])], dim=-1)
    return steps, a, x


def _windows(gen: torch.Generator, count: int, window: int, shift: int):
    gains = torch.where(torch.rand(count, generator=gen) < 0.5, 0.5, 1.5)
    chains, actions, targets = [], [], []
    for gain in gains.tolist():
        steps, a, x = _episode(gen, gain, window + shift + 1)
        chains.append(steps[: window + shift])
        actions.append(a[window - 1 : window])
        targets.append((x[window] - x[window - 1]).reshape(1))
    agents = torch.zeros(count, window + shift, MAX_AGENTS, F)
    stack = torch.stack
    return (
        ContextBatch(
            (stack(chains), agents), window, stack(actions), stack(targets),
            torch.ones(count, 1, dtype=torch.bool),
        ),
        gains,
    )  # fmt: skip


def test_the_context_learnt_from_episodes_identifies_their_hidden_gain():
    """Prediction + temporal + InfoNCE + KL training: a linear probe on the posterior mean
    tells the two plants apart on held-out windows; untrained, it cannot."""
    torch.manual_seed(0)
    config = ContextConfig(context_dim=4, hidden_size=32, attention_dim=8, lambda_kl=1e-3)
    estimator = ContextEstimator(3, F, 1, 1, config)
    gen = torch.Generator().manual_seed(6)
    held_out, gains = _windows(gen, 200, 12, 3)

    def probe_accuracy() -> float:
        with torch.no_grad():
            chain_steps, chain_agents = held_out.chain
            mean = estimator(chain_steps[:, :12], chain_agents[:, :12]).posterior.mean
        labels = gains > 1.0
        features = torch.cat([mean, torch.ones(len(mean), 1)], dim=-1)
        train, test = slice(0, 100), slice(100, 200)
        target = labels.float()[train, None] * 2 - 1
        weights = torch.linalg.lstsq(features[train], target).solution
        predicted = (features[test] @ weights).squeeze(-1) > 0
        hits = predicted == labels[test]
        return 0.5 * (hits[labels[test]].float().mean() + hits[~labels[test]].float().mean()).item()

    estimator.update_statistics(held_out.chain[0])
    before = probe_accuracy()
    optimiser = torch.optim.Adam(estimator.parameters(), lr=3e-3)
    first_terms = None
    for _ in range(150):
        batch, _ = _windows(gen, 32, 12, 3)
        loss, terms, _ = context_loss(estimator, batch)
        first_terms = first_terms or terms
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
    after = probe_accuracy()
    assert after >= 0.95 > before + 0.1, (before, after)
    assert terms["pred"] < 0.5 * first_terms["pred"]


def _stream(replay, stream: int, start: int, count: int, starts=None, closed=False, **kw):
    """``count`` transitions whose observation and action hold their number ``start + k``."""
    numbers = np.arange(start, start + count, dtype=np.float32)
    obs = np.repeat(numbers[:, None], 3, axis=1)
    replay.add_batch(
        obs, numbers[:, None], numbers, obs + 0.5, np.zeros(count, bool),
        stream=stream, starts=starts, closed=closed, **kw,
    )  # fmt: skip


def test_episode_replay_chains_follow_each_stream_across_calls_and_stop_at_episodes():
    replay = EpisodeReplay(100, 3, 1, seed=0)
    _stream(replay, 0, 0, 4)  # worker 0: episode A, steps 0-3, goes on
    _stream(replay, 1, 100, 3, closed=True)  # worker 1: one whole episode
    starts = np.array([False, False, True, False])
    _stream(replay, 0, 4, 4, starts=starts)  # A: 4, 5; episode B: 6, 7
    _stream(replay, 1, 103, 2)  # worker 1: a new episode (the last one was closed)
    slots, valid = replay.chain(np.array([8, 10, 9, 12]), 4)  # numbers 5, 7, 6, 104
    number = replay._obs[slots, 0]
    assert valid.tolist() == [
        [True, True, True, True],
        [False, False, True, True],  # 5 <- 4, 3, 2; 7 <- 6
        [False, False, False, True],
        [False, False, True, True],  # 6 starts B; 104 <- 103
    ]
    assert number[0].tolist() == [2, 3, 4, 5] and number[1, 2:].tolist() == [6, 7]
    assert number[3, 2:].tolist() == [103, 104]
    windows = replay.windows_at(np.array([8, 10]), 4)
    assert windows.prev_action[0, :, 0].tolist() == [1, 2, 3, 4]
    assert windows.prev_action[1, :, 0].tolist() == [0, 0, 0, 6]
    assert windows.obs[1, :2].abs().sum() == 0 and not windows.valid[1, :2].any()
    # a link into the part the ring has overwritten is padding
    small = EpisodeReplay(5, 3, 1)
    _stream(small, 0, 0, 8)
    slots, valid = small.chain(np.array([(8 - 1) % 5]), 6)
    assert valid[0].tolist() == [False, True, True, True, True, True]
    assert small._obs[slots[0, 1:], 0].tolist() == [3, 4, 5, 6, 7]
    # the links survive a checkpoint
    restored = EpisodeReplay(100, 3, 1, seed=0)
    restored.load_state_dict(replay.state_dict())
    index = np.array([8, 12])
    assert np.array_equal(restored.chain(index, 4)[0], replay.chain(index, 4)[0])
    with pytest.raises(TypeError, match="add_batch"):
        replay.add(np.zeros(3), np.zeros(1), 0.0, np.zeros(3), False)


def test_episode_replay_oversamples_informative_rows_and_balances_categories():
    replay = EpisodeReplay(10_000, 3, 1, seed=1, informative_share=0.3)
    category = np.zeros(1000, np.int8)
    category[:50] = 1  # few weather transitions
    informative = np.zeros(1000, bool)
    informative[500:510] = True  # 1% flagged
    _stream(replay, 0, 0, 1000, category=category, informative=informative)
    index = np.concatenate([replay.sample_index(200) for _ in range(50)])
    share = replay._informative[index].mean()
    assert share == pytest.approx(0.3 + 0.7 * 0.5 * 0.01, abs=0.01)
    assert replay._category[index].mean() == pytest.approx(0.35, abs=0.02)
    uniform = EpisodeReplay(10_000, 3, 1, seed=1, informative_share=0.0, balanced=False)
    _stream(uniform, 0, 0, 1000, category=category, informative=informative)
    index = np.concatenate([uniform.sample_index(200) for _ in range(50)])
    assert replay._category[index].mean() == pytest.approx(0.05, abs=0.01)
    with pytest.raises(ValueError, match="category"):
        _stream(replay, 0, 0, 2, category=np.array([0, 7]))


def test_the_category_term_teaches_a_linear_head_to_name_the_window_s_context():
    """Only the category term (the others weighted 0): the head on the posterior sample
    learns the plant's category from its windows; without labels there is no such term."""
    torch.manual_seed(0)
    config = ContextConfig(context_dim=4, hidden_size=32, attention_dim=8, lambda_pred=0.0,
                           lambda_temp=0.0, lambda_nce=0.0, lambda_kl=0.0)  # fmt: skip
    estimator = ContextEstimator(3, F, 1, 1, config)
    gen = torch.Generator().manual_seed(6)
    held_out, gains = _windows(gen, 200, 12, 3)
    estimator.update_statistics(held_out.chain[0])
    assert "category" not in context_loss(estimator, held_out)[1]
    optimiser = torch.optim.Adam(estimator.parameters(), lr=3e-3)
    for _ in range(120):
        batch, batch_gains = _windows(gen, 32, 12, 3)
        batch = batch._replace(category=(batch_gains > 1.0).long() * 2)  # nominal / behaviour
        loss, terms, _ = context_loss(estimator, batch)
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
    assert terms["category"] < 0.3
    with torch.no_grad():
        steps, agents = held_out.chain
        mean = estimator(steps[:, 3:], agents[:, 3:]).posterior.mean
        named = estimator.category_head(mean).argmax(dim=-1)
    assert (named == (gains > 1.0).long() * 2).float().mean() > 0.95
