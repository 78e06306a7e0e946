"""The gymnasium environment and its episode wiring.

- :mod:`.core`: :class:`DriveEnv`, the reset/step loop over the co-simulation;
- :mod:`.observation`: perception and the observation vector;
- :mod:`.rewards`: reward terms and cost channels;
- :mod:`.metrics`: the per-episode endpoints;
- :mod:`.episode`: scenario spec -> co-simulation setup, :class:`EpisodeInfo`.

The environment never imports the controllers: the runner (:mod:`arcrl_sumo.experiment.
episode`) couples them.
"""

from arcrl_sumo.env.core import DriveEnv
from arcrl_sumo.env.episode import EpisodeInfo, EpisodeSource, episode_source, setup_from_spec
from arcrl_sumo.env.metrics import EpisodeMetrics
from arcrl_sumo.env.observation import FRENET_REACH_M, PERCEPTION_MODES

__all__ = [
    "FRENET_REACH_M",
    "PERCEPTION_MODES",
    "DriveEnv",
    "EpisodeInfo",
    "EpisodeMetrics",
    "EpisodeSource",
    "episode_source",
    "setup_from_spec",
]
