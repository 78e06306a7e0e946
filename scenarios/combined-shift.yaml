# Combined shift: unseen driver behaviour (held-out profiles) plus camera and lidar
# corruption plus adverse friction, switched on unannounced at step 400 (20 s into the
# ego's drive at 20 Hz). Training episodes of this family use the training profiles.
family: combined-shift
description: Unseen traffic behaviour with camera and lidar corruption on adverse roads, from step 400.
categories: [towns, highways]
networks: []

route:
  eval_length_km: {low: 1.8, high: 7.4}      # towns
  train_length_km: {low: 0.4, high: 2.0}
  interactions: {low: 6, high: 31}
  train_interactions: {low: 1, high: 31}
  by_category:
    highways:
      eval_length_km: {low: 1.8, high: 3.2}
      train_length_km: {low: 0.4, high: 2.0}
      interactions: {low: 0, high: .inf}

demand:
  urban_veh_per_h_per_approach: {low: 420, high: 1180}
  highway_density_veh_per_km_per_lane: {low: 12, high: 46}
  vehicle_mix: {car: 0.82, van: 0.09, truck: 0.07, bus: 0.02}

behaviour:
  train_profiles: {nominal: 0.6, cautious: 0.4, aggressive: 1.0}
  # Held-out profiles only (checked): the behaviour part of the shift.
  eval_profiles: {hesitant: 0.4, erratic: 0.6, tailgater: 1.0}
  aggressive_probability: {low: 0.05, high: 0.45}   # the whole shift-grid axis

weather:
  friction: {low: 0.38, high: 0.82}
  visibility_m: {low: 150, high: 1000}
  rain_intensity: {low: 0.2, high: 0.8}

sensors:
  camera_dropout: {low: 0.05, high: 0.35}    # frame loss, up to the grid's 35 %
  camera_luminance: {low: 0.35, high: 0.85}  # attenuated
  camera_blur: {low: 0.1, high: 0.6}         # localised blur
  lidar_dropout_scale: {low: 0.2, high: 0.8} # range-dependent dropout

shift:
  name: combined
  at_step: 400

episode:
  time_limit_s: 1500.0
  warmup_s: 60.0
