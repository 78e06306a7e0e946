category: intersections
description: 4-leg fixed-time signal, 1 lane on every approach, 50 km/h
