"""The experiments' statistics, conditions and report on made-up rows (no episodes run)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from pursuit_bringup.experiments import analysis
from pursuit_bringup.experiments.conditions import (
    FIG3_STRATEGIES,
    TABLE3_MOTIONS,
    Job,
    Settings,
    jobs_of,
    motions_used,
)
from pursuit_bringup.experiments.report import RunInfo, direction, size, write_report
from pursuit_bringup.experiments.runner import COLUMNS
from pursuit_bringup.experiments.statistics import (
    Interval,
    mean_interval,
    paired_difference,
    percent_improvement,
)
from pursuit_coordinator.params import STRATEGIES

pytestmark = pytest.mark.unit


def test_mean_interval_is_students_t():
    data = [3.0, 5.0, 4.0, 8.0, 6.0]
    got = mean_interval(data)
    low, high = stats.t.interval(0.95, 4, loc=5.2, scale=stats.sem(data))
    assert got.value == pytest.approx(5.2)
    assert (got.low, got.high) == pytest.approx((low, high))
    assert got.n == 5


def test_mean_interval_edge_cases():
    one = mean_interval([7.0])
    assert one.value == 7.0 and math.isnan(one.low) and "no interval" in one.text()
    flat = mean_interval([2.0, 2.0, 2.0])
    assert (flat.low, flat.high) == (2.0, 2.0)
    with pytest.raises(ValueError, match="no episodes"):
        mean_interval([])


def test_paired_difference_uses_the_pairs():
    b = np.arange(20, dtype=float) * 10  # a wide spread between seeds
    a = b - 3.0 + np.tile([0.5, -0.5], 10)  # but A is always about 3 lower
    diff = paired_difference(a, b)
    assert diff.value == pytest.approx(-3.0)
    assert diff.high < 0  # paired: significant despite the spread
    with pytest.raises(ValueError, match="same non-zero length"):
        paired_difference([1.0, 2.0], [1.0])


def test_percent_improvement_signs_and_interval():
    rng = np.random.default_rng(1)
    b = rng.uniform(80, 120, 60)
    a = 0.8 * b + rng.normal(0, 2, 60)  # A takes about 20% less time
    gain = percent_improvement(a, b, lower_is_better=True)
    assert gain.value == pytest.approx(100 * (b.mean() - a.mean()) / b.mean())
    assert 15 < gain.low < gain.value < gain.high < 25
    higher = percent_improvement(b, a, lower_is_better=False)  # B's reward over A's
    assert higher.value == pytest.approx(100 * (b.mean() - a.mean()) / a.mean())
    again = percent_improvement(a, b, lower_is_better=True)
    assert (again.low, again.high) == (gain.low, gain.high)  # seeded bootstrap


def test_verdicts():
    assert direction(Interval(5, 1, 9, 10)) == "yes"
    assert direction(Interval(5, -1, 9, 10)).startswith("not shown")
    assert direction(Interval(-5, -9, -1, 10)).startswith("no (the opposite")
    assert size(Interval(20, 10, 30, 10), 18).startswith("yes")
    assert size(Interval(40, 30, 50, 10), 18).startswith("no")
    # holding the claim and no gain at all decides nothing (docs/results/report.md's
    # 4.9 % [-9.1, 21.2] read "yes" for the paper's 18 %)
    assert size(Interval(4.9, -9.1, 21.2, 10), 18).startswith("not shown")


def test_conditions_pair_the_seeds_and_share_arms():
    s = Settings(seeds=3, fig3_evaders=(4, 6))
    fig2 = jobs_of("fig2", s)
    assert [(j.condition.name, j.seed) for j in fig2] == [
        ("A", 0), ("A", 1), ("A", 2), ("B", 0), ("B", 1), ("B", 2)]
    a, b = fig2[0].config, fig2[3].config
    assert (a.coordinator.strategy, a.predator.forecast_model, a.motion) == (
        "association", "intelligent", "joint")
    assert (b.coordinator.strategy, b.predator.forecast_model, b.motion) == (
        "cbr", "random", "greedy")
    assert a.world == b.world  # same seed, same map and starts
    fig3 = jobs_of("fig3", s)
    assert len(fig3) == 2 * len(FIG3_STRATEGIES) * 3
    assert set(FIG3_STRATEGIES) <= set(STRATEGIES)
    table3 = jobs_of("table3", s)
    assert [j.condition.name for j in table3[::3]] == list(TABLE3_MOTIONS)
    keys = {j.key() for j in fig2 + fig3 + table3}
    # table3 joint == fig2 A, table3 greedy == fig3 association at 4 evaders
    assert len(keys) == len(fig2) + len(fig3) + len(table3) - 6
    assert motions_used(["fig3"], s) == []
    assert motions_used(["fig2"], Settings(a_motion="factored")) == ["factored"]


def test_settings_refuse_bad_values():
    with pytest.raises(ValueError, match="--seeds"):
        Settings(seeds=0).validate()
    with pytest.raises(ValueError, match="--a-motion"):
        Settings(a_motion="greedy").validate()
    with pytest.raises(ValueError, match="--fig3-ticks"):
        Settings(fig3_ticks=0).validate()


def fake_rows(seeds: int = 12) -> list[dict]:
    """Rows shaped like the runner's: A faster than B, association fastest."""
    rows = []
    speed = {"A": 50, "B": 60, "association": 50, "hungarian": 52, "cbr": 60, "random": 90,
             "greedy": 50, "joint": 55, "factored": 52}
    s = Settings(seeds=seeds, fig3_evaders=(4, 5))
    jobs: list[Job] = [j for e in ("fig2", "fig3", "table3") for j in jobs_of(e, s)]
    for job in jobs:
        c = job.condition
        time_ = speed[c.name] + 7 * c.n_evaders + (job.seed * 13) % 11
        censored = c.name == "random" and job.seed == 0
        rows.append({"experiment": c.experiment, "condition": c.name, "seed": job.seed,
                     **c.label, "capture_time": c.label["max_ticks"] if censored else time_,
                     "censored": censored, "ticks": time_, "n_captures": c.n_evaders,
                     "total_reward": 70 + job.seed % 5, "predator_moves": 10 * time_,
                     "pursuit_benefit": (70 + job.seed % 5) / (10 * time_),
                     "mean_sighting_to_capture": 20.0, "invalid_actions": 0,
                     "trajectory_sha256": "0" * 64})
    assert all(set(r) == set(COLUMNS) for r in rows)
    return rows


RUN = {"command": "experiment.sh all --seeds 12", "settings": {"seeds per condition": "0..11"},
       "policies": {"joint": "j.json.gz (sha256 0)"}, "episodes": 156,
       "unique_episodes": 132, "jobs": 2, "wall_seconds": 10.0, "episode_seconds": 19.0}


def test_report_puts_every_claim_beside_our_number(tmp_path):
    rows = fake_rows()
    path = write_report(tmp_path / "report.md", RunInfo([RUN]),
                        rows, "A: test", analysis.fig2(rows), analysis.fig3(rows),
                        analysis.table3(rows))
    text = path.read_text()
    assert "| A is better than B (capture time) | A saves 10.8%" in text
    assert "18% holistic increase" in text
    assert "- `experiment.sh all --seeds 12`: 156 rows, 132 episodes run" in text
    assert "association rules take the least time" in text
    assert "random selection is the worst" in text
    assert "Q-learning (joint) has a higher pursuit benefit than greedy" in text
    assert "2 of 156 episodes reached their tick limit" in text
    assert "| fig3 | random | 4 | 1 of 12 | 1500 |" in text
    width = None  # every table row has as many cells as its header
    for line in text.splitlines():
        if not line.startswith("|"):
            width = None
        elif width is None:
            width = line.count("|")
        else:
            assert line.count("|") == width, line


def test_an_interval_says_when_bca_fell_back_to_percentile(monkeypatch):
    from pursuit_bringup.experiments import statistics

    real = statistics._bootstrap
    monkeypatch.setattr(statistics, "_bootstrap", lambda f, a, b, method, seed: (
        (float("nan"), float("nan")) if method == "BCa" else real(f, a, b, method, seed)))
    gain = statistics.percent_improvement([1, 2, 3, 4], [2, 3, 4, 6], lower_is_better=True)
    assert gain.low <= gain.value <= gain.high
    assert gain.text().endswith("(percentile bootstrap: BCa undefined here)")
    monkeypatch.undo()
    assert statistics.percent_improvement([1, 2, 3, 4], [2, 3, 4, 6], True).note == ""


def test_comparisons_on_too_few_seeds_get_no_verdict(tmp_path):
    """A paired bootstrap over 2 seeds has 3 distinct resamples: a --quick run's
    intervals decide nothing, and the report says so instead of yes or no."""
    from pursuit_bringup.experiments.statistics import MIN_PAIRS

    few = "too few seeds (2) for a verdict"
    assert direction(Interval(-5.8, -11.1, -3.0, 2)) == few  # was "no (the opposite...)"
    assert size(Interval(20, 10, 30, 2), 18) == few
    assert direction(Interval(5, 1, 9, MIN_PAIRS)) == "yes"
    rows = fake_rows(seeds=2)
    text = write_report(tmp_path / "report.md", RunInfo([RUN]), rows, "A: test",
                        analysis.fig2(rows), analysis.fig3(rows),
                        analysis.table3(rows)).read_text()
    lines = text.splitlines()
    assert lines[2].startswith("**Too few seeds for a verdict:** comparisons here rest on "
                               "as few as 2 seeds (fewer than 10")
    claims = [line for line in lines if line.startswith("| ") and (
        "claim" not in line) and any(k in line for k in (
            "better than", "holistic", "differs little", "least time", "the worst",
            "higher pursuit benefit"))]
    assert len(claims) == 9 and all(line.endswith(f"| {few} |") for line in claims), claims
    assert "significant" not in text and "| yes |" not in text and "| no |" not in text
    many = write_report(tmp_path / "many.md", RunInfo([RUN]), fake_rows(), "A: test",
                        analysis.fig2(fake_rows()), None, None).read_text()
    assert "Too few seeds" not in many and "too few seeds" not in many


def test_a_damaged_csv_row_is_named_by_file_row_and_cell(tmp_path):
    from pursuit_bringup.experiments.cli import render
    from pursuit_bringup.experiments.runner import write_csv

    rows = [r for r in fake_rows(seeds=2) if r["experiment"] == "table3"]
    path = tmp_path / "table3.csv"
    write_csv(rows, path)
    assert render(tmp_path).is_file()
    good = path.read_text()
    path.write_text(good + "junk\n")
    with pytest.raises(ValueError) as caught:
        render(tmp_path)
    assert str(caught.value) == (f"{path}: row 7 after the header: experiment is 'junk', "
                                 "not 'table3'")
    lines = good.splitlines()
    lines[2] = lines[2].replace(",4,", ",x,", 1)  # n_evaders of the second row
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=r"table3.csv: row 2 after the header: n_evaders "
                                         r"is 'x', not a whole number$"):
        render(tmp_path)
    lines = good.splitlines()
    lines[3] = lines[3].replace(",False,", ",,", 1)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=r"row 3 after the header: censored is empty"):
        render(tmp_path)
