category: highways
description: Straight 3 km motorway, 3 lanes each way at 120 km/h, with a 200 m deceleration lane from
  1.5 km and a 1-lane 70 km/h off-ramp diverging tangentially to a 50 km/h local road on a bridge; the
  mirror on-ramp serves the other carriageway.
mainline_length_m: 3000.0
lanes_per_direction: 3
speed_kmh: 120
ramp_speed_kmh: 70
diverge_station_m: 1700.0
deceleration_lane_m: 200.0
ramp_length_m: 460.2
local_road_x_m: 2132.9
diverge_edges:
  decel: taper_e_diverge_e
  ramp: diverge_e_local_s
  mainline: diverge_e_east_end
