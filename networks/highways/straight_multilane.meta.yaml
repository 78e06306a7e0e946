category: highways
description: Straight 3.6 km motorway, 3 lanes each way at 120 km/h, over a +15 m crest and a -15 m sag
  (grades up to 2.6%); dead ends at both ends for turning around.
mainline_length_m: 3600.0
lanes_per_direction: 3
speed_kmh: 120
elevation_range_m:
- -15.0
- 15.0
max_grade_pct: 2.62
