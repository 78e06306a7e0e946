category: highways
description: Straight 3 km motorway, 3 lanes each way at 120 km/h, with a 1-lane 70 km/h on-ramp joining
  tangentially at 1.3 km and a 250 m acceleration lane that then ends; the mirror off-ramp serves the
  other carriageway; 50 km/h local road on a bridge.
mainline_length_m: 3000.0
lanes_per_direction: 3
speed_kmh: 120
ramp_speed_kmh: 70
merge_station_m: 1300.0
acceleration_lane_m: 250.0
ramp_length_m: 460.2
ramp_parallel_m: 150.0
local_road_x_m: 867.1
merge_edges:
  mainline: west_end_merge_e
  ramp: local_s_merge_e
  accel: merge_e_taper_e
