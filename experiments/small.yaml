# About an hour on a 2-core laptop: enough for the costs and the multipliers to move and
# for the learning curves to separate from a random policy; far from convergence.
profile: small
description: About an hour on a 2-core laptop (2 workers).
env_steps: 60000
workers: 2
steps_per_collect: 500
random_steps: 5000
updates_per_step: 0.25
batch_size: 256
replay_capacity: 200000
hidden: [256, 256]
checkpoint_every: 10000
families: {nominal-urban: 0.5, dense-highway: 0.3, adverse-weather: 0.2}
towns: []                  # empty: every network of the families' categories
bc_demo_steps: 40000
bc_epochs: 30
seeds: [0]
eval_episodes_per_family: 25    # 100 episodes per policy
eval_expected_duration: about 1-2 hours per policy with 2 workers
