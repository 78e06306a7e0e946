category: intersections
description: T-junction, side road yields, 2-lane major
