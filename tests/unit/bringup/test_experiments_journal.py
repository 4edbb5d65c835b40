"""The experiments' journal: every finished episode is kept as it ends, a rerun resumes
from it with the same rows, a line cut by a kill is ignored, and an episode of other
code or another policy is run again, never reused."""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import replace

import pytest

from pursuit_bringup.experiments import provenance, runner
from pursuit_bringup.experiments.conditions import Settings, jobs_of
from pursuit_bringup.experiments.runner import run_jobs

pytestmark = pytest.mark.unit


def small_jobs():
    jobs = jobs_of("fig3", replace(Settings.quick(seeds=2), fig3_evaders=(2,)))
    world = dict(width=14, height=10, n_predators=5, max_ticks=60)
    small = {}
    for job in jobs:  # the same conditions on a small map, so the test runs in seconds
        c = job.condition
        small.setdefault(c.name, replace(c, config=c.config.with_world(**world)))
    return [replace(job, condition=small[job.condition.name]) for job in jobs]


def test_a_rerun_resumes_from_the_journal(tmp_path):
    jobs, journal = small_jobs(), tmp_path / "episodes.jsonl"
    first, timing = run_jobs(jobs, 1, journal=journal)
    assert timing.resumed == 0
    lines = journal.read_text().splitlines()
    assert len(lines) == timing.unique_episodes
    again, timing = run_jobs(jobs, 1, journal=journal)
    assert timing.resumed == timing.unique_episodes and again == first
    # A kill mid-write leaves half a line and loses only the episodes after it.
    journal.write_text("\n".join(lines[:-1]) + "\n" + lines[-1][: len(lines[-1]) // 2])
    resumed, timing = run_jobs(jobs, 1, journal=journal)
    assert timing.resumed == timing.unique_episodes - 1 and resumed == first
    # The episode run again went on a line of its own, not onto the half line.
    _, timing = run_jobs(jobs, 1, journal=journal)
    assert timing.resumed == timing.unique_episodes


def test_episodes_of_other_code_or_policy_run_again(tmp_path, monkeypatch):
    jobs, journal = small_jobs()[:1], tmp_path / "episodes.jsonl"
    first, _ = run_jobs(jobs, 1, journal=journal)
    monkeypatch.setattr(runner, "provenance", lambda config: "other code")
    again, timing = run_jobs(jobs, 1, journal=journal)
    assert timing.resumed == 0 and again == first  # run again: the same seeded episode
    assert len(journal.read_text().splitlines()) == 2  # both kept, each with its own


def test_a_journal_of_the_earlier_format_is_not_reused(tmp_path):
    jobs, journal = small_jobs()[:1], tmp_path / "episodes.jsonl"
    first, _ = run_jobs(jobs, 1, journal=journal)
    entry = journal.read_text().splitlines()[0]
    old = json.loads(entry)
    del old["provenance"]  # how episodes were kept before: by config alone
    journal.write_text(json.dumps({"tag": {"policies": {}}}) + "\n" + json.dumps(old) + "\n")
    _, timing = run_jobs(jobs, 1, journal=journal)
    assert timing.resumed == 0


def test_the_code_digest_follows_the_episode_code_only(tmp_path, monkeypatch):
    package = tmp_path / "fake_cores"
    (package / "experiments").mkdir(parents=True)
    (package / "__init__.py").write_text("STEP = 1\n")
    (package / "experiments" / "report.py").write_text("TITLE = 'a'\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    first = provenance.sources_digest(("fake_cores",))
    (package / "experiments" / "report.py").write_text("TITLE = 'b'\n")
    assert provenance.sources_digest(("fake_cores",)) == first  # decides no episode
    (package / "__init__.py").write_text("STEP = 2\n")
    assert provenance.sources_digest(("fake_cores",)) != first


_REAL_OUTCOME = runner.outcome
_DOOMED: list = []  # the config whose worker the "kernel" kills


def _killed_by_the_system(config):
    if _DOOMED and config == _DOOMED[0]:
        os.kill(os.getpid(), signal.SIGKILL)
    return _REAL_OUTCOME(config)


def test_a_worker_killed_by_the_system_breaks_the_run_at_once(monkeypatch, tmp_path):
    """The kernel's OOM killer takes a worker: the run stops with BrokenProcessPool (the
    CLI says so in one line) instead of waiting for it forever; finished episodes stay."""
    jobs = small_jobs()
    monkeypatch.setattr(runner, "outcome", _killed_by_the_system)
    monkeypatch.setattr(sys.modules[__name__], "_DOOMED", [jobs[-1].config])
    started = time.monotonic()
    with pytest.raises(BrokenProcessPool):
        run_jobs(jobs, 2, journal=tmp_path / "episodes.jsonl")
    assert time.monotonic() - started < 60


def _slow_but_the_first(config):
    """The first config's episode as it is; every other one 60 s of a long episode."""
    if config != _DOOMED[0]:
        time.sleep(60)
    return _REAL_OUTCOME(config)


def test_an_interrupt_in_the_parent_kills_the_running_workers(monkeypatch):
    """Ctrl-C arrives in the parent (the workers ignore it) while episodes run: the
    running workers are killed, not waited for, before it is raised on."""
    import multiprocessing

    jobs = small_jobs()
    configs = {job.key(): job.config for job in jobs}
    monkeypatch.setattr(runner, "outcome", _slow_but_the_first)
    monkeypatch.setattr(sys.modules[__name__], "_DOOMED", [next(iter(configs.values()))])

    def interrupted(key, result) -> None:
        raise KeyboardInterrupt

    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        runner._run_in_pool(configs, 2, interrupted)
    assert time.monotonic() - started < 30  # the sleeping worker was not waited for
    deadline = time.monotonic() + 10
    while multiprocessing.active_children() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert multiprocessing.active_children() == []
