"""arcrl_sumo: SUMO co-simulation platform for risk-constrained adaptive RL in driving."""

import gymnasium

ENV_ID = "arcrl_sumo/Drive-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="arcrl_sumo.env:DriveEnv")
