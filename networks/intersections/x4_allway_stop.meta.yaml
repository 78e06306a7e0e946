category: intersections
description: 4-leg all-way stop, 1-lane roads
