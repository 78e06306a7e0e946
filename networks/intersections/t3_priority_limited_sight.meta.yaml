category: intersections
description: T-junction, side road sees foes only 1 m before the line
sight_distance_m: 25.0
