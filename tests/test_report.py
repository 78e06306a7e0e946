"""The Markdown report and Figure 3 from a synthetic results frame."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from arcrl_sumo.analysis import (
    ENDPOINT_NAMES,
    ENDPOINTS,
    FIGURES,
    endpoint_ci,
    operationally_superior,
    paired_difference,
    write_report,
)
from arcrl_sumo.results.store import ResultsStore

FAMILIES = ("dense-highway", "nominal-urban")
COMPLETION = {"sac": 0.80, "arcrl": 0.95, "expert": 0.90}
RESAMPLES = 2_000  # the report's default is 10,000; fewer keep the test quick
NUMBER = r"[+-]?\d+\.\d+"
CI = rf"{NUMBER} \[{NUMBER}, {NUMBER}\]"


def results(methods=("sac", "arcrl"), seeds=(0, 1, 2), routes=40, seed=0) -> pd.DataFrame:
    return pd.DataFrame(result_rows(methods, seeds, routes, seed))


def result_rows(methods, seeds, routes, seed) -> list[dict]:
    rng = np.random.default_rng(seed)
    rows = []
    for method in methods:
        for family in FAMILIES:
            for train_seed in seeds if method != "expert" else (None,):
                for route in range(routes):
                    km = rng.uniform(1.8, 7.4)
                    completed = bool(rng.random() < COMPLETION[method])
                    rows.append(
                        {
                            "method": method,
                            "train_seed": train_seed,
                            "family": family,
                            "network": f"net{route % 4}",
                            "route_seed": route,
                            "shift": "nominal",
                            "intensity": 0.0,
                            "controller": "policy",
                            "steps": 1000,
                            "completed": completed,
                            "distance_km": km,
                            "travel_time_s": float(rng.normal(500, 50)),
                            "collisions": int(rng.poisson(0.01 * km)),
                            "road_departures": 0,
                            "signal_violations": int(rng.poisson(0.005 * km)),
                            "energy_kwh_per_km": float(rng.normal(0.18, 0.01)),
                            "lateral_jerk_p95": float(rng.gamma(4, 0.5)),
                            "longitudinal_jerk_p95": float(rng.gamma(4, 0.5)),
                            "min_ttc_s": None if rng.random() < 0.2 else float(rng.gamma(3, 1)),
                            "ttc_exposure_s": float(rng.exponential(2)),
                            "outcome": "completed" if completed else "collision",
                            "error": "",
                        }
                    )
    return rows


def section(markdown: str, heading: str) -> str:
    start = markdown.index(f"## {heading}\n")
    end = markdown.find("\n## ", start + 1)
    return markdown[start : end if end >= 0 else None]


def cells(text: str, method: str, occurrence: int = 0) -> list[str]:
    rows = [line for line in text.splitlines() if line.startswith(f"| `{method}` |")]
    return [c.strip() for c in rows[occurrence].strip("|").split("|")]


def numbers(cell: str) -> list[float]:
    return [float(x) for x in re.findall(NUMBER, cell)]


@pytest.fixture(scope="module")
def frame() -> pd.DataFrame:
    return results()


@pytest.fixture(scope="module")
def report(frame, tmp_path_factory):
    return write_report(frame, tmp_path_factory.mktemp("report"), n_resamples=RESAMPLES)


def test_report_and_figures_exist(report):
    assert report.markdown.name == "report.md" and report.markdown.exists()
    assert set(report.figures) == set(FIGURES)
    for path in report.figures.values():
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10_000
    markdown = report.markdown.read_text()
    for name in FIGURES.values():
        assert f"]({name})" in markdown


def test_tables_hold_the_numbers_of_stats(frame, report):
    markdown = report.markdown.read_text()
    for family in FAMILIES:
        text = section(markdown, family)
        for method in ("sac", "arcrl"):
            row = cells(text, method)
            assert row[1:4] == ["3", "120", "0"]  # train seeds, episodes, errors
            part = frame[(frame["family"] == family) & (frame["method"] == method)]
            for name, cell in zip(ENDPOINT_NAMES, row[4:], strict=True):
                assert re.fullmatch(CI, cell), cell
                direct = endpoint_ci(part, name, n_resamples=RESAMPLES, seed=0)
                tolerance = 0.5 * 10 ** -ENDPOINTS[name].digits + 1e-9
                np.testing.assert_allclose(numbers(cell), direct[:3], rtol=0, atol=tolerance)
            completion = endpoint_ci(part, "completion_rate", n_resamples=RESAMPLES, seed=0)
            assert row[4] == completion.format(3)  # integer sums: exactly the same string

        # the comparison table: arcrl - sac, paired on route seeds, with the verdict
        candidate = frame[(frame["family"] == family) & (frame["method"] == "arcrl")]
        baseline = frame[(frame["family"] == family) & (frame["method"] == "sac")]
        row = cells(text, "arcrl", occurrence=1)
        diff = paired_difference(candidate, baseline, "completion_rate", n_resamples=RESAMPLES)
        assert row[1] == str(diff.n_pairs) == "40"
        assert row[2] == diff.difference.format(3, signed=True)
        verdict = operationally_superior(candidate, baseline, n_resamples=RESAMPLES)
        assert row[-1].startswith("**yes**" if verdict.superior else "no (")
        assert report.verdicts[(family, "arcrl")].superior == verdict.superior
        assert re.fullmatch(r"0\.\d{3}", row[-3])  # seed-wise permutation p (3 vs 3 seeds)

    pooled = section(markdown, "All families, pooled")
    assert cells(pooled, "arcrl")[2] == "240"
    assert report.verdicts[("all", "arcrl")].superior  # 0.95 vs 0.80 on 80 shared routes


def test_rerun_gives_identical_markdown(frame, report, tmp_path):
    again = write_report(frame, tmp_path, n_resamples=RESAMPLES)
    assert again.markdown.read_text() == report.markdown.read_text()
    for name, path in again.figures.items():
        assert path.read_bytes() == report.figures[name].read_bytes()


def test_reference_methods_only(tmp_path):
    only_expert = results(methods=("expert",), routes=30)
    report = write_report(only_expert, tmp_path, n_resamples=500)
    markdown = report.markdown.read_text()
    assert "No reference method `sac`" in markdown and "Paired differences" not in markdown
    assert cells(section(markdown, "nominal-urban"), "expert")[1:3] == ["–", "30"]
    assert report.verdicts == {} and all(p.exists() for p in report.figures.values())


def test_from_a_results_directory_at_full_resamples(tmp_path):
    with ResultsStore(tmp_path / "results") as store:
        for row in result_rows(("sac", "expert"), seeds=(0,), routes=15, seed=4):
            assert store.add(row)
    from_store = write_report(tmp_path / "results", tmp_path / "a")  # 10,000 resamples
    from_frame = write_report(store.to_frame(), tmp_path / "b")
    markdown = from_store.markdown.read_text()
    assert markdown == from_frame.markdown.read_text()
    assert "10,000 resamples" in markdown
    assert cells(section(markdown, "dense-highway"), "expert", occurrence=1)[1] == "15"


def test_the_report_says_how_each_method_acts_and_whether_it_had_demonstrations(tmp_path):
    frame = results(methods=("sac", "arcrl", "expert"), seeds=(0,), routes=10)
    learnt = frame["method"] != "expert"
    frame.loc[learnt, "action"] = "residual"
    frame.loc[learnt, "demonstrations"] = frame.loc[learnt, "method"] == "arcrl"
    markdown = write_report(frame, tmp_path, n_resamples=200).markdown.read_text()
    line = next(x for x in markdown.splitlines() if x.startswith("How each method"))
    assert "`sac`: residual actions, no demonstrations" in line
    assert "`arcrl`: residual actions, expert demonstrations" in line
    assert "`expert`: a reference driver" in line
    # Rows from before either column: no such line.
    plain = write_report(results(seeds=(0,), routes=10), tmp_path / "plain", n_resamples=200)
    assert "How each method" not in plain.markdown.read_text()
