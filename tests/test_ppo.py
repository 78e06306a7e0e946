"""PPO against known answers: GAE at lambda 0 and 1 in closed form, episode ends and
truncation, the clipped surrogate learning a point mass, the Lagrangian multipliers, and a
checkpoint that resumes bitwise. Real torch, small networks, one thread."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from test_agents import HIGH, LOW, PointMass, _evaluate

from arcrl_sumo.agents.ppo import PPO, PPOConfig, Rollout, gae


@pytest.fixture(autouse=True)
def _one_thread():
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def test_gae_is_the_td_residual_at_lambda_0_and_the_return_to_go_at_lambda_1():
    rng = np.random.default_rng(0)
    reward, value, next_value = rng.normal(size=(3, 6))
    terminated = np.array([0, 0, 1, 0, 0, 0], float)
    ends = np.array([0, 0, 1, 0, 0, 1], float)  # an episode ends at 2; the round at 5
    discount = np.full(6, 0.9)
    next_value[[0, 1, 3, 4]] = value[[1, 2, 4, 5]]  # V(s'_t) is V(s_(t+1)) inside an episode
    td = reward + 0.9 * (1 - terminated) * next_value - value
    assert np.allclose(gae(reward, value, next_value, terminated, ends, discount, 0.0), td)
    # lambda 1: the discounted rewards to the episode's end, bootstrapped where it is cut
    full = gae(reward, value, next_value, terminated, ends, discount, 1.0)
    first = reward[0] + 0.9 * reward[1] + 0.81 * reward[2] - value[0]  # terminated at 2
    last = reward[3] + 0.9 * reward[4] + 0.81 * (reward[5] + 0.9 * next_value[5]) - value[3]
    assert full[0] == pytest.approx(first) and full[3] == pytest.approx(last)


def _train(agent: PPO, env: PointMass, rounds: int, steps: int) -> dict:
    obs, stats = env.reset(), {}
    for _ in range(rounds):
        rows = {k: [] for k in ("obs", "action", "reward", "next_obs", "terminated", "ends")}
        episode_cost = []
        for t in range(steps):
            agent.observe(obs)
            action = agent.act(obs)
            nxt, reward, costs, term, trunc = env.step(action)
            episode_cost.append(costs["hazard"])
            done = term or trunc
            for key, value in zip(rows, (obs, action, reward, nxt, term, done or t == steps - 1),
                                  strict=True):  # fmt: skip
                rows[key].append(value)
            obs = env.reset() if done else nxt
        arrays = {k: np.array(v, dtype=np.float32) for k, v in rows.items()}
        costs = np.array(episode_cost, np.float32)[:, None][:, : len(agent.cost_names)]
        rollout = Rollout(*arrays.values(), np.full(steps, agent.config.gamma), costs)
        stats = agent.learn([rollout])
        if agent.cost_names:
            agent.update_lagrange({"hazard": float(np.mean(episode_cost))})
    return stats


def test_ppo_learns_to_reach_the_target_of_a_point_mass():
    rng = np.random.default_rng(0)
    random_return, _ = _evaluate(PointMass("reaching", 123), lambda o: rng.uniform(LOW, HIGH))
    config = PPOConfig(hidden_sizes=(64, 64), batch_size=64, gamma=0.9, lr=1e-3, seed=0)
    agent = PPO(2, LOW, HIGH, config)
    stats = _train(agent, PointMass("reaching", 1), rounds=15, steps=600)
    trained, _ = _evaluate(PointMass("reaching", 123), lambda o: agent.act(o, deterministic=True))
    # Measured -5.1 (random about -16.7, optimal about -1.7, SAC -2.5 in 3,000 steps).
    assert trained > -8.0 > random_return + 8.0, (trained, random_return)
    assert stats["epochs"] == 10 and agent.updates == 15 * 10 * 10
    assert 0.0 < stats["clip_fraction"] < 1.0


def test_the_lagrangian_multiplier_rises_over_budget_and_falls_under_it():
    config = PPOConfig(hidden_sizes=(8,), lagrangian=True, cost_budgets={"hazard": 10.0},
                       expected_episode_steps=30, lambda_lr=0.5, lambda_max=2.0)  # fmt: skip
    agent = PPO(1, LOW, HIGH, config)
    rises = [agent.update_lagrange({"hazard": 1.0})["hazard"] for _ in range(6)]  # 30 > 10
    assert rises == pytest.approx([0.5, 1.0, 1.5, 2.0, 2.0, 2.0])
    assert agent.update_lagrange({"hazard": 0.0})["hazard"] == pytest.approx(1.5)
    assert PPO(1, LOW, HIGH, PPOConfig()).update_lagrange({}) == {}


def test_a_ppo_checkpoint_resumes_bitwise():
    config = PPOConfig(hidden_sizes=(16,), batch_size=32, epochs=2, seed=5)
    a = PPO(2, LOW, HIGH, config)
    _train(a, PointMass("reaching", 2), rounds=2, steps=100)
    b = PPO.from_state_dict(a.state_dict())
    env_a, env_b = PointMass("reaching", 3), PointMass("reaching", 3)
    assert _train(a, env_a, 1, 100) == _train(b, env_b, 1, 100)
    for x, y in zip(a.actor.parameters(), b.actor.parameters(), strict=True):
        assert torch.equal(x, y)
    with pytest.raises(ValueError, match="bc_weight"):
        PPOConfig(bc_weight=0.5)
