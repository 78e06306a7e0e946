category: intersections
description: 4-leg priority junction, 2-lane major, 1-lane minor
