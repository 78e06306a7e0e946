category: towns
description: 'Old town: a 2 x 2 km core of 110 m blocks (30 km/h, one lane, right-before-left, several
  one-way streets) on hills up to 18 m, ringed by 50 km/h signalised boulevards, inside a 400 m grid of
  40 km/h collectors; 5.6 x 5.6 km.'
