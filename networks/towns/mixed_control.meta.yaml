category: towns
description: 'Mixed control over 5.4 x 5.4 km: 270 m grid where each junction is drawn from fixed-time
  signal, actuated signal, priority, priority-stop, all-way stop and right-before-left; 50 km/h arterials
  every 4 blocks, 40 km/h collectors between.'
