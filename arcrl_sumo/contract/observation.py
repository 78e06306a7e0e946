"""The observation vector's layout: one flat float32 Box with named groups.

This module depends on nothing: the environment fills the vector, controllers and agents
read it by name (:data:`OBSERVATION_LAYOUT`, :func:`decode`).
"""

from __future__ import annotations

import numpy as np

MAX_AGENTS = 12
"""Agent slots in the observation (nearest first, padded with a zero mask)."""

PREVIEW_M = (0.0, 2.5, 5.0, 7.5, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0, 100.0)
"""Distances ahead of the front bumper of the reference-path preview points [m]."""

STOP_HORIZON_M = 150.0
"""Stop-line distances are clipped here [m]."""

AGENT_FIELDS = (
    "s_m", "d_m", "v_s_mps", "v_d_mps", "heading_rad", "length_m", "width_m",
    "position_std_m", "existence", "mask",
)  # fmt: skip
"""Per-agent observation fields: a fused track in the ego-centred Frenet frame, its position
uncertainty (largest standard deviation) and existence probability, and the slot mask."""

GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("ego", ("vx_mps", "vy_mps", "yaw_rate_rps", "ax_mps2", "ay_mps2", "steer_rad",
             "speed_limit_mps", "grade_rad")),
    ("path", ("lateral_m", "heading_error_rad",
              *[f"{axis}{int(d)}_m" for d in PREVIEW_M for axis in ("x", "y")])),
    ("lane", ("left_boundary_m", "right_boundary_m", "lane_confidence", "lane_std_m")),
    ("stop", ("distance_m", "is_signal", "p_red", "p_amber", "p_green", "must_yield",
              "stop_sign", "junction_length_m")),
    ("route", ("remaining_km", "time_fraction")),
    ("perception", ("detection_range_m", "camera_frame_lost", "signal_confidence", "tracks")),
    ("agents", tuple(f"{k}.{f}" for k in range(MAX_AGENTS) for f in AGENT_FIELDS)),
)  # fmt: skip
"""(group, field names) in vector order."""


def _layout() -> dict[str, slice]:
    layout, start = {}, 0
    for group, names in GROUPS:
        layout[group] = slice(start, start + len(names))
        start += len(names)
    layout["_size"] = slice(0, start)
    layout["_names"] = [f"{g}.{f}" for g, fs in GROUPS for f in fs]  # type: ignore[assignment]
    return layout


OBSERVATION_LAYOUT = _layout()
"""Slices of the observation vector by group; ``_names`` lists every entry's name."""
OBSERVATION_SIZE = OBSERVATION_LAYOUT["_size"].stop

SCALAR_HEAD = slice(OBSERVATION_LAYOUT["ego"].start, OBSERVATION_LAYOUT["path"].start + 2)
"""Ego group and the path's lateral offset and heading error (contiguous)."""
SCALAR_TAIL = slice(OBSERVATION_LAYOUT["lane"].start, OBSERVATION_LAYOUT["perception"].stop)
"""Lane, stop, route and perception groups (contiguous, in this order)."""
assert SCALAR_TAIL.stop == OBSERVATION_LAYOUT["agents"].start
assert SCALAR_HEAD.stop + 2 * len(PREVIEW_M) == SCALAR_TAIL.start

SCALAR_NAMES = tuple(
    OBSERVATION_LAYOUT["_names"][SCALAR_HEAD] + OBSERVATION_LAYOUT["_names"][SCALAR_TAIL]  # type: ignore[index]
)
"""The scalar entries (everything but preview points and agents), in vector order: the
field list that the environment's scalar pack is built by and checked against."""


def decode(observation: np.ndarray) -> dict[str, np.ndarray]:
    """Split an observation into its named groups (agents as a (MAX_AGENTS, 10) array)."""
    out = {g: observation[s] for g, s in OBSERVATION_LAYOUT.items() if not g.startswith("_")}
    out["agents"] = out["agents"].reshape(MAX_AGENTS, len(AGENT_FIELDS))
    return out
