category: highways
description: 'Straight 3.3 km motorway at 120 km/h: a 450 m weaving section (on-ramp, auxiliary lane,
  off-ramp; 70 km/h ramps to two bridged 50 km/h local roads) on both carriageways, then 3 lanes drop
  to 2 (rightmost lane ends) 500 m before each end.'
mainline_length_m: 3300.0
lanes_per_direction: 3
speed_kmh: 120
ramp_speed_kmh: 70
weaving_length_m: 450.0
weaving_stations_m:
- 1425.0
- 1875.0
lane_drop_station_m: 2800.0
ramp_length_m: 460.2
local_road_x_m:
- 992.1
- 2307.9
weaving_edges:
  eastbound: weave_in_e_weave_out_e
  westbound: weave_out_w_weave_in_w
