"""Network load and route sampling time, against SUMO's own load of the same file.

Baselines measured in the same run: sumolib's plain parse (``readNet`` without internal
lanes) and SUMO's own load (``libsumo.start`` with the network only). Reported ratios:
our graph build (parse with internal lanes + junction-aware transitions) over each.
"""

from __future__ import annotations

import statistics
import time

import libsumo
import sumolib

from arcrl_sumo.networks.graph import RoadGraph
from arcrl_sumo.networks.library import LIBRARY_ROOT
from arcrl_sumo.networks.routes import DEFAULT_INTERACTIONS, DEFAULT_LENGTH_KM, sample_routes

CASES = [
    ("towns", "grid_regular"),
    ("towns", "multilane_arterials"),
    ("intersections", "x4_signal_fixed_3x2_pockets"),
    ("highways", "onramp_merge"),
]
REPEATS = 3
ROUTES = 10


def _best(fn) -> float:
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def _sumo_load(path: str) -> None:
    libsumo.start(["sumo", "-n", path, "--no-step-log", "true", "--no-warnings", "true"])
    libsumo.close()


def run() -> dict:
    rows = []
    for category, name in CASES:
        path = str(LIBRARY_ROOT / category / f"{name}.net.xml")
        parse_s = _best(lambda p=path: sumolib.net.readNet(p))
        sumo_s = _best(lambda p=path: _sumo_load(p))
        graph_s = _best(lambda p=path: RoadGraph(sumolib.net.readNet(p, withInternal=True)))
        graph = RoadGraph(sumolib.net.readNet(path, withInternal=True))
        per_route = []
        for seed in range(REPEATS):
            start = time.perf_counter()
            sample_routes(
                graph, ROUTES, seed, DEFAULT_LENGTH_KM[category], DEFAULT_INTERACTIONS[category]
            )
            per_route.append((time.perf_counter() - start) / ROUTES)
        rows.append(
            {
                "network": name,
                "edges": len(graph.edge_ids),
                "sumolib_parse_s": round(parse_s, 4),
                "sumo_load_s": round(sumo_s, 4),
                "graph_build_s": round(graph_s, 4),
                "graph_over_parse": round(graph_s / parse_s, 2),
                "graph_over_sumo_load": round(graph_s / sumo_s, 2),
                "route_ms": round(1000 * statistics.median(per_route), 2),
            }
        )
    return {
        "name": "networks",
        "notes": f"best of {REPEATS} loads; route_ms = median over {REPEATS} seeds of "
        f"(time to sample {ROUTES} routes with the category defaults) / {ROUTES}",
        "rows": rows,
    }
