"""``scripts/experiment.sh fig2|fig3|table3|all``: run the paper's experiments headless.

    experiment.sh all --seeds 100 --jobs 2 --out runs/experiments
    experiment.sh fig3 --quick
    experiment.sh report --out runs/experiments

Writes into ``--out``: ``<experiment>.csv`` (one row per episode), ``<experiment>.png``
(the paper's figure), ``report.md`` (each paper claim beside our number) and
``timing-<command>.json`` (the command, settings, policies and wall time: the only
output that changes from run to run). ``experiment.sh report --out DIR`` redraws the
figures and ``report.md`` from the CSVs in DIR, so experiments run separately into one
folder share one report.
"""

from __future__ import annotations

import json
import math
import os
import signal
import sys
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict
from pathlib import Path

from pursuit_predator.qlearning.loader import load_motion_policy, policy_digest, resolve_policy
from pursuit_predator.qlearning.policy import PolicyError
from pursuit_sim.atomic_file import unwritable
from pursuit_sim.ros_signals import raise_interrupt

from .. import checkout_root
from ..options import OneLineParser
from . import analysis, figures
from .conditions import EXPERIMENTS, Q_MOTIONS, TABLE3_MOTIONS, Settings, jobs_of, motions_used
from .report import RunInfo, write_report
from .runner import COLUMNS, run_jobs, write_csv

PROG = "experiment.sh"
COMMANDS = (*EXPERIMENTS, "all", "report")


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        import argparse

        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return value


def _counts(text: str) -> tuple[int, ...]:
    try:
        values = tuple(sorted({int(t) for t in text.split(",") if t.strip()}))
    except ValueError:
        values = ()
    if not values or values[0] < 1:
        import argparse

        raise argparse.ArgumentTypeError(
            f"must be a comma list of integers >= 1, got {text!r}")
    return values


def parser(command: str) -> OneLineParser:
    p = OneLineParser(prog=f"{PROG} {command}",
                      description="Run the paper's experiments headless.")
    add = p.add_argument
    add("--seeds", type=_positive, default=None,
        help="seeds 0..N-1 per condition (default 100; 2 with --quick)")
    add("--jobs", type=_positive, default=len(os.sched_getaffinity(0)),
        help="worker processes (default: the CPUs, %(default)s)")
    add("--out", default=None,
        help="output folder (default runs/experiments/<timestamp> in the checkout)")
    add("--quick", action="store_true",
        help="a small run: 2 seeds, 4 and 5 evaders in fig3, 300-tick limit")
    add("--a-motion", choices=Q_MOTIONS, default=Settings.a_motion,
        help="algorithm A's Q-learning motion (default %(default)s)")
    add("--fig3-motion", choices=TABLE3_MOTIONS, default=Settings.fig3_motion,
        help="motion of every fig3 arm (default %(default)s)")
    add("--ticks", type=_positive, default=None,
        help=f"tick limit of fig2 and table3 episodes (default {Settings.ticks})")
    add("--fig3-ticks", type=_positive, default=None,
        help=f"tick limit of fig3 episodes (default {Settings.fig3_ticks})")
    add("--fig3-evaders", type=_counts, default=None, metavar="LIST",
        help="comma list of fig3 evader counts (default 4,...,10; 4,5 with --quick)")
    add("--joint-policy", default="", metavar="FILE", help="default: the committed one")
    add("--factored-policy", default="", metavar="FILE", help="default: the committed one")
    return p


def settings_from(args) -> Settings:
    chosen = {"a_motion": args.a_motion, "fig3_motion": args.fig3_motion,
              "joint_policy": args.joint_policy, "factored_policy": args.factored_policy}
    base = Settings.quick(args.seeds, **chosen) if args.quick else \
        Settings(seeds=args.seeds or Settings.seeds, **chosen)
    ticks = {k: v for k, v in (("ticks", args.ticks), ("fig3_ticks", args.fig3_ticks),
                               ("fig3_evaders", args.fig3_evaders)) if v is not None}
    from dataclasses import replace

    return replace(base, **ticks).validate()


def policies(experiments: list[str], settings: Settings) -> dict[str, str]:
    """Each needed policy's path and digest; a missing or bad one is a ValueError."""
    out = {}
    for motion in motions_used(experiments, settings):
        try:
            load_motion_policy(motion, settings.policy_file(motion))
        except PolicyError as error:
            raise ValueError(f"the {motion} policy ({motion} Q-learning motion): {error}; "
                             f"train one with 'experiment.sh train --motion {motion}' and "
                             f"pass --{motion}-policy FILE") from None
        given = settings.policy_file(motion)
        out[motion] = (f"{resolve_policy(motion, given)} "
                       f"(sha256 {policy_digest(motion, given)[:16]})")
    return out


def a_label(settings: Settings) -> str:
    return f"A: association rules, intelligent forecast, Q-learning ({settings.a_motion})"


def run(command: str, settings: Settings, out: Path, n_jobs: int, argv: list[str]) -> int:
    """Run the episodes, write each experiment's CSV and this run's timing, then the
    figures and report of every experiment whose CSV is in ``out``."""
    experiments = list(EXPERIMENTS) if command == "all" else [command]
    used = policies(experiments, settings)
    refused = unwritable(out)  # made now, once the settings and policies are known good
    if refused:
        raise ValueError(f"--out: {refused}")
    jobs = [job for e in experiments for job in jobs_of(e, settings)]
    from tqdm import tqdm

    unique = len({job.key() for job in jobs})
    # On a terminal the bar redraws in place; into a log file, a line every 30 s.
    with tqdm(total=unique, desc=f"{command} ({len(jobs)} rows)", unit="ep",
              file=sys.stderr, mininterval=0.1 if sys.stderr.isatty() else 30) as bar:
        rows, timing = run_jobs(jobs, n_jobs, bar.update, out / "episodes.jsonl")
    for experiment in experiments:
        write_csv([r for r in rows if r["experiment"] == experiment],
                  out / f"{experiment}.csv")
    record = {"command": " ".join([PROG, *argv]),
              "settings": _settings_lines(settings, experiments), "policies": used,
              "a_label": a_label(settings), **asdict(timing)}
    (out / f"timing-{command}.json").write_text(json.dumps(record, indent=2) + "\n")
    render(out)
    resumed = f", {timing.resumed} of them from the journal" if timing.resumed else ""
    print(f"{out}: {', '.join(experiments)}; {timing.episodes} rows, "
          f"{timing.unique_episodes} episodes{resumed} in {timing.wall_seconds:.0f} s with "
          f"{n_jobs} processes; report {out / 'report.md'}")
    return 0


def render(out: Path) -> Path:
    """Figures and ``report.md`` from the CSVs in ``out`` (and the runs that made them,
    from their ``timing-*.json``); a missing folder or CSV is a ValueError."""
    import pandas as pd

    present = [e for e in EXPERIMENTS if (out / f"{e}.csv").is_file()]
    if not present:
        raise ValueError(f"no experiment CSV ({', '.join(EXPERIMENTS)}) in {out}")
    timings = sorted(out.glob("timing-*.json"))
    runs = [json.loads(p.read_text()) for p in timings]
    # fig2.csv is the last fig2 run's (``all`` or ``fig2``): A's label is that run's.
    newest = sorted(zip(timings, runs, strict=True), key=lambda pair: pair[0].stat().st_mtime)
    label = next((r["a_label"] for _, r in reversed(newest)
                  if "fig2" in r["settings"]["experiments"]),
                 "A: association rules, intelligent forecast, Q-learning")
    rows: list[dict] = []
    results = {"fig2": None, "fig3": None, "table3": None}
    for experiment in present:
        try:
            mine = pd.read_csv(out / f"{experiment}.csv").to_dict("records")
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as error:
            raise ValueError(f"{out / experiment}.csv: {str(error).splitlines()[0]}") from None
        missing = [c for c in COLUMNS if mine and c not in mine[0]]
        if not mine or missing:
            raise ValueError(f"{out / experiment}.csv: no rows or missing columns "
                             f"{', '.join(missing)}")
        check_rows(out / f"{experiment}.csv", experiment, mine)
        rows += mine
        results[experiment] = getattr(analysis, experiment)(mine)
    if results["fig2"] is not None:
        figures.plot_fig2(results["fig2"], out / "fig2.png", label)
    if results["fig3"] is not None:
        figures.plot_fig3(results["fig3"], out / "fig3.png")
    if results["table3"] is not None:
        figures.plot_table3(results["table3"], out / "table3.png")
    return write_report(out / "report.md", RunInfo(runs), rows, label, results["fig2"],
                        results["fig3"], results["table3"])


# The CSV's numeric columns (runner.COLUMNS): whole numbers, other numbers, and the one
# that is empty for an episode without a capture.
WHOLE = ("seed", "n_evaders", "max_ticks", "capture_time", "ticks", "n_captures",
         "predator_moves", "invalid_actions")
REAL = ("total_reward", "pursuit_benefit")
OPTIONAL = ("mean_sighting_to_capture",)


def check_rows(path: Path, experiment: str, rows: list[dict]) -> None:
    """A ValueError naming the file, the row (1: the first after the header) and the
    cell of the first row the analysis could not use (a hand-edited or damaged CSV)."""
    for number, row in enumerate(rows, start=1):
        where = f"{path}: row {number} after the header"
        if row["experiment"] != experiment:
            raise ValueError(f"{where}: experiment is {row['experiment']!r}, not "
                             f"{experiment!r}")
        for column in (*WHOLE, *REAL, *OPTIONAL):
            value = row[column]
            try:
                number_value = float(value)
            except (TypeError, ValueError):
                number_value = math.nan
            if math.isnan(number_value) and column in OPTIONAL:
                continue
            if not math.isfinite(number_value) or (
                    column in WHOLE and not number_value.is_integer()):
                kind = "a whole number" if column in WHOLE else "a number"
                shown = "empty" if _empty(value) else repr(value)
                raise ValueError(f"{where}: {column} is {shown}, not {kind}")
        censored = row["censored"]  # strings when another row's cell is not a bool
        if censored not in (True, False, "True", "False"):
            shown = "empty" if _empty(censored) else repr(censored)
            raise ValueError(f"{where}: censored is {shown}, not True or False")


def _empty(value) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


def _settings_lines(s: Settings, experiments: list[str]) -> dict[str, object]:
    lines: dict[str, object] = {"experiments": ", ".join(experiments),
                                "seeds per condition": f"0..{s.seeds - 1}"}
    if "fig2" in experiments or "table3" in experiments:
        lines["tick limit (fig2, table3)"] = s.ticks
    if "fig3" in experiments:
        lines["tick limit (fig3)"] = s.fig3_ticks
        lines["fig3 evaders"] = ", ".join(str(n) for n in s.fig3_evaders)
        lines["fig3 motion"] = s.fig3_motion
    if "fig2" in experiments:
        lines["A's motion"] = s.a_motion
    return lines


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    command = argv[0] if argv else ""
    if command not in COMMANDS:
        print(f"{PROG}: unknown experiment {command!r} (allowed: {', '.join(COMMANDS)})",
              file=sys.stderr)
        return 2
    p = parser(command)
    args = p.parse_args(argv[1:])
    if command == "report":
        if not args.out:
            print(f"{p.prog}: --out: the folder of an earlier run is needed", file=sys.stderr)
            return 2
        try:
            print(render(Path(args.out)))
        except ValueError as error:
            print(f"{p.prog}: {error}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print(f"\n{p.prog}: interrupted; the CSVs in {args.out} are untouched, the same "
                  "command redraws the figures and report.md from them", file=sys.stderr)
            return 130
        return 0
    # By default under the checkout's runs/, as run_pursuit.sh's, from any directory.
    out = Path(args.out) if args.out else \
        checkout_root() / "runs" / "experiments" / time.strftime("%Y%m%d-%H%M%S")
    if out.exists() and not out.is_dir():
        print(f"{p.prog}: --out: {out} exists and is not a directory", file=sys.stderr)
        return 2
    previous = signal.signal(signal.SIGTERM, raise_interrupt)  # a kill stops as Ctrl-C does
    try:
        settings = settings_from(args)
        return run(command, settings, out, args.jobs, argv)
    except ValueError as error:
        print(f"{p.prog}: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\n{p.prog}: interrupted; {_kept(out)}", file=sys.stderr)
        return 130
    except BrokenProcessPool:
        print(f"\n{p.prog}: a worker process died (killed by the system: out of memory?); "
              f"{_kept(out)}", file=sys.stderr)
        return 1
    finally:
        signal.signal(signal.SIGTERM, previous)


def _kept(out: Path) -> str:
    return (f"every episode finished so far is in {out / 'episodes.jsonl'}; the same "
            f"command with --out {out} resumes from there")


if __name__ == "__main__":
    sys.exit(main())
