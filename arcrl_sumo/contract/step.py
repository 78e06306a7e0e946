"""The typed step context: what a controller and the shield know besides the observation.

The environment builds one :class:`StepContext` per control cycle and hands it to the
runner in ``info["context"]``; the runner passes it to ``Controller.act(observation,
context)``. A learnt policy reads only the observation. The context carries what the
platform's privileged parts may use (the expert's ground-truth gap acceptance, the shield's
own view of the ego and the road); ``info`` keeps the same objects under their own keys for
gymnasium users.

The contract imports nothing of the platform (it sits below every floor), so the fields'
types are named in the docstring rather than imported.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True, slots=True)
class StepContext:
    """One control cycle's context.

    Attributes:
        world: Ground truth of this cycle (:class:`arcrl_sumo.sim.world.World`: ego state,
            agents, signal ahead, events).
            Privileged: the ego's own state (``world.ego``: speeds, accelerations, ABS
            activity, slip) is what its onboard sensors measure; everything else in it is
            the simulator's truth, never the policy's.
        path: The ego's reference path (:class:`arcrl_sumo.sim.roadmap.ReferencePath`:
            lane centres of the route, with widths).
        perception: What the onboard fusion stack reports
            (:class:`arcrl_sumo.perception.types.Perception`: tracks, lane, signal), or the
            ground truth through the same interface with ``--perception truth``.
        episode: The episode being run (:class:`arcrl_sumo.env.episode.EpisodeInfo`: its
            setup as announced at the start; a mid-episode shift is not announced here).
    """

    world: Any
    path: Any
    perception: Any
    episode: Any
