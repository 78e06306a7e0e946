category: intersections
description: 4-leg priority junction, 2-lane major with left-turn pockets
