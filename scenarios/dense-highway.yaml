# Dense highway interaction: merges, weaving and lane drops in heavy traffic with a mix
# of nominal, cautious and aggressive drivers. Dry road, clean sensors, no shift.
family: dense-highway
description: Highway geometries at 30-46 veh/km/lane with a nominal / aggressive driver mix.
categories: [highways]
networks: []

route:
  # The library's highways are 3.0-3.3 km long per carriageway (up to 4.9 km with ramps),
  # so evaluation routes cover 1.8-3.2 km: every geometry can produce them.
  eval_length_km: {low: 1.8, high: 3.2}
  train_length_km: {low: 0.4, high: 2.0}
  interactions: {low: 0, high: .inf}         # merges and diverges where the geometry has them

demand:
  highway_density_veh_per_km_per_lane: {low: 30, high: 46}   # upper half of 12-46: dense
  vehicle_mix: {car: 0.75, van: 0.10, truck: 0.13, bus: 0.02}

behaviour:
  # Weights are relative within the aggressive and the non-aggressive group; the
  # aggressive probability decides between the groups.
  train_profiles: {nominal: 0.7, cautious: 0.3, aggressive: 1.0}
  eval_profiles: {nominal: 0.7, cautious: 0.3, aggressive: 1.0}
  aggressive_probability: {low: 0.10, high: 0.35}

weather:
  friction: {low: 0.95, high: 1.05}
  visibility_m: {low: 2000, high: 10000}
  rain_intensity: {low: 0.0, high: 0.0}

sensors:
  camera_dropout: {low: 0.0, high: 0.0}
  camera_luminance: {low: 1.0, high: 1.0}
  camera_blur: {low: 0.0, high: 0.0}
  lidar_dropout_scale: {low: 0.0, high: 0.0}

shift:
  name: nominal
  at_step: null

episode:
  time_limit_s: 600.0       # 3.2 km in stop-and-go at 6 m/s, with margin
  warmup_s: 60.0
