"""Running the episodes of the experiments: one CSV row each, in several processes.

Results never depend on the number of processes: every episode is seeded by its own
config (the seed decides the map, the agents and every random choice), each worker
runs whole episodes, and rows are put back in the jobs' order whatever order the
workers finish in. Episodes that two experiments share (the same config) run once.
The longest-looking episodes (most evaders) are handed out first, so two workers
finish close together.

With a journal (``episodes.jsonl`` in the output folder) every finished episode is
appended and flushed as it ends, so a run that is killed loses only the episodes in
flight, and the same command run again resumes: episodes found in the journal are not
run again. A seeded episode's outcome is a function of its config, the code of the
cores and its policy's bytes (``provenance``), and the journal keeps each episode with
all three: one of other code or another policy is run again, never reused, and
experiments run one after another into one folder share it.
"""

from __future__ import annotations

import json
import multiprocessing
import signal
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..csv_rows import write_rows_csv
from ..episode import run_headless
from ..run_config import RunConfig
from .conditions import Job
from .provenance import provenance

# One row per episode. capture_time is the tick limit when the episode is censored
# (flagged in `censored`): a lower bound of the true capture time, never dropped.
COLUMNS = ("experiment", "condition", "seed", "n_evaders", "strategy", "forecast", "motion",
           "max_ticks", "capture_time", "censored", "ticks", "n_captures", "total_reward",
           "predator_moves", "pursuit_benefit", "mean_sighting_to_capture",
           "invalid_actions", "trajectory_sha256")
# What an episode gives, before the condition's columns are added.
OUTCOME = COLUMNS[COLUMNS.index("capture_time"):]


@dataclass
class Timing:
    """Wall time of a batch (never in the CSV: it changes from run to run)."""

    episodes: int = 0
    unique_episodes: int = 0
    jobs: int = 1
    wall_seconds: float = 0.0
    episode_seconds: float = 0.0  # sum over episodes, as measured inside the workers
    resumed: int = 0              # episodes taken from the journal, not run again


def outcome(config: RunConfig) -> tuple[dict[str, Any], float]:
    """Run one episode; its outcome columns and its wall time (for ``Timing``)."""
    summary = run_headless(config)
    limit = config.world.max_ticks
    row = {k: summary[k] for k in OUTCOME if k not in ("capture_time",
                                                       "trajectory_sha256")}
    row["capture_time"] = limit if summary["censored"] else summary["capture_time"]
    row["trajectory_sha256"] = summary["trajectory_sha256"]
    return row, float(summary["wall_seconds"] or 0.0)


def job_row(job: Job, result: dict[str, Any]) -> dict[str, Any]:
    c = job.condition
    return {"experiment": c.experiment, "condition": c.name, "seed": job.seed,
            **c.label, **result}


def run_jobs(jobs: Sequence[Job], n_jobs: int = 1,
             progress: Callable[[int], None] | None = None,
             journal: Path | None = None) -> tuple[list[dict], Timing]:
    """Every job's row, in the order of ``jobs``; ``progress(k)`` after k more episodes.
    ``journal``: see the module docstring."""
    started = time.perf_counter()
    keys = [job.key() for job in jobs]
    unique: dict[str, RunConfig] = {}
    for key, job in zip(keys, jobs, strict=True):
        unique.setdefault(key, job.config)
    origin = {key: provenance(config) for key, config in unique.items()}
    results = read_journal(journal, origin) if journal else {}
    resumed = len(results)
    if resumed and progress is not None:
        progress(resumed)
    order = sorted((k for k in unique if k not in results),
                   key=lambda k: -unique[k].world.n_evaders)
    with _Journal(journal) as log:
        if n_jobs <= 1:
            for key in order:
                results[key] = log.add(key, origin[key], outcome(unique[key]))
                _tick(progress)
        else:
            # The workers ignore Ctrl-C (the terminal sends it to the whole group): the
            # parent alone stops, kills them and keeps what the journal holds.
            pool = multiprocessing.Pool(n_jobs, initializer=_ignore_interrupts)
            try:
                items = [(key, unique[key]) for key in order]
                for key, result in pool.imap_unordered(_keyed_outcome, items):
                    results[key] = log.add(key, origin[key], result)
                    _tick(progress)
                pool.close()
            except BaseException:
                pool.terminate()
                raise
            finally:
                pool.join()
    rows = [job_row(job, results[key][0]) for job, key in zip(jobs, keys, strict=True)]
    timing = Timing(len(jobs), len(unique), n_jobs, time.perf_counter() - started,
                    sum(seconds for _, seconds in results.values()), resumed)
    return rows, timing


def _ignore_interrupts() -> None:
    """A worker's signals: Ctrl-C is the parent's to act on, and a SIGTERM (the parent's
    ``terminate``) ends it, whatever handler the parent had when it forked."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _keyed_outcome(item: tuple[str, RunConfig]) -> tuple[str, tuple[dict[str, Any], float]]:
    key, config = item
    return key, outcome(config)


def read_journal(path: Path, wanted: dict[str, str]
                 ) -> dict[str, tuple[dict[str, Any], float]]:
    """The finished episodes of earlier runs among ``wanted`` (key -> provenance): an
    entry counts only with the same provenance. A line cut short by a kill, and the
    entries of a journal written before episodes kept their provenance, are ignored."""
    if not path.is_file():
        return {}
    found = {}
    for line in path.read_text().splitlines():
        try:
            entry = json.loads(line)
        except ValueError:
            continue  # the last line of a killed run
        key = entry.get("key") if isinstance(entry, dict) else None
        if key in wanted and entry.get("provenance") == wanted[key]:
            found[key] = (entry["row"], float(entry["seconds"]))
    return found


class _Journal:
    """Appends each finished episode and flushes it (a no-op without a path)."""

    def __init__(self, path: Path | None):
        self.path, self.handle = path, None

    def __enter__(self) -> _Journal:
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            cut = self.path.is_file() and self.path.stat().st_size > 0 \
                and not self.path.read_bytes().endswith(b"\n")
            self.handle = self.path.open("a")
            if cut:  # a kill mid-line: the next entry starts on a line of its own
                self.handle.write("\n")
        return self

    def add(self, key: str, origin: str, result: tuple[dict[str, Any], float]
            ) -> tuple[dict[str, Any], float]:
        if self.handle is not None:
            self._write({"key": key, "provenance": origin, "row": result[0],
                         "seconds": result[1]})
        return result

    def _write(self, entry: dict[str, Any]) -> None:
        self.handle.write(json.dumps(entry, sort_keys=True) + "\n")
        self.handle.flush()

    def __exit__(self, *exc) -> None:
        if self.handle is not None:
            self.handle.close()


def _tick(progress: Callable[[int], None] | None) -> None:
    if progress is not None:
        progress(1)


def write_csv(rows: Sequence[dict[str, Any]], path: Path) -> Path:
    """The rows as CSV (``None`` as an empty cell), columns in ``COLUMNS`` order."""
    return write_rows_csv(rows, path, COLUMNS)
