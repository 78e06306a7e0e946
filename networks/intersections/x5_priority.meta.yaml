category: intersections
description: 5-leg priority junction, 2-lane main road, three yielding legs
