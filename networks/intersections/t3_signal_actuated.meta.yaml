category: intersections
description: T-junction, actuated signal, 2-lane major, 1-lane side road
