# Nominal urban driving: the reference conditions every shift is compared against.
# Towns and single intersections, dry road, ordinary drivers, clean sensors, no shift.
# Ranges are uniform {low, high}; units are in the field names (km, veh/h, m, s).
family: nominal-urban
description: Towns and intersection layouts on a dry road with ordinary drivers and clean sensors.
categories: [towns, intersections]
networks: []                      # empty: every registered town and intersection layout

route:
  # Towns (the first category): the paper's 1.8-7.4 km routes with 6-31 controlled
  # interactions for evaluation; shorter training segments with at least one interaction.
  eval_length_km: {low: 1.8, high: 7.4}
  train_length_km: {low: 0.4, high: 2.0}
  interactions: {low: 6, high: 31}
  train_interactions: {low: 1, high: 31}
  by_category:
    # A single junction's routes are 0.2-0.6 km and cross it once (or twice).
    intersections:
      eval_length_km: {low: 0.35, high: 0.65}
      train_length_km: {low: 0.2, high: 0.65}
      interactions: {low: 1, high: .inf}

demand:
  urban_veh_per_h_per_approach: {low: 420, high: 1180}   # the paper's whole urban range
  vehicle_mix: {car: 0.85, van: 0.08, truck: 0.04, bus: 0.03}

behaviour:
  # Nominal families may evaluate on the training profiles.
  train_profiles: {nominal: 0.8, cautious: 0.2}
  eval_profiles: {nominal: 0.8, cautious: 0.2}
  aggressive_probability: {low: 0.0, high: 0.0}          # no aggressive drivers

weather:
  friction: {low: 0.95, high: 1.05}                      # dry asphalt
  visibility_m: {low: 2000, high: 10000}
  rain_intensity: {low: 0.0, high: 0.0}

sensors:                                                 # clean perception
  camera_dropout: {low: 0.0, high: 0.0}
  camera_luminance: {low: 1.0, high: 1.0}
  camera_blur: {low: 0.0, high: 0.0}
  lidar_dropout_scale: {low: 0.0, high: 0.0}

shift:
  name: nominal
  at_step: null                                          # nothing changes mid-episode

episode:
  time_limit_s: 1800.0      # 7.4 km at a 4.1 m/s congested-urban average (15 km/h)
  warmup_s: 60.0            # background traffic fills the network before the ego enters
