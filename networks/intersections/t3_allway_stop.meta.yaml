category: intersections
description: T-junction all-way stop
