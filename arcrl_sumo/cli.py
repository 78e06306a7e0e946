"""The ``arcrl`` command line: a thin face over the platform's packages."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from tqdm import tqdm


def _range(text: str):
    from arcrl_sumo.networks.routes import Range

    try:
        return Range.parse(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(
        prog="arcrl", description="arcrl_sumo: SUMO co-simulation for risk-constrained RL"
    )
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of an error (for bug reports)"
    )
    top = parser.add_subparsers(dest="command", required=True)

    dirs = _networks_parser(top)
    _simulate_parser(top, dirs)
    _train_parser(top, dirs)
    _eval_shift_parser(top, dirs)
    _report_parser(top)
    _budgets_parser(top)
    _probe_parser(top)
    _recovery_parser(top)
    _deploy_parser(top)
    return parser


def _networks_parser(top) -> argparse.ArgumentParser:
    """``arcrl networks list|check|routes|build``; returns the shared ``--networks-dir`` parent."""
    networks = top.add_parser("networks", help="the network library: list, check, routes, build")
    sub = networks.add_subparsers(dest="action", required=True)
    dirs = argparse.ArgumentParser(add_help=False)
    dirs.add_argument(
        "--networks-dir",
        action="append",
        default=[],
        metavar="DIR",
        help="extra folder of networks (repeatable; also $ARCRL_NETWORKS_DIR)",
    )

    listing = sub.add_parser("list", parents=[dirs], help="every discovered network")
    listing.add_argument("--json", action="store_true", help="print JSON")
    listing.add_argument(
        "--no-validate", action="store_true", help="skip validation (faster; no 'valid' column)"
    )

    check = sub.add_parser(
        "check", parents=[dirs], help="validate network files or names (exit 1 if any fails)"
    )
    check.add_argument("paths", nargs="+", metavar="PATH|NAME")
    check.add_argument("--length", type=_range, help="route length that must exist [km]")
    check.add_argument("--interactions", type=_range, help="interaction count that must exist")
    check.add_argument("--json", action="store_true", help="print JSON")

    routes = sub.add_parser("routes", parents=[dirs], help="sample seeded routes on a network")
    routes.add_argument("name", help="network name (see `list`) or a .net.xml path")
    routes.add_argument(
        "--length", type=_range, help="route length [km], e.g. 1.8-7.4 (category default)"
    )
    routes.add_argument(
        "--interactions", type=_range, help="controlled interactions, e.g. 6-31 (category default)"
    )
    routes.add_argument("--n", type=_positive_int, default=5, help="number of routes")
    routes.add_argument("--seed", type=int, default=0, help="sampling seed")
    routes.add_argument("--json", action="store_true", help="print JSON")

    build = sub.add_parser("build", help="rebuild library networks from their recipes")
    build.add_argument("names", nargs="*", help="networks to build (default: all)")
    build.add_argument("--root", type=Path, help="library root to write (default: networks/)")
    return dirs


def _simulate_parser(top, dirs: argparse.ArgumentParser) -> None:
    """``arcrl simulate``."""
    simulate = top.add_parser("simulate", parents=[dirs], help="run episodes with a controller")
    simulate.add_argument(
        "--controller",
        default="expert",
        help="constant, random, expert, base, policy or arcrl (with --checkpoint) or a "
        "plugin's name (see --list-controllers)",
    )
    simulate.add_argument(
        "--list-controllers",
        action="store_true",
        help="list the built-in and plugin controllers (and plugins that cannot be used, and "
        "why), then exit",
    )
    simulate.add_argument(
        "--checkpoint",
        type=Path,
        metavar="PATH",
        help="training checkpoint to drive with (--controller policy: any method's; "
        "--controller arcrl: an arcrl run's, through the runtime controller)",
    )
    simulate.add_argument(
        "--family",
        help="scenario family (default: nominal-urban, or with --network the first family "
        "that draws the network's category: dense-highway for a highway)",
    )
    simulate.add_argument("--network", help="network name (default: sampled from the family)")
    simulate.add_argument(
        "--category",
        choices=("towns", "intersections", "highways"),
        help="sample only the family's networks of this category",
    )
    simulate.add_argument("--episodes", type=_positive_int, default=5, help="episodes to run")
    simulate.add_argument("--seed", type=int, default=0, help="first episode index (>= 0)")
    simulate.add_argument(
        "--max-steps",
        type=_positive_int,
        metavar="N",
        help="end each episode after N control cycles (outcome step_limit)",
    )
    simulate.add_argument("--split", choices=("train", "eval"), default="eval")
    simulate.add_argument("--json", action="store_true", help="one JSON row per episode")
    simulate.add_argument("--gui", action="store_true", help="sumo-gui through traci")
    simulate.add_argument(
        "--perception",
        choices=("fused", "truth"),
        default="fused",
        help="observation from the onboard fusion stack (default) or ground truth",
    )
    simulate.add_argument(
        "--step-log", type=Path, metavar="FILE", help="write one JSON row per step to FILE"
    )
    simulate.add_argument(
        "--shield",
        choices=("on", "off"),
        default="off",
        help="pass every action through the safety shield (status counts in the rows)",
    )
    simulate.add_argument(
        "--adapt",
        choices=("on", "off"),
        default="on",
        help="--controller arcrl: online adaptation of the experts' adapters (decisions in "
        "the rows' 'adaptation')",
    )


def _train_parser(top, dirs: argparse.ArgumentParser) -> None:
    """``arcrl train``."""
    train = top.add_parser(
        "train", parents=[dirs], help="train a method (sac, csac, drsac, bc, ppo, arcrl, latent)"
    )
    train.add_argument(
        "--method",
        default="csac",
        choices=("sac", "csac", "drsac", "bc", "ppo", "arcrl", "latent"),
        help="the learning method",
    )
    train.add_argument("--town", default="all", help="all, or one network name")
    train.add_argument("--profile", default="small", help="smoke, small, paper or a YAML path")
    train.add_argument("--seed", type=int, default=0, help="training seed")
    train.add_argument("--workers", type=_positive_int, help="rollout workers (profile's)")
    train.add_argument("--backend", choices=("local", "ray"), default="local")
    train.add_argument("--address", help="Ray cluster address (ray backend)")
    train.add_argument("--runs-dir", type=Path, default=Path("runs"), help="run directories")
    resume = train.add_mutually_exclusive_group()
    resume.add_argument("--resume", action="store_true", help="resume (error if none)")
    resume.add_argument("--fresh", action="store_true", help="start over, ignoring a checkpoint")
    train.add_argument("--no-progress", action="store_true", help="no progress bar")
    train.add_argument(
        "--device", default="cpu", help="learner device: cpu or cuda[:k] (rollouts stay on CPU)"
    )


def _eval_shift_parser(top, dirs: argparse.ArgumentParser) -> None:
    """``arcrl eval-shift``."""
    evaluate = top.add_parser(
        "eval-shift", parents=[dirs], help="evaluate checkpoints and references under shift"
    )
    evaluate.add_argument(
        "--shift", default="combined", help="nominal, weather, behaviour, sensor or combined"
    )
    evaluate.add_argument("--intensity", type=float, help="shift intensity (the shift's default)")
    evaluate.add_argument("--runs", type=Path, default=Path("runs"), help="training runs")
    evaluate.add_argument("--methods", help="comma-separated trained methods (default: all found)")
    evaluate.add_argument(
        "--references",
        default="expert,base",
        help="comma-separated reference controllers (default: the expert and the "
        "observation-only base driver)",
    )
    evaluate.add_argument("--families", help="comma-separated scenario families (default: all 4)")
    evaluate.add_argument(
        "--networks",
        help="comma-separated networks to evaluate on (each family on those of its "
        "categories; default: the families' own)",
    )
    evaluate.add_argument("--episodes", type=_positive_int, help="episodes per family")
    evaluate.add_argument("--profile", default="small", help="smoke, small or paper")
    evaluate.add_argument("--workers", type=_positive_int, help="parallel episodes")
    evaluate.add_argument("--backend", choices=("local", "ray"), default="local")
    evaluate.add_argument("--address", help="Ray cluster address (ray backend)")
    evaluate.add_argument("--shield", choices=("on", "off"), default="off")
    evaluate.add_argument(
        "--adapt",
        choices=("on", "off"),
        default="on",
        help="arcrl checkpoints: online adaptation (off: labelled arcrl-frozen)",
    )
    evaluate.add_argument("--out", type=Path, help="results directory (results/eval-SHIFT)")
    evaluate.add_argument("--no-progress", action="store_true", help="no progress bar")


def _report_parser(top) -> None:
    """``arcrl report``."""
    report = top.add_parser("report", help="rewrite the report of a results directory")
    report.add_argument("results", type=Path, help="results directory of an eval-shift run")
    report.add_argument("--reference", help="method the others are compared with")


def _budgets_parser(top) -> None:
    """``arcrl budgets``."""
    budgets = top.add_parser(
        "budgets", help="measure a reference driver's costs and suggest CSAC budgets"
    )
    budgets.add_argument("--profile", default="small", help="smoke, small, paper or a YAML path")
    budgets.add_argument("--controller", default="expert", help="reference controller (or base)")
    budgets.add_argument("--steps", type=_positive_int, default=20_000, help="steps in all")
    budgets.add_argument("--workers", type=_positive_int, help="rollout workers (profile's)")
    budgets.add_argument("--seed", type=int, default=0, help="episode stream seed")
    budgets.add_argument(
        "--margin", type=float, default=1.5, help="budget = margin x measured episode cost"
    )
    budgets.add_argument("--json", action="store_true", help="one JSON object")


def _study_parser(top, name: str, help_text: str, checkpoint: str, episodes: tuple) -> None:
    """A study over a checkpoint's episodes (``probe``, ``recovery``, ``deploy-study``).

    ``episodes`` is (default, help) of ``--episodes``.
    """
    study = top.add_parser(name, help=help_text)
    study.add_argument("--checkpoint", type=Path, required=True, help=checkpoint)
    study.add_argument("--episodes", type=_positive_int, default=episodes[0], help=episodes[1])
    study.add_argument("--seed", type=int, default=0, help="first evaluation episode index")
    study.add_argument("--workers", type=_positive_int, default=2, help="parallel episodes")
    study.add_argument("--out", type=Path, help="write the report and its data (JSON) here")
    study.add_argument("--json", action="store_true", help="print the report as JSON")
    study.add_argument("--no-progress", action="store_true", help="no progress bar")


def _probe_parser(top) -> None:
    """``arcrl probe``."""
    _study_parser(top, "probe", "linear probes of a context checkpoint's posterior (arcrl, "
                  "latent)", "training checkpoint",
                  (8, "episodes per condition and timing"))  # fmt: skip


def _probe(args: argparse.Namespace) -> int:
    from arcrl_sumo.analysis import probes
    from arcrl_sumo.experiment import probe

    method = probe.check_checkpoint(args.checkpoint)
    tasks = probe.plan(args.checkpoint, args.episodes, args.seed)
    traces = probe.collect(tasks, args.workers, progress=not args.no_progress)
    result = {"checkpoint": str(args.checkpoint), "method": method, "seed": args.seed,
              **probes.report(traces)}  # fmt: skip
    return _study_output(args, result, traces, probes.format_report)


def _study_output(args: argparse.Namespace, result: dict, data: list, text) -> int:
    """A study's ending: ``--out`` gets the report and its data, stdout the report."""
    from arcrl_sumo.experiment.pool import save

    if args.out is not None:
        save(args.out, result, data)
    print(json.dumps(result, indent=2) if args.json else text(result))
    return 0


def _recovery_parser(top) -> None:
    """``arcrl recovery``."""
    _study_parser(top, "recovery", "an arcrl checkpoint after an unannounced shift, "
                  "adaptation on vs off", "arcrl checkpoint",
                  (40, "paired episodes (each on and off)"))  # fmt: skip


def _recovery(args: argparse.Namespace) -> int:
    from arcrl_sumo.analysis import recovery as analysis
    from arcrl_sumo.control.runtime import ARCRLController
    from arcrl_sumo.experiment import recovery

    ARCRLController(args.checkpoint, adapt=False).close()  # a clear error before any episode
    tasks = recovery.plan(args.checkpoint, args.episodes, args.seed)
    traces = recovery.collect(tasks, args.workers, progress=not args.no_progress)
    result = {"checkpoint": str(args.checkpoint), "seed": args.seed,
              **analysis.report(traces, recovery.HORIZON_S)}  # fmt: skip
    return _study_output(args, result, traces, analysis.format_report)


def _deploy_parser(top) -> None:
    """``arcrl deploy-study``."""
    _study_parser(top, "deploy-study", "an arcrl checkpoint quantised and under compute "
                  "stress", "arcrl checkpoint", (20, "episodes per variant"))  # fmt: skip


def _deploy(args: argparse.Namespace) -> int:
    from arcrl_sumo.analysis import deployment as analysis
    from arcrl_sumo.control.runtime import ARCRLController
    from arcrl_sumo.experiment import deployment

    ARCRLController(args.checkpoint, adapt=False).close()  # a clear error before any episode
    tasks = deployment.plan(args.checkpoint, args.episodes, args.seed)
    rows = deployment.collect(tasks, args.workers, progress=not args.no_progress)
    result = {"checkpoint": str(args.checkpoint), "seed": args.seed,
              "episodes_from": f"{deployment.FAMILY} {deployment.CATEGORY}, "
                               f"{deployment.SHIFT} shift",
              "variants": analysis.report(rows)}  # fmt: skip
    return _study_output(args, result, rows, analysis.format_report)


def _budgets(args: argparse.Namespace) -> int:
    from arcrl_sumo.experiment.budgets import calibrate

    result = calibrate(
        args.profile, args.controller, args.steps, args.workers, args.seed, args.margin
    )
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
        return 0
    print(
        f"{result.controller}: {result.steps} steps, {result.km:.1f} km, "
        f"{result.completed}/{result.episodes} episodes completed"
    )
    print(f"{'channel':<16}{'per step':>12}{'per episode':>14}{'per 1000 km':>14}{'budget':>10}")
    for name, value in result.per_step.items():
        print(
            f"{name:<16}{value:>12.5f}{result.per_episode[name]:>14.3f}"
            f"{_number(result.per_1000_km[name]):>14}{result.budgets[name]:>10.3f}"
        )
    budgets = ", ".join(f"{k}: {v:g}" for k, v in result.budgets.items())
    print(f"profile: agent: {{csac: {{cost_budgets: {{{budgets}}}}}}}")
    return 0


def _number(value: float | None) -> str:
    return "-" if value is None else f"{value:.1f}"


COMMANDS = {
    "networks": lambda args: _networks(args),
    "simulate": lambda args: _simulate(args),
    "train": lambda args: _train(args),
    "eval-shift": lambda args: _eval_shift(args),
    "budgets": lambda args: _budgets(args),
    "probe": lambda args: _probe(args),
    "recovery": lambda args: _recovery(args),
    "deploy-study": lambda args: _deploy(args),
    "report": lambda args: _report(args),
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status.

    Bad input never shows a traceback: every error ends in one ``arcrl: error: ...`` line on
    stderr and exit status 2 (``--debug`` re-raises it, with its traceback).
    """
    args = build_parser().parse_args(argv)
    try:
        _use_networks_dirs(getattr(args, "networks_dir", None) or [])
        return COMMANDS[args.command](args)
    except KeyboardInterrupt:
        print("arcrl: interrupted", file=sys.stderr)
        return 130
    except Exception as error:
        if args.debug:
            raise
        print(f"arcrl: error: {error_line(error)}", file=sys.stderr)
        return 2


def _use_networks_dirs(folders: Sequence[Path | str]) -> None:
    """Put ``--networks-dir`` folders in the environment, where workers see them too.

    Raises:
        RegistryError: naming a folder that does not exist.
    """
    import os

    from arcrl_sumo.networks.registry import NETWORKS_DIR_ENV, network_roots

    if not folders:
        return
    network_roots(folders)  # every folder must exist
    named = [str(Path(f).expanduser().resolve()) for f in folders]
    current = [p for p in os.environ.get(NETWORKS_DIR_ENV, "").split(os.pathsep) if p]
    os.environ[NETWORKS_DIR_ENV] = os.pathsep.join(dict.fromkeys(current + named))


def error_line(error: BaseException) -> str:
    """One line for an error: its message (a KeyError's unquoted), else its type."""
    message = error.args[0] if isinstance(error, KeyError) and error.args else str(error)
    message = " ".join(str(message).split())
    known = (ValueError, OSError, LookupError, RuntimeError)
    if not message:
        return type(error).__name__
    return message if isinstance(error, known) else f"{type(error).__name__}: {message}"


def _report(args: argparse.Namespace) -> int:
    from arcrl_sumo.analysis.report import report_results

    print(report_results(args.results, args.reference))
    return 0


def _networks(args: argparse.Namespace) -> int:
    actions = {
        "list": _networks_list,
        "check": _networks_check,
        "routes": _networks_routes,
        "build": _networks_build,
    }
    return actions[args.action](args)


def _networks_list(args: argparse.Namespace) -> int:
    from arcrl_sumo.networks import registry, validation

    entries = registry.discover(args.networks_dir)
    cache = registry.JsonCache(registry.cache_dir() / "verdicts.json")
    rows = []
    for entry in tqdm(entries, desc="inspecting", unit="net", file=sys.stderr, leave=False):
        row: dict[str, object] = {
            "name": entry.name,
            "qualified": entry.qualified,
            "category": entry.category,
            "category_source": entry.category_source,
            "path": str(entry.path),
            "lane_km": None,
            "junctions": None,
            "signalised_junctions": None,
        }
        problems = [entry.problem] if entry.problem else []
        if not problems:
            try:
                summary = registry.summarise(entry.path)
                row["lane_km"] = round(summary.lane_km, 2)
                row["junctions"] = summary.junctions
                row["signalised_junctions"] = summary.signalised
            except Exception as error:  # a file that breaks the parser mid-way
                problems.append(f"{entry.path}: not readable as a network ({error})")
        if not args.no_validate or problems:
            if not problems:
                verdict = validation.validate_cached(entry.path, entry.category, cache)
                problems = list(verdict.problems)
            row["valid"] = not problems
            row["problems"] = problems
        if entry.note:
            row["note"] = entry.note
        rows.append(row)
    cache.save()
    for row in rows:
        if row.get("note"):
            print(f"arcrl: note: name clash: {row['note']}", file=sys.stderr)
        if row.get("problems"):
            print(f"arcrl: invalid: {row['name']}: {row['problems'][0]}", file=sys.stderr)
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        _print_table(rows)
    return 0


def _networks_check(args: argparse.Namespace) -> int:
    from arcrl_sumo.networks import registry, validation

    targets = []  # (path, category) per argument: a path, or a name the registry knows
    named: dict[str, registry.NetworkEntry] | None = None  # discovered once, on the first name
    for text in args.paths:
        path = Path(text)
        if path.exists() or path.name.endswith(registry.NETWORK_SUFFIXES):
            targets.append((path, None))
            continue
        if named is None:
            entries = registry.discover(args.networks_dir)
            named = {e.qualified: e for e in entries} | {e.name: e for e in entries}
        if text not in named:
            registry.find(text, args.networks_dir)  # raises with the closest names
        targets.append((named[text].path, named[text].category))
    verdicts = [
        validation.validate(path, category, args.length, args.interactions)
        for path, category in tqdm(
            targets, desc="checking", unit="net", file=sys.stderr, leave=False
        )
    ]
    if args.json:
        print(json.dumps([v.as_dict() for v in verdicts], indent=2))
    else:
        for verdict in verdicts:
            print(verdict.line())
    return 0 if all(v.ok for v in verdicts) else 1


def _networks_routes(args: argparse.Namespace) -> int:
    from arcrl_sumo.networks import registry
    from arcrl_sumo.networks.routes import (
        DEFAULT_INTERACTIONS,
        DEFAULT_LENGTH_KM,
        NoRouteError,
        sample_routes,
    )

    entry = registry.find(args.name, args.networks_dir)
    length = args.length or DEFAULT_LENGTH_KM[entry.category]
    interactions = args.interactions or DEFAULT_INTERACTIONS[entry.category]
    try:
        routes = sample_routes(entry.path, args.n, args.seed, length, interactions)
    except NoRouteError as error:
        print(f"arcrl: {error}", file=sys.stderr)
        return 1
    if args.json:
        print(
            json.dumps(
                {
                    "network": entry.name,
                    "seed": args.seed,
                    "length_km": str(length),
                    "interactions": str(interactions),
                    "routes": [r.as_dict() for r in routes],
                },
                indent=2,
            )
        )
    else:
        print(f"{entry.name} ({entry.category}), seed {args.seed}:")
        for k, route in enumerate(routes):
            kinds = ", ".join(f"{n} {kind}" for kind, n in sorted(route.interaction_kinds.items()))
            print(
                f"  {k}: {route.length_m / 1000:.2f} km, {route.junctions} junctions, "
                f"{route.interactions} interactions ({kinds or 'none'}), "
                f"{len(route.edges)} edges: {route.edges[0]} .. {route.edges[-1]}"
            )
    return 0


def _networks_build(args: argparse.Namespace) -> int:
    from arcrl_sumo.networks.library import LIBRARY_ROOT, build_library

    root = args.root or LIBRARY_ROOT
    built = build_library(root, args.names or None)
    print(f"built {len(built)} networks under {root}")
    return 0


def _simulate(args: argparse.Namespace) -> int:
    import contextlib

    from arcrl_sumo.env import DriveEnv
    from arcrl_sumo.experiment.episode import run_episode

    if args.list_controllers:
        return _list_controllers(args.json)
    from arcrl_sumo.env.episode import family_for_network

    args.family = args.family or family_for_network(args.network)
    _check_episode_range(args.seed, args.episodes)
    if args.gui:
        _check_display()
    if (args.controller in CHECKPOINT_CONTROLLERS) != (args.checkpoint is not None):
        raise ValueError("--controller policy or arcrl and --checkpoint PATH go together")
    kwargs = {"checkpoint": args.checkpoint} if args.checkpoint is not None else {}
    runtime = args.controller == "arcrl"
    if runtime:  # the runtime controller runs the shield itself
        kwargs |= {"shield": args.shield, "adapt": args.adapt}
    controller = _make_controller(args.controller, kwargs)
    if args.shield == "on" and not runtime:
        from arcrl_sumo.control.shielded import ShieldedController

        controller = ShieldedController(controller)
    if args.category is not None and args.network is not None:
        raise ValueError("--network and --category: give one")
    if args.category is not None:
        episodes = {"episode_source": _category_source(args.family, args.category, args.split)}
    else:
        episodes = {"family": args.family, "network": args.network}
    env = DriveEnv(**episodes, split=args.split, gui=args.gui, perception=args.perception)
    log = args.step_log.open("w", encoding="utf-8") if args.step_log else None
    # stdout is the rows' alone: anything else printed while episodes run (traci's
    # connection retries, a plugin's prints) goes to stderr; --json stays one row a line
    rows_out = sys.stdout
    with contextlib.redirect_stdout(sys.stderr):
        try:
            for index in range(args.seed, args.seed + args.episodes):
                on_step = None
                if log is not None:
                    on_step = _step_logger(log, env, controller, index, args.shield == "on")
                result = run_episode(env, controller, index, on_step, args.max_steps)
                if args.gui and index == args.seed:
                    _check_gui_started(result)
                row = {
                    "episode": index,
                    "controller": args.controller,
                    "steps": result.steps,
                    **result.metrics.as_dict(),
                }
                if args.shield == "on" and result.started:
                    row["shield"] = dict(controller.counts)
                if result.started and controller.summary():
                    row["policy"] = controller.summary()
                if result.started and getattr(controller, "decisions", None):
                    row["adaptation"] = [d.as_dict() for d in controller.decisions]
                _print_episode(row, args.json, rows_out)
        finally:
            env.close()
            close = getattr(controller, "close", None)
            if close is not None:
                close()
            if log is not None:
                log.close()
    return 0


def _list_controllers(as_json: bool) -> int:
    """``arcrl simulate --list-controllers``: every controller, plugins with their problems."""
    from arcrl_sumo.control.base import listing

    rows = _plugin_warnings(listing)
    if as_json:
        print(json.dumps([row.as_dict() for row in rows]), flush=True)
        return 0
    width = max(len(row.name) for row in rows)
    for row in rows:
        line = f"{row.name:<{width}}  {row.source}"
        if row.target:
            line += f" {row.target}"
        if row.problem:
            line += f": {row.problem}"
        print(line, flush=True)
    return 0


def _check_episode_range(seed: int, episodes: int) -> None:
    """``--seed`` and ``--episodes`` name episode indices of a split (0 to 10^8 - 1)."""
    from arcrl_sumo.env.episode import INDICES_PER_SPLIT

    if seed < 0:
        raise ValueError(f"--seed {seed}: the first episode index must be 0 or more")
    if seed + episodes > INDICES_PER_SPLIT:
        raise ValueError(
            f"--seed {seed} --episodes {episodes}: episode indices go to "
            f"{INDICES_PER_SPLIT - 1} at most"
        )


def _check_display() -> None:
    """``--gui`` needs a display: refuse up front where none is set (X11 or Wayland)."""
    import os

    if sys.platform in ("win32", "darwin"):
        return
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise ValueError(
            "--gui: no display ($DISPLAY and $WAYLAND_DISPLAY are not set); run without "
            "--gui, or under a virtual display (xvfb-run -a arcrl simulate --gui ...)"
        )


def _check_gui_started(result) -> None:
    """The first episode under ``--gui``: sumo-gui that did not start ends the run."""
    import os

    error = result.metrics.error
    if result.steps == 0 and result.metrics.outcome == "error" and "failed to start" in error:
        display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
        raise ValueError(f"--gui: sumo-gui did not start on display {display!r}: {error}")


def _make_controller(name: str, kwargs: dict):
    """The controller ``name``; the plugins' warnings (see :func:`_plugin_warnings`)."""
    from arcrl_sumo.control.base import make

    return _plugin_warnings(lambda: make(name, **kwargs))


def _plugin_warnings(call):
    """``call()``, controller plugin warnings (shadowed, unreadable) as one line each."""
    import warnings

    from arcrl_sumo.control.base import ControllerPluginWarning

    default, shown = warnings.showwarning, set()

    def show(message, category, filename, lineno, file=None, line=None):
        if not issubclass(category, ControllerPluginWarning):
            default(message, category, filename, lineno, file, line)
        elif str(message) not in shown:
            shown.add(str(message))
            print(f"arcrl: warning: {message}", file=sys.stderr, flush=True)

    with warnings.catch_warnings():
        warnings.simplefilter("always", ControllerPluginWarning)
        warnings.showwarning = show
        return call()


def _category_source(family: str, category: str, split: str):
    """The episodes of ``family`` on its networks of ``category`` (each drawn uniformly)."""
    from arcrl_sumo.experiment.rollout import EnvSpec, mixed_source
    from arcrl_sumo.networks.registry import discover

    networks = tuple(sorted(n.name for n in discover() if n.category == category))
    if not networks:
        raise ValueError(f"--category {category}: no such networks")
    return mixed_source(EnvSpec(families={family: 1.0}, networks=networks, split=split))


LOGGED = ("shield", "context_", "gate_", "detector_", "adapt_")
"""Controller diagnostics the step log keeps: the shield's, ARCRL's context and gates, the
runtime controller's adaptation state (the step's costs by channel, ``cost_<name>``, come
with every row)."""

CHECKPOINT_CONTROLLERS = ("policy", "arcrl")
"""Controllers that drive a training checkpoint (``--checkpoint``)."""


def _step_logger(log, env, controller, index: int, shielded: bool):
    """The per-step log writer of ``arcrl simulate --step-log``: one JSON row a cycle."""

    def write(step) -> None:
        record = {"episode": index, **env.step_log()}
        record.update({f"cost_{k}": v for k, v in (step.info.get("costs") or {}).items()})
        diagnostics = controller.diagnostics()
        logged = LOGGED if shielded else LOGGED[1:]
        record.update({k: v for k, v in diagnostics.items() if k.startswith(logged)})
        log.write(json.dumps(record, default=str) + "\n")

    return write


_SIMULATE_COLUMNS = (
    "completed",
    "collisions",
    "road_departures",
    "signal_violations",
    "distance_km",
    "travel_time_s",
)


def _print_episode(row: dict, as_json: bool, out=None) -> None:
    out = out or sys.stdout
    if as_json:
        print(json.dumps(row), file=out, flush=True)
        return
    if row["outcome"] == "error":
        after = f" after {row['steps']} steps" if row["steps"] else ""
        print(
            f"episode {row['episode']} {row['network']}: error{after}: {row['error']}",
            file=out,
            flush=True,
        )
        return
    cells = ", ".join(
        f"{c} {row[c]:.2f}" if isinstance(row[c], float) else f"{c} {row[c]}"
        for c in _SIMULATE_COLUMNS
    )
    line = f"episode {row['episode']} {row['network']}: {row['outcome']}; {cells}"
    print(line, file=out, flush=True)


def _train(args: argparse.Namespace) -> int:
    from arcrl_sumo.experiment.train import TrainRequest, train

    request = TrainRequest(
        method=args.method,
        town=args.town,
        profile=args.profile,
        seed=args.seed,
        workers=args.workers,
        backend=args.backend,
        address=args.address,
        runs_dir=args.runs_dir,
        resume=True if args.resume else (False if args.fresh else None),
        progress=not args.no_progress,
        device=args.device,
    )
    result = train(request)
    print(
        json.dumps(
            {
                "run_dir": str(result.run_dir),
                "env_steps": result.env_steps,
                "updates": result.updates,
                "episodes": result.episodes,
                "checkpoint": str(result.checkpoint),
            }
        ),
        flush=True,
    )
    return 0


def _eval_shift(args: argparse.Namespace) -> int:
    from arcrl_sumo.experiment.evaluate import FAMILIES, EvalRequest, evaluate

    def names(text: str | None) -> tuple[str, ...] | None:
        return None if text is None else tuple(n.strip() for n in text.split(",") if n.strip())

    request = EvalRequest(
        shift=args.shift,
        intensity=args.intensity,
        runs_dir=args.runs,
        methods=names(args.methods),
        references=names(args.references) or (),
        families=names(args.families) or FAMILIES,
        episodes=args.episodes,
        profile=args.profile,
        workers=args.workers,
        backend=args.backend,
        address=args.address,
        shield=args.shield == "on",
        adapt=args.adapt == "on",
        out_dir=args.out,
        progress=not args.no_progress,
        networks=names(args.networks) or (),
    )
    from arcrl_sumo.analysis.report import report_results

    print(report_results(evaluate(request)))
    return 0


def _print_table(rows: list[dict[str, object]]) -> None:
    columns = ["name", "category", "lane_km", "junctions", "signalised_junctions"]
    if any("valid" in row for row in rows):
        columns.append("valid")
    headers = {"lane_km": "lane km", "signalised_junctions": "signals"}
    cells = [["-" if row.get(c) is None else str(row[c]) for c in columns] for row in rows]
    widths = [
        max(len(headers.get(c, c)), *(len(cell[k]) for cell in cells)) if cells else len(c)
        for k, c in enumerate(columns)
    ]
    print("  ".join(headers.get(c, c).ljust(w) for c, w in zip(columns, widths, strict=True)))
    for cell in cells:
        print("  ".join(v.ljust(w) for v, w in zip(cell, widths, strict=True)))
    counts: dict[str, int] = {}
    for row in rows:
        counts[str(row["category"])] = counts.get(str(row["category"]), 0) + 1
    print(", ".join(f"{n} {c}" for c, n in counts.items()))


if __name__ == "__main__":
    sys.exit(main())
