"""eval-shift end to end on real SUMO: references only, kill -9 midway, resume, report."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from helpers import REPO, run_cli

from arcrl_sumo.results.store import ResultsStore

ARGS = (
    "eval-shift", "--shift", "combined", "--references", "expert,constant",
    "--families", "nominal-urban", "--episodes", "3", "--workers", "1", "--no-progress",
)  # fmt: skip


def _rows(out: Path) -> list[dict]:
    with ResultsStore(out, readonly=True) as store:
        return store.rows()


def test_eval_shift_survives_kill_and_resumes_without_loss_or_duplicates(tmp_path):
    out, runs = tmp_path / "eval", tmp_path / "no-runs"
    args = (*ARGS, "--runs", str(runs), "--out", str(out))
    child = subprocess.Popen(
        [sys.executable, "-m", "arcrl_sumo.cli", *args],
        cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True,
    )  # fmt: skip
    store_file = out / "episodes.jsonl"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and child.poll() is None:
        if store_file.exists() and store_file.read_bytes().count(b"\n") >= 2:
            break
        time.sleep(0.05)
    os.killpg(child.pid, signal.SIGKILL)
    child.wait()
    before = _rows(out)
    assert 2 <= len(before) < 6
    result = run_cli(*args)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "no checkpoint" in result.stderr  # references only, said clearly
    rows = _rows(out)
    keys = [(r["method"], r["route_seed"]) for r in rows]
    assert len(keys) == len(set(keys)) == 6
    assert set(keys) == {(m, 10**9 + i) for m in ("expert", "constant") for i in range(3)}
    # Finished episodes were not redone: the rows stored before the kill are unchanged.
    assert rows[: len(before)] == before
    # Paired: both references drove the same route on every seed.
    by_seed = {}
    for r in rows:
        by_seed.setdefault(r["route_seed"], set()).add(r["network"])
    assert all(len(networks) == 1 for networks in by_seed.values())
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "`expert`" in report and "`constant`" in report
    for name in ("fig3a_completion.png", "fig3b_collisions.png", "fig3c_travel_time_energy.png"):
        assert (out / name).stat().st_size > 1000
    assert (out / "episodes.parquet").exists() and (out / "episodes.csv").exists()
    # `arcrl report` regenerates the same report from the stored rows alone.
    (out / "report.md").unlink()
    again = run_cli("report", str(out))
    assert again.returncode == 0, again.stderr
    assert (out / "report.md").read_text(encoding="utf-8") == report
