category: intersections
description: Single-lane roundabout, 3 legs, radius 15 m
radius_m: 15.0
