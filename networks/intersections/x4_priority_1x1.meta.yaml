category: intersections
description: 4-leg priority junction, 1-lane roads, minor road yields
