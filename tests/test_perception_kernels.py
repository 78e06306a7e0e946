"""The compiled fusion stack against its plain numpy reference (``tests/reference/perception.py``).

The kernels run the reference's operations in its order, but numpy computes some of them
through SIMD loops that fuse multiply-adds on machines that have them (the complex modulus
of the ranges, the corner products, the batched 4x4 products of the Kalman filter), while
the kernels round every operation (and take the range from the C library's ``hypot``). So
the floats agree to the last bits, not bitwise: :data:`RTOL` relative (1e-12 where a
track's state has run through hundreds of Kalman cycles; single-cycle quantities agree to
a few ulps). Everything discrete must be identical: which objects each sensor detects,
the track ids, their order and missed frames, births and drops, the lane and signal
estimates (scalar Python arithmetic, unchanged), and in a real episode the observations
(float32: the last-bit float64 differences do not reach them).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from arcrl_sumo.control.base import make
from arcrl_sumo.env import DriveEnv
from arcrl_sumo.perception import NOMINAL, FusionStack, SensorSettings, Tracker, geometry, kernels
from arcrl_sumo.perception.fusion import warm_up
from arcrl_sumo.perception.types import FusedPerception
from arcrl_sumo.sim.world import Agent
from tests.reference.perception import (
    ReferenceSensorSuite,
    ReferenceTracker,
    geometry_reference,
    reference_stack,
)

RTOL = 1e-12
"""Relative tolerance of the floats against the reference (scaled by max(1, |value|))."""

CORRUPTED = SensorSettings(
    camera_dropout=0.2,
    camera_luminance=0.6,
    camera_blur=0.35,
    lidar_dropout_scale=0.5,
    rain_intensity=0.8,
    visibility_m=90.0,
)
"""Frame loss, low light, blur, lidar dropout, rain above the ghost threshold, fog."""

GEOMETRY = ("dx", "dy", "range_m", "bearing_rad", "relative_bearing_rad", "visible_fraction")


def close(a, b) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= RTOL * np.maximum(1.0, np.abs(b))))


def random_boxes(rng, n: int) -> np.ndarray:
    return np.column_stack(
        (
            rng.uniform(-70.0, 70.0, n),
            rng.uniform(-70.0, 70.0, n),
            rng.uniform(-4.0, 4.0, n),
            rng.uniform(3.0, 12.0, n),
            rng.uniform(1.5, 2.6, n),
        )
    )


def test_geometry_matches_the_reference_on_random_scenes():
    rng = np.random.default_rng(5)
    occluded = 0
    for trial in range(300):
        n = int(rng.integers(0, 30))
        boxes = random_boxes(rng, n)
        if n and trial % 7 == 0:
            boxes[0, :2] = (1.02, -2.03)  # on the sensor: the bearing is kept defined
        ego = (1.0, -2.0, float(rng.uniform(-math.pi, math.pi)))
        got, want = geometry(boxes, *ego), geometry_reference(boxes, *ego)
        for name in GEOMETRY:
            assert close(getattr(got, name), getattr(want, name)), (trial, name)
        # the visible fraction is a count of rays: identical, not merely close
        assert np.array_equal(got.visible_fraction, want.visible_fraction), trial
        occluded += int(np.sum(got.visible_fraction < 1.0))
    assert occluded > 100  # the scenes exercise the occlusion test


def _agents(start, t: float, count: int) -> list[Agent]:
    """Agents on straight lines, looping every 8 s; the first ``count`` of them."""
    return [
        Agent(v, x + s * math.cos(yaw) * (t % 8.0), y + s * math.sin(yaw) * (t % 8.0), yaw, s,
              length, 1.85, "passenger")
        for v, x, y, yaw, s, length in start[:count]
    ]  # fmt: skip


def _signature(perception) -> tuple:
    return tuple((t.track_id, t.missed_frames) for t in perception.tracks)


def _values(perception) -> list:
    return [
        (t.x_m, t.y_m, t.vx_mps, t.vy_mps, t.yaw_rad, t.length_m, t.width_m, t.existence,
         t.position_std_m, *t.covariance.ravel().tolist())
        for t in perception.tracks
    ]  # fmt: skip


@pytest.mark.parametrize("settings", [NOMINAL, CORRUPTED], ids=["nominal", "corrupted"])
def test_fusion_stack_matches_the_reference_frame_by_frame(settings):
    rng = np.random.default_rng(11)
    start = [
        (f"v{k}", *rng.uniform(-60.0, 60.0, 2), rng.uniform(-3.0, 3.0), rng.uniform(0.0, 15.0),
         rng.uniform(4.0, 12.0))
        for k in range(24)
    ]  # fmt: skip
    compiled, reference = FusionStack(settings, seed=3), reference_stack(settings, seed=3)
    ids_seen, previous, dropped, ghosts = set(), set(), 0, 0
    for step in range(500):
        t = 0.05 * step
        agents = _agents(start, t, 4 + step % 21)  # objects come and go
        args = (agents, 2.0 * t, 0.5, 0.1 * math.sin(t), (1.7, 1.8, 0.002), ("y", 70.0 - t))
        got, want = compiled.update(*args), reference.update(*args)
        frame, ref_frame = compiled.last_frame, reference.last_frame
        for sensor in ("lidar", "camera"):
            a, b = getattr(frame, sensor), getattr(ref_frame, sensor)
            assert a.ids == b.ids, (step, sensor)
            assert close(a.rows, b.rows), (step, sensor)
        assert np.array_equal(frame.visible_fraction, ref_frame.visible_fraction)
        assert isinstance(got, FusedPerception)
        assert _signature(got) == _signature(want), step
        assert close(_values(got), _values(want)), step
        assert close(got.track_rows, want.track_rows), step
        assert got.lane == want.lane and got.signal == want.signal, step
        assert got.detection_range_m == want.detection_range_m
        assert got.camera_frame_lost == want.camera_frame_lost
        current = {t.track_id for t in got.tracks}
        ids_seen |= current
        dropped += len(previous - current)
        previous = current
        ghosts += sum(tid.startswith("ghost") for tid in frame.lidar.ids)
    assert len(ids_seen) >= 20 and dropped > 0  # births and drops both happened
    assert (ghosts > 0) == (settings is CORRUPTED)


def test_track_filter_matches_the_reference_on_hand_made_detections():
    """The tracker alone: updates, births mid-list, a sensor seeing a lidar-born track."""
    rng = np.random.default_rng(2)
    compiled, reference = Tracker(), ReferenceTracker()
    pool = [f"a{k}" for k in range(12)]
    for step in range(200):
        sensors = []
        for _ in range(2):
            chosen = sorted(rng.choice(len(pool), int(rng.integers(0, 9)), replace=False))
            boxes = random_boxes(rng, len(chosen))
            sensors.append(ReferenceSensorSuite(step).observe(
                [pool[k] for k in chosen], boxes, 0.0, 0.0, 0.0, (1.7, 1.8, 0.0), None, NOMINAL
            ).lidar)  # fmt: skip
        args = (0.05, sensors, 0.0, 0.0, 120.0 if step % 50 else 40.0)
        got, want = compiled.step(*args), reference.step(*args)
        assert [(t.track_id, t.missed_frames) for t in got] == [
            (t.track_id, t.missed_frames) for t in want
        ]
        assert close(
            [(t.x_m, t.vx_mps, t.yaw_rad, t.existence, *t.covariance.ravel()) for t in got],
            [(t.x_m, t.vx_mps, t.yaw_rad, t.existence, *t.covariance.ravel()) for t in want],
        ), step
    assert len(compiled) > 0 and len(compiled) == len(reference)


def test_reported_tracks_are_snapshots_and_read_only():
    stack = FusionStack(NOMINAL, seed=4)
    agents = [Agent("a", 20.0, 0.0, 0.0, 5.0, 4.5, 1.8, "passenger")]
    first = stack.update(agents, 0.0, 0.0, 0.0, (1.7, 1.8, 0.0), None)
    rows = first.track_rows.copy()
    for _ in range(5):
        stack.update(agents, 0.0, 0.0, 0.0, (1.7, 1.8, 0.0), None)
    (track,) = first.tracks  # built now, after five more cycles: still the first cycle's
    assert np.array_equal(first.track_rows, rows)
    assert (track.x_m, track.existence, track.missed_frames) == (rows[0, 0], rows[0, 8], 0)
    with pytest.raises(ValueError):
        track.covariance[0, 0] = 1.0
    with pytest.raises(ValueError, match="shape"):
        stack.update(agents, 0.0, 0.0, 0.0, (1.7, 1.8, 0.0), None, boxes=np.zeros((2, 5)))


NETWORK = "x4_signal_fixed_2x2"
SEED = 3
STEPS = 260
SWITCH = 130
"""The sensors switch to :data:`CORRUPTED` at this step (as a mid-episode shift does)."""


def _episode(actions: list | None) -> tuple[list, list, list]:
    """Observations, track ids and actions of one fused episode (the expert's, or replayed).

    With ``actions`` the fusion stack runs the reference sensors and tracker.
    """
    env = DriveEnv(family="nominal-urban", network=NETWORK, split="eval")
    if actions is not None:
        env.fusion.sensors, env.fusion.tracker = ReferenceSensorSuite(), ReferenceTracker()
    expert = make("expert")
    observations, tracks, taken = [], [], []
    try:
        obs, info = env.reset(seed=SEED)
        expert.reset(info["episode"])
        observations.append(obs)
        for step in range(STEPS):
            if step == SWITCH:
                env.fusion.set_settings(CORRUPTED)
            action = expert.act(obs, info["context"]) if actions is None else actions[step]
            taken.append(action)
            obs, _, terminated, truncated, info = env.step(action)
            observations.append(obs)
            tracks.append(_signature(info["perception"]))
            if terminated or truncated:
                break
    finally:
        env.close()
    return observations, tracks, taken


def test_a_real_episode_gives_the_reference_observations():
    warm_up()
    compiled = {k: len(getattr(kernels, k).signatures) for k in ("sense", "track_cycle")}
    observations, tracks, actions = _episode(None)
    # the warm-up compiled every signature the episode used: none was compiled in a step
    assert {k: len(getattr(kernels, k).signatures) for k in compiled} == compiled
    ref_observations, ref_tracks, _ = _episode(actions)
    assert len(observations) == len(ref_observations) > SWITCH + 50
    assert tracks == ref_tracks
    assert sum(len(t) for t in tracks) > 200  # traffic was tracked
    assert any(tid.startswith("ghost") for step in tracks for tid, _ in step)
    for step, (got, want) in enumerate(zip(observations, ref_observations, strict=True)):
        np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-6, err_msg=f"step {step}")
