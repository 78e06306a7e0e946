"""The observation-only base driver: the reference every learnt policy is measured against.

``arcrl simulate --controller base`` and ``arcrl eval-shift --references expert,base``.
It is the expert's driving laws (:mod:`arcrl_sumo.control.expert`) fed by the observation
alone, as a deployed car would be:

- path tracking (Stanley with curvature feed-forward) on the observation's path preview;
- the desired speed: the speed limit, slowed for the preview's curvature;
- IDM car following behind the nearest fused track in the ego's lane;
- signals (red, amber it can stop for), stop signs, and not blocking the box, from the
  observation's stop group.

What it does not have is what only ground truth gives the expert: gap acceptance at
yields from each vehicle's movement through the junction, and the gap check before the
route's lane changes (the path preview's own blend is followed). It never reads
``context.world``, ``context.path`` or the episode's setup.

It is also the ``residual`` action interface's base (:mod:`arcrl_sumo.control.interface`):
a residual policy adds a bounded correction to this driver's action.
"""

from __future__ import annotations

import numpy as np

from arcrl_sumo.contract import StepContext
from arcrl_sumo.control.base import register
from arcrl_sumo.control.expert import ExpertController


@register("base")
class BaseDriver(ExpertController):
    """The expert's control laws on the observation alone (no world, path or network)."""

    def reset(self, episode) -> None:
        """Forget the previous episode's state; nothing of the episode's setup is read."""
        self._reset_state()
        self._network = None

    def act(self, observation: np.ndarray, context: StepContext | None) -> np.ndarray:
        """The action from the observation alone (``context`` is ignored)."""
        return super().act(observation, None)
