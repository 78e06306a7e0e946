category: towns
description: 'Suburbs over 6 x 6 km: 2-lane 70 km/h arterials on a 1.2 km grid meeting at roundabouts
  (two-lane where both arterials are), 40 km/h collectors every 300 m with stop signs at arterials and
  all-way stops among themselves.'
