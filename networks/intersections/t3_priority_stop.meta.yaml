category: intersections
description: T-junction, side road stops (priority-stop)
