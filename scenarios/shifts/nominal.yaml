# The nominal "shift": nothing changes. apply_shift(family, "nominal") returns the family
# as it is, so nominal results sit in the same tables as the shifted ones.
name: nominal
description: No distribution shift; the family's own conditions hold throughout.
intensity: 0.0
at_step: null             # nothing switches mid-episode
