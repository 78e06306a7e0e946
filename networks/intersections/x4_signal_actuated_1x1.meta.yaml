category: intersections
description: 4-leg actuated signal, 1 lane on every approach
