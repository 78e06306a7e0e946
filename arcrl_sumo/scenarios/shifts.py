"""Named distribution shifts and the shift-intensity grid, applied to scenario families.

A named shift (``scenarios/shifts/<name>.yaml``: nominal, weather, behaviour, sensor,
combined) gives the conditions it changes at full intensity. :func:`apply_shift` turns a
family into the same family under that shift at an intensity in [0, 1]:

* Every range the shift changes is interpolated linearly, its low and its high end
  separately: at intensity ``t`` the family's ``Uniform(a_low, a_high)`` and the shift's
  ``Uniform(b_low, b_high)`` give ``Uniform((1 - t) a_low + t b_low, (1 - t) a_high +
  t b_high)``. So ``t = 0`` is the family's range, ``t = 1`` exactly the shift's range,
  and e.g. nominal-urban's friction 0.95-1.05 under the weather shift (0.38-0.82) is
  0.665-0.935 at ``t = 0.5``. A section the shift has (weather, sensors) is interpolated
  field by field as a whole; a section it lacks stays the family's.
* The aggressive-driver probability interpolates the same way, from the family's range,
  or from 0.05 (the nominal aggressive share before a behaviour shift, the grid's low
  end) when the family has no aggressive drivers.
* For ``t > 0`` a shift that changes behaviour puts its held-out (split: eval) profiles
  in the evaluation split. Training profiles stay the family's; only where they name no
  aggressive profile and the aggressive probability becomes nonzero are the library's
  aggressive training profiles added (weight 1), because every split with a nonzero
  aggressive probability needs an aggressive profile to select (``check_family``).
* The family's shift becomes ``ShiftConfig(name, at_step)`` of the definition, marked
  ``partial`` below intensity 1. Intensity 0 and the nominal shift change nothing: the
  family is returned as it is.

The family name stays the same, so ``setup_from_spec`` still finds the family's pre-shift
training profiles by name. The result passes the same validation as ``load_family``.

The heatmap grid (``scenarios/grids/heatmap.yaml``) crosses friction, aggressive-driver
probability and, optionally, camera dropout; :func:`apply_cell` pins one cell's values.
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

from arcrl_sumo.scenarios.behaviour import BehaviourProfile, check_family, load_behaviours
from arcrl_sumo.scenarios.config import (
    ADVERSE_FRICTION,
    AGGRESSIVE_PROBABILITY,
    SCENARIOS_DIR,
    SHIFT_NAMES,
    BehaviourConfig,
    FamilyConfig,
    FieldProblem,
    ScenarioConfigError,
    SensorConfig,
    ShiftConfig,
    ShiftName,
    Uniform,
    WeatherConfig,
    display_path,
    load_yaml,
    number,
)

SHIFTS_DIR = SCENARIOS_DIR / "shifts"
"""One YAML file per named shift."""
GRIDS_DIR = SCENARIOS_DIR / "grids"
"""Shift-intensity grids."""
DEFAULT_SHIFT_STEP = 400
"""Control step (20 Hz) of the unannounced mid-episode shift: 20 s into the ego's drive."""
DRY_FRICTION = 1.0
"""Friction of a dry-road grid column, besides the adverse band."""
MAX_CAMERA_DROPOUT = 0.35
"""Highest camera frame-loss probability of the SPEC."""

T = TypeVar("T", WeatherConfig, SensorConfig)


# ---------------------------------------------------------------------------------------
# Shift definitions
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class ShiftBehaviour:
    """Driver behaviour of a shift at full intensity.

    Attributes:
        eval_profiles: Held-out (split: eval) profile name -> relative weight in
            evaluation episodes [-]; training profiles are never changed.
        aggressive_probability: Probability that a background vehicle is aggressive [-],
            within [0.05, 0.45].
    """

    eval_profiles: dict[str, float] = field(metadata={"range": (0.0, 1e6)})
    aggressive_probability: Uniform = field(metadata={"range": AGGRESSIVE_PROBABILITY})

    def __post_init__(self) -> None:
        if not self.eval_profiles:
            raise FieldProblem("eval_profiles", "must name at least one profile")
        for profile, weight in self.eval_profiles.items():
            if weight <= 0:
                raise FieldProblem(f"eval_profiles.{profile}", "weight must be above 0")


@dataclass(frozen=True, kw_only=True)
class ShiftDefinition:
    """One named distribution shift (``scenarios/shifts/<name>.yaml``).

    The sections give the conditions at full intensity (1), each complete; a shift has
    exactly the sections its name changes (weather: weather; behaviour: behaviour;
    sensor: sensors; combined: all three; nominal: none).

    Attributes:
        name: The shift, also the file's stem: nominal, weather, behaviour, sensor or
            combined.
        description: What the shift changes, in a sentence.
        intensity: Intensity :func:`apply_shift` uses when given none [0-1].
        at_step: Control step (20 Hz) of the unannounced mid-episode shift [step]; null:
            the shifted conditions hold from the start. Default 400; null for nominal.
        weather: Road and weather at full intensity; friction within 0.38-0.82.
        behaviour: Held-out driver profiles and aggressive probability at full intensity.
        sensors: Perception corruption at full intensity; must corrupt some sensor.
    """

    name: ShiftName
    description: str
    intensity: float = field(default=1.0, metadata={"range": (0.0, 1.0)})
    at_step: int | None = field(default=DEFAULT_SHIFT_STEP, metadata={"range": (1, 10**6)})
    weather: WeatherConfig | None = None
    behaviour: ShiftBehaviour | None = None
    sensors: SensorConfig | None = None

    def __post_init__(self) -> None:
        if not self.description.strip():
            raise FieldProblem("description", "must not be empty")
        config = self.config
        changes = {
            "weather": config.changes_weather,
            "behaviour": config.changes_behaviour,
            "sensors": config.changes_sensors,
        }
        for section, changed in changes.items():
            present = getattr(self, section) is not None
            if changed and not present:
                raise FieldProblem(section, f"required: a {self.name} shift changes {section}")
            if present and not changed:
                raise FieldProblem(
                    section, f"a {self.name} shift does not change {section}; leave it out"
                )
        if self.name == "nominal" and self.at_step is not None:
            raise FieldProblem("at_step", "a nominal shift switches nothing; use null")
        if self.weather is not None:
            friction = self.weather.friction
            low, high = ADVERSE_FRICTION
            if not (low <= friction.low and friction.high <= high):
                raise FieldProblem(
                    "weather.friction",
                    f"{friction} is outside the adverse band {number(low)}-{number(high)}",
                )
        if self.sensors is not None and not self.sensors.corrupted:
            raise FieldProblem("sensors", "must corrupt some sensor")

    @property
    def config(self) -> ShiftConfig:
        """The family ``shift`` section this shift sets at full intensity."""
        return ShiftConfig(name=self.name, at_step=self.at_step)


def check_shift(definition: ShiftDefinition, profiles: dict[str, BehaviourProfile]) -> None:
    """Check a shift's behaviour profiles against the library.

    Evaluation weights may name only held-out (split: eval) profiles, and must include an
    aggressive one for the aggressive probability to select.

    Raises:
        FieldProblem: with the field path within the definition.
    """
    if definition.behaviour is None:
        return
    weights = definition.behaviour.eval_profiles
    for name in weights:
        path = f"behaviour.eval_profiles.{name}"
        if name not in profiles:
            raise FieldProblem(path, f"unknown profile; known: {', '.join(profiles)}")
        if profiles[name].split != "eval":
            raise FieldProblem(
                path,
                f"{name!r} is a training profile; a shift evaluates only on held-out "
                "(split: eval) profiles",
            )
    if not any(profiles[name].aggressive for name in weights):
        raise FieldProblem(
            "behaviour.eval_profiles",
            "has no aggressive profile for behaviour.aggressive_probability to select",
        )


def list_shifts(folder: Path = SHIFTS_DIR) -> list[str]:
    """Names of the shift definitions in ``folder``, in :data:`SHIFT_NAMES` order."""
    order = {name: k for k, name in enumerate(SHIFT_NAMES)}
    stems = (p.stem for p in folder.glob("*.yaml"))
    return sorted(stems, key=lambda stem: (order.get(stem, len(order)), stem))


def _resolve(name_or_path: str | Path, folder: Path, kind: str, known: list[str]) -> Path:
    text = str(name_or_path)
    path = Path(text)
    if text.endswith((".yaml", ".yml")) or path.exists():
        return path
    path = folder / f"{text}.yaml"
    if not path.exists():
        raise ScenarioConfigError(text, "", f"no such {kind}; known: {', '.join(known)}")
    return path


def load_shift(name_or_path: str | Path) -> ShiftDefinition:
    """Load and validate a named shift (``scenarios/shifts/<name>.yaml``) or a shift file.

    The ``name`` field must match the file's stem, and behaviour profiles must be held-out
    profiles of the library.

    Raises:
        ScenarioConfigError: naming the file, the field path and the problem; for an
            unknown name, listing the known shifts.
    """
    path = _resolve(name_or_path, SHIFTS_DIR, "shift", list_shifts())
    definition = load_yaml(ShiftDefinition, path)
    source = display_path(path)
    if definition.name != path.stem:
        raise ScenarioConfigError(
            source, "name", f"{definition.name!r} does not match the file name {path.stem!r}"
        )
    try:
        check_shift(definition, load_behaviours())
    except FieldProblem as problem:
        raise ScenarioConfigError(source, problem.field, problem.problem) from None
    return definition


# ---------------------------------------------------------------------------------------
# Applying a shift
# ---------------------------------------------------------------------------------------


def _mix(nominal: float, full: float, intensity: float) -> float:
    """``(1 - t) nominal + t full``: exactly ``nominal`` at 0 and ``full`` at 1."""
    value = (1.0 - intensity) * nominal + intensity * full
    return min(max(value, min(nominal, full)), max(nominal, full))


def interpolate(nominal: Uniform, full: Uniform, intensity: float) -> Uniform:
    """The range at ``intensity``: low and high ends each linear from nominal to full.

    Example: ``interpolate(Uniform(0.95, 1.05), Uniform(0.38, 0.82), 0.5)`` is
    ``Uniform(0.665, 0.935)``.
    """
    return Uniform(_mix(nominal.low, full.low, intensity), _mix(nominal.high, full.high, intensity))


def _interpolate_config(nominal: T, full: T, intensity: float) -> T:
    values = {
        f.name: interpolate(getattr(nominal, f.name), getattr(full, f.name), intensity)
        for f in dataclasses.fields(nominal)
    }
    return type(nominal)(**values)


def check_intensity(intensity: float) -> float:
    """``intensity`` as a float in [0, 1].

    Raises:
        ValueError: naming ``intensity``, for a non-number, NaN or a value outside [0, 1].
    """
    if isinstance(intensity, bool) or not isinstance(intensity, (int, float)):
        raise ValueError(f"intensity must be a number in [0, 1], not {intensity!r}")
    if not 0.0 <= intensity <= 1.0:  # also rejects NaN
        raise ValueError(f"intensity must be in [0, 1], got {intensity}")
    return float(intensity)


def _train_profiles(
    weights: dict[str, float], aggressive: Uniform, profiles: dict[str, BehaviourProfile]
) -> dict[str, float]:
    """The family's training weights, plus the aggressive training profiles if it has none."""
    weights = dict(weights)
    if aggressive.is_zero or any(profiles[n].aggressive for n in weights if n in profiles):
        return weights
    for name, profile in profiles.items():
        if profile.split == "train" and profile.aggressive:
            weights[name] = 1.0
    return weights


def _validated(family: FamilyConfig, changes: dict[str, object], source: str) -> FamilyConfig:
    """``family`` with ``changes``, checked like :func:`~.sampler.load_family` checks."""
    try:
        shifted = dataclasses.replace(family, **changes)
        check_family(shifted, load_behaviours())
    except FieldProblem as problem:
        raise ScenarioConfigError(source, problem.field, problem.problem) from None
    return shifted


def apply_shift(
    family: FamilyConfig, shift: ShiftDefinition | str, intensity: float | None = None
) -> FamilyConfig:
    """The family under a named shift at an intensity (see the module docstring).

    Args:
        family: A loaded family (``load_family``).
        shift: A shift definition, or a shift name or file for :func:`load_shift`.
        intensity: 0 (the family unchanged) to 1 (the shift's full ranges); None: the
            definition's default intensity.

    Returns:
        A new frozen family whose weather, behaviour, sensors and shift realise the shift.

    Raises:
        ValueError: for an intensity outside [0, 1].
        ScenarioConfigError: for an unknown or invalid shift, or a result that fails the
            family checks (e.g. a behaviour shift on a library without aggressive
            training profiles).
    """
    definition = shift if isinstance(shift, ShiftDefinition) else load_shift(shift)
    t = check_intensity(definition.intensity if intensity is None else intensity)
    if definition.name == "nominal" or t == 0.0:
        return family
    changes: dict[str, object] = {}
    if definition.weather is not None:
        changes["weather"] = _interpolate_config(family.weather, definition.weather, t)
    if definition.sensors is not None:
        changes["sensors"] = _interpolate_config(family.sensors, definition.sensors, t)
    if definition.behaviour is not None:
        base = family.behaviour.aggressive_probability
        if base.is_zero:
            base = Uniform(AGGRESSIVE_PROBABILITY[0], AGGRESSIVE_PROBABILITY[0])
        aggressive = interpolate(base, definition.behaviour.aggressive_probability, t)
        changes["behaviour"] = BehaviourConfig(
            train_profiles=_train_profiles(
                family.behaviour.train_profiles, aggressive, load_behaviours()
            ),
            eval_profiles=dict(definition.behaviour.eval_profiles),
            aggressive_probability=aggressive,
        )
    changes["shift"] = ShiftConfig(
        name=definition.name, at_step=definition.at_step, partial=t < 1.0
    )
    source = f"{family.family} under the {definition.name} shift at intensity {number(t)}"
    return _validated(family, changes, source)


# ---------------------------------------------------------------------------------------
# Shift-intensity grid
# ---------------------------------------------------------------------------------------


def _check_axis(name: str, values: tuple[float, ...]) -> None:
    if not values:
        raise FieldProblem(name, "must list at least one value")
    for k, value in enumerate(values):
        if abs(value * 100 - round(value * 100)) > 1e-9:
            raise FieldProblem(f"{name}[{k}]", f"{value} is not a multiple of 0.01")
        if k and not values[k - 1] < value:
            raise FieldProblem(
                f"{name}[{k}]",
                f"{number(value)} does not follow {number(values[k - 1])}: values must "
                "increase, without repeats",
            )


def _check_friction(value: float, path: str) -> None:
    low, high = ADVERSE_FRICTION
    if not (low <= value <= high or value == DRY_FRICTION):
        raise FieldProblem(
            path,
            f"{number(value)} is outside the adverse band {number(low)}-{number(high)} "
            f"(or {number(DRY_FRICTION)} for a dry road)",
        )


def _check_band(value: float, bounds: tuple[float, float], path: str) -> None:
    if not bounds[0] <= value <= bounds[1]:
        raise FieldProblem(
            path, f"{number(value)} is outside {number(bounds[0])}-{number(bounds[1])}"
        )


@dataclass(frozen=True, kw_only=True)
class IntensityGrid:
    """A shift-intensity grid (``scenarios/grids/<name>.yaml``): the heatmap's axes.

    Axis values are multiples of 0.01 in increasing order.

    Attributes:
        description: What the grid covers, in a sentence.
        friction: Tyre-road friction values [-], within the adverse band 0.38-0.82, or
            1.0 for a dry-road column.
        aggressive_probability: Aggressive-driver probabilities [-], within 0.05-0.45.
        camera_dropout: Camera frame-loss probabilities [-], within 0-0.35; null or
            absent: not an axis, cells keep the family's camera dropout.
    """

    description: str
    friction: tuple[float, ...] = field(metadata={"range": (ADVERSE_FRICTION[0], DRY_FRICTION)})
    aggressive_probability: tuple[float, ...] = field(metadata={"range": AGGRESSIVE_PROBABILITY})
    camera_dropout: tuple[float, ...] | None = field(
        default=None, metadata={"range": (0.0, MAX_CAMERA_DROPOUT)}
    )

    def __post_init__(self) -> None:
        if not self.description.strip():
            raise FieldProblem("description", "must not be empty")
        for k, value in enumerate(self.friction):
            _check_friction(value, f"friction[{k}]")
        for k, value in enumerate(self.aggressive_probability):
            _check_band(value, AGGRESSIVE_PROBABILITY, f"aggressive_probability[{k}]")
        for k, value in enumerate(self.camera_dropout or ()):
            _check_band(value, (0.0, MAX_CAMERA_DROPOUT), f"camera_dropout[{k}]")
        _check_axis("friction", self.friction)
        _check_axis("aggressive_probability", self.aggressive_probability)
        if self.camera_dropout is not None:
            _check_axis("camera_dropout", self.camera_dropout)

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of values per axis (friction, aggressive probability[, dropout])."""
        axes = (self.friction, self.aggressive_probability, self.camera_dropout)
        return tuple(len(axis) for axis in axes if axis is not None)


@dataclass(frozen=True)
class GridCell:
    """One heatmap cell: the pinned values of the shifted quantities.

    Attributes:
        friction: Tyre-road friction [-].
        aggressive_probability: Probability that a background vehicle is aggressive [-].
        camera_dropout: Camera frame-loss probability [-]; None: the family's.
        key: Stable name of the cell, e.g. ``mu0.38_agg0.05_drop0.00`` (no ``_drop`` part
            when dropout is not an axis).
    """

    friction: float
    aggressive_probability: float
    camera_dropout: float | None = None
    key: str = field(init=False)

    def __post_init__(self) -> None:
        _check_friction(self.friction, "friction")
        _check_band(self.aggressive_probability, AGGRESSIVE_PROBABILITY, "aggressive_probability")
        key = f"mu{self.friction:.2f}_agg{self.aggressive_probability:.2f}"
        if self.camera_dropout is not None:
            _check_band(self.camera_dropout, (0.0, MAX_CAMERA_DROPOUT), "camera_dropout")
            key += f"_drop{self.camera_dropout:.2f}"
        object.__setattr__(self, "key", key)


def list_grids(folder: Path = GRIDS_DIR) -> list[str]:
    """Names of the grids in ``folder``."""
    return sorted(p.stem for p in folder.glob("*.yaml"))


def load_grid(name_or_path: str | Path = "heatmap") -> IntensityGrid:
    """Load and validate a grid by name (``scenarios/grids/<name>.yaml``) or path.

    Raises:
        ScenarioConfigError: naming the file, the field path and the problem; for an
            unknown name, listing the known grids.
    """
    return load_yaml(IntensityGrid, _resolve(name_or_path, GRIDS_DIR, "grid", list_grids()))


def grid_cells(grid: IntensityGrid) -> list[GridCell]:
    """Every cell of ``grid``: friction-major, then aggressive probability, then dropout.

    The order follows the (increasing) axis values, so it is the same on every call.
    """
    dropouts = grid.camera_dropout if grid.camera_dropout is not None else (None,)
    return [
        GridCell(friction, aggressive, dropout)
        for friction, aggressive, dropout in itertools.product(
            grid.friction, grid.aggressive_probability, dropouts
        )
    ]


def apply_cell(
    family: FamilyConfig, cell: GridCell, at_step: int | None = DEFAULT_SHIFT_STEP
) -> FamilyConfig:
    """The family in one heatmap cell: the combined shift with the cell's values pinned.

    Friction, aggressive probability and (when the cell has one) camera dropout become
    point ranges ``Uniform(v, v)``, so every episode has exactly the cell's values.
    Evaluation uses the combined shift's held-out profiles; training profiles stay the
    family's (plus the aggressive training profiles where it has none, as in
    :func:`apply_shift`); everything else is the family's. The shift is a partial
    ``combined`` shift at ``at_step``.

    Args:
        family: A loaded family.
        cell: One of :func:`grid_cells`.
        at_step: Control step of the unannounced shift; None: from the start.

    Raises:
        ValueError: for an ``at_step`` that is not None or an integer in 1 to 10**6.
        ScenarioConfigError: for a result that fails the family checks.
    """
    if at_step is not None and (
        isinstance(at_step, bool) or not isinstance(at_step, int) or not 1 <= at_step <= 10**6
    ):
        raise ValueError(f"at_step must be None or an integer in 1 to 10**6, not {at_step!r}")
    combined = load_shift("combined")
    assert combined.behaviour is not None  # checked by ShiftDefinition
    aggressive = Uniform(cell.aggressive_probability, cell.aggressive_probability)
    sensors = family.sensors
    if cell.camera_dropout is not None:
        dropout = Uniform(cell.camera_dropout, cell.camera_dropout)
        sensors = dataclasses.replace(sensors, camera_dropout=dropout)
    changes: dict[str, object] = {
        "weather": dataclasses.replace(
            family.weather, friction=Uniform(cell.friction, cell.friction)
        ),
        "behaviour": BehaviourConfig(
            train_profiles=_train_profiles(
                family.behaviour.train_profiles, aggressive, load_behaviours()
            ),
            eval_profiles=dict(combined.behaviour.eval_profiles),
            aggressive_probability=aggressive,
        ),
        "sensors": sensors,
        "shift": ShiftConfig(name="combined", at_step=at_step, partial=True),
    }
    return _validated(family, changes, f"{family.family} in heatmap cell {cell.key}")
