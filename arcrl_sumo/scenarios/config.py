"""Scenario family configs: frozen, typed dataclasses read from ``scenarios/*.yaml``.

Validation is strict, because a misspelt key that is silently ignored runs a whole
experiment under the wrong conditions. An unknown key, a missing required key, a wrong type
or an out-of-range value raises :class:`ScenarioConfigError` naming the file, the dotted
field path and the problem, e.g. ``scenarios/nominal-urban.yaml:
demand.urban_veh_per_h_per_approach: high 1500 is above the allowed 1180``.

The loader (:func:`from_mapping`) is generic: it walks a dataclass's fields and type hints
and checks each field's ``metadata["range"]``, so adding a field to a config needs no loader
code. Cross-field rules live in each class's ``__post_init__`` and raise
:class:`FieldProblem` with a path relative to that class; the loader prefixes the rest.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import random
import types
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, TypeVar, Union, get_args, get_origin, get_type_hints

import yaml

from arcrl_sumo.networks.registry import CATEGORIES
from arcrl_sumo.networks.routes import Range

SCENARIOS_DIR = Path(__file__).resolve().parents[2] / "scenarios"
"""The repository's ``scenarios/`` folder: one YAML file per family, plus behaviours.yaml."""

T = TypeVar("T")

INF = math.inf
ADVERSE_FRICTION = (0.38, 0.82)
"""Tyre-road friction band of the adverse-weather shift (SPEC: 0.38 to 0.82)."""
AGGRESSIVE_PROBABILITY = (0.05, 0.45)
"""Aggressive-agent probability band of the shift-intensity grid (SPEC: 0.05 to 0.45)."""

Category = Literal["towns", "intersections", "highways"]
ShiftName = Literal["nominal", "weather", "behaviour", "sensor", "combined"]
SHIFT_NAMES: tuple[str, ...] = get_args(ShiftName)
assert get_args(Category) == CATEGORIES, "Category must list the registry's categories"


class ScenarioConfigError(ValueError):
    """A config file is invalid; the message names the file, the field path and the problem.

    Attributes:
        source: The file (or a description of where the data came from).
        field: Dotted path of the offending field, e.g. ``weather.friction``.
        problem: What is wrong with it.
    """

    def __init__(self, source: str, field: str, problem: str) -> None:
        self.source, self.field, self.problem = source, field, problem
        super().__init__(f"{source}: {field}: {problem}" if field else f"{source}: {problem}")

    def __reduce__(self):
        # picklable with its three arguments (a worker process's error reaches its pool)
        return type(self), (self.source, self.field, self.problem)


class FieldProblem(ValueError):
    """An invalid value, with a field path relative to the object that found it.

    Raised by ``__post_init__`` validators; :func:`from_mapping` turns it into a
    :class:`ScenarioConfigError` with the full path and the file name.

    Attributes:
        field: Dotted path below the validating object ("" for the object itself).
        problem: What is wrong.
    """

    def __init__(self, field: str, problem: str) -> None:
        self.field, self.problem = field, problem
        super().__init__(f"{field}: {problem}" if field else problem)

    def __reduce__(self):
        return type(self), (self.field, self.problem)


def join_path(path: str, key: str) -> str:
    """Dotted field path ``path.key`` (``path[3]`` for list items, ``path`` for "")."""
    if not key:
        return path
    if not path:
        return key
    return f"{path}{key}" if key.startswith("[") else f"{path}.{key}"


def number(value: float) -> str:
    """A number as people write it: 1500.0 -> ``1500``, 0.38 -> ``0.38``."""
    return f"{value:g}"


@dataclass(frozen=True)
class Uniform:
    """A uniform distribution over the closed interval [low, high].

    Attributes:
        low: Lower bound, in the unit of the field that holds it.
        high: Upper bound, in the same unit; ``.inf`` only where a field allows it.
    """

    low: float
    high: float

    def __post_init__(self) -> None:
        if not self.low <= self.high:  # also rejects NaN
            raise FieldProblem("", f"low {number(self.low)} is above high {number(self.high)}")

    def __contains__(self, value: float) -> bool:
        return self.low <= value <= self.high

    @property
    def midpoint(self) -> float:
        """Mean of the distribution."""
        return 0.5 * (self.low + self.high)

    @property
    def is_zero(self) -> bool:
        """True for the point mass at 0 (a disabled effect)."""
        return self.low == 0.0 and self.high == 0.0

    def sample(self, rng: random.Random) -> float:
        """One draw; always consumes one number from ``rng``, even when low == high."""
        return rng.uniform(self.low, self.high)

    def as_range(self) -> Range:
        """The interval as a route-sampler :class:`~arcrl_sumo.networks.routes.Range`."""
        return Range(self.low, self.high)

    def __str__(self) -> str:
        return f"{number(self.low)}-{number(self.high)}"


# ---------------------------------------------------------------------------------------
# Generic loader
# ---------------------------------------------------------------------------------------


def from_mapping(cls: type[T], data: object, source: str = "<mapping>") -> T:
    """Build the frozen dataclass ``cls`` from plain data, validating strictly.

    Supported field types: float, int, str, bool, Literal, ``X | None``, ``tuple[X, ...]``,
    ``list[X]`` (built as a tuple), ``dict[str, X]`` and nested dataclasses. A field's
    ``metadata["range"] = (low, high)`` bounds its value: a number, both ends of a
    :class:`Uniform`, or every value of a dict / item of a tuple.

    Args:
        cls: The dataclass to build.
        data: Parsed YAML (a mapping).
        source: Name of the file, used in error messages.

    Raises:
        ScenarioConfigError: naming ``source``, the dotted field path and the problem.
    """
    try:
        return _build(cls, data, "")
    except FieldProblem as problem:
        raise ScenarioConfigError(source, problem.field, problem.problem) from None


def load_yaml(cls: type[T], path: Path | str) -> T:
    """Read a YAML file into the dataclass ``cls`` (see :func:`from_mapping`).

    Raises:
        ScenarioConfigError: for a missing file, invalid YAML (duplicate keys included) or
            any invalid field.
    """
    path = Path(path)
    source = display_path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ScenarioConfigError(source, "", f"cannot read ({error.strerror})") from None
    try:
        data = yaml.load(text, Loader=_StrictLoader)
    except yaml.YAMLError as error:
        raise ScenarioConfigError(source, "", f"not valid YAML ({error})") from None
    return from_mapping(cls, data, source)


def display_path(path: Path) -> str:
    """``path`` relative to the working directory when below it, else absolute."""
    resolved = path.resolve()
    try:
        return str(resolved.relative_to(Path.cwd()))
    except ValueError:
        return str(resolved)


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that rejects duplicate mapping keys (PyYAML keeps the last one silently)."""


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    seen: set[object] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _describe(value: object) -> str:
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 40 else text[:37] + '...'}"


def _build(hint: Any, value: object, path: str) -> Any:
    """Convert ``value`` to the type ``hint``, raising FieldProblem with the full path."""
    origin = get_origin(hint)
    if hint is Any:
        return value
    if origin is Union or origin is types.UnionType:
        options = [a for a in get_args(hint) if a is not type(None)]
        if value is None:
            if len(options) < len(get_args(hint)):
                return None
            raise FieldProblem(path, "must not be null")
        if len(options) != 1:
            raise TypeError(f"{path}: only X | None unions are supported, not {hint}")
        return _build(options[0], value, path)
    if value is None:
        raise FieldProblem(path, "must not be null")
    if origin is Literal:
        allowed = get_args(hint)
        if not any(value == a and type(value) is type(a) for a in allowed):
            raise FieldProblem(
                path, f"{value!r} is not one of {', '.join(str(a) for a in allowed)}"
            )
        return value
    if dataclasses.is_dataclass(hint):
        return _build_dataclass(hint, value, path)
    if origin in (tuple, list):
        if not isinstance(value, (list, tuple)):
            raise FieldProblem(path, f"expected a list, got {_describe(value)}")
        args = get_args(hint)
        if origin is tuple and not (len(args) == 2 and args[1] is Ellipsis):
            if len(value) != len(args):
                raise FieldProblem(path, f"expected {len(args)} items, got {len(value)}")
            return tuple(
                _build(a, v, f"{path}[{k}]")
                for k, (a, v) in enumerate(zip(args, value, strict=True))
            )
        return tuple(_build(args[0], v, f"{path}[{k}]") for k, v in enumerate(value))
    if origin is dict:
        key_hint, value_hint = get_args(hint)
        if not isinstance(value, Mapping):
            raise FieldProblem(path, f"expected a mapping, got {_describe(value)}")
        built = {}
        for key, item in value.items():
            if not isinstance(key, str):
                raise FieldProblem(path, f"keys must be strings, got {_describe(key)}")
            child = join_path(path, key)
            built[_build(key_hint, key, child)] = _build(value_hint, item, child)
        return built
    if hint is bool:
        if not isinstance(value, bool):
            raise FieldProblem(path, f"expected true or false, got {_describe(value)}")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise FieldProblem(path, f"expected an integer, got {_describe(value)}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FieldProblem(path, f"expected a number, got {_describe(value)}")
        if math.isnan(value):
            raise FieldProblem(path, "expected a number, got NaN")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise FieldProblem(path, f"expected a string, got {_describe(value)}")
        return value
    raise TypeError(f"{path}: unsupported config field type {hint!r}")


def _build_dataclass(cls: type[T], value: object, path: str) -> T:
    if not isinstance(value, Mapping):
        raise FieldProblem(path, f"expected a mapping, got {_describe(value)}")
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    for key in value:
        if key not in fields:
            close = difflib.get_close_matches(str(key), fields, n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise FieldProblem(
                join_path(path, str(key)),
                f"unknown field ({hint}allowed: {', '.join(fields)})",
            )
    hints = get_type_hints(cls)
    kwargs: dict[str, object] = {}
    for name, spec in fields.items():
        child = join_path(path, name)
        if name not in value:
            required = (
                spec.default is dataclasses.MISSING and spec.default_factory is dataclasses.MISSING
            )
            if required:
                raise FieldProblem(child, "missing required field")
            continue
        built = _build(hints[name], value[name], child)
        if "range" in spec.metadata:
            check_range(built, spec.metadata["range"], child)
        kwargs[name] = built
    try:
        return cls(**kwargs)
    except FieldProblem as problem:
        raise FieldProblem(join_path(path, problem.field), problem.problem) from None


def check_range(value: object, bounds: tuple[float, float], path: str) -> None:
    """Check a number, both ends of a Uniform, or each item of a dict / tuple, against bounds.

    Raises:
        FieldProblem: e.g. ``high 1500 is above the allowed 1180``.
    """
    low, high = bounds
    if value is None:
        return
    if isinstance(value, Uniform):
        for end, number_ in (("low", value.low), ("high", value.high)):
            _check_number(number_, low, high, path, f"{end} ")
    elif isinstance(value, dict):
        for key, item in value.items():
            check_range(item, bounds, join_path(path, key))
    elif isinstance(value, tuple):
        for k, item in enumerate(value):
            check_range(item, bounds, f"{path}[{k}]")
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        _check_number(value, low, high, path, "")


def _check_number(value: float, low: float, high: float, path: str, label: str) -> None:
    if value < low:
        raise FieldProblem(path, f"{label}{number(value)} is below the allowed {number(low)}")
    if value > high:
        raise FieldProblem(path, f"{label}{number(value)} is above the allowed {number(high)}")


def sample_fields(config: object, rng: random.Random) -> dict[str, float]:
    """One draw of every :class:`Uniform` field of ``config``, in field order."""
    return {
        f.name: getattr(config, f.name).sample(rng)
        for f in dataclasses.fields(config)  # type: ignore[arg-type]
        if isinstance(getattr(config, f.name), Uniform)
    }


# ---------------------------------------------------------------------------------------
# Scenario family
# ---------------------------------------------------------------------------------------


def _integral(value: float) -> bool:
    return value == INF or float(value).is_integer()


@dataclass(frozen=True, kw_only=True)
class RouteLimits:
    """Route length and interaction limits of one network category.

    Attributes:
        eval_length_km: Route length of evaluation episodes [km].
        train_length_km: Route length of training episodes [km]; shorter segments allowed.
        interactions: Controlled interactions (signals, stops, yields, merges) on evaluation
            routes [count]; ``high: .inf`` for no upper bound.
        train_interactions: Controlled interactions on training routes [count]; None: as
            ``interactions`` (short training segments usually need a lower minimum).
    """

    eval_length_km: Uniform = field(metadata={"range": (0.05, 50.0)})
    train_length_km: Uniform = field(metadata={"range": (0.05, 50.0)})
    interactions: Uniform = field(metadata={"range": (0.0, INF)})
    train_interactions: Uniform | None = field(default=None, metadata={"range": (0.0, INF)})

    def __post_init__(self) -> None:
        for name in ("interactions", "train_interactions"):
            counts = getattr(self, name)
            if counts is not None and not (_integral(counts.low) and _integral(counts.high)):
                raise FieldProblem(name, f"{counts} is not a range of whole counts")

    def length_km(self, split: str) -> Uniform:
        """Route length range [km] of the split ("train" or "eval")."""
        return self.train_length_km if split == "train" else self.eval_length_km

    def interaction_range(self, split: str) -> Uniform:
        """Admissible interaction count range of the split ("train" or "eval")."""
        if split == "train" and self.train_interactions is not None:
            return self.train_interactions
        return self.interactions


@dataclass(frozen=True, kw_only=True)
class RouteConfig(RouteLimits):
    """Route limits of the family's first category, with overrides for the others.

    Attributes:
        by_category: Limits of other categories (e.g. intersections, whose routes are at
            most about 0.6 km) keyed by category; a category not listed uses the top level.
    """

    by_category: dict[Category, RouteLimits] = field(default_factory=dict)

    def limits(self, category: str) -> RouteLimits:
        """The route limits of networks of ``category``."""
        return self.by_category.get(category, self)  # type: ignore[call-overload]


@dataclass(frozen=True, kw_only=True)
class DemandConfig:
    """Background traffic demand.

    Attributes:
        urban_veh_per_h_per_approach: Inflow per junction approach on towns and
            intersections [veh/h]; required when the family draws from those categories.
        highway_density_veh_per_km_per_lane: Initial and sustained traffic density on
            highways [veh/km/lane]; required when the family draws highways.
        vehicle_mix: Share of each vehicle class (see ``behaviour.VEHICLE_CLASSES``) [-];
            shares sum to 1.
    """

    urban_veh_per_h_per_approach: Uniform | None = field(
        default=None, metadata={"range": (420.0, 1180.0)}
    )
    highway_density_veh_per_km_per_lane: Uniform | None = field(
        default=None, metadata={"range": (12.0, 46.0)}
    )
    vehicle_mix: dict[str, float] = field(metadata={"range": (0.0, 1.0)})

    def __post_init__(self) -> None:
        if not self.vehicle_mix:
            raise FieldProblem("vehicle_mix", "must name at least one vehicle class")
        total = sum(self.vehicle_mix.values())
        if abs(total - 1.0) > 1e-6:
            raise FieldProblem("vehicle_mix", f"shares sum to {total:.6g}, not 1 (within 1e-6)")


@dataclass(frozen=True, kw_only=True)
class BehaviourConfig:
    """Which driver behaviour profiles (``scenarios/behaviours.yaml``) background traffic uses.

    A background vehicle is aggressive (drawn from the aggressive profiles of the split's
    weights) with the episode's aggressive probability, otherwise drawn from the others;
    weights are relative within each of those two groups.

    Attributes:
        train_profiles: Profile name -> relative weight in training episodes [-].
        eval_profiles: Profile name -> relative weight in evaluation episodes [-].
        aggressive_probability: Probability that a background vehicle is aggressive [-];
            within [0.05, 0.45], or exactly 0 for none.
    """

    train_profiles: dict[str, float] = field(metadata={"range": (0.0, 1e6)})
    eval_profiles: dict[str, float] = field(metadata={"range": (0.0, 1e6)})
    aggressive_probability: Uniform = field(metadata={"range": (0.0, AGGRESSIVE_PROBABILITY[1])})

    def __post_init__(self) -> None:
        for name in ("train_profiles", "eval_profiles"):
            weights = getattr(self, name)
            if not weights:
                raise FieldProblem(name, "must name at least one profile")
            for profile, weight in weights.items():
                if weight <= 0:
                    raise FieldProblem(f"{name}.{profile}", "weight must be above 0")
        probability = self.aggressive_probability
        if not probability.is_zero and probability.low < AGGRESSIVE_PROBABILITY[0]:
            raise FieldProblem(
                "aggressive_probability",
                f"low {number(probability.low)} is below the allowed "
                f"{number(AGGRESSIVE_PROBABILITY[0])} (use low: 0, high: 0 for none)",
            )

    def profiles(self, split: str) -> dict[str, float]:
        """Profile weights of the split ("train" or "eval")."""
        return self.train_profiles if split == "train" else self.eval_profiles


@dataclass(frozen=True, kw_only=True)
class WeatherConfig:
    """Road and weather conditions.

    Attributes:
        friction: Tyre-road friction coefficient [-]; dry about 0.95-1.05, adverse within
            [0.38, 0.82].
        visibility_m: Meteorological visibility range [m].
        rain_intensity: Rain intensity from none (0) to torrential (1) [-]; drives sensor
            noise and spray.
    """

    friction: Uniform = field(metadata={"range": (0.1, 1.2)})
    visibility_m: Uniform = field(metadata={"range": (20.0, 20000.0)})
    rain_intensity: Uniform = field(metadata={"range": (0.0, 1.0)})


@dataclass(frozen=True, kw_only=True)
class SensorConfig:
    """Perception corruption.

    Attributes:
        camera_dropout: Probability that a camera frame is lost [-], at most 0.35.
        camera_luminance: Camera luminance factor [-]; 1 = full, lower attenuates.
        camera_blur: Strength of localised camera blur [-]; 0 = sharp, 1 = strongest.
        lidar_dropout_scale: Scale of the range-dependent lidar dropout curve [-]; 0 = none,
            1 = the lidar model's full curve (returns far away drop first).
    """

    camera_dropout: Uniform = field(metadata={"range": (0.0, 0.35)})
    camera_luminance: Uniform = field(metadata={"range": (0.0, 1.0)})
    camera_blur: Uniform = field(metadata={"range": (0.0, 1.0)})
    lidar_dropout_scale: Uniform = field(metadata={"range": (0.0, 1.0)})

    @property
    def corrupted(self) -> bool:
        """True when any corruption can be drawn."""
        return (
            self.camera_dropout.high > 0
            or self.camera_luminance.low < 1
            or self.camera_blur.high > 0
            or self.lidar_dropout_scale.high > 0
        )


@dataclass(frozen=True, kw_only=True)
class ShiftConfig:
    """The distribution shift the family realises.

    Attributes:
        name: Which shift: nominal, weather, behaviour, sensor or combined.
        at_step: Control step (20 Hz) of the unannounced mid-episode shift: the episode
            starts under nominal conditions and switches to the sampled ones there [step];
            null: the sampled conditions hold from the start.
        partial: True for a family derived at reduced strength (``apply_shift`` below
            intensity 1, a heatmap cell from ``apply_cell``): its conditions may lie between
            nominal and the full shift, so the full-shift rules (friction in the adverse
            band for a weather shift, some sensor corrupted for a sensor shift) do not
            apply. False (the default, every YAML family): they do.
    """

    name: ShiftName
    at_step: int | None = field(default=None, metadata={"range": (1, 10**6)})
    partial: bool = False

    @property
    def changes_weather(self) -> bool:
        """True for the weather and combined shifts."""
        return self.name in ("weather", "combined")

    @property
    def changes_behaviour(self) -> bool:
        """True for the behaviour and combined shifts."""
        return self.name in ("behaviour", "combined")

    @property
    def changes_sensors(self) -> bool:
        """True for the sensor and combined shifts."""
        return self.name in ("sensor", "combined")


@dataclass(frozen=True, kw_only=True)
class EpisodeConfig:
    """Episode timing.

    Attributes:
        time_limit_s: Simulated time the ego has to complete its route; truncation after
            it [s].
        warmup_s: Background traffic warm-up before the ego enters [s].
    """

    time_limit_s: float = field(metadata={"range": (1.0, 86400.0)})
    warmup_s: float = field(metadata={"range": (0.0, 3600.0)})


@dataclass(frozen=True, kw_only=True)
class FamilyConfig:
    """One scenario family (``scenarios/<family>.yaml``).

    Attributes:
        family: Family name, by convention the file's stem.
        description: What the family tests, in a sentence or two.
        categories: Network categories it draws from (towns, intersections, highways).
        networks: Explicit network names; empty: every network of ``categories``.
        route: Route length and interaction limits.
        demand: Background traffic demand.
        behaviour: Driver behaviour profiles of background traffic.
        weather: Road and weather conditions.
        sensors: Perception corruption.
        shift: The distribution shift and when it happens.
        episode: Episode timing.
    """

    family: str
    description: str
    categories: tuple[Category, ...]
    networks: tuple[str, ...] = ()
    route: RouteConfig
    demand: DemandConfig
    behaviour: BehaviourConfig
    weather: WeatherConfig
    sensors: SensorConfig
    shift: ShiftConfig
    episode: EpisodeConfig

    def __post_init__(self) -> None:
        if not self.family.strip():
            raise FieldProblem("family", "must not be empty")
        if not self.categories:
            raise FieldProblem("categories", "must name at least one category")
        if len(set(self.categories)) != len(self.categories):
            raise FieldProblem("categories", "lists a category twice")
        for category in self.route.by_category:
            if category not in self.categories:
                raise FieldProblem(
                    f"route.by_category.{category}",
                    f"{category} is not one of the family's categories "
                    f"({', '.join(self.categories)})",
                )
        urban = {"towns", "intersections"} & set(self.categories)
        if urban and self.demand.urban_veh_per_h_per_approach is None:
            raise FieldProblem(
                "demand.urban_veh_per_h_per_approach", f"required for {', '.join(sorted(urban))}"
            )
        if (
            "highways" in self.categories
            and self.demand.highway_density_veh_per_km_per_lane is None
        ):
            raise FieldProblem(
                "demand.highway_density_veh_per_km_per_lane", "required for highways"
            )
        friction = self.weather.friction
        low, high = ADVERSE_FRICTION
        full = not self.shift.partial
        if (
            full
            and self.shift.changes_weather
            and not (low <= friction.low and friction.high <= high)
        ):
            raise FieldProblem(
                "weather.friction",
                f"{friction} is outside the adverse band {number(low)}-{number(high)} "
                f"that a {self.shift.name} shift requires",
            )
        if full and self.shift.changes_sensors and not self.sensors.corrupted:
            raise FieldProblem("sensors", f"a {self.shift.name} shift must corrupt some sensor")

    def route_limits(self, category: str) -> RouteLimits:
        """Route limits of networks of ``category``."""
        return self.route.limits(category)
