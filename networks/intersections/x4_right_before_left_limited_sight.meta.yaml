category: intersections
description: 4-leg uncontrolled junction, every approach sees foes only 1 m before the line
sight_distance_m: 25.0
