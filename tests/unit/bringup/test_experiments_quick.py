"""``experiment.sh all --quick`` end to end: CSV columns, figures, report, and the same
CSV from one process and from two. The policies are tiny ones trained here (one short
episode each), so the test does not depend on the committed ones."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from PIL import Image
from process_helpers import own_group

from pursuit_bringup.experiments.conditions import FIG3_STRATEGIES, QUICK_EVADERS, QUICK_SEEDS
from pursuit_bringup.experiments.runner import COLUMNS
from pursuit_bringup.run_config import RunConfig
from pursuit_bringup.training import train

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = ROOT / "scripts" / "experiment.sh"
EXPECTED_ROWS = {"fig2": 2 * QUICK_SEEDS,
                 "fig3": len(FIG3_STRATEGIES) * len(QUICK_EVADERS) * QUICK_SEEDS,
                 "table3": 3 * QUICK_SEEDS}


@pytest.fixture(scope="module")
def policies(tmp_path_factory) -> list[str]:
    folder = tmp_path_factory.mktemp("policies")
    base = RunConfig().with_world(max_ticks=60)
    args = []
    for learner in ("joint", "factored"):
        path = folder / f"{learner}.json.gz"
        train(base, learner, episodes=1, seed=0).policy.save(path)
        args += [f"--{learner}-policy", str(path)]
    return args


def experiment(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(SCRIPT), *args], capture_output=True, text=True, timeout=240,
                          cwd=ROOT, check=False)


@pytest.fixture(scope="module")
def quick_runs(policies, tmp_path_factory) -> tuple[Path, Path]:
    outs = []
    for jobs in ("1", "2"):
        out = tmp_path_factory.mktemp(f"jobs{jobs}")
        result = experiment("all", "--quick", "--jobs", jobs, "--out", str(out), *policies)
        assert result.returncode == 0, result.stderr
        assert "Traceback" not in result.stderr
        outs.append(out)
    return outs[0], outs[1]


@pytest.mark.slow
def test_csv_has_a_row_per_episode_with_the_columns(quick_runs):
    out = quick_runs[0]
    for experiment_name, n in EXPECTED_ROWS.items():
        with (out / f"{experiment_name}.csv").open() as handle:
            reader = csv.DictReader(handle)
            rows = list(reader)
        assert tuple(reader.fieldnames) == COLUMNS
        assert len(rows) == n
        assert {r["experiment"] for r in rows} == {experiment_name}
        for row in rows:
            assert row["censored"] in ("True", "False")
            assert int(row["capture_time"]) <= int(row["max_ticks"])
            if row["censored"] == "True":
                assert int(row["capture_time"]) == int(row["max_ticks"])


@pytest.mark.slow
def test_figures_and_report_are_well_formed(quick_runs):
    out = quick_runs[0]
    for name in ("fig2", "fig3", "table3"):
        with Image.open(out / f"{name}.png") as image:
            assert image.format == "PNG" and image.width > 400 and image.height > 300
    report = (out / "report.md").read_text()
    for heading in ("## Fig. 2", "## Fig. 3", "## Table 3", "## Censored episodes"):
        assert heading in report
    for claim in ("A is better than B", "18% holistic increase",
                  "association rules take the least time", "random selection is the worst",
                  "higher pursuit benefit than greedy"):
        assert claim in report
    assert "nan" not in report.replace("no interval", "")
    assert "- `experiment.sh all --quick --jobs 1" in report  # the run, from timing-all.json
    redrawn = experiment("report", "--out", str(out))
    assert redrawn.returncode == 0, redrawn.stderr
    assert (out / "report.md").read_text() == report  # the same from the CSVs alone


@pytest.mark.slow
def test_one_process_and_two_give_the_same_csv(quick_runs):
    one, two = quick_runs
    for name in EXPECTED_ROWS:
        assert (one / f"{name}.csv").read_bytes() == (two / f"{name}.csv").read_bytes()


@pytest.mark.unit
def test_a_missing_policy_or_unknown_experiment_is_one_line(tmp_path):
    result = experiment("fig2", "--quick", "--a-motion", "factored", "--factored-policy",
                        str(tmp_path / "none.json.gz"), "--out", str(tmp_path / "out"))
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1
    assert "factored policy" in result.stderr and "Traceback" not in result.stderr
    result = experiment("fig9")
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
    result = experiment("fig3", "--seeds", "0")
    assert result.returncode == 2 and "--seeds" in result.stderr


@pytest.mark.slow
def test_ctrl_c_stops_every_process_and_keeps_the_journal(tmp_path):
    """A terminal's Ctrl-C reaches the whole process group, the workers included: the
    run stops at once (no worker left running the queue), in one line, exit 130."""
    journal = tmp_path / "episodes.jsonl"

    process = subprocess.Popen(
        [str(SCRIPT), "table3", "--seeds", "60", "--jobs", "2",
         "--out", str(tmp_path)], preexec_fn=own_group, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and process.poll() is None and (
                not journal.is_file() or journal.read_text().count("\n") < 2):
            time.sleep(0.1)
        assert process.poll() is None, process.stderr.read()
        os.killpg(process.pid, signal.SIGINT)
        status = process.wait(timeout=30)
        err = process.stderr.read()
        time.sleep(0.5)  # a worker left running would still be in the group now
        left = subprocess.run(["ps", "-o", "pid=", "-g", str(process.pid)],
                              capture_output=True, text=True, check=False).stdout.split()
    finally:
        try:  # whatever the run left behind, the workers included
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    assert status == 130, err
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith("experiment.sh table3: interrupted; ")
    assert left == []
    entries = [json.loads(line) for line in journal.read_text().splitlines()]
    assert len(entries) >= 2


@pytest.mark.slow
def test_the_report_labels_arm_a_as_the_run_that_wrote_fig2(quick_runs, policies, tmp_path):
    """``all`` then ``fig2 --a-motion factored`` into one folder: fig2.csv is the second
    run's, and so must be the label of its arm A (it was the first timing file's)."""
    import shutil

    out = tmp_path / "runs"
    shutil.copytree(quick_runs[0], out)
    result = experiment("fig2", "--quick", "--a-motion", "factored", "--out", str(out),
                        *policies)
    assert result.returncode == 0, result.stderr
    report = (out / "report.md").read_text()
    assert "A: association rules, intelligent forecast, Q-learning (factored);" in report
    assert "A: association rules, intelligent forecast, Q-learning (joint)" not in report
