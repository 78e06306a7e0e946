category: intersections
description: 4-leg fixed-time signal, 2-lane major and 1-lane minor road
