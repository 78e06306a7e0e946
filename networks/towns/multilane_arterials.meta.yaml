category: towns
description: 'Multi-lane arterials over 6 x 6 km: 3-lane 70 km/h arterials every 750 m with actuated signals
  and exclusive left-turn pockets (protected left phases); 30 km/h local streets every 250 m stop at the
  arterials.'
