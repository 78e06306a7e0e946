# About an hour on a 2-core laptop: enough for the costs and the multipliers to move and
# for the learning curves to separate from a random policy; far from convergence.
profile: small
description: About an hour on a 2-core laptop (2 workers).
env_steps: 60000
workers: 2
steps_per_collect: 500
random_steps: 5000
updates_per_step: 0.25
learner_threads: 2         # both cores on the updates (the workers idle meanwhile)
batch_size: 256
replay_capacity: 200000
hidden: [256, 256]
checkpoint_every: 10000
families: {nominal-urban: 0.5, dense-highway: 0.3, adverse-weather: 0.2}
towns: []                  # empty: every network of the families' categories
bc_demo_steps: 40000
bc_epochs: 30
bc_noise_std: [0.1, 0.5]   # DART: noise on the executed expert action, clean labels
seeds: [0]
eval_episodes_per_family: 25    # 100 episodes per policy
eval_expected_duration: about 1-2 hours per policy with 2 workers
# The context methods (arcrl, latent) train on randomised contexts (drsac's distribution,
# experiments/domain-randomisation.yaml) with the intensity cut at an outcome-driven level:
# at this profile's ~30 training episodes, trials of 5 episodes let the level rise at most
# twice (0.5 -> 1.0). Their BC demonstrations are recorded over the whole range.
context_curriculum: {start: 0.5, step: 0.25, window: 5, trials: 3, completion: 0.92}
# Every method learns a bounded correction to the observation-only base driver (the
# README's "Action interfaces" says why: with raw actions, SAC and CSAC completed no route
# at this budget (measured in issue 22), the residual keeps the car on the road from the
# first step). The 0.5 s
# filter keeps a full-range flip of the correction (4 m/s^2) below the jerk channel's
# 8 m/s^3 (0.38 m/s^2 a cycle): exploration alone never trips it (with 0.15 s, measured,
# the first 10,000 steps cost 0.14-0.24 jerk a step against a budget of 0.025).
action: {kind: residual, steer_rate_radps: 0.15, accel_mps2: 2.0, time_constant_s: 0.5}
agent:
  # Temperature on the reward's scale (progress is ~0.05 a step), a 10 s horizon, the
  # multi-head cost critic, multipliers that fall as fast as they rise, capped on the
  # reward's scale. Budgets per 6,000 steps, 1.5x what the drivers cost on this profile's
  # training episodes (`arcrl budgets --profile small --controller base|expert --steps
  # 20000`: base jerk 594, expert jerk 172, expert collision incl. TTC risk 3.3). A jerk
  # budget below the base's own (150, the first try) made the policy cancel the base's
  # acceleration and stand (14 of 30 intersection routes stuck).
  csac:
    gamma: 0.995
    initial_alpha: 0.01
    cost_critic: heads
    lambda_update: normalised
    lambda_lr: 0.05
    lambda_max: 10.0
    cost_budgets: {collision: 6.0, road_departure: 0.5, red_light: 0.5, jerk: 900.0}
    # Warm start from the DART demonstrations (the actor, its normaliser, the replay), a
    # constant BC term (TD3+BC's weight) and 5-step returns. Measured (issue 22): with the
    # BC term fading out over 10,000 updates, 24 of 30 held-out intersection routes; kept
    # constant, 44 of 45 intersections and 26 of 55 towns on 100 held-out episodes.
    init: bc
    bc_weight: 0.4
    bc_decay_updates: 0
    n_step: 5
  # ARCRL and the latent-context baseline: CSAC's settings above (the same budgets, BC warm
  # start, BC term and returns), plus the context (and ARCRL's experts and uncertainty
  # scaling) at their defaults (arcrl_sumo/agents/common.py).
  arcrl: &context
    gamma: 0.995
    initial_alpha: 0.01
    cost_critic: heads
    lambda_update: normalised
    lambda_lr: 0.05
    lambda_max: 10.0
    cost_budgets: {collision: 6.0, road_departure: 0.5, red_light: 0.5, jerk: 900.0}
    init: bc
    bc_weight: 0.4
    bc_decay_updates: 0
    n_step: 5
  latent: *context
  # PPO-Lagrangian with the same budgets and warm start (its BC term is on the unit action
  # scale: PPO's loss has no critic scale to multiply by).
  ppo:
    gamma: 0.995
    lagrangian: true
    cost_budgets: {collision: 6.0, road_departure: 0.5, red_light: 0.5, jerk: 900.0}
    init: bc
    bc_weight: 0.4
  sac: {gamma: 0.995, initial_alpha: 0.01}
  drsac: {gamma: 0.995, initial_alpha: 0.01}
