category: intersections
description: 4-leg fixed-time signal, 3-lane 60 km/h major and 2-lane minor, left-turn pockets with protected
  left phases
