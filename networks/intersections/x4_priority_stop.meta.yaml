category: intersections
description: 4-leg junction, minor road stops (priority-stop)
