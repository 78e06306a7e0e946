category: intersections
description: T-junction, fixed-time signal, 2-lane major, 1-lane side road
