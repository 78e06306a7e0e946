category: intersections
description: Offset T pair 40 m apart, side roads yield
offset_m: 40.0
