category: intersections
description: Two-lane roundabout, 5 two-lane legs, radius 30 m
radius_m: 30.0
