"""Helpers shared by the tests: real netconvert builds, real CLI runs."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from arcrl_sumo.networks.library import LIBRARY_ROOT
from arcrl_sumo.networks.plainxml import netconvert_binary

REPO = Path(__file__).resolve().parents[1]


def library_net(category: str, name: str) -> Path:
    return LIBRARY_ROOT / category / f"{name}.net.xml"


def netconvert(tmp: Path, nodes: str, edges: str, *options: str) -> Path:
    """Build a small network from inline plain XML with real netconvert."""
    (tmp / "n.nod.xml").write_text(f"<nodes>{nodes}</nodes>")
    (tmp / "e.edg.xml").write_text(f"<edges>{edges}</edges>")
    out = tmp / "built.net.xml"
    subprocess.run(
        [netconvert_binary(), "-n", "n.nod.xml", "-e", "e.edg.xml", "-o", out.name, *options],
        cwd=tmp,
        check=True,
        capture_output=True,
    )
    return out


def copy_net(src: Path, dest_dir: Path, name: str | None = None) -> Path:
    dest_dir.mkdir(parents=True, exist_ok=True)
    dest = dest_dir / (name or src.name)
    shutil.copyfile(src, dest)
    return dest


def run_cli(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """Run the real ``arcrl`` CLI in a subprocess."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run(
        [sys.executable, "-m", "arcrl_sumo.cli", *args],
        capture_output=True,
        text=True,
        env=full_env,
        check=False,
        cwd=REPO,
    )


def quiet_setup(net, edges, **kw):
    """An episode setup on ``edges`` of ``net`` without background traffic (0 s warm-up)."""
    from arcrl_sumo.sim.traffic import TrafficPlan
    from arcrl_sumo.sim.world import EpisodeSetup

    plan = TrafficPlan(None, None, {"car": 1.0}, {"nominal": 1.0}, 0)
    car = {"vClass": "passenger", "length": "4.5", "width": "1.8", "decel": "4.5", "tau": "1.0"}
    defaults = {"warmup_s": 0.0, "time_limit_s": 120.0}
    defaults.update(kw)
    return EpisodeSetup(str(net), tuple(edges), plan, lambda c, p, r: dict(car), **defaults)


def fixed_source(setup):
    """An episode source that always returns ``setup``."""
    from arcrl_sumo.env import EpisodeInfo

    def source(split: str, index: int) -> EpisodeInfo:
        return EpisodeInfo(setup, "test", "test", split, index)

    return source


DELETE = object()
"""Value for :func:`with_field` that removes the field."""


def with_field(data: dict, dotted: str, value) -> dict:
    """A deep copy of parsed YAML ``data`` with the field at ``dotted`` set (or DELETEd)."""
    import copy

    data = copy.deepcopy(data)
    *parents, last = dotted.split(".")
    node = data
    for key in parents:
        node = node[key]
    if value is DELETE:
        del node[last]
    else:
        node[last] = value
    return data


def park_car(api, position_m: float, vehicle_id: str = "parked", lane: int = 0) -> None:
    """A standing car on the ego's route, ``position_m`` along its first edge's ``lane``."""
    api.vehicle.add(
        vehicle_id, "ego_route", typeID="car__nominal__0", depart="now", departLane=str(lane),
        departPos=str(position_m), departSpeed="0",
    )  # fmt: skip
    api.vehicle.setSpeed(vehicle_id, 0.0)
