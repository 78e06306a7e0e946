category: intersections
description: 5-leg actuated signal
