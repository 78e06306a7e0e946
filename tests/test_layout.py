"""The house: which package may import which, checked on the source and at run time.

Floors, each importing only from floors below it (``../shared/DESIGN.md``):

    5  cli
    4  analysis, experiment
    3  control, env
    2  shield, sim, scenarios
    1  vehicle, agents, networks, perception, contract, results

:data:`ALLOWED` lists, per package, the packages it may import; the first test checks that
the allowed edges respect the floors and form no circle, the second that every import in
the source (module level and inside functions) is an allowed edge, the rest that importing
a package at run time loads nothing it must not (``sys.modules`` of a fresh interpreter).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "arcrl_sumo"

FLOORS = {
    "cli": 5,
    "analysis": 4,
    "experiment": 4,
    "control": 3,
    "env": 3,
    "shield": 2,
    "sim": 2,
    "scenarios": 2,
    "vehicle": 1,
    "agents": 1,
    "networks": 1,
    "perception": 1,
    "contract": 1,
    "results": 1,
}

ALLOWED = {
    "cli": {"analysis", "experiment", "control", "env", "networks"},
    "analysis": {"results"},
    "experiment": {
        "agents", "contract", "control", "env", "networks", "results", "scenarios", "sim",
        "vehicle",
    },
    "control": {"agents", "contract", "shield", "sim", "vehicle"},
    "env": {"contract", "perception", "scenarios", "sim", "vehicle"},
    "shield": {"contract", "perception", "vehicle"},
    "sim": {"contract", "networks", "vehicle"},
    "scenarios": {"contract", "networks"},
    "vehicle": {"contract"},
    "agents": {"contract"},
    "networks": set(),
    "perception": {"contract"},
    "contract": set(),
    "results": set(),
}  # fmt: skip
"""Package -> the packages it may import (besides itself). ``contract`` depends on
nothing, so every floor may read it."""


def _package_of(module: str) -> str | None:
    parts = module.split(".")
    if parts[0] != "arcrl_sumo" or len(parts) < 2:
        return None
    return parts[1]


def _imports(path: Path) -> set[str]:
    """Every ``arcrl_sumo`` module a source file imports, at any depth of its code."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found |= {f"{node.module}.{alias.name}" for alias in node.names}
    return {name for name in found if name.startswith("arcrl_sumo.")}


def test_the_allowed_edges_go_down_the_floors_and_form_no_circle():
    assert set(ALLOWED) == set(FLOORS)
    for package, targets in ALLOWED.items():
        for target in targets:
            assert target in FLOORS, f"{package} -> unknown {target}"
            lower = FLOORS[target] < FLOORS[package]
            assert lower or target == "contract", f"{package} -> {target} runs sideways or up"
    assert ALLOWED["contract"] == set()


def test_every_import_in_the_source_is_an_allowed_edge():
    checked = 0
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE)
        package = relative.parts[0].removesuffix(".py")
        if package == "__init__":
            continue
        assert package in FLOORS, f"{relative}: a package that has no floor yet"
        for module in _imports(path):
            target = _package_of(module)
            if target is None or target == package or module == "arcrl_sumo.__init__":
                continue
            if target not in FLOORS:  # `from arcrl_sumo.x import name` of a sub-module
                continue
            assert target in ALLOWED[package], f"{relative} imports {module}"
            checked += 1
    assert checked > 50  # the walk saw the package's imports


def _loaded_after(statement: str) -> set[str]:
    code = f"import sys; {statement}; print('\\n'.join(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(out.stdout.split())


SUMO = ("libsumo", "traci", "sumolib")


@pytest.mark.parametrize(
    ("package", "forbidden"),
    [
        (
            "arcrl_sumo.shield",
            (
                *SUMO,
                "torch",
                "arcrl_sumo.agents",
                "arcrl_sumo.control",
                "arcrl_sumo.env",
                "arcrl_sumo.sim",
                "arcrl_sumo.networks",
                "arcrl_sumo.scenarios",
            ),
        ),
        (
            "arcrl_sumo.vehicle",
            (
                *SUMO,
                "torch",
                "cvxpy",
                "arcrl_sumo.sim",
                "arcrl_sumo.perception",
                "arcrl_sumo.networks",
            ),
        ),
        (
            "arcrl_sumo.agents",
            (
                *SUMO,
                "arcrl_sumo.env",
                "arcrl_sumo.control",
                "arcrl_sumo.sim",
                "arcrl_sumo.scenarios",
            ),
        ),
        (
            "arcrl_sumo.env",
            (
                "torch",
                "cvxpy",
                "arcrl_sumo.control",
                "arcrl_sumo.agents",
                "arcrl_sumo.shield",
                "arcrl_sumo.experiment",
            ),
        ),
        (
            "arcrl_sumo.contract",
            (
                *SUMO,
                "torch",
                "numba",
                "arcrl_sumo.vehicle",
                "arcrl_sumo.sim",
                "arcrl_sumo.env",
                "arcrl_sumo.perception",
            ),
        ),
        (
            "arcrl_sumo.results",
            (*SUMO, "torch", "arcrl_sumo.env", "arcrl_sumo.experiment", "arcrl_sumo.analysis"),
        ),
        (
            "arcrl_sumo.analysis",
            (*SUMO, "torch", "arcrl_sumo.experiment", "arcrl_sumo.env", "arcrl_sumo.sim"),
        ),
        (
            "arcrl_sumo.control.base",
            (
                *SUMO,
                "torch",
                "cvxpy",
                "arcrl_sumo.control.expert",
                "arcrl_sumo.control.builtin",
                "arcrl_sumo.shield",
            ),
        ),
    ],
)
def test_importing_a_package_loads_only_its_allowed_closure(package, forbidden):
    loaded = _loaded_after(f"import {package}")
    assert package in loaded
    bad = sorted(m for m in loaded if m.split(".")[0] in forbidden or m.startswith(forbidden))
    assert bad == [], f"import {package} loads {bad[:5]}"


def test_the_controller_registry_finds_its_builtins_without_importing_them():
    loaded = _loaded_after(
        "from arcrl_sumo.control.base import available; names = available(); "
        "assert {'constant', 'random', 'expert', 'shielded', 'policy'} <= set(names), names"
    )
    assert "arcrl_sumo.control.expert" not in loaded and "arcrl_sumo.shield" not in loaded
