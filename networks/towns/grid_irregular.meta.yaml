category: towns
description: 'Irregular grid over 5.4 x 5 km: block sides 180 to 420 m, jittered junctions, 8% of local
  links missing; 60 km/h arterials with actuated signals, 40 km/h collectors with priority junctions,
  30 km/h local streets.'
