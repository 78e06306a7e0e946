category: intersections
description: T-junction, fixed-time signal, left-turn pocket into the side road (protected left)
