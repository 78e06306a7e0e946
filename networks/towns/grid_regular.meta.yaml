category: towns
description: Regular 250 m street grid over 5 x 5 km; 2-lane 50 km/h arterials every 1 km with fixed-time
  signals where they cross; 30 km/h local streets, right-before-left among themselves and yielding to
  arterials.
