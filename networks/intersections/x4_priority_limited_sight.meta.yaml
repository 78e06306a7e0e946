category: intersections
description: 4-leg priority junction, minor approaches see foes only 1 m before the line
sight_distance_m: 25.0
