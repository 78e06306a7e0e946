"""Scenario families: strict YAML configs, behaviour profiles, seeded episode sampling."""

from __future__ import annotations

import random
import re
import statistics

import pytest
import yaml
from helpers import DELETE, with_field

from arcrl_sumo.networks.routes import NoRouteError
from arcrl_sumo.scenarios import (
    VEHICLE_CLASSES,
    ScenarioConfigError,
    Uniform,
    episode_seed,
    list_families,
    load_behaviours,
    load_family,
    profile_shares,
    sample_episode,
    vtype_attributes,
)
from arcrl_sumo.scenarios.config import SCENARIOS_DIR, FieldProblem

FAMILIES = ["adverse-weather", "combined-shift", "dense-highway", "nominal-urban"]


def _raw(name: str) -> dict:
    return yaml.safe_load((SCENARIOS_DIR / f"{name}.yaml").read_text())


def _write(tmp_path, data: dict, name: str = "family.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _error(tmp_path, data: dict) -> str:
    path = _write(tmp_path, data)
    with pytest.raises(ScenarioConfigError) as caught:
        load_family(path)
    message = str(caught.value)
    assert message.startswith(str(path)) or path.name in message
    return message


# ---- loading and validation --------------------------------------------------------------


def test_the_four_families_load_with_their_shifts():
    assert list_families() == FAMILIES
    families = {name: load_family(name) for name in FAMILIES}
    assert {n: f.shift.name for n, f in families.items()} == {
        "adverse-weather": "weather",
        "combined-shift": "combined",
        "dense-highway": "nominal",
        "nominal-urban": "nominal",
    }
    assert families["combined-shift"].shift.at_step == 400
    assert families["dense-highway"].categories == ("highways",)
    assert families["dense-highway"].demand.highway_density_veh_per_km_per_lane == Uniform(30, 46)
    assert families["adverse-weather"].weather.friction == Uniform(0.38, 0.82)
    assert families["nominal-urban"].route.eval_length_km == Uniform(1.8, 7.4)
    assert families["nominal-urban"].route_limits("intersections").eval_length_km.high < 1.0
    profiles = load_behaviours()
    assert all(
        profiles[p].split == "eval" for p in families["combined-shift"].behaviour.eval_profiles
    )


@pytest.mark.parametrize(
    ("dotted", "value", "expected"),
    [
        ("weather.frictoin", {"low": 0.9, "high": 1.0}, "weather.frictoin: unknown field"),
        ("surprise", 1, "surprise: unknown field"),
        (
            "demand.urban_veh_per_h_per_approach",
            {"low": 600, "high": 1500},
            "demand.urban_veh_per_h_per_approach: high 1500 is above the allowed 1180",
        ),
        (
            "demand.urban_veh_per_h_per_approach",
            {"low": 300, "high": 900},
            "demand.urban_veh_per_h_per_approach: low 300 is below the allowed 420",
        ),
        ("sensors.camera_dropout", {"low": 0.0, "high": 0.5}, "sensors.camera_dropout: high 0.5"),
        ("weather.friction", {"low": 1.0, "high": 0.9}, "weather.friction: low 1 is above high"),
        ("episode.time_limit_s", "long", "episode.time_limit_s: expected a number, got str"),
        ("shift.at_step", 400.5, "shift.at_step: expected an integer, got float"),
        ("shift.name", "sunny", "shift.name: 'sunny' is not one of nominal"),
        ("categories", ["towns", "village"], "categories[1]: 'village' is not one of"),
        ("behaviour.train_profiles.nominal", "heavy", "behaviour.train_profiles.nominal: expected"),
        ("route.eval_length_km", [1.8, 7.4], "route.eval_length_km: expected a mapping, got list"),
        ("sensors.camera_blur", DELETE, "sensors.camera_blur: missing required field"),
        ("weather.friction.high", DELETE, "weather.friction.high: missing required field"),
        ("route.by_category.intersections.interactions", {"low": 0.5, "high": 2}, "whole counts"),
        (
            "route.by_category.highways",
            _raw("nominal-urban")["route"]["by_category"]["intersections"],
            "route.by_category.highways: highways is not one of the family's categories",
        ),
        ("networks", ["old_town", "no_such_town"], "networks[1]: no network named"),
        ("networks", ["straight_multilane"], "networks[0]: straight_multilane is a highways"),
    ],
)
def test_invalid_fields_raise_naming_file_and_field(tmp_path, dotted, value, expected):
    message = _error(tmp_path, with_field(_raw("nominal-urban"), dotted, value))
    assert expected in message


def test_unknown_key_error_suggests_the_close_name(tmp_path):
    message = _error(tmp_path, with_field(_raw("nominal-urban"), "episode.warmup", 60.0))
    assert "did you mean 'warmup_s'" in message


def test_duplicate_yaml_key_is_rejected(tmp_path):
    path = tmp_path / "dup.yaml"
    text = (SCENARIOS_DIR / "nominal-urban.yaml").read_text()
    path.write_text(text + "\nfamily: again\n")
    with pytest.raises(ScenarioConfigError, match="duplicate key 'family'"):
        load_family(path)


def test_vehicle_mix_must_sum_to_one_and_name_known_classes(tmp_path):
    data = _raw("nominal-urban")
    short = with_field(data, "demand.vehicle_mix", {"car": 0.8, "van": 0.1})
    assert "demand.vehicle_mix: shares sum to 0.9, not 1" in _error(tmp_path, short)
    tram = with_field(data, "demand.vehicle_mix", {"car": 0.9, "tram": 0.1})
    assert "demand.vehicle_mix.tram: unknown vehicle class" in _error(tmp_path, tram)
    within = with_field(data, "demand.vehicle_mix", {"car": 0.7, "van": 0.2, "bus": 0.1 + 1e-9})
    assert load_family(_write(tmp_path, within)).demand.vehicle_mix["bus"] == pytest.approx(0.1)


def test_behaviour_shift_must_evaluate_on_held_out_profiles(tmp_path):
    data = _raw("combined-shift")
    leaked = with_field(
        data, "behaviour.eval_profiles", {"hesitant": 1.0, "nominal": 1.0, "tailgater": 1}
    )
    message = _error(tmp_path, leaked)
    assert "behaviour.eval_profiles.nominal: 'nominal' is a training profile" in message
    # a nominal family may evaluate on training profiles, but never train on held-out ones
    assert load_family("nominal-urban").behaviour.eval_profiles == {"nominal": 0.8, "cautious": 0.2}
    peeking = with_field(_raw("nominal-urban"), "behaviour.train_profiles", {"hesitant": 1.0})
    assert "behaviour.train_profiles.hesitant: 'hesitant' is a held-out" in _error(
        tmp_path, peeking
    )


def test_aggressive_probability_needs_and_excludes_aggressive_profiles(tmp_path):
    data = _raw("dense-highway")
    none = with_field(data, "behaviour.train_profiles", {"nominal": 1.0})
    assert "behaviour.train_profiles: has no aggressive profile" in _error(tmp_path, none)
    zero = with_field(data, "behaviour.aggressive_probability", {"low": 0.0, "high": 0.0})
    assert "behaviour.train_profiles.aggressive: is an aggressive profile" in _error(tmp_path, zero)
    small = with_field(data, "behaviour.aggressive_probability", {"low": 0.01, "high": 0.2})
    assert "low 0.01 is below the allowed 0.05" in _error(tmp_path, small)


def test_shift_rules_tie_friction_and_sensors_to_the_shift(tmp_path):
    dry = with_field(_raw("adverse-weather"), "weather.friction", {"low": 0.5, "high": 1.0})
    assert "weather.friction: 0.5-1 is outside the adverse band 0.38-0.82" in _error(tmp_path, dry)
    clean = _raw("combined-shift")
    for name in ("camera_dropout", "camera_blur", "lidar_dropout_scale"):
        clean["sensors"][name] = {"low": 0.0, "high": 0.0}
    clean["sensors"]["camera_luminance"] = {"low": 1.0, "high": 1.0}
    assert "sensors: a combined shift must corrupt some sensor" in _error(tmp_path, clean)


def test_missing_demand_for_a_category_is_reported(tmp_path):
    data = _raw("adverse-weather")
    del data["demand"]["highway_density_veh_per_km_per_lane"]
    assert "demand.highway_density_veh_per_km_per_lane: required for highways" in _error(
        tmp_path, data
    )


def test_unknown_family_name_lists_the_known_ones():
    with pytest.raises(ScenarioConfigError, match="known: adverse-weather, combined-shift"):
        load_family("sunny-suburb")


# ---- behaviour profiles ------------------------------------------------------------------


def test_profiles_split_into_train_and_held_out_eval():
    profiles = load_behaviours()
    assert {n for n, p in profiles.items() if p.split == "train"} == {
        "nominal",
        "cautious",
        "aggressive",
    }
    assert {n for n, p in profiles.items() if p.split == "eval"} >= {"hesitant", "tailgater"}


@pytest.mark.parametrize("name", sorted(load_behaviours()))
def test_profile_samples_are_sumo_attributes_in_range(name):
    profile = load_behaviours()[name]
    rng = random.Random(1234)
    draws = [profile.sample(rng) for _ in range(2000)]
    keys = {
        "tau": profile.time_headway_s,
        "minGap": profile.min_gap_m,
        "jmTimegapMinor": profile.junction_gap_s,
        "jmDriveAfterRedTime": profile.drive_after_red_s,
        "sigma": profile.accel_noise,
        "actionStepLength": profile.action_step_s,
        "lcAssertive": profile.lane_change_assertiveness,
        "speedFactor": profile.speed_factor,
        "accel": profile.accel_mps2,
        "decel": profile.decel_mps2,
    }
    assert set(draws[0]) == set(keys)
    for key, bounds in keys.items():
        values = [float(d[key]) for d in draws]
        assert all(bounds.low - 1e-4 <= v <= bounds.high + 1e-4 for v in values), key
    steps = [float(d["actionStepLength"]) / 0.05 for d in draws]
    assert all(abs(s - round(s)) < 1e-9 and s >= 1 for s in steps)
    # Seeded Monte Carlo: the uniform mean lies within 3 % of the midpoint (the standard
    # error of 2000 draws is about 0.6 % of it here).
    tau = statistics.fmean(float(d["tau"]) for d in draws)
    assert tau == pytest.approx(profile.time_headway_s.midpoint, rel=0.03)
    assert profile.sample(random.Random(5)) == profile.sample(random.Random(5))


def test_action_step_rounding_stays_inside_its_range(tmp_path):
    from arcrl_sumo.scenarios.behaviour import BehaviourProfile
    from arcrl_sumo.scenarios.config import from_mapping

    raw = yaml.safe_load((SCENARIOS_DIR / "behaviours.yaml").read_text())["profiles"]["nominal"]
    narrow = dict(raw, action_step_s={"low": 0.12, "high": 0.18})
    profile = from_mapping(BehaviourProfile, narrow, "narrow")
    values = {profile.sample(random.Random(k))["actionStepLength"] for k in range(300)}
    assert values == {"0.15"}
    with pytest.raises(
        ScenarioConfigError, match=re.escape("action_step_s: 0.11-0.14 contains no multiple")
    ):
        from_mapping(BehaviourProfile, dict(raw, action_step_s={"low": 0.11, "high": 0.14}), "x")
    with pytest.raises(ScenarioConfigError, match="time_headway_s: low 1 is below the largest"):
        from_mapping(BehaviourProfile, dict(raw, action_step_s={"low": 0.5, "high": 1.2}), "x")


def test_vehicle_class_caps_the_driver():
    assert set(VEHICLE_CLASSES) == {"car", "van", "truck", "bus"}
    driver = load_behaviours()["aggressive"].sample(random.Random(0))
    truck = vtype_attributes("truck", driver)
    assert (
        truck["vClass"] == "truck" and float(truck["length"]) == VEHICLE_CLASSES["truck"].length_m
    )
    assert float(truck["accel"]) == VEHICLE_CLASSES["truck"].accel_mps2 < float(driver["accel"])
    assert truck["tau"] == driver["tau"]


def test_profile_shares_give_aggressive_profiles_the_aggressive_probability():
    shares = profile_shares({"nominal": 3.0, "cautious": 1.0, "aggressive": 1.0}, 0.2)
    assert shares == pytest.approx({"nominal": 0.6, "cautious": 0.2, "aggressive": 0.2})
    assert profile_shares({"nominal": 1.0}, 0.0) == {"nominal": 1.0}


# ---- episode sampling --------------------------------------------------------------------


def test_same_arguments_same_spec_other_index_other_spec():
    family = load_family("combined-shift")
    first = sample_episode(family, "eval", 11)
    assert sample_episode(load_family("combined-shift"), "eval", 11) == first
    other = sample_episode(family, "eval", 12)
    assert other != first and other.seed != first.seed
    assert (other.weather, other.sensors, other.sumo_seed) != (
        first.weather,
        first.sensors,
        first.sumo_seed,
    )
    named = sample_episode(family, "train", 3, network="old_town")
    assert named == sample_episode(family, "train", 3, network="old_town")
    assert named.network == "old_town" and named.category == "towns"


def test_train_and_eval_seeds_are_disjoint():
    top = 10**8 - 1
    assert episode_seed("train", top) < episode_seed("eval", 0)
    train = {episode_seed("train", k) for k in range(5000)}
    evaluation = {episode_seed("eval", k) for k in range(5000)}
    assert len(train) == len(evaluation) == 5000 and not train & evaluation
    for bad in (-1, 10**8):
        with pytest.raises(ValueError, match="outside 0 to 99999999"):
            episode_seed("train", bad)
    family = load_family("dense-highway")
    with pytest.raises(ValueError, match="split must be 'train' or 'eval', not 'test'"):
        sample_episode(family, "test", 0)
    specs = [sample_episode(family, split, 0) for split in ("train", "eval")]
    assert specs[0].seed == 0 and specs[1].seed == 10**9
    assert specs[0].sumo_seed != specs[1].sumo_seed


@pytest.mark.parametrize("name", FAMILIES)
def test_sampled_values_lie_in_the_configured_ranges(name):
    family = load_family(name)
    for split in ("train", "eval"):
        for index in range(6):
            spec = sample_episode(family, split, index)
            assert spec.family == family.family and spec.split == split
            assert spec.category in family.categories
            limits = family.route_limits(spec.category)
            assert spec.route_length_m / 1000.0 in limits.length_km(split)
            assert spec.route_interactions in limits.interaction_range(split)
            assert spec.route_edges and spec.network_path.endswith(".net.xml")
            demand = family.demand
            if spec.category == "highways":
                assert spec.demand.urban_veh_per_h_per_approach is None
                density = spec.demand.highway_density_veh_per_km_per_lane
                assert density in demand.highway_density_veh_per_km_per_lane
            else:
                assert spec.demand.highway_density_veh_per_km_per_lane is None
                assert spec.demand.urban_veh_per_h_per_approach in (
                    demand.urban_veh_per_h_per_approach
                )
            assert spec.demand.vehicle_mix == demand.vehicle_mix
            for group in ("weather", "sensors"):
                config, sampled = getattr(family, group), getattr(spec, group)
                for field, value in vars(sampled).items():
                    assert value in getattr(config, field), f"{group}.{field}"
            assert spec.behaviour.profile_weights == family.behaviour.profiles(split)
            assert spec.behaviour.aggressive_probability in family.behaviour.aggressive_probability
            assert sum(spec.behaviour.profile_shares.values()) == pytest.approx(1.0)
            assert spec.shift == family.shift
            assert spec.time_limit_s == family.episode.time_limit_s
            assert 0 <= spec.sumo_seed < 2**31


def test_route_length_follows_the_split_range():
    family = load_family("nominal-urban")
    towns = family.route_limits("towns")
    # Training range 0.4-2.0 km, evaluation 1.8-7.4 km: long routes only in evaluation.
    train = [sample_episode(family, "train", k, network="grid_irregular") for k in range(4)]
    evaluation = [sample_episode(family, "eval", k, network="grid_irregular") for k in range(4)]
    assert all(s.route_length_m / 1000 in towns.train_length_km for s in train)
    assert all(s.route_length_m / 1000 in towns.eval_length_km for s in evaluation)
    assert all(6 <= s.route_interactions <= 31 for s in evaluation)
    assert max(s.route_length_m for s in train) < 2000 < max(s.route_length_m for s in evaluation)


def test_networks_are_drawn_across_the_family_categories():
    family = load_family("nominal-urban")
    categories = {sample_episode(family, "train", k).category for k in range(24)}
    assert categories == {"towns", "intersections"}


def test_a_network_without_a_route_falls_back_to_the_next(tmp_path):
    data = _raw("dense-highway")
    data["networks"] = ["curved_varying_radius", "lane_drop_weaving"]
    # only lane_drop_weaving (4.9 km with ramps) has routes longer than 3.6 km
    data["route"]["eval_length_km"] = {"low": 3.6, "high": 4.5}
    family = load_family(_write(tmp_path, data))
    specs = [sample_episode(family, "eval", k) for k in range(6)]
    assert {s.network for s in specs} == {"lane_drop_weaving"}
    with pytest.raises(NoRouteError, match="curved_varying_radius"):
        sample_episode(family, "eval", 0, network="curved_varying_radius")
    data["route"]["eval_length_km"] = {"low": 8.0, "high": 9.0}
    impossible = load_family(_write(tmp_path, data))
    with pytest.raises(NoRouteError, match="on any of 2 networks"):
        sample_episode(impossible, "eval", 0)


def test_a_named_network_outside_the_family_is_refused():
    with pytest.raises(ValueError, match="old_town is a towns network"):
        sample_episode(load_family("dense-highway"), "eval", 0, network="old_town")
    with pytest.raises(ValueError, match="no network named"):
        sample_episode(load_family("dense-highway"), "eval", 0, network="autobahn")


def test_field_problem_is_a_value_error_with_its_path():
    with pytest.raises(FieldProblem, match="low 2 is above high 1"):
        Uniform(2.0, 1.0)
    assert issubclass(ScenarioConfigError, ValueError)


def test_config_errors_cross_process_boundaries_intact():
    # A worker process's error must reach its pool: an exception that cannot be unpickled
    # leaves multiprocessing.Pool waiting forever (it hung `arcrl probe` once).
    import multiprocessing as mp
    import pickle

    from arcrl_sumo.env.metrics import EpisodeMetrics
    from arcrl_sumo.experiment.episode import EpisodeStartError
    from arcrl_sumo.scenarios.config import FieldProblem, ScenarioConfigError, Uniform

    for error in (FieldProblem("a.b", "bad"), ScenarioConfigError("f.yaml", "a", "bad"),
                  EpisodeStartError(3, EpisodeMetrics(error="jammed"))):  # fmt: skip
        again = pickle.loads(pickle.dumps(error))
        assert type(again) is type(error) and str(again) == str(error)
    with mp.get_context("spawn").Pool(1) as pool, pytest.raises(FieldProblem, match="low"):
        pool.apply_async(Uniform, (2.0, 1.0)).get(timeout=120)
