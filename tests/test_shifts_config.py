"""Named shifts (scenarios/shifts/*.yaml), apply_shift and the shift-intensity grid."""

from __future__ import annotations

import dataclasses
import itertools
import math
import re

import pytest
import yaml
from helpers import DELETE, with_field

from arcrl_sumo.scenarios import (
    GridCell,
    IntensityGrid,
    ScenarioConfigError,
    ShiftDefinition,
    Uniform,
    apply_cell,
    apply_shift,
    grid_cells,
    list_families,
    list_shifts,
    load_behaviours,
    load_family,
    load_grid,
    load_shift,
    sample_episode,
)
from arcrl_sumo.scenarios.config import SHIFT_NAMES, FieldProblem, ShiftConfig
from arcrl_sumo.scenarios.shifts import GRIDS_DIR, SHIFTS_DIR, interpolate

FAMILIES = ["adverse-weather", "combined-shift", "dense-highway", "nominal-urban"]
HELD_OUT = {"hesitant", "erratic", "tailgater"}
TRAINING = {"nominal", "cautious", "aggressive"}


def _raw(folder, name: str) -> dict:
    return yaml.safe_load((folder / f"{name}.yaml").read_text())


def _write(tmp_path, data: dict, name: str):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


# ---- shift definitions -------------------------------------------------------------------


def test_every_named_shift_loads_and_its_name_matches_its_file():
    assert (
        list_shifts()
        == list(SHIFT_NAMES)
        == [
            "nominal",
            "weather",
            "behaviour",
            "sensor",
            "combined",
        ]
    )
    assert sorted(p.stem for p in SHIFTS_DIR.glob("*.yaml")) == sorted(SHIFT_NAMES)
    shifts = {name: load_shift(name) for name in list_shifts()}
    for name, shift in shifts.items():
        assert isinstance(shift, ShiftDefinition) and shift.name == name
        assert 0.0 <= shift.intensity <= 1.0
    sections = {
        n: tuple(s for s in ("weather", "behaviour", "sensors") if getattr(d, s) is not None)
        for n, d in shifts.items()
    }
    assert sections == {
        "nominal": (),
        "weather": ("weather",),
        "behaviour": ("behaviour",),
        "sensor": ("sensors",),
        "combined": ("weather", "behaviour", "sensors"),
    }
    assert shifts["nominal"].at_step is None
    assert all(shifts[n].at_step == 400 for n in SHIFT_NAMES if n != "nominal")
    assert shifts["weather"].weather.friction == Uniform(0.38, 0.82)
    assert shifts["combined"].weather.friction == Uniform(0.38, 0.82)
    assert shifts["combined"].sensors.camera_dropout.high == 0.35
    assert shifts["combined"].sensors.lidar_dropout_scale.high > 0
    assert shifts["combined"].behaviour.aggressive_probability.high == 0.45
    profiles = load_behaviours()
    for name in ("behaviour", "combined"):
        eval_profiles = set(shifts[name].behaviour.eval_profiles)
        assert eval_profiles == HELD_OUT
        assert all(profiles[p].split == "eval" for p in eval_profiles)


def test_shift_and_grid_subfolders_are_not_scenario_families():
    assert SHIFTS_DIR.is_dir() and GRIDS_DIR.is_dir()
    assert list_families() == FAMILIES
    with pytest.raises(ScenarioConfigError, match="no such scenario family"):
        load_family("shifts")


@pytest.mark.parametrize(
    ("name", "dotted", "value", "expected"),
    [
        ("weather", "weather.frictoin", 0.5, "weather.frictoin: unknown field (did you mean"),
        ("combined", "surprise", 1, "surprise: unknown field"),
        (
            "sensor",
            "sensors.camera_dropout",
            {"low": 0.1, "high": 0.5},
            "sensors.camera_dropout: high 0.5 is above the allowed 0.35",
        ),
        (
            "weather",
            "weather.friction",
            {"low": 0.3, "high": 0.9},
            "weather.friction: 0.3-0.9 is outside the adverse band 0.38-0.82",
        ),
        (
            "behaviour",
            "behaviour.aggressive_probability",
            {"low": 0.05, "high": 0.6},
            "behaviour.aggressive_probability: high 0.6 is above the allowed 0.45",
        ),
        ("combined", "intensity", 1.5, "intensity: 1.5 is above the allowed 1"),
        ("combined", "at_step", 400.5, "at_step: expected an integer, got float"),
        ("combined", "sensors", DELETE, "sensors: required: a combined shift changes sensors"),
        ("nominal", "at_step", 400, "at_step: a nominal shift switches nothing"),
        ("weather", "name", "sunny", "name: 'sunny' is not one of nominal"),
        ("weather", "description", DELETE, "description: missing required field"),
        (
            "behaviour",
            "behaviour.eval_profiles",
            {"hesitant": 1.0, "nominal": 1.0, "tailgater": 1.0},
            "behaviour.eval_profiles.nominal: 'nominal' is a training profile",
        ),
        (
            "behaviour",
            "behaviour.eval_profiles",
            {"hesitant": 1.0, "wild": 1.0},
            "behaviour.eval_profiles.wild: unknown profile",
        ),
        (
            "behaviour",
            "behaviour.eval_profiles",
            {"hesitant": 1.0},
            "behaviour.eval_profiles: has no aggressive profile",
        ),
    ],
)
def test_invalid_shift_files_raise_naming_file_and_field(tmp_path, name, dotted, value, expected):
    path = _write(tmp_path, with_field(_raw(SHIFTS_DIR, name), dotted, value), name)
    with pytest.raises(ScenarioConfigError) as caught:
        load_shift(path)
    message = str(caught.value)
    assert path.name in message and expected in message


def test_shift_name_must_match_the_file_name(tmp_path):
    path = _write(tmp_path, _raw(SHIFTS_DIR, "weather"), "rain")
    with pytest.raises(ScenarioConfigError) as caught:
        load_shift(path)
    assert str(caught.value).endswith(
        "rain.yaml: name: 'weather' does not match the file name 'rain'"
    )


def test_a_section_the_shift_does_not_change_is_refused(tmp_path):
    data = _raw(SHIFTS_DIR, "weather")
    data["sensors"] = _raw(SHIFTS_DIR, "sensor")["sensors"]
    with pytest.raises(ScenarioConfigError, match="sensors: a weather shift does not change"):
        load_shift(_write(tmp_path, data, "weather"))
    clean = _raw(SHIFTS_DIR, "sensor")
    clean["sensors"] = {k: {"low": 0.0, "high": 0.0} for k in clean["sensors"]}
    clean["sensors"]["camera_luminance"] = {"low": 1.0, "high": 1.0}
    with pytest.raises(ScenarioConfigError, match="sensors: must corrupt some sensor"):
        load_shift(_write(tmp_path, clean, "sensor"))


def test_unknown_shift_name_lists_the_known_ones():
    with pytest.raises(ScenarioConfigError, match="no such shift; known: nominal, weather"):
        load_shift("fog")
    with pytest.raises(ScenarioConfigError, match="no such shift"):
        apply_shift(load_family("nominal-urban"), "fog")


# ---- apply_shift ---------------------------------------------------------------------------


def test_intensity_interpolates_low_and_high_linearly():
    family = load_family("nominal-urban")  # friction 0.95-1.05, visibility 2000-10000
    weather = load_shift("weather")  # friction 0.38-0.82, visibility 80-600
    assert apply_shift(family, weather, 0.0) == family
    full = apply_shift(family, weather, 1.0)
    assert full.weather == weather.weather  # exactly the shift's ranges, no rounding
    assert full.shift == ShiftConfig(name="weather", at_step=400)
    assert apply_shift(family, "weather") == full  # the definition's default intensity 1
    half = apply_shift(family, weather, 0.5)
    assert half.weather.friction.low == pytest.approx((0.95 + 0.38) / 2)
    assert half.weather.friction.high == pytest.approx((1.05 + 0.82) / 2)
    assert half.weather.visibility_m.low == pytest.approx(1040.0)
    assert half.weather.rain_intensity == Uniform(0.15, 0.5)
    assert half.shift == ShiftConfig(name="weather", at_step=400, partial=True)
    quarter = apply_shift(family, weather, 0.25).weather.friction
    assert quarter.low == pytest.approx(0.95 - 0.25 * 0.57)
    assert quarter.high == pytest.approx(1.05 - 0.25 * 0.23)
    # what the shift does not change stays the family's
    assert half.sensors == family.sensors and half.behaviour == family.behaviour
    assert (half.route, half.demand, half.episode) == (family.route, family.demand, family.episode)
    assert half.family == family.family
    assert interpolate(Uniform(0.0, 0.0), Uniform(0.05, 0.35), 0.5) == Uniform(0.025, 0.175)


def test_aggressive_probability_interpolates_from_the_family_or_from_five_percent():
    none = apply_shift(load_family("nominal-urban"), "behaviour", 0.5).behaviour
    assert none.aggressive_probability.low == pytest.approx(0.05)
    assert none.aggressive_probability.high == pytest.approx(0.25)
    dense = apply_shift(load_family("dense-highway"), "behaviour", 0.5).behaviour
    assert dense.aggressive_probability.low == pytest.approx(0.075)  # 0.10 -> 0.05
    assert dense.aggressive_probability.high == pytest.approx(0.40)  # 0.35 -> 0.45
    assert set(none.eval_profiles) == set(dense.eval_profiles) == HELD_OUT
    # nominal-urban trains without aggressive drivers: the training one is added
    assert none.train_profiles == {"nominal": 0.8, "cautious": 0.2, "aggressive": 1.0}
    assert dense.train_profiles == load_family("dense-highway").behaviour.train_profiles


def test_combined_shift_at_full_intensity_samples_adverse_held_out_corrupted_episodes():
    family = load_family("nominal-urban")
    shifted = apply_shift(family, "combined", 1.0)
    reference = load_family("combined-shift")
    assert shifted.weather == reference.weather and shifted.sensors == reference.sensors
    assert shifted.behaviour.eval_profiles == reference.behaviour.eval_profiles
    assert shifted.shift == reference.shift == ShiftConfig(name="combined", at_step=400)
    profiles = load_behaviours()
    frictions, dropouts = [], []
    for index in range(20):
        spec = sample_episode(shifted, "eval", index)
        assert 0.38 <= spec.weather.friction <= 0.82
        assert 0.05 <= spec.sensors.camera_dropout <= 0.35
        assert 0.05 <= spec.behaviour.aggressive_probability <= 0.45
        shares = spec.behaviour.profile_shares
        assert set(shares) <= HELD_OUT and sum(shares.values()) == pytest.approx(1.0)
        assert all(profiles[p].split == "eval" for p in shares)
        assert spec.shift == ShiftConfig(name="combined", at_step=400)
        frictions.append(spec.weather.friction)
        dropouts.append(spec.sensors.camera_dropout)
    assert max(frictions) - min(frictions) > 0.2 and min(dropouts) > 0
    train = sample_episode(shifted, "train", 0).behaviour.profile_shares
    assert set(train) <= TRAINING


def test_combined_shift_at_intensity_zero_samples_the_nominal_family():
    family = load_family("nominal-urban")
    assert apply_shift(family, "combined", 0.0) == family
    for index in range(5):
        spec = sample_episode(apply_shift(family, "combined", 0.0), "eval", index)
        assert spec == sample_episode(family, "eval", index)
        assert spec.sensors.camera_dropout == 0.0 and spec.weather.friction >= 0.95


@pytest.mark.parametrize("name", FAMILIES)
def test_nominal_shift_changes_nothing(name):
    family = load_family(name)
    assert apply_shift(family, "nominal") == family
    assert apply_shift(family, "nominal", 1.0) == family
    assert all(apply_shift(family, s, 0.0) == family for s in SHIFT_NAMES)


@pytest.mark.parametrize("name", FAMILIES)
@pytest.mark.parametrize("shift", ["behaviour", "combined"])
def test_training_and_evaluation_profiles_stay_disjoint(name, shift):
    profiles = load_behaviours()
    for intensity in (0.1, 0.5, 1.0):
        behaviour = apply_shift(load_family(name), shift, intensity).behaviour
        train, evaluation = set(behaviour.train_profiles), set(behaviour.eval_profiles)
        assert not train & evaluation
        assert {profiles[p].split for p in train} == {"train"}
        assert {profiles[p].split for p in evaluation} == {"eval"}


def _yaml_ready(value):
    if isinstance(value, dict):
        return {k: _yaml_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_yaml_ready(v) for v in value]
    return value


@pytest.mark.parametrize(
    ("family", "shift", "intensity"),
    [
        ("nominal-urban", "combined", 1.0),
        ("nominal-urban", "combined", 0.5),
        ("dense-highway", "behaviour", 0.3),
        ("adverse-weather", "sensor", 1.0),
        ("combined-shift", "weather", 0.7),
    ],
)
def test_shifted_family_passes_load_family_validation(tmp_path, family, shift, intensity):
    shifted = apply_shift(load_family(family), shift, intensity)
    data = _yaml_ready(dataclasses.asdict(shifted))
    path = tmp_path / f"{family}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    assert load_family(path) == shifted


def test_full_shift_rules_still_hold_at_intensity_one():
    family = load_family("nominal-urban")
    with pytest.raises(FieldProblem, match="outside the adverse band"):
        dataclasses.replace(
            apply_shift(family, "weather", 1.0),
            weather=apply_shift(family, "weather", 0.5).weather,
        )


@pytest.mark.parametrize("bad", [-0.1, 1.5, math.nan, True, "high"])
def test_intensity_outside_zero_to_one_is_refused(bad):
    with pytest.raises(ValueError, match="intensity"):
        apply_shift(load_family("nominal-urban"), "weather", bad)


# ---- shift-intensity grid --------------------------------------------------------------------


def test_heatmap_grid_cells_are_the_product_of_its_axes_in_a_stable_order():
    grid = load_grid()
    assert isinstance(grid, IntensityGrid) and load_grid("heatmap") == grid
    assert grid.friction == (0.38, 0.49, 0.60, 0.71, 0.82)
    assert grid.aggressive_probability == (0.05, 0.15, 0.25, 0.35, 0.45)
    assert grid.camera_dropout == (0.0, 0.35)
    cells = grid_cells(grid)
    assert len(cells) == math.prod(grid.shape) == 5 * 5 * 2
    assert len({c.key for c in cells}) == len(cells)
    assert cells == grid_cells(load_grid())
    assert cells[0].key == "mu0.38_agg0.05_drop0.00"
    assert cells[1].key == "mu0.38_agg0.05_drop0.35"
    assert cells[2].key == "mu0.38_agg0.15_drop0.00"
    assert cells[-1].key == "mu0.82_agg0.45_drop0.35"
    expected = itertools.product(grid.friction, grid.aggressive_probability, grid.camera_dropout)
    assert [(c.friction, c.aggressive_probability, c.camera_dropout) for c in cells] == list(
        expected
    )


@pytest.mark.parametrize("family_name", ["nominal-urban", "dense-highway"])
def test_apply_cell_pins_the_cell_values_in_every_episode(family_name):
    family = load_family(family_name)
    cells = grid_cells(load_grid())
    for cell in (cells[0], cells[len(cells) // 2 + 1], cells[-1]):
        pinned = apply_cell(family, cell)
        assert pinned.shift == ShiftConfig(name="combined", at_step=400, partial=True)
        assert pinned.weather.visibility_m == family.weather.visibility_m
        assert pinned.sensors.camera_blur == family.sensors.camera_blur
        assert pinned.demand == family.demand
        for index in range(6):
            spec = sample_episode(pinned, "eval", index)
            assert spec.weather.friction == cell.friction
            assert spec.behaviour.aggressive_probability == cell.aggressive_probability
            assert spec.sensors.camera_dropout == cell.camera_dropout
            assert set(spec.behaviour.profile_shares) <= HELD_OUT
    assert apply_cell(family, cells[0], at_step=None).shift.at_step is None
    with pytest.raises(ValueError, match="at_step"):
        apply_cell(family, cells[0], at_step=0)


def test_a_grid_without_a_dropout_axis_keeps_the_family_dropout(tmp_path):
    data = _raw(GRIDS_DIR, "heatmap")
    del data["camera_dropout"]
    data["friction"] = [0.38, 0.82, 1.0]  # 1.0: a dry-road column
    grid = load_grid(_write(tmp_path, data, "small"))
    cells = grid_cells(grid)
    assert grid.shape == (3, 5) and len(cells) == 15
    assert cells[-1].key == "mu1.00_agg0.45"
    family = load_family("combined-shift")
    spec = sample_episode(apply_cell(family, cells[-1]), "eval", 0)
    assert spec.weather.friction == 1.0
    assert spec.sensors.camera_dropout in family.sensors.camera_dropout


@pytest.mark.parametrize(
    ("dotted", "value", "expected"),
    [
        ("friction", [0.38, 0.9], "friction[1]: 0.9 is outside the adverse band 0.38-0.82"),
        ("friction", [0.3, 0.5], "friction[0]: 0.3 is below the allowed 0.38"),
        ("friction", [0.38, 1.1], "friction[1]: 1.1 is above the allowed 1"),
        ("aggressive_probability", [0.05, 0.5], "aggressive_probability[1]: 0.5 is above"),
        ("aggressive_probability", [0.0, 0.1], "aggressive_probability[0]: 0 is below"),
        ("camera_dropout", [0.0, 0.4], "camera_dropout[1]: 0.4 is above the allowed 0.35"),
        ("friction", [0.49, 0.38], "friction[1]: 0.38 does not follow 0.49"),
        ("friction", [0.38, 0.38], "friction[1]: 0.38 does not follow 0.38"),
        ("friction", [0.385], "friction[0]: 0.385 is not a multiple of 0.01"),
        ("friction", [], "friction: must list at least one value"),
        ("camera_droput", [0.0], "camera_droput: unknown field (did you mean 'camera_dropout'"),
        ("aggressive_probability", DELETE, "aggressive_probability: missing required field"),
    ],
)
def test_bad_grid_values_raise_naming_file_and_field(tmp_path, dotted, value, expected):
    path = _write(tmp_path, with_field(_raw(GRIDS_DIR, "heatmap"), dotted, value), "grid")
    with pytest.raises(ScenarioConfigError) as caught:
        load_grid(path)
    message = str(caught.value)
    assert path.name in message and expected in message


def test_grid_cells_outside_the_bands_are_refused():
    with pytest.raises(ValueError, match=re.escape("friction: 0.2 is outside the adverse band")):
        GridCell(0.2, 0.05, 0.0)
    with pytest.raises(ValueError, match=re.escape("camera_dropout: 0.5 is outside 0-0.35")):
        GridCell(0.38, 0.05, 0.5)
    with pytest.raises(ScenarioConfigError, match="no such grid; known: heatmap"):
        load_grid("mosaic")
