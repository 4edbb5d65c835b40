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
import signal
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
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
            def keep(key: str, result: tuple[dict[str, Any], float]) -> None:
                results[key] = log.add(key, origin[key], result)
                _tick(progress)

            _run_in_pool({key: unique[key] for key in order}, n_jobs, keep)
    rows = [job_row(job, results[key][0]) for job, key in zip(jobs, keys, strict=True)]
    timing = Timing(len(jobs), len(unique), n_jobs, time.perf_counter() - started,
                    sum(seconds for _, seconds in results.values()), resumed)
    return rows, timing


_STOPS = {signal.SIGINT, signal.SIGTERM}


def _run_in_pool(configs: dict[str, RunConfig], n_jobs: int,
                 keep: Callable[[str, tuple[dict[str, Any], float]], None]) -> None:
    """``keep(key, outcome)`` for every config, as the workers finish them.

    A terminal's Ctrl-C reaches the whole process group: the workers ignore it, and the
    parent, on it or on any error, cancels what has not started and kills the workers,
    so none goes on with the queue. A worker that dies (the kernel's OOM killer) breaks
    the pool at once (``BrokenProcessPool``). The signals stay blocked while the
    workers are forked, so that none sees one before its handlers are set."""
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _STOPS)
    try:
        pool = ProcessPoolExecutor(max_workers=n_jobs, initializer=_worker_signals)
        futures = {pool.submit(outcome, config): key for key, config in configs.items()}
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
    try:
        for future in as_completed(futures):
            keep(futures[future], future.result())
    except BaseException:
        # The running episodes: the executor has no public kill, and its shutdown drops
        # the table of processes, so they are taken first.
        workers = list((getattr(pool, "_processes", None) or {}).values())
        for worker in workers:
            worker.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _worker_signals() -> None:
    """Ctrl-C is the parent's to act on; a SIGTERM (the parent's ``terminate``) ends the
    worker, whatever handler the parent had when it forked; then the signals unblock."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOPS)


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
            cut = _ends_mid_line(self.path)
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


def _ends_mid_line(path: Path) -> bool:
    """Whether the file's last byte is not a newline (a kill mid-write)."""
    if not path.is_file() or path.stat().st_size == 0:
        return False
    with path.open("rb") as handle:
        handle.seek(-1, 2)
        return handle.read(1) != b"\n"


def _tick(progress: Callable[[int], None] | None) -> None:
    if progress is not None:
        progress(1)


def write_csv(rows: Sequence[dict[str, Any]], path: Path) -> Path:
    """The rows as CSV (``None`` as an empty cell), columns in ``COLUMNS`` order."""
    return write_rows_csv(rows, path, COLUMNS)
