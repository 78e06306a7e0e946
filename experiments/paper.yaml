# The paper's budget: 1.2 M environment steps per method and seed, 5 training seeds.
# Meant for a Ray cluster (--backend ray --address ...); days on a laptop.
profile: paper
description: The paper's 1.2 M environment steps x 5 seeds (a Ray cluster).
env_steps: 1200000
workers: 32
steps_per_collect: 500
random_steps: 20000
updates_per_step: 1.0
batch_size: 256
replay_capacity: 1000000
hidden: [256, 256]
checkpoint_every: 50000
families: {nominal-urban: 0.4, dense-highway: 0.3, adverse-weather: 0.3}
towns: []
bc_demo_steps: 400000
bc_epochs: 50
seeds: [0, 1, 2, 3, 4]
eval_episodes_per_family: 3000  # the paper's 12,000 evaluation episodes per policy
eval_expected_duration: days on a laptop; hours on a 64-core Ray cluster
