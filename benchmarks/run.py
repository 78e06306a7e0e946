"""Benchmark runner behind ``make bench``: one JSON file per benchmark, then a summary.

Every other module ``<name>.py`` in this folder is a benchmark exposing ``run() -> dict``
returning
``{"name": ..., "rows": [ {...}, ... ], "notes": ...}``. Timings are reported next to a
baseline measured in the same run (these machines are noisy), so the ratios are what to
compare across machines.

Usage: ``python -m benchmarks.run [NAME ...]`` (default: all).
"""

from __future__ import annotations

import importlib
import json
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"


def available() -> list[str]:
    return sorted(p.stem for p in HERE.glob("*.py") if p.stem not in ("run", "__init__"))


def main(argv: list[str]) -> int:
    names = argv or available()
    unknown = sorted(set(names) - set(available()))
    if unknown:
        print(f"unknown benchmark(s): {', '.join(unknown)}; available: {', '.join(available())}")
        return 2
    RESULTS.mkdir(exist_ok=True)
    for name in names:
        module = importlib.import_module(f"benchmarks.{name}")
        started = time.time()
        result = module.run()
        result["machine"] = {"python": platform.python_version(), "platform": platform.platform()}
        result["wall_s"] = round(time.time() - started, 2)
        out = RESULTS / f"{name}.json"
        tmp = out.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(result, indent=2) + "\n")
        tmp.replace(out)
        _summary(result, out)
    return 0


def _summary(result: dict, out: Path) -> None:
    rows = result["rows"]
    print(f"\n== {result['name']} ({result['wall_s']} s) -> {out.relative_to(HERE.parent)}")
    if result.get("notes"):
        print(result["notes"])
    columns = list(rows[0])
    widths = [max(len(c), *(len(_cell(r[c])) for r in rows)) for c in columns]
    print("  ".join(c.ljust(w) for c, w in zip(columns, widths, strict=True)))
    for row in rows:
        print("  ".join(_cell(row[c]).ljust(w) for c, w in zip(columns, widths, strict=True)))


def _cell(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
