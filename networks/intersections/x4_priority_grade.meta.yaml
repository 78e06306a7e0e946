category: intersections
description: 4-leg priority junction on a slope (+14 m to -10 m)
