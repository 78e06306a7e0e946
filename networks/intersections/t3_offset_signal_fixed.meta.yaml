category: intersections
description: Offset T pair 60 m apart on a 2-lane road, both fixed-time signals
offset_m: 60.0
