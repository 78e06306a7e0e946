category: intersections
description: 4-leg priority junction, minor road crossing at 60 deg
