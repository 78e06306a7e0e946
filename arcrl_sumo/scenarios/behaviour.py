"""Driver behaviour profiles and vehicle classes of the background traffic.

A behaviour profile (``scenarios/behaviours.yaml``) is a distribution over SUMO vType
parameters: each parameter is a :class:`~arcrl_sumo.scenarios.config.Uniform`, and one draw
gives the attributes of one background vehicle's vType. Profiles are split into training
profiles and held-out evaluation profiles; a behaviour-shift family evaluates only on
profiles never seen in training.

A vehicle class (:data:`VEHICLE_CLASSES`) gives the body and the capability of the vehicle;
:func:`vtype_attributes` combines a class with a profile draw, so a truck driven by an
aggressive driver still accelerates like a truck.
"""

from __future__ import annotations

import dataclasses
import math
import random
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Literal

from arcrl_sumo.contract import CONTROL_PERIOD_S
from arcrl_sumo.scenarios.config import (
    SCENARIOS_DIR,
    FamilyConfig,
    FieldProblem,
    Uniform,
    load_yaml,
    number,
)

BEHAVIOURS_PATH = SCENARIOS_DIR / "behaviours.yaml"
"""The behaviour profile library."""


def _sumo(name: str, low: float, high: float, **extra: float) -> dict[str, object]:
    """Field metadata: the SUMO vType attribute ``name`` and the allowed range."""
    return {"sumo": name, "range": (low, high), **extra}


@dataclass(frozen=True, kw_only=True)
class BehaviourProfile:
    """A distribution over the SUMO vType parameters of one kind of driver.

    Every parameter field carries ``metadata["sumo"]``, the vType attribute it sets, so
    :meth:`sample` needs no per-parameter code.

    Attributes:
        split: ``train`` (used in training) or ``eval`` (held out for evaluation).
        aggressive: Whether the family's aggressive probability selects this profile.
        description: The driver in a sentence.
        time_headway_s: Desired time headway, SUMO ``tau`` [s].
        min_gap_m: Standstill gap to the leader, SUMO ``minGap`` [m].
        junction_gap_s: Accepted time gap when entering a minor road, SUMO
            ``jmTimegapMinor`` [s].
        drive_after_red_s: Time after a signal turns red during which the driver still
            passes, SUMO ``jmDriveAfterRedTime`` [s]; -1 (low and high) disables.
        accel_noise: Driver imperfection (acceleration noise), SUMO ``sigma`` [0-1].
        action_step_s: Response delay, SUMO ``actionStepLength`` [s]; rounded to a multiple
            of the 0.05 s simulation step.
        lane_change_assertiveness: Willingness to accept small lane-change gaps, SUMO
            ``lcAssertive`` [-].
        speed_factor: Desired speed as a multiple of the speed limit, SUMO ``speedFactor``
            [-].
        accel_mps2: Desired maximum acceleration, SUMO ``accel`` [m/s^2]; capped by the
            vehicle class.
        decel_mps2: Desired (comfortable) deceleration, SUMO ``decel`` [m/s^2]; capped by
            the vehicle class.
    """

    split: Literal["train", "eval"]
    aggressive: bool = False
    description: str
    time_headway_s: Uniform = field(metadata=_sumo("tau", 0.1, 5.0))
    min_gap_m: Uniform = field(metadata=_sumo("minGap", 0.3, 10.0))
    junction_gap_s: Uniform = field(metadata=_sumo("jmTimegapMinor", 0.0, 10.0))
    drive_after_red_s: Uniform = field(metadata=_sumo("jmDriveAfterRedTime", -1.0, 10.0))
    accel_noise: Uniform = field(metadata=_sumo("sigma", 0.0, 1.0))
    action_step_s: Uniform = field(
        metadata=_sumo("actionStepLength", CONTROL_PERIOD_S, 2.0, multiple_of=CONTROL_PERIOD_S)
    )
    lane_change_assertiveness: Uniform = field(metadata=_sumo("lcAssertive", 0.1, 10.0))
    speed_factor: Uniform = field(metadata=_sumo("speedFactor", 0.5, 2.0))
    accel_mps2: Uniform = field(metadata=_sumo("accel", 0.3, 6.0))
    decel_mps2: Uniform = field(metadata=_sumo("decel", 1.0, 10.0))

    def __post_init__(self) -> None:
        red = self.drive_after_red_s
        if not (red.low == red.high == -1.0 or red.low >= 0.0):
            raise FieldProblem("drive_after_red_s", f"{red} mixes -1 (disabled) with times")
        step = self.action_step_s
        if math.floor(step.high / CONTROL_PERIOD_S + 1e-9) < math.ceil(
            step.low / CONTROL_PERIOD_S - 1e-9
        ):
            raise FieldProblem(
                "action_step_s", f"{step} contains no multiple of {CONTROL_PERIOD_S}"
            )
        # SUMO warns, and vehicles may collide, when the headway is below the response delay.
        if self.time_headway_s.low < step.high:
            raise FieldProblem(
                "time_headway_s",
                f"low {number(self.time_headway_s.low)} is below the largest response delay "
                f"(action_step_s high {number(step.high)})",
            )

    def sample(self, rng: random.Random) -> dict[str, str]:
        """One driver: SUMO vType attribute -> value string, one draw per parameter."""
        attributes = {}
        for spec in dataclasses.fields(self):
            if "sumo" not in spec.metadata:
                continue
            distribution: Uniform = getattr(self, spec.name)
            value = distribution.sample(rng)
            if "multiple_of" in spec.metadata:
                value = _round_within(value, spec.metadata["multiple_of"], distribution)
            attributes[spec.metadata["sumo"]] = f"{round(value, 4):g}"
        return attributes


def _round_within(value: float, step: float, bounds: Uniform) -> float:
    """The multiple of ``step`` nearest to ``value`` that lies within ``bounds``."""
    lowest = math.ceil(bounds.low / step - 1e-9)
    highest = math.floor(bounds.high / step + 1e-9)
    return min(max(round(value / step), lowest), highest) * step


@dataclass(frozen=True, kw_only=True)
class BehaviourLibrary:
    """The profiles of ``scenarios/behaviours.yaml``.

    Attributes:
        profiles: Profile name -> profile.
    """

    profiles: dict[str, BehaviourProfile]

    def __post_init__(self) -> None:
        splits = {p.split for p in self.profiles.values()}
        for split in ("train", "eval"):
            if split not in splits:
                raise FieldProblem("profiles", f"needs at least one profile with split: {split}")


@lru_cache(maxsize=4)
def _load_library(path: str) -> BehaviourLibrary:
    return load_yaml(BehaviourLibrary, path)


def load_behaviours(path: Path | str = BEHAVIOURS_PATH) -> dict[str, BehaviourProfile]:
    """The behaviour profiles by name (cached per file).

    Raises:
        ScenarioConfigError: for an invalid profile file.
    """
    return _load_library(str(Path(path).resolve())).profiles


@dataclass(frozen=True)
class VehicleClass:
    """Body and capability of one background vehicle class.

    No emission class is set: SUMO's default applies, and energy is reported for the ego
    only.

    Attributes:
        vclass: SUMO vehicle class (lane access permissions).
        length_m: Body length [m].
        width_m: Body width [m].
        max_speed_mps: Top speed (or speed limiter) [m/s].
        accel_mps2: Highest acceleration the powertrain delivers [m/s^2].
        decel_mps2: Highest deceleration of ordinary braking [m/s^2].
        emergency_decel_mps2: Deceleration of an emergency stop [m/s^2].
    """

    vclass: str
    length_m: float
    width_m: float
    max_speed_mps: float
    accel_mps2: float
    decel_mps2: float
    emergency_decel_mps2: float


VEHICLE_CLASSES: dict[str, VehicleClass] = {
    # Mid-size passenger car.
    "car": VehicleClass("passenger", 4.6, 1.8, 50.0, 3.5, 7.5, 9.0),
    # Delivery van (3.5 t).
    "van": VehicleClass("delivery", 6.0, 2.05, 44.4, 2.5, 6.5, 8.0),
    # Rigid lorry, EU speed limiter at 90 km/h.
    "truck": VehicleClass("truck", 9.5, 2.5, 25.0, 1.1, 4.5, 7.0),
    # 12 m city / coach bus, speed limiter at 100 km/h.
    "bus": VehicleClass("bus", 12.0, 2.55, 27.8, 1.2, 4.5, 7.0),
}
"""Background vehicle classes by name (the keys of a family's ``demand.vehicle_mix``)."""


def vtype_attributes(vehicle_class: str, driver: dict[str, str]) -> dict[str, str]:
    """SUMO vType attributes of one vehicle: a class's body plus a profile draw.

    The driver's desired acceleration and deceleration are capped by what the class can do.

    Args:
        vehicle_class: A key of :data:`VEHICLE_CLASSES`.
        driver: One :meth:`BehaviourProfile.sample` draw.

    Raises:
        KeyError: for an unknown vehicle class.
    """
    body = VEHICLE_CLASSES[vehicle_class]
    attributes = dict(driver)
    attributes.update(
        vClass=body.vclass,
        length=f"{body.length_m:g}",
        width=f"{body.width_m:g}",
        maxSpeed=f"{body.max_speed_mps:g}",
        emergencyDecel=f"{body.emergency_decel_mps2:g}",
    )
    for key, cap in (("accel", body.accel_mps2), ("decel", body.decel_mps2)):
        if key in attributes:
            attributes[key] = f"{min(float(attributes[key]), cap):g}"
    return attributes


def profile_shares(
    weights: dict[str, float],
    aggressive_probability: float,
    profiles: dict[str, BehaviourProfile] | None = None,
) -> dict[str, float]:
    """Probability that a background vehicle uses each profile.

    Aggressive profiles share ``aggressive_probability``, the others the rest, each group
    in proportion to its weights (a group without profiles passes its share to the other).

    Args:
        weights: Profile name -> relative weight (a family's train or eval profiles).
        aggressive_probability: Probability that a vehicle is aggressive [-].
        profiles: The profile library; the default library when None.
    """
    profiles = load_behaviours() if profiles is None else profiles
    groups = {
        True: {n: w for n, w in weights.items() if profiles[n].aggressive},
        False: {n: w for n, w in weights.items() if not profiles[n].aggressive},
    }
    share = {True: aggressive_probability, False: 1.0 - aggressive_probability}
    if not groups[True] or not groups[False]:
        share = {True: float(bool(groups[True])), False: float(bool(groups[False]))}
    shares = {}
    for aggressive, group in groups.items():
        total = sum(group.values())
        for name, weight in group.items():
            shares[name] = share[aggressive] * weight / total
    return shares


def check_family(family: FamilyConfig, profiles: dict[str, BehaviourProfile]) -> None:
    """Check a family's references to vehicle classes and behaviour profiles.

    Training weights may use only training profiles. A family whose shift changes behaviour
    (behaviour, combined) evaluates only on held-out profiles; the others may evaluate on
    training profiles. A nonzero aggressive probability needs an aggressive profile in each
    split's weights, and a zero one none.

    Raises:
        FieldProblem: with the field path within the family.
    """
    for name in family.demand.vehicle_mix:
        if name not in VEHICLE_CLASSES:
            raise FieldProblem(
                f"demand.vehicle_mix.{name}",
                f"unknown vehicle class; known: {', '.join(VEHICLE_CLASSES)}",
            )
    held_out = family.shift.changes_behaviour
    for split in ("train", "eval"):
        path = f"behaviour.{split}_profiles"
        weights = family.behaviour.profiles(split)
        for name in weights:
            if name not in profiles:
                raise FieldProblem(
                    f"{path}.{name}", f"unknown profile; known: {', '.join(profiles)}"
                )
            kind = profiles[name].split
            if split == "train" and kind != "train":
                raise FieldProblem(
                    f"{path}.{name}",
                    f"{name!r} is a held-out (split: eval) profile; training uses only "
                    "split: train profiles",
                )
            if split == "eval" and held_out and kind != "eval":
                raise FieldProblem(
                    f"{path}.{name}",
                    f"{name!r} is a training profile; a {family.shift.name} shift evaluates "
                    "only on held-out (split: eval) profiles",
                )
        aggressive = [n for n in weights if profiles[n].aggressive]
        if family.behaviour.aggressive_probability.is_zero and aggressive:
            raise FieldProblem(
                f"{path}.{aggressive[0]}",
                "is an aggressive profile but behaviour.aggressive_probability is 0",
            )
        if not family.behaviour.aggressive_probability.is_zero and not aggressive:
            raise FieldProblem(
                path, "has no aggressive profile for behaviour.aggressive_probability to select"
            )
