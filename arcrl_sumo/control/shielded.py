"""A controller wrapper that passes every proposed action through the safety shield."""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.contract import StepContext
from arcrl_sumo.control.base import Controller, check_action, describe, make, register
from arcrl_sumo.shield import FrictionEstimator, Shield, ShieldInput, ShieldReport
from arcrl_sumo.shield.shield import ACCEPTED, STATUSES
from arcrl_sumo.vehicle import VehicleParams


@register("shielded")
class ShieldedController(Controller):
    """``inner`` proposes, the :class:`~arcrl_sumo.shield.Shield` decides.

    The shield is reset with every episode (no memory of previous commands or tracks). It
    plans with its own friction bound (:class:`~arcrl_sumo.shield.FrictionEstimator`):
    the friction announced with the episode, tightened by what the ego measures, never the
    true friction after an unannounced shift. Its report of the last cycle is
    :attr:`report` and flat in :meth:`diagnostics` (with ``shield_friction``).

    Example:
        >>> controller = ShieldedController(make("random", seed=1))
        >>> action = controller.act(observation, info["context"])
    """

    def __init__(
        self,
        inner: Controller | str = "expert",
        shield: Shield | None = None,
        params: VehicleParams | None = None,
    ) -> None:
        """Wrap ``inner`` (a controller or a registered name) with ``shield``."""
        self.inner = make(inner) if isinstance(inner, str) else inner
        self.params = params or (shield.params if shield is not None else VehicleParams())
        self.shield = shield or Shield(self.params)
        self.friction = FrictionEstimator(self.params)
        self.report: ShieldReport | None = None
        self.counts = dict.fromkeys((*STATUSES, "overrun"), 0)
        """Steps of the current episode by shield status (accepted, projected, replaced),
        the cycles over the shield's wall-clock budget (``overrun``, recorded), and per
        intervention its causes (``projected:collision``, ``replaced:lane_boundary``, ...)
        and replacement reasons (``reason:infeasible``, ...)."""

    def reset(self, episode) -> None:
        """Reset the inner controller, the shield and the friction bound."""
        self.inner.reset(episode)
        self.shield.reset()
        self.friction.reset(float(episode.setup.friction))
        self.report = None
        self.counts = dict.fromkeys((*STATUSES, "overrun"), 0)

    def act(self, observation: np.ndarray, context: StepContext) -> np.ndarray:
        """The inner controller's proposal, filtered by the shield.

        A proposal that is not two numbers is an
        :class:`~arcrl_sumo.control.base.ActionError` naming the inner controller; a
        non-finite one is the shield's to replace.
        """
        proposal = check_action(self.inner.act(observation, context), describe(self.inner), False)
        return self.filter(proposal, context)

    def filter(self, proposal: np.ndarray, context: StepContext) -> np.ndarray:
        """The shield's final action for ``proposal`` this cycle (counted, reported)."""
        action, self.report = self.shield.filter(proposal, self._input(context))
        self._count(self.report)
        return action

    def replace(self, context: StepContext, reason: str, proposal=(math.nan, math.nan)):
        """The shield's emergency action instead of any proposal, for ``reason``."""
        action, self.report = self.shield.replace(proposal, self._input(context), reason)
        self._count(self.report)
        return action

    def _input(self, context: StepContext) -> ShieldInput:
        friction = self.friction.update(context.world.ego, context.world.grade_rad)
        return ShieldInput.from_context(context, friction, self.params)

    def _count(self, report: ShieldReport) -> None:
        counts = self.counts
        counts[report.status] += 1
        counts["overrun"] += int(report.overrun)
        if report.status != ACCEPTED:  # the causes of each intervention, and the reasons
            for cause in report.causes:
                key = f"{report.status}:{cause}"
                counts[key] = counts.get(key, 0) + 1
            if report.reason:
                key = f"reason:{report.reason}"
                counts[key] = counts.get(key, 0) + 1

    def summary(self) -> dict[str, float]:
        """The inner controller's episode summary."""
        return self.inner.summary()

    def diagnostics(self) -> dict:
        """The inner controller's diagnostics plus the shield's (``shield_*`` keys).

        ``shield_friction`` is the friction bound the shield planned this cycle with.
        """
        out = dict(self.inner.diagnostics())
        if self.report is not None:
            out.update(self.report.as_dict())
            out["shield_friction"] = self.friction.bound
        return out
