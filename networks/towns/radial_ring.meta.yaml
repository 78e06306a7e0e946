category: towns
description: 'Radial-ring city 8.4 km across: 8 concentric ring roads (radius 0.3 to 4.2 km, 70 km/h outer
  ring) and radial spokes that multiply outwards; fixed-time signals where spokes cross rings, priority
  T-junctions where new spokes start; a 35 m hill at the centre.'
