"""Seeded episode sampling: a family config plus (split, index) gives one EpisodeSpec.

The episode seed is ``index`` for training and ``10**9 + index`` for evaluation, with
``index < 10**8``, so training and evaluation seeds are disjoint by construction. Each
concern (network and route, demand, behaviour, weather, sensors, SUMO) draws from its own
``random.Random`` derived from that seed, so adding a weather field does not move the
routes, and two families with the same categories and route limits give the same routes
for the same index: evaluation routes are paired across methods and across shifts.
"""

from __future__ import annotations

import dataclasses
import hashlib
import random
from dataclasses import dataclass
from pathlib import Path

from arcrl_sumo.networks.registry import CATEGORIES, NetworkEntry, discover, find
from arcrl_sumo.networks.routes import NoRouteError, sample_routes
from arcrl_sumo.scenarios.behaviour import (
    BEHAVIOURS_PATH,
    check_family,
    load_behaviours,
    profile_shares,
)
from arcrl_sumo.scenarios.config import (
    SCENARIOS_DIR,
    FamilyConfig,
    FieldProblem,
    ScenarioConfigError,
    ShiftConfig,
    display_path,
    load_yaml,
    sample_fields,
)

SPLITS = ("train", "eval")
INDICES_PER_SPLIT = 10**8
"""Episode indices per split: ``0 <= index < 10**8``."""
EVAL_SEED_OFFSET = 10**9
"""Evaluation seeds start here, far above every training seed."""


@dataclass(frozen=True)
class DemandSample:
    """Sampled background demand; the figure that does not apply to the network is None.

    Attributes:
        urban_veh_per_h_per_approach: Inflow per junction approach [veh/h] (towns,
            intersections).
        highway_density_veh_per_km_per_lane: Traffic density [veh/km/lane] (highways).
        vehicle_mix: Vehicle class -> share [-].
    """

    urban_veh_per_h_per_approach: float | None
    highway_density_veh_per_km_per_lane: float | None
    vehicle_mix: dict[str, float]


@dataclass(frozen=True)
class BehaviourSample:
    """Sampled driver behaviour of background traffic.

    Attributes:
        profile_weights: The split's profile weights, as configured [-].
        aggressive_probability: Probability that a background vehicle is aggressive [-].
        profile_shares: Probability that a background vehicle uses each profile [-].
    """

    profile_weights: dict[str, float]
    aggressive_probability: float
    profile_shares: dict[str, float]


@dataclass(frozen=True)
class WeatherSample:
    """Sampled road and weather conditions.

    Attributes:
        friction: Tyre-road friction coefficient [-].
        visibility_m: Visibility range [m].
        rain_intensity: Rain intensity, 0 none to 1 torrential [-].
    """

    friction: float
    visibility_m: float
    rain_intensity: float


@dataclass(frozen=True)
class SensorSample:
    """Sampled perception corruption.

    Attributes:
        camera_dropout: Camera frame-loss probability [-].
        camera_luminance: Camera luminance factor, 1 = full [-].
        camera_blur: Localised camera blur strength [-].
        lidar_dropout_scale: Scale of the range-dependent lidar dropout [-].
    """

    camera_dropout: float
    camera_luminance: float
    camera_blur: float
    lidar_dropout_scale: float


@dataclass(frozen=True)
class EpisodeSpec:
    """Everything needed to set up one episode, fixed by (family, split, index, network).

    Attributes:
        family: Family name.
        split: ``train`` or ``eval``.
        seed: Episode seed (``index`` for train, ``10**9 + index`` for eval).
        network: Network name.
        network_path: The ``.net.xml`` file.
        category: The network's category.
        route_edges: The ego's route, edge ids in driving order.
        route_length_m: Route driving distance [m].
        route_interactions: Controlled interactions on the route [count].
        demand: Background demand.
        behaviour: Background driver behaviour.
        weather: Road and weather conditions.
        sensors: Perception corruption.
        shift: Shift name and unannounced shift step (None: conditions from the start).
        time_limit_s: Time limit of the ego's drive [s].
        warmup_s: Background traffic warm-up before the ego enters [s].
        sumo_seed: Seed for SUMO's ``--seed``.
    """

    family: str
    split: str
    seed: int
    network: str
    network_path: str
    category: str
    route_edges: tuple[str, ...]
    route_length_m: float
    route_interactions: int
    demand: DemandSample
    behaviour: BehaviourSample
    weather: WeatherSample
    sensors: SensorSample
    shift: ShiftConfig
    time_limit_s: float
    warmup_s: float
    sumo_seed: int

    def as_dict(self) -> dict[str, object]:
        """Plain-data form for logs and JSON."""
        return dataclasses.asdict(self)


def episode_seed(split: str, index: int) -> int:
    """The episode seed of ``index`` in ``split``; train and eval seeds never coincide.

    Raises:
        ValueError: for a split other than train / eval or an index out of range.
    """
    if split not in SPLITS:
        raise ValueError(f"split must be 'train' or 'eval', not {split!r}")
    if isinstance(index, bool) or not isinstance(index, int):
        raise ValueError(f"episode index must be an integer, not {index!r}")
    if not 0 <= index < INDICES_PER_SPLIT:
        raise ValueError(f"episode index {index} is outside 0 to {INDICES_PER_SPLIT - 1}")
    return index if split == "train" else EVAL_SEED_OFFSET + index


def _stream(seed: int, purpose: str) -> random.Random:
    # A string seed is hashed with SHA-512 by random.Random: stable across runs and
    # platforms, independent of PYTHONHASHSEED.
    return random.Random(f"arcrl-episode:{purpose}:{seed}")


def list_families(folder: Path = SCENARIOS_DIR) -> list[str]:
    """Names of the scenario families in ``folder`` (every YAML but behaviours.yaml)."""
    return sorted(p.stem for p in folder.glob("*.yaml") if p.resolve() != BEHAVIOURS_PATH.resolve())


def load_family(name_or_path: str | Path) -> FamilyConfig:
    """Load and fully validate a scenario family by name (``scenarios/<name>.yaml``) or path.

    Beyond the field checks of the config classes, the vehicle classes, behaviour profiles
    (and their train / eval split) and explicit network names must exist.

    Raises:
        ScenarioConfigError: naming the file, the field path and the problem.
    """
    text = str(name_or_path)
    path = Path(text)
    if not (text.endswith((".yaml", ".yml")) or path.exists()):
        path = SCENARIOS_DIR / f"{text}.yaml"
        if not path.exists():
            raise ScenarioConfigError(
                text, "", f"no such scenario family; known: {', '.join(list_families())}"
            )
    family = load_yaml(FamilyConfig, path)
    try:
        check_family(family, load_behaviours())
        _candidates(family)
    except FieldProblem as problem:
        raise ScenarioConfigError(display_path(path), problem.field, problem.problem) from None
    return family


def family_for_network(network: str | None, default: str = "nominal-urban") -> str:
    """The family to run ``network`` with: ``default``, else the first that draws its category.

    Raises:
        ValueError: for an unknown network, or one no family draws.
    """
    if network is None:
        return default
    try:
        category = find(network).category
    except KeyError as error:
        raise ValueError(error.args[0]) from None
    for name in [default, *(n for n in list_families() if n != default)]:
        if category in load_family(name).categories:
            return name
    raise ValueError(f"network {network}: no scenario family draws {category} networks")


def _candidates(family: FamilyConfig) -> list[NetworkEntry]:
    """The family's usable networks, in registry order (category, then name).

    A network that fails validation (:func:`~arcrl_sumo.networks.validation.usable`) is never
    drawn; naming one in the family's ``networks`` is an error with the validator's reason.
    """
    from arcrl_sumo.networks.validation import entry_verdict, usable

    entries = discover()
    if not family.networks:
        found = [e for e in entries if e.category in family.categories and usable(e)]
        if not found:
            raise FieldProblem("categories", "no usable network of these categories is registered")
        return found
    by_name = {e.name: e for e in entries} | {e.qualified: e for e in entries}
    chosen = []
    for k, name in enumerate(family.networks):
        if name not in by_name:
            raise FieldProblem(f"networks[{k}]", f"no network named {name!r}")
        if not usable(by_name[name]):
            verdict = entry_verdict(by_name[name])
            raise FieldProblem(f"networks[{k}]", f"{name} is unusable: {verdict.line()}")
        if by_name[name].category not in family.categories:
            raise FieldProblem(
                f"networks[{k}]",
                f"{name} is a {by_name[name].category} network, not one of the family's "
                f"categories ({', '.join(family.categories)})",
            )
        chosen.append(by_name[name])
    order = {c: k for k, c in enumerate(CATEGORIES)}
    return sorted(chosen, key=lambda e: (order[e.category], e.name))


def _network_order(family: FamilyConfig, rng: random.Random) -> list[NetworkEntry]:
    """Candidate networks, the seeded pick first, then its fallbacks.

    The category is drawn first (uniformly among the family's categories that have
    networks) so 42 intersection layouts do not crowd out 8 towns; then a network of it by
    rendezvous hashing: each network scores a hash of (episode seed, name) and the highest
    wins. A network added to the category takes only the episodes it wins (about 1 in
    n + 1) and moves no other episode to another network; a name is stable (the library
    keeps its names, :func:`~arcrl_sumo.networks.registry.discover`). Fallbacks: the rest of
    that category by score, then the other categories.
    """
    try:
        candidates = _candidates(family)
    except FieldProblem as problem:
        raise ValueError(f"scenario family {family.family}: {problem}") from None
    categories = [c for c in family.categories if any(e.category == c for e in candidates)]
    category = categories[rng.randrange(len(categories))]
    draw = rng.getrandbits(64)
    same = sorted(
        (e for e in candidates if e.category == category),
        key=lambda e: (-_rendezvous(draw, e.name), e.name),
    )
    return same + [e for e in candidates if e.category != category]


def _rendezvous(draw: int, name: str) -> int:
    """A network's score for one episode's draw (stable across runs and platforms)."""
    digest = hashlib.blake2b(f"{draw}:{name}".encode(), digest_size=8).digest()
    return int.from_bytes(digest, "big")


def sample_episode(
    family: FamilyConfig, split: str, index: int, network: str | None = None
) -> EpisodeSpec:
    """Sample the episode ``index`` of ``split``; the same arguments give the same spec.

    Args:
        family: A loaded family (:func:`load_family`).
        split: ``train`` or ``eval``; selects the route length range and profiles.
        index: Episode index, 0 to 10**8 - 1.
        network: Network name (or path) to use; None: drawn from the family's networks,
            falling back to the next one when a network has no admissible route.

    Raises:
        ValueError: for a bad split or index, an unknown network or one outside the
            family's categories.
        NoRouteError: if no candidate network has a route in the split's ranges.
    """
    seed = episode_seed(split, index)
    if network is None:
        order = _network_order(family, _stream(seed, "network"))
    else:
        from arcrl_sumo.networks.validation import entry_verdict

        try:
            entry = find(network)
        except KeyError as error:
            raise ValueError(error.args[0]) from None
        verdict = entry_verdict(entry)
        if verdict is not None and not verdict.ok:
            raise ValueError(f"network {entry.name} is unusable: {verdict.line()}")
        if entry.category not in family.categories:
            raise ValueError(
                f"network {entry.name} is a {entry.category} network; family "
                f"{family.family} draws from {', '.join(family.categories)}"
            )
        order = [entry]
    failures = []
    for entry in order:
        limits = family.route_limits(entry.category)
        length, interactions = limits.length_km(split), limits.interaction_range(split)
        try:
            (route,) = sample_routes(
                entry.path, 1, seed, length.as_range(), interactions.as_range()
            )
            break
        except NoRouteError as error:
            seen = str(error).rsplit(" (", 1)[-1].rstrip(")") if network is not None else ""
            seen = f"; {seen}" if seen else ""
            failures.append(f"{entry.name} ({length} km, {interactions} interactions{seen})")
    else:
        hint = (
            f" (the family's {split} routes on {entry.category} are {length} km: another "
            f"--split or family may fit)"
            if network is not None
            else ""
        )
        raise NoRouteError(
            f"scenario family {family.family}: no {split} route for seed {seed} on "
            f"any of {len(failures)} networks: {'; '.join(failures)}{hint}"
        )
    return EpisodeSpec(
        family=family.family,
        split=split,
        seed=seed,
        network=entry.name,
        network_path=str(entry.path),
        category=entry.category,
        route_edges=route.edges,
        route_length_m=route.length_m,
        route_interactions=route.interactions,
        demand=_demand(family, entry.category, _stream(seed, "demand")),
        behaviour=_behaviour(family, split, _stream(seed, "behaviour")),
        weather=WeatherSample(**sample_fields(family.weather, _stream(seed, "weather"))),
        sensors=SensorSample(**sample_fields(family.sensors, _stream(seed, "sensors"))),
        shift=family.shift,
        time_limit_s=family.episode.time_limit_s,
        warmup_s=family.episode.warmup_s,
        sumo_seed=_stream(seed, "sumo").randrange(2**31 - 1),
    )


def _demand(family: FamilyConfig, category: str, rng: random.Random) -> DemandSample:
    # Both figures are drawn whenever configured, so the draw does not depend on which
    # network was picked; only the one that applies is kept.
    drawn = sample_fields(family.demand, rng)
    highway = category == "highways"
    return DemandSample(
        urban_veh_per_h_per_approach=None if highway else drawn["urban_veh_per_h_per_approach"],
        highway_density_veh_per_km_per_lane=(
            drawn["highway_density_veh_per_km_per_lane"] if highway else None
        ),
        vehicle_mix=dict(family.demand.vehicle_mix),
    )


def _behaviour(family: FamilyConfig, split: str, rng: random.Random) -> BehaviourSample:
    weights = dict(family.behaviour.profiles(split))
    probability = family.behaviour.aggressive_probability.sample(rng)
    return BehaviourSample(weights, probability, profile_shares(weights, probability))
