category: intersections
description: '4-leg fixed-time signal on a slope: approaches from +14 m to -10 m elevation'
