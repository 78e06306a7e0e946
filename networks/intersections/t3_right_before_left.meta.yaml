category: intersections
description: T-junction uncontrolled, right before left
