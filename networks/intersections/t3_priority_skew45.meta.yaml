category: intersections
description: T-junction, side road at 45 deg yields
