"""Episode reset cost per town against SUMO's own start on the same network.

A training episode's reset (``DriveEnv.reset``: sample the episode, start SUMO on the
network, warm the background traffic up for the family's 60 s, insert the ego, first
observation) is timed for ``RESETS`` nominal-urban training episodes of each town after a
first one (caches warm). The baseline is a bare ``libsumo.start`` + ``close`` of the same
``.net.xml`` with the platform's SUMO options, in a separate process (libsumo runs one
simulation per process), timed just before. ``ratio`` = reset / SUMO start: what the
platform adds on top of loading the network, which no reset can avoid while every episode
starts a fresh SUMO.
"""

from __future__ import annotations

import multiprocessing
import statistics
import time

from arcrl_sumo.networks.registry import discover

RESETS = 3


def _sumo_start(connection, net_file: str) -> None:
    import libsumo

    from arcrl_sumo.sim.session import BASE_OPTIONS

    times = []
    for _ in range(RESETS + 1):
        started = time.perf_counter()
        libsumo.start(["sumo", "-n", net_file, "--seed", "1", *BASE_OPTIONS])
        times.append(time.perf_counter() - started)
        libsumo.close()
    connection.send(statistics.median(times[1:]))


def _baseline(net_file: str) -> float:
    parent, child = multiprocessing.get_context("spawn").Pipe()
    process = multiprocessing.get_context("spawn").Process(
        target=_sumo_start, args=(child, net_file)
    )
    process.start()
    value = parent.recv()
    process.join()
    return value


def _resets(network: str) -> float:
    from arcrl_sumo.env import DriveEnv

    env = DriveEnv(family="nominal-urban", network=network, split="train")
    try:
        env.reset(options={"index": 0})
        times = []
        for index in range(1, RESETS + 1):
            started = time.perf_counter()
            env.reset(options={"index": index})
            times.append(time.perf_counter() - started)
        return statistics.median(times)
    finally:
        env.close()


def run() -> dict:
    rows = []
    for entry in discover():
        if entry.category != "towns":
            continue
        sumo = _baseline(str(entry.path))
        reset = _resets(entry.name)
        rows.append(
            {
                "network": entry.name,
                "reset_s": round(reset, 3),
                "sumo_start_s": round(sumo, 3),
                "ratio": round(reset / sumo, 2),
            }
        )
    return {
        "name": "reset",
        "notes": f"median of {RESETS} nominal-urban training resets per town (60 s warm-up, "
        "fused perception) vs a bare libsumo start of the same network",
        "rows": rows,
    }
