category: intersections
description: Two-lane roundabout, 4 two-lane legs, radius 25 m
radius_m: 25.0
