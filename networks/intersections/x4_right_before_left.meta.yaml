category: intersections
description: 4-leg uncontrolled junction, right before left
