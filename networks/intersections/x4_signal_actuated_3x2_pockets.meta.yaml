category: intersections
description: 4-leg actuated signal, 3-lane major and 2-lane minor, protected-left pockets
