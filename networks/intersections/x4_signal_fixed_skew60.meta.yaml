category: intersections
description: 4-leg fixed-time signal, minor road crossing at 60 deg
