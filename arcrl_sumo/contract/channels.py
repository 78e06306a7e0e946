"""The named reward terms and cost channels of every environment step.

The environment's ``info["reward_terms"]`` and ``info["costs"]`` carry exactly these keys, in
this order; the reward is the sum of the terms, each cost channel has its own budget.
"""

from __future__ import annotations

REWARD_TERMS = ("progress", "speed", "lawful", "comfort", "completion")
"""Reward terms (``info["reward_terms"]``); the reward is their sum."""

COST_CHANNELS = ("collision", "road_departure", "red_light", "jerk")
"""Cost channels (``info["costs"]``): collision incl. low TTC, road departure, red-light
running, excessive jerk."""
