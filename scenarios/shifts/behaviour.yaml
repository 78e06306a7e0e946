# Behaviour shift: background traffic switches to driver profiles never seen in training
# (scenarios/behaviours.yaml, split: eval) with up to 45 % aggressive drivers. Training
# episodes keep the family's training profiles.
name: behaviour
description: Held-out driver profiles (hesitant, erratic, tailgater), up to 45 % aggressive, from step 400.
intensity: 1.0
at_step: 400

behaviour:
  eval_profiles: {hesitant: 0.4, erratic: 0.6, tailgater: 1.0}   # held-out only (checked)
  aggressive_probability: {low: 0.05, high: 0.45}                # the whole grid axis
