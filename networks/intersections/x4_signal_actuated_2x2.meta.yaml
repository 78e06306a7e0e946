category: intersections
description: 4-leg actuated signal, 2 lanes on every approach
