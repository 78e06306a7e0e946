# Adverse weather: wet to icy roads (tyre-road friction 0.38-0.82), rain and reduced
# visibility, in towns and on highways. Drivers and sensor corruption stay nominal; the
# rain intensity is what the sensor models respond to.
family: adverse-weather
description: Towns and highways at friction 0.38-0.82 in rain with reduced visibility.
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
  train_profiles: {nominal: 0.7, cautious: 0.3, aggressive: 1.0}
  eval_profiles: {nominal: 0.7, cautious: 0.3, aggressive: 1.0}
  aggressive_probability: {low: 0.05, high: 0.15}

weather:
  friction: {low: 0.38, high: 0.82}          # the adverse band of the shift grid
  visibility_m: {low: 80, high: 600}         # heavy rain / spray to light rain
  rain_intensity: {low: 0.3, high: 1.0}

sensors:
  camera_dropout: {low: 0.0, high: 0.0}
  camera_luminance: {low: 1.0, high: 1.0}
  camera_blur: {low: 0.0, high: 0.0}
  lidar_dropout_scale: {low: 0.0, high: 0.0}

shift:
  name: weather
  at_step: null             # adverse from the start (a training family as well)

episode:
  time_limit_s: 1500.0      # slower driving on a slippery road
  warmup_s: 60.0
