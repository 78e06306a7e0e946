category: intersections
description: Single-lane roundabout, 5 legs, radius 20 m
radius_m: 20.0
