# Randomisation distribution of domain-randomised SAC (drsac): each training episode draws
# a shift and an intensity from these, so the policy sees friction, behaviour and sensor
# corruption during training (the held-out evaluation profiles stay unseen: a shifted
# family's training split keeps the training profiles).
shifts: {nominal: 0.2, weather: 0.3, behaviour: 0.2, sensor: 0.3}
intensity: {low: 0.0, high: 1.0}
