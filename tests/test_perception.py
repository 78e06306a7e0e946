"""The perception stack against its own models: seeded statistics with binomial tolerances."""

from __future__ import annotations

import math
from dataclasses import replace
from itertools import pairwise

import numpy as np
import pytest

from arcrl_sumo.perception import (
    DROP_AFTER_MISSES,
    MAX_RANGE_M,
    NO_SIGNAL,
    NOMINAL,
    TENTATIVE_DROP_AFTER_MISSES,
    FusionStack,
    SensorSettings,
    camera_detection_probability,
    geometry,
    lane_degradation,
    lidar_dropout_probability,
    signal_class,
    signal_error_probability,
)
from arcrl_sumo.perception.fusion import LANE_HOLD_DECAY
from arcrl_sumo.scenarios.sampler import SensorSample, WeatherSample
from arcrl_sumo.sim.world import Agent

STRAIGHT = (1.75, 1.75, 0.0)
CAMERA_OFF = replace(NOMINAL, camera_dropout=1.0)


def car(vid, x, y, yaw=0.0, speed=0.0, length=4.5, width=1.8) -> Agent:
    return Agent(vid, x, y, yaw, speed, length, width, "passenger")


def polar(vid, range_m, bearing, **kw) -> Agent:
    return car(vid, range_m * math.cos(bearing), range_m * math.sin(bearing), **kw)


def detection_counts(stack, agents, frames, **kw) -> dict[str, int]:
    """Frames in which each agent's track was updated by a detection (missed_frames == 0)."""
    counts = dict.fromkeys((a.vehicle_id for a in agents), 0)
    for _ in range(frames):
        out = stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, kw.get("signal"))
        for t in out.tracks:
            if t.track_id in counts and t.missed_frames == 0:
                counts[t.track_id] += 1
    return counts


def binomial_tolerance(p: float, n: int, sigmas: float = 4.0) -> float:
    return sigmas * math.sqrt(max(p * (1.0 - p), 1e-4) / n)


# -- lidar --------------------------------------------------------------------------------


RANGES = (10.0, 40.0, 70.0, 100.0, 115.0)


def _lidar_rates(settings: SensorSettings, frames: int, seed: int) -> tuple[list, list]:
    # distinct bearings (1.25 rad apart): no occlusion; camera off: every update is lidar's
    agents = [polar(f"v{k}", r, 1.25 * k) for k, r in enumerate(RANGES)]
    stack = FusionStack(settings, seed)
    counts = detection_counts(stack, agents, frames)
    assert np.all(stack.last_frame.visible_fraction == 1.0)
    empirical = [1.0 - counts[f"v{k}"] / frames for k in range(len(RANGES))]
    model = [lidar_dropout_probability(r, settings) for r in RANGES]
    return empirical, model


@pytest.mark.parametrize(
    ("scale", "rain"), [(0.0, 0.0), (0.6, 0.0), (0.6, 0.5), (1.0, 0.4)], ids=str
)
def test_lidar_dropout_matches_the_model_and_rises_with_range(scale, rain):
    frames = 3000
    settings = replace(CAMERA_OFF, lidar_dropout_scale=scale, rain_intensity=rain)
    empirical, model = _lidar_rates(settings, frames, seed=11)
    for got, want in zip(empirical, model, strict=True):
        assert got == pytest.approx(want, abs=binomial_tolerance(want, frames))
    assert all(b >= a for a, b in pairwise(model)) and model[-1] > model[0]
    # wherever the model rises clearly (it saturates at LIDAR_MAX_DROPOUT), so does the data
    for (a, b), (pa, pb) in zip(pairwise(empirical), pairwise(model), strict=True):
        if pb - pa > 2.0 * binomial_tolerance(pb, frames):
            assert b > a


def test_lidar_dropout_rises_with_rain_and_scale():
    frames = 3000
    dry, _ = _lidar_rates(replace(CAMERA_OFF, lidar_dropout_scale=0.3), frames, seed=3)
    wet, _ = _lidar_rates(
        replace(CAMERA_OFF, lidar_dropout_scale=0.3, rain_intensity=0.55), frames, seed=3
    )
    assert wet[3] > dry[3] + 0.1 and wet[4] > dry[4] + 0.1  # 100 m, 115 m
    for r in (30.0, 80.0):
        levels = [
            lidar_dropout_probability(r, replace(NOMINAL, rain_intensity=rain))
            for rain in (0.0, 0.3, 0.6, 1.0)
        ]
        assert all(b > a for a, b in pairwise(levels))
        scales = [
            lidar_dropout_probability(r, replace(NOMINAL, lidar_dropout_scale=s))
            for s in (0.0, 0.5, 1.0)
        ]
        assert all(b > a for a, b in pairwise(scales))
    assert lidar_dropout_probability(MAX_RANGE_M + 1.0, NOMINAL) == 1.0
    assert lidar_dropout_probability(5.0, NOMINAL) < 0.02


# -- camera -------------------------------------------------------------------------------


@pytest.mark.parametrize("dropout", [0.2, 0.35])
def test_camera_frame_loss_rate_matches_the_setting(dropout):
    frames = 4000
    stack = FusionStack(replace(NOMINAL, camera_dropout=dropout), seed=5)
    agents = [polar("a", 20.0, 0.1)]
    lost = 0
    previous = None
    for _ in range(frames):
        out = stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, ("G", 30.0))
        frame = stack.last_frame
        lost += out.camera_frame_lost
        if out.camera_frame_lost:
            # the whole frame is gone: no camera detections, no lane or signal update
            assert len(frame.camera) == 0 and frame.lane is None
            assert not out.signal.observed
            if previous is not None:  # the lane estimate is held, its confidence decays
                assert out.lane.left_m == previous.lane.left_m
                assert out.lane.confidence == pytest.approx(
                    LANE_HOLD_DECAY * previous.lane.confidence
                )
                assert out.lane.std_m > previous.lane.std_m
        else:
            assert out.signal.observed
        previous = out
    assert lost / frames == pytest.approx(dropout, abs=binomial_tolerance(dropout, frames))


def test_camera_detection_falls_with_luminance_blur_and_range():
    lum = [
        camera_detection_probability(60.0, replace(NOMINAL, camera_luminance=v))
        for v in (1, 0.5, 0.2)
    ]
    assert lum[0] > lum[1] > lum[2]
    blurred = camera_detection_probability(30.0, replace(NOMINAL, camera_blur=0.8), in_blur=True)
    assert blurred < 0.5 * camera_detection_probability(30.0, NOMINAL)
    far = [camera_detection_probability(r, NOMINAL) for r in (10.0, 60.0, 110.0)]
    assert far[0] > far[1] > far[2]
    assert camera_detection_probability(60.0, replace(NOMINAL, visibility_m=50.0)) == 0.0


# -- tracks -------------------------------------------------------------------------------


def _position_trace(track) -> float:
    return float(track.covariance[0, 0] + track.covariance[1, 1])


def test_lost_track_coasts_with_growing_covariance_then_is_dropped():
    stack = FusionStack(NOMINAL, seed=2)
    dt, speed = 0.05, 10.0
    for k in range(40):
        agents = [car("a", 30.0 + speed * k * dt, 3.0, speed=speed)]
        out = stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, None)
    (track,) = out.tracks
    assert track.missed_frames == 0 and track.existence > 0.99
    assert track.vx_mps == pytest.approx(speed, abs=1.5)
    traces, existence = [_position_trace(track)], [track.existence]
    for miss in range(1, DROP_AFTER_MISSES + 3):
        out = stack.update([], 0.0, 0.0, 0.0, STRAIGHT, None)  # the car is no longer seen
        if miss < DROP_AFTER_MISSES:
            (track,) = out.tracks
            assert track.missed_frames == miss
            traces.append(_position_trace(track))
            existence.append(track.existence)
            # coasting on the motion model
            assert track.x_m == pytest.approx(30.0 + speed * (39 + miss) * dt, abs=1.5)
        else:
            assert out.tracks == ()
    assert all(b > a for a, b in pairwise(traces))
    assert all(b < a for a, b in pairwise(existence))


def test_new_track_starts_broad_and_tightens():
    stack = FusionStack(NOMINAL, seed=1)
    agents = [car("a", 20.0, 0.0)]
    first = stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, None).tracks[0]
    for _ in range(30):
        later = stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, None).tracks[0]
    assert first.covariance[2, 2] >= 50.0 and first.covariance[3, 3] >= 50.0
    assert later.covariance[2, 2] < 0.1 * first.covariance[2, 2]
    assert first.existence < 0.6 < 0.99 < later.existence


def _mean_std(settings, agents, frames=200, seed=4, warmup=50) -> dict[str, float]:
    stack = FusionStack(settings, seed)
    sums = dict.fromkeys((a.vehicle_id for a in agents), 0.0)
    counts = dict.fromkeys(sums, 0)
    for k in range(frames):
        out = stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, None)
        if k >= warmup:
            for t in out.tracks:
                if t.track_id in sums:
                    sums[t.track_id] += t.position_std_m
                    counts[t.track_id] += 1
    return {key: sums[key] / counts[key] for key in sums}


def test_covariance_grows_with_range_corruption_and_occlusion():
    agents = [polar("near", 10.0, 0.3), polar("far", 90.0, -0.3)]
    nominal = _mean_std(NOMINAL, agents)
    assert nominal["far"] > 2.0 * nominal["near"]
    corrupted = _mean_std(
        SensorSettings(
            camera_dropout=0.3,
            camera_luminance=0.4,
            camera_blur=0.6,
            lidar_dropout_scale=0.7,
            rain_intensity=0.5,
            visibility_m=500.0,
        ),
        agents,
    )
    assert corrupted["near"] > 1.3 * nominal["near"]
    assert corrupted["far"] > 1.3 * nominal["far"]
    # a car half hidden behind another at the same range is less certain than in the open
    half = [car("front", 20.0, 0.0), car("half", 40.0, 1.8), polar("open", 40.0, -0.6)]
    occluded = _mean_std(NOMINAL, half)
    assert occluded["half"] > 1.2 * occluded["open"]


def test_heading_from_velocity_when_moving_else_measured_yaw():
    stack = FusionStack(NOMINAL, seed=8)
    for k in range(60):
        agents = [
            car("north", 25.0, -10.0 + 12.0 * 0.05 * k, yaw=math.pi / 2, speed=12.0),
            car("parked", -15.0, 8.0, yaw=0.7),
        ]
        out = stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, None)
    tracks = {t.track_id: t for t in out.tracks}
    assert tracks["north"].yaw_rad == pytest.approx(math.pi / 2, abs=0.1)
    assert tracks["north"].vy_mps == pytest.approx(12.0, abs=1.0)
    assert tracks["parked"].speed_mps < 1.0
    assert tracks["parked"].yaw_rad == pytest.approx(0.7, abs=0.1)
    assert [t.track_id for t in out.tracks] == ["parked", "north"]  # nearest first


# -- occlusion ----------------------------------------------------------------------------


def test_visible_fraction_of_boxes_behind_others():
    boxes = np.array(
        [
            [20.0, 0.0, 0.0, 4.5, 1.8],  # occluder
            [40.0, 0.0, 0.0, 4.5, 1.8],  # right behind it
            [40.0, 2.2, 0.0, 4.5, 1.8],  # partly behind it
            [40.0, 12.0, 0.0, 4.5, 1.8],  # in the open
        ]
    )
    vis = geometry(boxes, 0.0, 0.0, 0.0).visible_fraction
    assert vis[0] == 1.0 and vis[1] == 0.0 and vis[3] == 1.0
    assert 0.0 < vis[2] < 1.0
    # the ego behind the far car instead: now the near car is the one hidden
    vis = geometry(boxes[:2], 60.0, 0.0, math.pi).visible_fraction
    assert vis.tolist() == [0.0, 1.0]


def test_occluded_car_is_detected_far_less_often():
    frames = 1500
    agents = [
        car("occluder", 20.0, 0.0),
        car("hidden", 40.0, 0.0),  # same line of sight, behind the occluder
        polar("open", 40.0, 0.5),  # same range, in the open, in the camera's view
    ]
    counts = detection_counts(FusionStack(NOMINAL, seed=9), agents, frames)
    assert counts["open"] / frames > 0.95
    assert counts["hidden"] / frames < 0.1
    assert counts["hidden"] < 0.1 * counts["open"]


def test_visibility_caps_the_detection_range():
    stack = FusionStack(replace(NOMINAL, visibility_m=50.0), seed=1)
    agents = [polar("in", 30.0, 0.2), polar("out", 70.0, -0.2)]
    seen = set()
    for _ in range(200):
        out = stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, None)
        seen.update(t.track_id for t in out.tracks)
        assert out.detection_range_m == 50.0
    assert seen == {"in"}
    assert FusionStack(NOMINAL).update([], 0, 0, 0, STRAIGHT, None).detection_range_m == 120.0


# -- traffic lights -----------------------------------------------------------------------


def _mean_true_probability(settings, distance, seeds=10, frames=100) -> float:
    total = 0.0
    for seed in range(seeds):
        state = "Gry"[seed % 3]
        index = signal_class(state)
        stack = FusionStack(settings, seed)
        for _ in range(frames):
            out = stack.update([], 0.0, 0.0, 0.0, STRAIGHT, (state, distance))
            total += (out.signal.p_red, out.signal.p_amber, out.signal.p_green)[index]
    return total / (seeds * frames)


@pytest.mark.parametrize(
    ("axis", "levels"),
    [
        ("camera_luminance", (1.0, 0.7, 0.4, 0.1)),
        ("camera_blur", (0.0, 0.35, 0.7, 1.0)),
        ("distance", (10.0, 40.0, 80.0, 115.0)),
        ("visibility_m", (10_000.0, 400.0, 150.0, 60.0)),
    ],
)
def test_true_signal_probability_degrades_monotonically(axis, levels):
    means = []
    for level in levels:
        if axis == "distance":
            means.append(_mean_true_probability(NOMINAL, level))
        else:
            means.append(_mean_true_probability(replace(NOMINAL, **{axis: level}), 50.0))
    assert all(b < a for a, b in pairwise(means)), means
    assert means[0] > 0.9
    errors = [
        signal_error_probability(50.0, replace(NOMINAL, camera_luminance=v)) for v in (1, 0.5, 0)
    ]
    assert errors[0] < errors[1] < errors[2] < 2.0 / 3.0


def test_signal_filter_follows_changes_and_holds_on_lost_frames():
    stack = FusionStack(NOMINAL, seed=0)
    for _ in range(20):
        out = stack.update([], 0.0, 0.0, 0.0, STRAIGHT, ("r", 40.0))
    assert out.signal.p_red > 0.95 and out.signal.confidence == out.signal.p_red
    assert out.signal.p_red + out.signal.p_amber + out.signal.p_green == pytest.approx(1.0)
    for _ in range(10):
        out = stack.update([], 0.0, 0.0, 0.0, STRAIGHT, ("G", 39.0))
    assert out.signal.p_green > 0.9
    # a lost frame keeps a slightly flattened belief
    stack.set_settings(replace(NOMINAL, camera_dropout=1.0))
    held = stack.update([], 0.0, 0.0, 0.0, STRAIGHT, ("G", 38.0))
    assert not held.signal.observed
    assert out.signal.p_green - 0.05 < held.signal.p_green < out.signal.p_green
    # passing the stop line: a new light further on starts from scratch
    stack.set_settings(NOMINAL)
    for _ in range(20):
        stack.update([], 0.0, 0.0, 0.0, STRAIGHT, ("r", 5.0))
    fresh = stack.update([], 0.0, 0.0, 0.0, STRAIGHT, ("G", 90.0)).signal
    assert fresh.p_red < 0.5 < fresh.p_green
    assert stack.update([], 0.0, 0.0, 0.0, STRAIGHT, None).signal == NO_SIGNAL
    assert stack.update([], 0.0, 0.0, 0.0, STRAIGHT, ("O", 30.0)).signal == NO_SIGNAL


def test_signal_state_characters():
    assert [signal_class(c) for c in "ruyYGgs"] == [0, 0, 1, 1, 2, 2, 0]
    assert signal_class("o") is None and signal_class("") is None
    with pytest.raises(ValueError, match="signal state"):
        FusionStack().update([], 0.0, 0.0, 0.0, STRAIGHT, ("x", 30.0))


# -- lane ---------------------------------------------------------------------------------


def _lane_stats(settings, curvature=0.0, frames=300, seed=6) -> tuple[float, float]:
    stack = FusionStack(settings, seed)
    conf = std = 0.0
    for _ in range(frames):
        lane = stack.update([], 0.0, 0.0, 0.0, (1.6, 1.9, curvature), None).lane
        conf += lane.confidence
        std += lane.std_m
    return conf / frames, std / frames


@pytest.mark.parametrize(
    ("axis", "levels"),
    [
        ("camera_luminance", (1.0, 0.6, 0.3)),
        ("camera_blur", (0.0, 0.5, 1.0)),
        ("camera_dropout", (0.0, 0.2, 0.35)),
        ("curvature", (0.0, 0.01, 0.03)),
    ],
)
def test_lane_confidence_falls_with_camera_degradation_and_curvature(axis, levels):
    stats = []
    for level in levels:
        if axis == "curvature":
            stats.append(_lane_stats(NOMINAL, curvature=level))
        else:
            stats.append(_lane_stats(replace(NOMINAL, **{axis: level})))
    confidence = [c for c, _ in stats]
    std = [s for _, s in stats]
    assert all(b < a for a, b in pairwise(confidence)), confidence
    assert all(b > a for a, b in pairwise(std)), std
    assert confidence[0] > 0.6


def test_lane_estimate_tracks_the_truth_on_a_clean_straight_road():
    stack = FusionStack(NOMINAL, seed=3)
    lanes = [stack.update([], 0, 0, 0, (1.6, 1.9, 0.0), None).lane for _ in range(200)]
    assert np.mean([ln.left_m for ln in lanes]) == pytest.approx(1.6, abs=0.02)
    assert np.mean([ln.right_m for ln in lanes]) == pytest.approx(1.9, abs=0.02)
    assert np.mean([ln.confidence for ln in lanes]) > 0.95
    assert min(ln.confidence for ln in lanes) > 0.8  # a rare missed fit is held
    assert lane_degradation(NOMINAL, 0.02) > lane_degradation(NOMINAL, 0.0)


# -- rain ghosts --------------------------------------------------------------------------


def _ghosts(rain: float, frames: int = 400) -> tuple[dict[str, int], list]:
    stack = FusionStack(replace(NOMINAL, rain_intensity=rain), seed=12)
    agents = [polar(f"v{k}", 15.0 + 12.0 * k, 1.2 * k) for k in range(5)]
    lifetimes: dict[str, int] = {}
    ghost_tracks = []
    for _ in range(frames):
        for t in stack.update(agents, 0.0, 0.0, 0.0, STRAIGHT, None).tracks:
            if t.track_id.startswith("ghost"):
                lifetimes[t.track_id] = lifetimes.get(t.track_id, 0) + 1
                ghost_tracks.append(t)
            else:
                assert t.track_id.startswith("v")
    return lifetimes, ghost_tracks


def test_ghost_detections_appear_in_heavy_rain_only_and_die_young():
    assert _ghosts(0.3)[0] == {} and _ghosts(0.6)[0] == {}
    moderate, _ = _ghosts(0.7)
    heavy, tracks = _ghosts(1.0)
    assert len(heavy) > 100 and len(heavy) > 1.5 * len(moderate) > 0
    # never confirmed: gone after the tentative miss limit, existence stays low
    assert max(heavy.values()) <= TENTATIVE_DROP_AFTER_MISSES
    assert max(t.existence for t in tracks) <= 0.5 + 1e-9


# -- determinism and shift ----------------------------------------------------------------


def _signature(out) -> tuple:
    tracks = tuple(
        (
            t.track_id,
            t.x_m,
            t.y_m,
            t.vx_mps,
            t.vy_mps,
            t.yaw_rad,
            t.existence,
            t.missed_frames,
            *t.covariance.ravel().tolist(),
        )
        for t in out.tracks
    )
    return tracks, out.lane, out.signal, out.camera_frame_lost, out.detection_range_m


def _sequence(stack, frames=150) -> list:
    out = []
    for k in range(frames):
        agents = [
            car("a", 10.0 + 0.5 * k, 3.0, speed=10.0),
            car("b", 40.0 - 0.3 * k, -3.5, yaw=math.pi, speed=6.0),
            car("c", 60.0, 0.0),
            car("d", 80.0, 0.2),
        ]
        out.append(_signature(stack.update(agents, 0.2 * k, 0.0, 0.0, STRAIGHT, ("y", 50.0))))
    return out


def test_same_seed_same_outputs_different_seed_different():
    settings = SensorSettings(0.2, 0.6, 0.5, 0.5, 0.8, 300.0)
    first = _sequence(FusionStack(settings, seed=7))
    assert first == _sequence(FusionStack(settings, seed=7))
    assert first != _sequence(FusionStack(settings, seed=8))
    reused = FusionStack(settings, seed=99)
    _sequence(reused, 20)
    reused.reset(7)
    assert _sequence(reused) == first


def test_set_settings_mid_run_lowers_confidences_from_the_next_update():
    stack = FusionStack(NOMINAL, seed=21)
    shifted = SensorSettings(
        camera_dropout=0.3,
        camera_luminance=0.4,
        camera_blur=0.6,
        lidar_dropout_scale=0.8,
        rain_intensity=0.5,
        visibility_m=80.0,
    )
    agents = [polar("a", 50.0, 0.1), polar("b", 25.0, -0.4)]
    phases = []
    for phase in range(2):
        lane = signal = std = detected = 0.0
        frames = 400
        for k in range(frames):
            out = stack.update(agents, 0.0, 0.0, 0.0, (1.7, 1.8, 0.005), ("G", 45.0))
            if phase == 1 and k == 0:
                assert out.detection_range_m == 80.0  # the shift acts on this very update
            tracks = {t.track_id: t for t in out.tracks}
            lane += out.lane.confidence / frames
            signal += out.signal.p_green / frames
            if "a" in tracks:
                std += tracks["a"].position_std_m / frames
                detected += (tracks["a"].missed_frames == 0) / frames
        phases.append((lane, signal, std, detected))
        if phase == 0:
            assert out.detection_range_m == 120.0
            stack.set_settings(shifted)
            assert stack.settings is shifted
    before, after = phases
    assert after[0] < 0.7 * before[0]  # lane confidence
    assert after[1] < before[1]  # p(true signal state)
    assert after[2] > 1.3 * before[2]  # position std of the 50 m track
    assert after[3] < before[3] - 0.03  # frames in which it was detected


# -- settings -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("camera_dropout", 1.5),
        ("camera_dropout", -0.01),
        ("camera_luminance", 1.2),
        ("camera_blur", -0.5),
        ("lidar_dropout_scale", float("nan")),
        ("rain_intensity", 2.0),
        ("visibility_m", 0.0),
        ("visibility_m", "foggy"),
        ("camera_blur", "0.5"),
        ("camera_dropout", True),
    ],
)
def test_bad_settings_raise_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        SensorSettings(**{field: value})


def test_settings_from_samples():
    sensors = SensorSample(0.1, 0.5, 0.3, 0.4)
    weather = WeatherSample(friction=0.6, visibility_m=250.0, rain_intensity=0.7)
    settings = SensorSettings.from_samples(sensors, weather)
    assert settings == SensorSettings(0.1, 0.5, 0.3, 0.4, 0.7, 250.0)
    with pytest.raises(ValueError, match="camera_luminance"):
        SensorSettings.from_samples(SensorSample(0.1, 1.5, 0.3, 0.4), weather)
    assert NOMINAL.camera_dropout == 0.0 and NOMINAL.visibility_m >= 1000.0


def test_fast_track_construction_equals_the_dataclass():
    from dataclasses import asdict

    from arcrl_sumo.perception import Track
    from arcrl_sumo.perception.types import new_track

    values = ("a", 1.0, 2.0, 3.0, -1.0, 0.5, 4.5, 1.8, np.eye(4) * 0.3, 0.9, 2)
    fast, plain = new_track(values), Track(*values)
    assert fast == plain and repr(fast) == repr(plain)
    assert fast.position_std_m == plain.position_std_m
    assert list(asdict(fast)) == list(asdict(plain))
    with pytest.raises(AttributeError):  # still frozen
        fast.x_m = 0.0


def test_truth_perception_builds_its_tracks_on_first_use():
    from dataclasses import fields
    from dataclasses import replace as replace_fields

    from arcrl_sumo.perception import LaneEstimate, Perception, TruthPerception, truth_tracks

    agents = (car("a", 10.0, 1.0, 0.2, 8.0), car("b", -5.0, 0.0, 3.0, 2.0, length=12.0))
    lane = LaneEstimate(1.7, 1.8, 1.0, 0.0)
    lazy = TruthPerception.of(agents, lane, NO_SIGNAL, 70.0)
    assert "tracks" not in lazy.__dict__  # nothing built yet
    eager = Perception(truth_tracks(agents), lane, NO_SIGNAL, 70.0)
    assert isinstance(lazy, Perception)
    assert repr(lazy) == repr(eager).replace("Perception(", "TruthPerception(", 1)
    assert lazy.tracks == eager.tracks and lazy.tracks is lazy.tracks  # built once
    track = lazy.tracks[0]
    assert track.vx_mps == 8.0 * math.cos(0.2) and track.position_std_m == 0.0
    assert [f.name for f in fields(lazy)] == [f.name for f in fields(Perception)]
    assert replace_fields(lazy, detection_range_m=50.0).tracks == eager.tracks
