category: intersections
description: Y-junction, fixed-time signal, side road at 45 deg
