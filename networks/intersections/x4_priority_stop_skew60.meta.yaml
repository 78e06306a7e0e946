category: intersections
description: 4-leg priority-stop junction, minor road at 60 deg
