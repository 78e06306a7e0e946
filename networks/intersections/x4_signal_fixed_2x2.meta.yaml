category: intersections
description: 4-leg fixed-time signal, 2 lanes on every approach, 50 km/h
