# CI-sized run: a few minutes on one core. Checks that every part runs end to end (rollouts
# in real SUMO, updates, checkpoints, logs); its numbers mean nothing.
profile: smoke
description: End-to-end check of the training pipeline in a few minutes.
env_steps: 1200            # environment steps over all workers
workers: 1
steps_per_collect: 200     # per worker, between update phases
random_steps: 400          # uniform random actions before the policy acts (SAC family)
updates_per_step: 0.25     # gradient updates per collected environment step
batch_size: 64
replay_capacity: 20000
hidden: [64, 64]
checkpoint_every: 400      # environment steps
families: {nominal-urban: 1.0}
towns: [x4_signal_fixed_1x1]      # the networks TOWN=all trains on in this profile
bc_demo_steps: 600
bc_epochs: 5
seeds: [0]
eval_episodes_per_family: 1     # 4 families x (references + checkpoints)
# The context methods' outcome curriculum, at a size a few episodes move (every finished
# episode is a trial; a completed one raises the level).
context_curriculum: {start: 0.5, step: 0.25, window: 1, trials: 1, completion: 0.0}
eval_expected_duration: a few minutes with 2 workers
