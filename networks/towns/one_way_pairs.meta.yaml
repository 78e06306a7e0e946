category: towns
description: 'One-way pairs over 5.2 x 5.2 km: a 200 m grid of alternating one-way 2-lane 50 km/h streets,
  signalised where two cross (fixed-time), bounded every 1.2 km by two-way 3-lane 60 km/h avenues with
  signals.'
