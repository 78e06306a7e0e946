category: intersections
description: 5-leg all-way stop
