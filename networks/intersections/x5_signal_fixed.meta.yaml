category: intersections
description: 5-leg fixed-time signal, 2-lane main road and three 1-lane legs
