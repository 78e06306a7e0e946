category: highways
description: 'Curved 3.25 km motorway, 2 lanes each way at 100 km/h: alternating left/right curves of
  1500, 700, 450 and 900 m radius with 100 m clothoid transitions, shape points every 25 m, rolling elevation
  within +/-11 m (grades up to 3.8%).'
mainline_length_m: 3250.0
lanes_per_direction: 2
speed_kmh: 100
curve_radii_m:
- 1500.0
- 700.0
- 450.0
- 900.0
transition_length_m: 100.0
max_grade_pct: 3.75
