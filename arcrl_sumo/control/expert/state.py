"""The expert's per-episode state: what it carries from one step to the next.

The path and its junction points, the stop-line state (stop sign served, last distance to
the line, time in amber, time waited), the junction yielded at, the tracked vehicles'
speeds, smoothed accelerations, yaws and yaw rates, the odometer, and the route's lane
change under way and those done. ``reset`` sets all of it afresh.
"""

from __future__ import annotations

import math

import numpy as np

from arcrl_sumo.contract import CONTROL_PERIOD_S


class EpisodeState:
    """Per-episode state of :class:`~arcrl_sumo.control.expert.ExpertController`."""

    def _reset_state(self) -> None:
        """Forget the previous episode's state (all but the network file)."""
        self._points: dict[str, np.ndarray] = {}
        self._path = None
        self._stopped_at_sign = False
        self._last_stop = math.inf
        self._amber_s = 0.0
        self._waited_s = 0.0
        self._yield_junction = ""
        self._speeds: dict[str, float] = {}
        self._accels: dict[str, float] = {}
        self._yaws: dict[str, float] = {}
        self._turns: dict[str, float] = {}
        self._odometer = 0.0
        self._change: tuple[float, float, float] | None = None
        self._changes_done: set[float] = set()

    def _track_accelerations(self, world) -> None:
        """Smoothed acceleration and yaw rate of each vehicle in view, from last step."""
        speeds, accels, yaws, turns = {}, {}, {}, {}
        for agent in world.agents:
            key = agent.vehicle_id
            previous = self._speeds.get(key)
            if previous is not None:
                rate = (agent.speed - previous) / CONTROL_PERIOD_S
                accels[key] = 0.8 * self._accels.get(key, rate) + 0.2 * rate
                turn = math.remainder(agent.yaw - self._yaws[key], 2.0 * math.pi) / CONTROL_PERIOD_S
                turns[key] = 0.8 * self._turns.get(key, turn) + 0.2 * turn
            speeds[key] = agent.speed
            yaws[key] = agent.yaw
        self._speeds, self._accels, self._yaws, self._turns = speeds, accels, yaws, turns
