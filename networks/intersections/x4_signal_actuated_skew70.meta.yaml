category: intersections
description: 4-leg actuated signal, minor road crossing at 70 deg
