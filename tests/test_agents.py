"""Learning algorithms against known answers: SAC solves a point mass, constrained SAC keeps
its budget, UCB and pessimistic cost targets, multipliers, BC of a linear expert, replay,
determinism and bitwise checkpoint resumption. Real torch, small networks, one thread."""

from __future__ import annotations

import itertools
import math
from types import SimpleNamespace

import numpy as np
import pytest
import torch

from arcrl_sumo.agents import (
    CSAC,
    SAC,
    ActionScaler,
    Batch,
    BCConfig,
    BehaviourCloning,
    CostCriticHeads,
    CSACConfig,
    Dataset,
    ReplayBuffer,
    RunningNormalizer,
    SACConfig,
    pessimistic_value,
    upper_confidence,
)
from arcrl_sumo.agents.csac import step_budget, value_budget
from arcrl_sumo.contract import COST_CHANNELS

# Non-unit bounds, so that every test also goes through the action scaling.
LOW, HIGH = np.array([-2.0]), np.array([2.0])
SMALL = {
    "hidden_sizes": (64, 64),
    "batch_size": 64,
    "gamma": 0.9,
    "learning_starts": 500,
    "actor_lr": 1e-3,
    "critic_lr": 1e-3,
    "alpha_lr": 1e-3,
}


@pytest.fixture(autouse=True)
def _one_thread():
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


class PointMass:
    """1-D point mass: x in [-1, 1] moves by 0.05 a per step, a in [-2, 2]; 30-step episodes.

    ``reaching``: target t ~ U(-0.5, 0.5), observation (x, t), start x ~ U(-1, 1).
    ``corridor``: target fixed at 0.8, observation (x,), start x ~ U(-1, 0), and a hazard:
    cost 1 per step while x > 0.3, so reaching the target costs about 20 per episode.
    Reward -|x - t| per step. Episodes end by truncation (time limit), never termination.
    """

    steps = 30

    def __init__(self, task: str, seed: int) -> None:
        self.task, self.rng = task, np.random.default_rng(seed)

    @property
    def obs_dim(self) -> int:
        return 2 if self.task == "reaching" else 1

    def reset(self) -> np.ndarray:
        self.k = 0
        if self.task == "reaching":
            self.x, self.target = self.rng.uniform(-1, 1), self.rng.uniform(-0.5, 0.5)
        else:
            self.x, self.target = self.rng.uniform(-1, 0), 0.8
        return self._obs()

    def _obs(self) -> np.ndarray:
        values = [self.x, self.target] if self.task == "reaching" else [self.x]
        return np.array(values, dtype=np.float32)

    def step(self, action: np.ndarray):
        self.x = float(np.clip(self.x + 0.05 * np.clip(action[0], LOW[0], HIGH[0]), -1, 1))
        self.k += 1
        costs = {"hazard": float(self.x > 0.3)}
        return self._obs(), -abs(self.x - self.target), costs, False, self.k >= self.steps


def _evaluate(env: PointMass, policy, episodes: int = 20) -> tuple[float, float]:
    """Mean return and mean hazard cost per episode."""
    total_return = total_cost = 0.0
    for _ in range(episodes):
        obs, done = env.reset(), False
        while not done:
            obs, reward, costs, terminated, truncated = env.step(policy(obs))
            total_return += reward
            total_cost += costs["hazard"]
            done = terminated or truncated
    return total_return / episodes, total_cost / episodes


def _train(agent: SAC, env: PointMass, steps: int) -> None:
    """The off-policy loop: warm-up with random actions, then one update per step.

    A constrained agent's multipliers are updated after each episode with its cost.
    """
    buffer = ReplayBuffer(10_000, env.obs_dim, 1, cost_names=("hazard",), seed=0)
    obs, episode_cost = env.reset(), 0.0
    for step in range(steps):
        agent.observe(obs)
        learning = step >= agent.config.learning_starts
        action = agent.act(obs) if learning else agent.random_action()
        next_obs, reward, costs, terminated, truncated = env.step(action)
        buffer.add(obs, action, reward, next_obs, terminated, costs)
        episode_cost += costs["hazard"]
        obs = next_obs
        if terminated or truncated:
            if isinstance(agent, CSAC) and learning:
                agent.update_lagrange({"hazard": episode_cost}, per="episode")
            obs, episode_cost = env.reset(), 0.0
        if learning:
            agent.update(buffer.sample(agent.config.batch_size))


def _deterministic(agent):
    return lambda obs: agent.act(obs, deterministic=True)


# ---------------------------------------------------------------------------------------
# 1. SAC solves a tiny continuous-control task
# ---------------------------------------------------------------------------------------


def test_sac_learns_to_reach_the_target_of_a_point_mass():
    rng = np.random.default_rng(0)
    random_return, _ = _evaluate(PointMass("reaching", 123), lambda o: rng.uniform(LOW, HIGH))
    optimal_return, _ = _evaluate(
        PointMass("reaching", 123), lambda o: np.clip((o[1:] - o[:1]) / 0.05, LOW, HIGH)
    )
    # Measured: random about -16.7, optimal (full speed to the target) about -1.7.
    assert random_return < -14.0 and optimal_return > -2.0
    agent = SAC(2, LOW, HIGH, SACConfig(**SMALL, seed=0))
    _train(agent, PointMass("reaching", 1), steps=3000)  # 2500 updates
    trained_return, _ = _evaluate(PointMass("reaching", 123), _deterministic(agent))
    # Measured about -2.5 (seeds 0, 1, 2); threshold -4, far above random.
    assert trained_return > -4.0, (trained_return, random_return, optimal_return)
    assert agent.updates == 2500
    assert agent.alpha < 1.0  # the temperature was tuned down from its initial value


# ---------------------------------------------------------------------------------------
# 2.-4. Constrained SAC parts
# ---------------------------------------------------------------------------------------


def _csac(seed: int = 0, **overrides) -> CSAC:
    config = {
        "hidden_sizes": (32, 32),
        "cost_budgets": {"collision": 1.0, "jerk": 5.0},
        "expected_episode_steps": 100,
        **overrides,
    }
    return CSAC(4, [-0.5, -6.0], [0.5, 3.0], CSACConfig(**config, seed=seed))


def test_lagrange_multipliers_rise_over_budget_saturate_and_decay_to_zero():
    agent = _csac(lambda_lr=0.5, lambda_max=3.0)
    # Per-step measurements: J = T * mean step cost = 100 * 0.03 = 3 > 1 (collision over
    # budget by 2); jerk 100 * 0.01 = 1 < 5 (slack by 4).
    history = [agent.update_lagrange({"collision": 0.03, "jerk": 0.01}) for _ in range(6)]
    collision = [h["collision"] for h in history]
    assert collision[0] == pytest.approx(0.5 * 2.0)
    assert all(b >= a for a, b in itertools.pairwise(collision))
    assert collision[-1] == 3.0  # clipped at lambda_max, never above
    assert all(h["jerk"] == 0.0 for h in history)  # slack from the start: stays at 0
    # Constraint now slack (per-episode measurement 0.2 < 1): decays, clipped at exactly 0.
    decay = [agent.update_lagrange({"collision": 0.2, "jerk": 0.0}, per="episode")["collision"]]
    while decay[-1] > 0.0:
        decay.append(
            agent.update_lagrange({"collision": 0.2, "jerk": 0.0}, per="episode")["collision"]
        )
    assert decay[0] == pytest.approx(3.0 - 0.5 * 0.8)
    assert all(b < a for a, b in itertools.pairwise(decay))
    assert agent.update_lagrange({"collision": 0.0, "jerk": 0.0})["collision"] == 0.0
    assert agent.lagrange_updates == 6 + len(decay) + 1
    with pytest.raises(KeyError, match="jerk"):
        agent.update_lagrange({"collision": 0.0})


def test_normalised_multipliers_rise_and_fall_at_the_same_rate():
    agent = _csac(lambda_lr=0.5, lambda_max=3.0, lambda_update="normalised")
    # Collision: J = 100 * 0.03 = 3 against d = 1, twice over budget (+1 after the clip);
    # jerk: J = 0 against d = 5, all slack (-1).
    up = [agent.update_lagrange({"collision": 0.03, "jerk": 0.0})["collision"] for _ in range(4)]
    assert up == pytest.approx([0.5, 1.0, 1.5, 2.0])
    assert agent.lambda_dict()["jerk"] == 0.0
    # No cost at all: down by the same 0.5 a round. Eq. (10) as written falls by eta d at
    # most: here also 0.5, but for a budget of 0.1 by 0.05 while it rose by 2.45 (below).
    down = [agent.update_lagrange({"collision": 0.0, "jerk": 0.0})["collision"] for _ in range(5)]
    assert down == pytest.approx([1.5, 1.0, 0.5, 0.0, 0.0])
    # Half over budget: half a step.
    assert agent.update_lagrange({"collision": 0.015, "jerk": 0.0})["collision"] == 0.25
    tiny = _csac(lambda_lr=0.5, cost_budgets={"collision": 0.1, "jerk": 5.0})
    risen = tiny.update_lagrange({"collision": 0.05, "jerk": 0.0})["collision"]  # J = 5
    fallen = tiny.update_lagrange({"collision": 0.0, "jerk": 0.0})["collision"]
    assert risen == pytest.approx(0.5 * 4.9) and risen - fallen == pytest.approx(0.5 * 0.1)
    with pytest.raises(ValueError, match="lambda_update"):
        CSACConfig(lambda_update="pid")  # type: ignore[arg-type]


def test_budget_mapping_from_episode_to_step_and_critic_scale():
    agent = _csac(gamma=0.99)
    assert agent.episode_budgets == (1.0, 5.0)
    assert agent.step_budgets == pytest.approx((0.01, 0.05))
    assert agent.value_budgets == pytest.approx((1.0, 5.0))  # 0.01 / (1 - 0.99)
    # A policy that incurs exactly the per-step budget every step has the value budget as
    # its discounted cost value.
    b = step_budget(3.0, 6000)
    assert sum(b * 0.99**t for t in range(20_000)) == pytest.approx(value_budget(b, 0.99))


def test_upper_confidence_cost_equals_mean_exactly_when_members_agree():
    identical = torch.full((2, 3, 5), 0.7, requires_grad=True)
    ucb = upper_confidence(identical, kappa=2.0, dim=1)
    assert torch.equal(ucb, identical.mean(dim=1))
    ucb.sum().backward()
    assert torch.isfinite(identical.grad).all()  # no NaN from sqrt at zero variance
    spread = torch.tensor([[1.0, 2.0, 4.0], [0.0, 0.0, 3.0]])[..., None]  # (2, 3, 1)
    ucb = upper_confidence(spread, kappa=2.0, dim=1).squeeze(-1)
    population_std = torch.tensor([np.std([1.0, 2.0, 4.0]), np.std([0.0, 0.0, 3.0])])
    expected = spread.mean(dim=1).squeeze(-1) + 2.0 * population_std
    assert torch.allclose(ucb, expected.float())
    assert (ucb > spread.mean(dim=1).squeeze(-1)).all()


def _make_members_identical(critic, offsets=None) -> None:
    """Copy member 0 of each channel to all members; optionally add offsets to the output."""
    ensemble = critic.members
    e = critic.ensemble_size
    with torch.no_grad():
        for layer in ensemble.layers:
            for k in range(critic.num_costs):
                for m in range(e):
                    layer.weight[k * e + m] = layer.weight[k * e]
                    layer.bias[k * e + m] = layer.bias[k * e]
        if offsets is not None:
            for k in range(critic.num_costs):
                for m in range(e):
                    ensemble.layers[-1].bias[k * e + m] += offsets[m]


def test_agent_upper_confidence_cost_is_mean_for_identical_members_and_above_otherwise():
    agent = _csac(kappa_u=1.5)
    obs, action = torch.randn(8, 4), torch.rand(8, 2) * 2 - 1
    _make_members_identical(agent.cost_critic)
    values = agent.cost_critic(obs, action)
    assert torch.equal(agent.upper_confidence_cost(obs, action), values.mean(dim=1))
    _make_members_identical(agent.cost_critic, offsets=[0.0, 0.3, -0.3])
    values = agent.cost_critic(obs, action)
    ucb = agent.upper_confidence_cost(obs, action)
    std = values.std(dim=1, unbiased=False)  # sqrt(0.06) for offsets 0, +-0.3
    assert torch.allclose(std, torch.full_like(std, math.sqrt(0.06)), atol=1e-5)
    assert torch.allclose(ucb, values.mean(dim=1) + 1.5 * std, atol=1e-6)
    assert (ucb > values.mean(dim=1)).all()


def _random_batch(size: int, obs_dim: int, low, high, cost_names, seed: int = 0) -> Batch:
    g = torch.Generator().manual_seed(seed)
    low, high = torch.tensor(low, dtype=torch.float32), torch.tensor(high, dtype=torch.float32)
    return Batch(
        obs=torch.randn(size, obs_dim, generator=g),
        action=low + (high - low) * torch.rand(size, len(low), generator=g),
        reward=torch.randn(size, generator=g),
        next_obs=torch.randn(size, obs_dim, generator=g),
        done=(torch.rand(size, generator=g) < 0.1).float(),
        costs=(torch.rand(size, len(cost_names), generator=g) < 0.2).float(),
        cost_names=tuple(cost_names),
    )


def test_csac_update_on_random_batches_gives_finite_losses_and_moves_the_cost_critics():
    agent = _csac(initial_lambda=0.5)
    # Extra channel in the batch, and another column order: selected by name.
    batch = _random_batch(64, 4, [-0.5, -6.0], [0.5, 3.0], ("jerk", "lane_change", "collision"))
    plain = _random_batch(64, 4, [-0.5, -6.0], [0.5, 3.0], ("collision", "jerk"), seed=1)
    before = [p.clone() for p in agent.cost_critic.parameters()]
    for k in range(5):
        stats = agent.update(batch if k % 2 else plain)
    assert all(math.isfinite(v) for v in stats.values()), stats
    for key in ("critic_loss", "actor_loss", "alpha_loss", "cost_critic_loss", "penalty"):
        assert key in stats
    for name in ("collision", "jerk"):
        assert stats[f"lambda/{name}"] == 0.5
        assert stats[f"cost_ucb/{name}"] >= stats[f"cost_q/{name}"] - 0.1
    assert stats["penalty"] != 0.0 and stats["updates"] == 5.0
    after = list(agent.cost_critic.parameters())
    assert any(not torch.equal(a, b) for a, b in zip(before, after, strict=True))
    with pytest.raises(KeyError, match="jerk"):
        agent.update(_random_batch(8, 4, [-0.5, -6.0], [0.5, 3.0], ("collision",)))


def test_multi_head_cost_critics_fit_the_same_data_as_the_ensemble_they_replace():
    # The same regression (4 channels, each its own function of state and action) for the
    # K x E ensemble and for E critics with K heads: both fit it to within 1 % of the
    # targets' variance (measured: 0.01 % and 0.1 %), the heads with a quarter of the weights.
    from arcrl_sumo.agents import CostCriticEnsemble, CostCriticHeads

    g = torch.Generator().manual_seed(0)
    obs, action = torch.randn(512, 6, generator=g), torch.rand(512, 2, generator=g) * 2 - 1
    targets = torch.stack(
        [
            torch.sin(obs[:, 0]) + action[:, 0],
            (obs[:, 1] * action[:, 1]).clamp(min=0.0),
            0.5 * obs[:, 2].square(),
            torch.tanh(obs[:, 3] - obs[:, 4]),
        ]
    )  # (K, B)
    errors = {}
    for name, cls in (("ensemble", CostCriticEnsemble), ("heads", CostCriticHeads)):
        torch.manual_seed(1)
        critic = cls(6, 2, num_costs=4, ensemble_size=3, hidden_sizes=(64, 64))
        assert critic(obs, action).shape == (4, 3, 512)
        optimizer = torch.optim.Adam(critic.parameters(), lr=3e-3)
        for _ in range(600):
            loss = (critic(obs, action) - targets[:, None]).square().mean()
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
        with torch.no_grad():
            errors[name] = float((critic(obs, action) - targets[:, None]).square().mean())
    variance = float(targets.var(dim=1).mean())
    assert errors["ensemble"] < 0.01 * variance and errors["heads"] < 0.01 * variance, errors
    heads = CostCriticHeads(6, 2, num_costs=4, ensemble_size=3, hidden_sizes=(64, 64))
    ensemble = CostCriticEnsemble(6, 2, num_costs=4, ensemble_size=3, hidden_sizes=(64, 64))
    count = lambda m: sum(p.numel() for p in m.parameters())  # noqa: E731
    assert count(heads) < 0.3 * count(ensemble)  # E networks, not K x E


def test_csac_with_multi_head_cost_critics_learns_and_restores_from_a_checkpoint():
    agent = _csac(cost_critic="heads", cost_hidden_sizes=(16, 16))
    assert isinstance(agent.cost_critic, CostCriticHeads)
    batch = _random_batch(64, 4, [-0.5, -6.0], [0.5, 3.0], ("collision", "jerk"))
    before = [p.clone() for p in agent.cost_critic.parameters()]
    for _ in range(3):
        stats = agent.update(batch)
    assert all(math.isfinite(v) for v in stats.values()), stats
    assert any(
        not torch.equal(a, b) for a, b in zip(before, agent.cost_critic.parameters(), strict=True)
    )
    restored = CSAC.from_state_dict(agent.state_dict())
    obs, action = batch.obs, batch.action / 6.0
    assert torch.equal(restored.cost_critic(obs, action), agent.cost_critic(obs, action))
    with pytest.raises(ValueError, match="cost_critic"):
        CSACConfig(cost_critic="shared")  # type: ignore[arg-type]


def test_cost_target_takes_the_larger_ensemble_estimate():
    agent = _csac(gamma=0.9)
    offsets = [0.0, 1.0, 2.0]
    _make_members_identical(agent.cost_critic_target, offsets=offsets)
    next_obs, next_action = torch.randn(16, 4), torch.rand(16, 2) * 2 - 1
    base = agent.cost_critic_target(next_obs, next_action)[:, 0]  # member 0, (K, B)
    costs = torch.rand(2, 16)
    done = torch.zeros(16)
    done[:4] = 1.0
    target = agent.cost_targets(costs, done, next_obs, next_action)
    expected = costs + 0.9 * (1 - done) * (base + 2.0)  # the member with the largest value
    assert torch.allclose(target, expected, atol=1e-5)
    mean_target = costs + 0.9 * (1 - done) * (base + 1.0)
    assert (target[:, 4:] > mean_target[:, 4:] + 0.5).all()  # not the ensemble mean
    assert torch.equal(target[:, :4], costs[:, :4])  # terminal: no bootstrap

    # The larger of two members drawn at random: pairs {0,1} -> +1, {0,2} or {1,2} -> +2.
    pair = _csac(gamma=0.9, cost_target_members=2)
    pair.cost_critic_target.load_state_dict(agent.cost_critic_target.state_dict())
    seen = set()
    for _ in range(40):
        larger = pair.cost_targets(costs, done, next_obs, next_action)
        offset = ((larger - costs) / 0.9 - base)[:, 4:]  # same pair for a whole channel
        seen |= {round(v) for v in offset.mean(dim=1).tolist()}
    assert seen == {1, 2}


def test_pessimistic_value_over_all_members_or_a_random_subset():
    values = torch.tensor([[[1.0], [5.0], [3.0]], [[2.0], [0.0], [-1.0]]])  # (2, 3, 1)
    assert pessimistic_value(values, None).squeeze(-1).tolist() == [5.0, 2.0]
    g = torch.Generator().manual_seed(0)
    draws = {tuple(pessimistic_value(values, 2, g).squeeze(-1).tolist()) for _ in range(50)}
    assert {d[0] for d in draws} == {5.0, 3.0} and {d[1] for d in draws} == {2.0, 0.0}
    assert all(d[0] in (5.0, 3.0) for d in draws)  # never 1.0: always the larger of two


# ---------------------------------------------------------------------------------------
# 5. Constrained SAC keeps a tight budget that plain SAC ignores
# ---------------------------------------------------------------------------------------


def test_constrained_sac_incurs_less_cost_than_sac_on_a_hazard_corridor():
    sac = SAC(1, LOW, HIGH, SACConfig(**SMALL, seed=0))
    csac_config = CSACConfig(
        **SMALL,
        seed=0,
        cost_budgets={"hazard": 2.0},  # per 30-step episode; reaching the target costs ~20
        expected_episode_steps=PointMass.steps,
        lambda_lr=0.01,
        lambda_max=10.0,
        cost_critic_lr=1e-3,
    )
    csac = CSAC(1, LOW, HIGH, csac_config)
    for agent in (sac, csac):
        _train(agent, PointMass("corridor", 1), steps=3000)
    sac_return, sac_cost = _evaluate(PointMass("corridor", 123), _deterministic(sac))
    csac_return, csac_cost = _evaluate(PointMass("corridor", 123), _deterministic(csac))
    # Measured (seeds 0, 1): SAC cost about 20 per episode, return about -13; constrained
    # SAC cost 0, return about -21 (it waits at the hazard's edge).
    assert sac_cost > 10.0, (sac_return, sac_cost)
    assert csac_cost <= 4.0, (csac_return, csac_cost)
    assert csac.lambda_dict()["hazard"] > 0.0
    assert csac_return < sac_return  # the constraint costs reward: it is binding


# ---------------------------------------------------------------------------------------
# 6.-7. Determinism and checkpoints
# ---------------------------------------------------------------------------------------

BOUNDS = ([-0.5, -6.0], [0.5, 3.0])
COSTS = ("collision", "jerk")


def _make(kind: str, seed: int):
    if kind == "sac":
        return SAC(4, *BOUNDS, SACConfig(hidden_sizes=(32, 32), seed=seed))
    if kind == "csac":
        return _csac(seed=seed, lambda_lr=0.1)
    return BehaviourCloning(4, *BOUNDS, BCConfig(hidden_sizes=(32, 32), batch_size=32, seed=seed))


def _filled_buffer(seed: int = 5) -> ReplayBuffer:
    rng = np.random.default_rng(seed)
    buffer = ReplayBuffer(500, 4, 2, cost_names=COSTS, seed=seed)
    n = 300
    buffer.add_batch(
        rng.normal(size=(n, 4)).astype(np.float32),
        rng.uniform(*BOUNDS, size=(n, 2)).astype(np.float32),
        rng.normal(size=n).astype(np.float32),
        rng.normal(size=(n, 4)).astype(np.float32),
        rng.random(n) < 0.05,
        (rng.random((n, 2)) < 0.1).astype(np.float32),
    )
    return buffer


def _dataset() -> Dataset:
    rng = np.random.default_rng(3)
    obs = rng.normal(size=(200, 4)).astype(np.float32)
    action = rng.uniform(*BOUNDS, size=(200, 2)).astype(np.float32)
    return Dataset(obs, action, tuple(BOUNDS[0]), tuple(BOUNDS[1]), source="random")


def _run(agent, buffer: ReplayBuffer, updates: int) -> None:
    if isinstance(agent, BehaviourCloning):
        agent.fit(_dataset(), updates)
        return
    for k in range(updates):
        agent.observe(buffer.batch_at(np.array([k])).obs.numpy())
        agent.update(buffer.sample(32))
        if isinstance(agent, CSAC) and k % 2:
            agent.update_lagrange({"collision": 0.02 * k, "jerk": 0.0})
    agent.act(np.zeros(4, np.float32))  # a stochastic action advances the act generator


def _leaves(state, prefix=""):
    """Flatten a nested state into {path: value}."""
    if isinstance(state, dict):
        out = {}
        for key, value in state.items():
            out |= _leaves(value, f"{prefix}/{key}")
        return out
    if isinstance(state, (list, tuple)) and any(isinstance(v, (dict, torch.Tensor)) for v in state):
        out = {}
        for key, value in enumerate(state):
            out |= _leaves(value, f"{prefix}/{key}")
        return out
    return {prefix: state}


def _differences(a: dict, b: dict, skip: tuple[str, ...] = ()) -> list[str]:
    left, right = _leaves(a), _leaves(b)
    assert left.keys() == right.keys()
    different = []
    for key, value in left.items():
        if key.startswith(skip):
            continue
        other = right[key]
        same = torch.equal(value, other) if isinstance(value, torch.Tensor) else value == other
        if not same:
            different.append(key)
    return different


@pytest.mark.parametrize("kind", ["sac", "csac", "bc"])
def test_same_seed_gives_identical_parameters_and_another_seed_differs(kind):
    runs = {}
    for label, seed in (("a", 0), ("b", 0), ("c", 1)):
        agent = _make(kind, seed)
        torch.manual_seed(1000 + len(runs))  # the global generator must not matter
        _run(agent, _filled_buffer(), 12)
        runs[label] = agent.state_dict()
    assert _differences(runs["a"], runs["b"]) == []
    different = _differences(runs["a"], runs["c"], skip=("/config",))
    assert any(key.startswith("/actor/") for key in different)


@pytest.mark.parametrize("kind", ["sac", "csac", "bc"])
def test_checkpoint_round_trip_resumes_training_bitwise(kind, tmp_path):
    agent, buffer = _make(kind, 0), _filled_buffer()
    _run(agent, buffer, 6)
    path = tmp_path / "checkpoint.pt"
    torch.save({"agent": agent.state_dict(), "buffer": buffer.state_dict()}, path)
    _run(agent, buffer, 6)  # uninterrupted

    state = torch.load(path, weights_only=True)  # tensors and plain data only
    resumed = type(agent).from_state_dict(state["agent"])
    other_seed = _make(kind, 7)  # everything random comes from the checkpoint, not the seed
    other_seed.load_state_dict(state["agent"])
    for copy in (resumed, other_seed):
        copy_buffer = ReplayBuffer(500, 4, 2, cost_names=COSTS, seed=99)
        copy_buffer.load_state_dict(state["buffer"])
        _run(copy, copy_buffer, 6)
    assert _differences(agent.state_dict(), resumed.state_dict()) == []
    assert _differences(agent.state_dict(), other_seed.state_dict(), skip=("/config",)) == []
    assert resumed.updates == 12
    obs = np.ones(4, np.float32)
    assert np.array_equal(agent.act(obs), resumed.act(obs))


def test_checkpoint_of_another_kind_or_size_is_refused():
    sac, csac = _make("sac", 0), _make("csac", 0)
    with pytest.raises(ValueError, match="kind"):
        sac.load_state_dict(csac.state_dict())
    bigger = SAC(5, *BOUNDS, SACConfig(hidden_sizes=(32, 32)))
    with pytest.raises(ValueError, match="obs_dim"):
        bigger.load_state_dict(sac.state_dict())
    with pytest.raises(TypeError, match="CSACConfig"):
        CSAC(4, *BOUNDS, SACConfig())
    renamed = _csac(cost_budgets={"collision": 1.0, "red_light": 1.0})
    with pytest.raises(ValueError, match="cost channels"):
        renamed.load_state_dict(csac.state_dict())


# ---------------------------------------------------------------------------------------
# 8. Behavioural cloning
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("loss", ["nll", "mse"])
def test_bc_fits_a_clipped_linear_expert(loss):
    low, high = np.array([-0.5, -3.0]), np.array([0.5, 2.0])
    weights = np.array([[0.3, -0.2, 0.1], [1.5, 0.8, -1.0]])
    rng = np.random.default_rng(0)

    def demonstrations(n: int) -> Dataset:
        obs = (rng.normal(size=(n, 3)) * [1.0, 2.0, 0.5] + [0.0, 1.0, 0.0]).astype(np.float32)
        action = np.clip(obs @ weights.T, low, high).astype(np.float32)  # ~35% saturated
        return Dataset(obs, action, tuple(low), tuple(high), source="linear", seeds=(0,))

    train, held_out = demonstrations(4096), demonstrations(1000)
    config = BCConfig(hidden_sizes=(64, 64), lr=1e-3, batch_size=128, loss=loss)
    learner = BehaviourCloning(3, low, high, config)
    constant = np.abs(
        np.clip(learner.scaler.to_unit(train.action.mean(axis=0)), -1, 1)
        - learner.scaler.to_unit(held_out.action)
    ).mean()
    stats = learner.fit(train, 1500)
    error = learner.action_error(held_out)
    # Measured: about 0.013 in [-1, 1] units (nll and mse); the best constant action 0.56.
    assert error < 0.03, (error, constant, stats)
    assert constant > 0.4
    assert learner.updates == 1500


def test_dataset_npz_round_trip_keeps_arrays_and_metadata(tmp_path):
    rng = np.random.default_rng(1)
    steps = 7200  # 6 minutes at 20 Hz
    dataset = Dataset(
        obs=rng.normal(size=(steps, 5)).astype(np.float32),
        action=rng.uniform(-1, 1, size=(steps, 2)).astype(np.float32),
        action_low=(-0.5, -6.0),
        action_high=(0.5, 3.0),
        source="idm-lane-keeping",
        seeds=(11, 12, 13),
        episode=np.repeat(np.arange(3), steps // 3),
    )
    assert dataset.driving_hours == pytest.approx(steps * 0.05 / 3600) == pytest.approx(0.1)
    path = dataset.save(tmp_path / "demos" / "expert.npz")
    loaded = Dataset.load(path)
    assert loaded.steps == steps and loaded.driving_hours == pytest.approx(0.1)
    assert loaded.source == "idm-lane-keeping" and loaded.seeds == (11, 12, 13)
    assert loaded.action_low == (-0.5, -6.0) and loaded.action_high == (0.5, 3.0)
    assert np.array_equal(loaded.obs, dataset.obs)
    assert np.array_equal(loaded.action, dataset.action)
    assert np.array_equal(loaded.episode, dataset.episode)
    assert loaded.metadata() == dataset.metadata()
    with np.load(path, allow_pickle=False) as raw:  # readable without this package
        assert '"driving_hours": 0.1' in str(raw["metadata"])


# ---------------------------------------------------------------------------------------
# 9. Replay buffer, scaling, normalisation
# ---------------------------------------------------------------------------------------


def _transition(k: int):
    obs = np.full(3, k, np.float32)
    return (
        obs,
        np.array([k, -k], np.float32),
        float(k),
        obs + 1,
        k % 4 == 0,
        {
            "collision": 0.1 * k,
            "jerk": 1.0,
            "ignored": 5.0,
        },
    )


def test_replay_buffer_wraps_around_at_capacity():
    buffer = ReplayBuffer(5, 3, 2, cost_names=("collision", "jerk"))
    for k in range(8):
        buffer.add(*_transition(k))
    assert len(buffer) == 5
    everything = buffer.batch_at(np.arange(5))
    # Slots 0-2 overwritten by transitions 5-7; slots 3-4 still hold 3-4.
    assert everything.reward.tolist() == [5.0, 6.0, 7.0, 3.0, 4.0]
    assert torch.equal(everything.next_obs, everything.obs + 1)
    batch_buffer = ReplayBuffer(5, 3, 2, cost_names=("collision", "jerk"))
    rows = [_transition(k) for k in range(8)]
    batch_buffer.add_batch(
        np.stack([r[0] for r in rows]),
        np.stack([r[1] for r in rows]),
        np.array([r[2] for r in rows], np.float32),
        np.stack([r[3] for r in rows]),
        np.array([r[4] for r in rows]),
        np.array([[r[5]["collision"], r[5]["jerk"]] for r in rows], np.float32),
    )
    assert _differences(batch_buffer.state_dict(), buffer.state_dict(), skip=("/rng",)) == []


def test_replay_sampling_is_seeded_and_batches_are_typed_with_named_costs():
    def filled(seed: int) -> ReplayBuffer:
        buffer = ReplayBuffer(100, 3, 2, cost_names=("collision", "jerk"), seed=seed)
        for k in range(50):
            buffer.add(*_transition(k))
        return buffer

    a, b, c = filled(3).sample(16), filled(3).sample(16), filled(4).sample(16)
    assert torch.equal(a.obs, b.obs) and not torch.equal(a.obs, c.obs)
    assert (a.obs.shape, a.action.shape, a.reward.shape) == ((16, 3), (16, 2), (16,))
    assert (a.next_obs.shape, a.done.shape, a.costs.shape) == ((16, 3), (16,), (16, 2))
    assert all(t.dtype == torch.float32 for t in (a.obs, a.action, a.reward, a.done, a.costs))
    assert a.cost_names == ("collision", "jerk")
    assert torch.allclose(a.cost("collision"), 0.1 * a.reward)  # stored by name
    assert torch.equal(a.cost_dict()["jerk"], torch.ones(16))
    assert torch.equal(a.done, (a.reward % 4 == 0).float())  # terminated only
    with pytest.raises(KeyError, match="red_light"):
        a.cost("red_light")
    with pytest.raises(KeyError, match="jerk"):
        filled(0).add(np.zeros(3), np.zeros(2), 0.0, np.zeros(3), False, {"collision": 0.0})
    with pytest.raises(ValueError, match="reward"):
        Batch(a.obs, a.action, a.reward[:3], a.next_obs, a.done, a.costs, a.cost_names)


def test_replay_state_dict_round_trip_continues_the_same_samples():
    buffer = ReplayBuffer(20, 3, 2, cost_names=("collision", "jerk"), seed=8)
    for k in range(12):
        buffer.add(*_transition(k))
    buffer.sample(4)
    state = buffer.state_dict()
    restored = ReplayBuffer(20, 3, 2, cost_names=("collision", "jerk"), seed=0)
    restored.load_state_dict(state)
    assert torch.equal(buffer.sample(8).obs, restored.sample(8).obs)
    buffer.add(*_transition(99))
    restored.add(*_transition(99))
    assert _differences(buffer.state_dict(), restored.state_dict()) == []


def test_action_scaler_maps_bounds_to_unit_box_for_arrays_and_tensors():
    scaler = ActionScaler([-0.5, -6.0], [0.5, 3.0])
    bounds = np.array([[-0.5, -6.0], [0.5, 3.0], [0.0, -1.5]])
    assert np.allclose(scaler.to_unit(bounds), [[-1, -1], [1, 1], [0, 0]])
    tensor = torch.tensor(bounds, dtype=torch.float32)
    assert torch.allclose(scaler.from_unit(scaler.to_unit(tensor)), tensor)
    with pytest.raises(ValueError, match="below"):
        ActionScaler([1.0], [1.0])


def test_the_centred_action_map_sends_unit_zero_to_no_steering_and_no_acceleration():
    # The ego's box: [-0.6, 0.6] rad/s x [-11, 4] m/s^2. Affine, unit 0 brakes at -3.5.
    low, high = [-0.6, -11.0], [0.6, 4.0]
    affine, centred = ActionScaler(low, high), ActionScaler(low, high, centre=[0.0, 0.0])
    assert affine.from_unit(np.zeros(2)).tolist() == [0.0, -3.5]
    assert centred.from_unit(np.zeros(2)).tolist() == [0.0, 0.0]
    # Both ends and both halves, piecewise linear, for arrays and tensors, and the inverse.
    units = np.array([[-1.0, -1.0], [1.0, 1.0], [-0.5, -0.5], [0.5, 0.5]])
    expected = [[-0.6, -11.0], [0.6, 4.0], [-0.3, -5.5], [0.3, 2.0]]
    assert np.allclose(centred.from_unit(units), expected)
    tensor = torch.tensor(expected, dtype=torch.float32)
    assert torch.allclose(centred.to_unit(tensor), torch.tensor(units, dtype=torch.float32))
    assert centred.to_unit(np.array([0.0, 0.0])).tolist() == [0.0, 0.0]
    with pytest.raises(ValueError, match="centre"):
        ActionScaler(low, high, centre=[0.0, 5.0])
    # An untrained SAC actor with the centred map: its deterministic acceleration is near 0.
    sac = SAC(4, low, high, SACConfig(hidden_sizes=(16, 16), action_map="centred"))
    obs = torch.zeros(64, 4)
    accel = sac.scaler.from_unit(sac.actor.act(obs))[:, 1]
    assert accel.abs().max() < 1.0
    with pytest.raises(ValueError, match="action_map"):
        SACConfig(action_map="polar")  # type: ignore[arg-type]


def test_running_normalizer_matches_the_statistics_of_all_data_seen():
    rng = np.random.default_rng(0)
    data = rng.normal(3.0, [1.0, 5.0], size=(1000, 2))
    normalizer = RunningNormalizer(2)
    for chunk in np.array_split(data, 7):
        normalizer.update(chunk)
    assert np.allclose(normalizer.mean.numpy(), data.mean(axis=0))
    assert np.allclose(normalizer.var.numpy(), data.var(axis=0))
    out = normalizer(torch.tensor(data, dtype=torch.float32))
    assert torch.allclose(out.mean(dim=0), torch.zeros(2), atol=1e-4)
    assert torch.allclose(out.std(dim=0, unbiased=False), torch.ones(2), atol=1e-4)
    identity = RunningNormalizer(2, enabled=False)
    identity.update(data)
    assert torch.equal(identity(torch.tensor(data)), torch.tensor(data))


def test_config_validation_names_the_field():
    with pytest.raises(ValueError, match="gamma"):
        SACConfig(gamma=1.5)
    with pytest.raises(ValueError, match="cost_budgets"):
        CSACConfig(cost_budgets={"collision": -1.0})
    with pytest.raises(ValueError, match="cost_target_members"):
        CSACConfig(ensemble_size=3, cost_target_members=4)
    with pytest.raises(ValueError, match="loss"):
        BCConfig(loss="huber")  # type: ignore[arg-type]
    assert CSACConfig().cost_names == COST_CHANNELS


# ---------------------------------------------------------------------------------------
# Invariants
# ---------------------------------------------------------------------------------------


def test_agent_constants_match_the_environment():
    from arcrl_sumo.contract import REWARD_TERMS
    from arcrl_sumo.env.rewards import costs, rewards

    quiet = SimpleNamespace(
        collision_with=(), road_departure=False, red_light=False, completed=False
    )
    step_costs = costs(quiet, math.inf, (0.0, 0.0))  # the env's cost channels on a quiet step
    assert tuple(step_costs) == COST_CHANNELS
    world = SimpleNamespace(events=quiet, speed_limit_mps=10.0, ego=SimpleNamespace(vx_mps=5.0))
    assert tuple(rewards(world, 0.25, (0.0, 0.0))) == REWARD_TERMS


# ---------------------------------------------------------------------------------------
# n-step targets and the BC term of a warm start
# ---------------------------------------------------------------------------------------


def test_an_n_step_batch_bootstraps_with_gamma_to_its_horizon():
    agent = SAC(2, LOW, HIGH, SACConfig(**SMALL, seed=3))
    rng = np.random.default_rng(0)
    obs, next_obs = rng.normal(size=(2, 4, 2)).astype(np.float32)
    batch = Batch(
        obs=torch.from_numpy(obs),
        action=torch.tensor([[0.5], [-1.0], [1.5], [0.0]]),
        reward=torch.tensor([1.0, 2.0, -1.0, 0.5]),
        next_obs=torch.from_numpy(next_obs),
        done=torch.tensor([0.0, 0.0, 1.0, 0.0]),
        costs=torch.zeros(4, 0),
        horizon=torch.tensor([1.0, 3.0, 2.0, 5.0]),
    )
    discount = batch.discount(0.9)
    assert discount.tolist() == pytest.approx([0.9, 0.729, 0.81, 0.59049])
    # The agent's target, recomputed from the same draw of next actions.
    generator = torch.Generator().manual_seed(0)
    generator.set_state(agent.generator.get_state())
    with torch.no_grad():
        x_next = agent.obs_normalizer(batch.next_obs)
        next_action, next_log_pi = agent.actor.sample(x_next, generator)
        next_q = agent.critic_target(x_next, next_action).min(dim=0).values
        soft = next_q - agent.alpha * next_log_pi
    expected = batch.reward + discount * (1 - batch.done) * soft
    one_step = batch.reward + 0.9 * (1 - batch.done) * soft
    stats = agent.update(batch)
    assert stats["target_q"] == pytest.approx(float(expected.mean()), rel=1e-5)
    assert stats["target_q"] != pytest.approx(float(one_step.mean()), rel=1e-3)


def test_replay_keeps_the_horizon_and_reads_old_checkpoints_as_one_step():
    buffer = ReplayBuffer(10, 3, 2, cost_names=("collision", "jerk"), seed=1)
    for k in range(4):
        buffer.add(*_transition(k), horizon=k + 1)
    state = buffer.state_dict()
    assert state["horizon"].tolist() == [1.0, 2.0, 3.0, 4.0]
    assert buffer.batch_at(np.array([3, 0])).horizon.tolist() == [4.0, 1.0]
    old = {k: v for k, v in state.items() if k != "horizon"}
    restored = ReplayBuffer(10, 3, 2, cost_names=("collision", "jerk"), seed=0)
    restored.load_state_dict(old)
    assert restored.batch_at(np.arange(4)).horizon.tolist() == [1.0] * 4


def test_the_bc_term_pulls_the_actor_to_the_demonstrations_and_fades_out():
    with pytest.raises(ValueError, match="bc_weight: needs demonstrations"):
        SACConfig(bc_weight=1.0)
    config = SACConfig(**SMALL, init="bc", bc_weight=1.0, bc_decay_updates=300, seed=4)
    assert [config.bc_weight_at(k) for k in (0, 150, 300, 400)] == [1.0, 0.5, 0.0, 0.0]
    # Replay of random actions with reward 1: Q grows; nothing in it prefers any action.
    buffer = ReplayBuffer(2000, 2, 1, seed=0)
    rng = np.random.default_rng(1)
    obs = rng.uniform(-1, 1, (2000, 2)).astype(np.float32)
    buffer.add_batch(
        obs,
        rng.uniform(-2, 2, (2000, 1)).astype(np.float32),
        np.ones(2000, np.float32),
        obs,
        np.zeros(2000, bool),
    )
    # The demonstrator always commands 1.5 (unit 0.75).
    demo_obs = torch.from_numpy(rng.uniform(-1, 1, (256, 2)).astype(np.float32))
    demo_action = torch.full((256, 1), 1.5)
    cloned, plain = SAC(2, LOW, HIGH, config), SAC(2, LOW, HIGH, config)
    errors = []
    for _ in range(200):
        stats = cloned.update(buffer.sample(64), (demo_obs, demo_action))
        errors.append(stats["bc_mse"])
        plain.update(buffer.sample(64))
    assert errors[-1] < 0.5 * errors[0]
    gap = {
        name: float(np.abs(agent.act(demo_obs.numpy(), deterministic=True) - 1.5).mean())
        for name, agent in (("cloned", cloned), ("plain", plain))
    }
    assert gap["cloned"] < 0.5 * gap["plain"], gap
    # Past the decay the term is gone: no statistics, no demonstrations needed.
    for _ in range(101):
        stats = cloned.update(buffer.sample(64), (demo_obs, demo_action))
    assert "bc_mse" not in stats and cloned.config.bc_weight_at(cloned.updates) == 0.0


def test_the_demonstration_sampler_is_seeded_and_resumes_its_draws():
    from arcrl_sumo.agents import DemonstrationSampler

    obs = np.arange(20, dtype=np.float32).reshape(10, 2)
    action = np.arange(10, dtype=np.float32).reshape(10, 1)
    sampler = DemonstrationSampler(obs, action, seed=5)
    first_obs, first_action = sampler.sample(6)
    assert torch.equal(first_obs[:, 0] / 2, first_action[:, 0])  # pairs stay together
    state = sampler.state_dict()
    expected = sampler.sample(4)[1]
    restored = DemonstrationSampler(obs, action, seed=0)
    restored.load_state_dict(state)
    assert torch.equal(restored.sample(4)[1], expected)
    with pytest.raises(ValueError, match="for 10 demonstrations"):
        DemonstrationSampler(obs[:5], action[:5]).load_state_dict(state)
