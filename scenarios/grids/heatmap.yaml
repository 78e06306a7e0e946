# Shift-intensity heatmap: friction x aggressive-driver probability (x camera dropout).
# Each cell is the combined shift with these three quantities pinned (every episode of the
# cell has exactly these values), held-out drivers in evaluation, and everything else from
# the family it is applied to (apply_cell). Values: multiples of 0.01, increasing.
description: Friction over the adverse band against 5-45 % aggressive drivers, clean and 35 % camera dropout.
friction: [0.38, 0.49, 0.60, 0.71, 0.82]          # SPEC adverse band 0.38-0.82 (1.0: dry)
aggressive_probability: [0.05, 0.15, 0.25, 0.35, 0.45]  # SPEC band 0.05-0.45
camera_dropout: [0.0, 0.35]                       # SPEC band 0-0.35; optional axis
