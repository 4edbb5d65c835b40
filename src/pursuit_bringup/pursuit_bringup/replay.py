"""``scripts/replay.sh``: a recorded run (or a headless episode log) as GIF, PNG, summary.

``replay.sh RUN [--gif FILE] [--png FILE] [--summary] [--stride N] [--fps F]``, where
RUN is a rosbag2 bag of a ROS run (``runs/<stamp>/bag``), or the headless runner's
``episode.json`` (or the ``--out`` folder holding it). Both become one ``EpisodeLog``,
so both get the same pictures: the animation of ``episode_anim`` and the whole-episode
figure of ``episode_plot``. ``--summary`` prints the run's summary recomputed from the
bag (``bag_summary``; JSON on stdout, equal to the run's summary.json under
``pursuit_sim.summary.comparable``). Only rosbags, matplotlib and the ROS-free cores are
needed, no ROS install. Any bad input is one line on stderr and a non-zero exit.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from pursuit_sim.atomic_file import replace_atomic
from pursuit_sim.ros_signals import raise_interrupt

from .bag_io import DEFAULT_PREFIX, BagError
from .cli_types import int_at_least, positive_number
from .episode import EpisodeLog

INTERRUPTED = 130  # the exit status of a Ctrl-C (128 + SIGINT), as the other scripts
LOG_NAME = "episode.json"
LOG_KEYS = ("width", "height", "blocked", "evader_types", "predator_cells", "evader_cells",
            "teams", "captures")


class ReplayError(Exception):
    """Input the replay cannot use; the message is one line."""


def _parser() -> argparse.ArgumentParser:
    from .options import OneLineParser

    parser = OneLineParser(prog="replay.sh", description=__doc__.split("\n")[0])
    parser.add_argument("run", help="a bag directory or the run folder holding it (bag/), "
                                    "an episode.json, or the folder holding episode.json")
    parser.add_argument("--gif", help="write the animation here (one frame per tick, or "
                                      "per --stride ticks)")
    parser.add_argument("--png", help="write the whole-episode figure here")
    parser.add_argument("--summary", action="store_true",
                        help="print the run's summary (JSON), recomputed from the bag")
    parser.add_argument("--stride", type=int_at_least(1), default=1,
                        help="draw every N-th tick (default %(default)s; the last is "
                             "always drawn)")
    parser.add_argument("--fps", type=positive_number, default=8.0,
                        help="GIF frames per second (default %(default)s)")
    parser.add_argument("--prefix", default=DEFAULT_PREFIX,
                        help="topic prefix of the run (default %(default)s)")
    return parser


# -- input ---------------------------------------------------------------------------------
def episode_log_path(run: Path) -> Path | None:
    """The episode log ``run`` names, or None when ``run`` should be a bag."""
    if run.is_file() and run.suffix == ".json":
        return run
    if run.is_dir() and not (run / "metadata.yaml").exists() and (run / LOG_NAME).is_file():
        return run / LOG_NAME
    return None


def load_episode_log(path: Path) -> EpisodeLog:
    """An ``EpisodeLog`` from the headless runner's episode.json (teams keys back to int)."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ReplayError(f"{path}: not readable as JSON ({' '.join(str(error).split())})") \
            from None
    missing = [k for k in LOG_KEYS if not isinstance(data, dict) or k not in data]
    if missing:
        raise ReplayError(f"{path}: not an episode log (no {', '.join(missing)})")
    data["teams"] = [{int(e): list(m) for e, m in t.items()} for t in data["teams"]]
    log = EpisodeLog(**{k: data[k] for k in LOG_KEYS})
    if not log.predator_cells or len(log.evader_cells) != len(log.predator_cells):
        raise ReplayError(f"{path}: episode log without per-tick cells")
    return log


def _load(args: argparse.Namespace) -> tuple[EpisodeLog, dict[str, Any] | None]:
    """(the episode, its summary when asked for or available for the PNG's title)."""
    from .bag_episode import episode_log_from_bag

    run = Path(args.run)
    log_path = episode_log_path(run)
    if log_path is not None:
        if args.summary:
            raise ReplayError(f"{log_path}: --summary needs a bag (an episode log holds no "
                              f"configuration; the headless runner wrote summary.json "
                              f"beside it)")
        return load_episode_log(log_path), None
    if run.is_dir() and not (run / "metadata.yaml").exists() \
            and (run / "bag" / "metadata.yaml").is_file():
        run = run / "bag"  # a run folder of run_pursuit.sh: its bag
    log = episode_log_from_bag(run, args.prefix)
    summary = None
    if args.summary or args.png:
        from .bag_summary import summary_from_bag

        try:
            summary = summary_from_bag(run, args.prefix)
        except BagError:
            if args.summary:
                raise
    return log, summary


# -- output --------------------------------------------------------------------------------
class Written(list):
    """The outputs written so far, and whether the GIF's progress bar has an open line."""

    bar_open = False


def _write(args: argparse.Namespace, log: EpisodeLog, summary: dict[str, Any] | None,
           written: Written) -> None:
    """The outputs asked for, each whole or not at all (``replace_atomic``); ``written``
    gets each one's path once it is in place."""
    if args.gif:
        from tqdm import tqdm

        from .episode_anim import animate_episode, frame_indices

        total = len(frame_indices(len(log.predator_cells), args.stride))
        # On a terminal the bar redraws in place; into a log file, a line every 30 s.
        written.bar_open = True  # from before the bar's first line to after its close
        with tqdm(total=total, desc="replay: gif", unit="frame", file=sys.stderr,
                  mininterval=0.1 if sys.stderr.isatty() else 30, leave=False) as bar:
            frames = replace_atomic(args.gif, lambda path: animate_episode(
                log, path, stride=args.stride, fps=args.fps, progress=bar.update))
        print(f"replay: {args.gif}: {frames} frames", file=sys.stderr)
        written.bar_open = False
        written.append(args.gif)
    if args.png:
        from .episode_plot import plot_episode
        from .figures import title_of

        replace_atomic(args.png, lambda path: plot_episode(
            log, path, title_of(summary) if summary else None))
        print(f"replay: {args.png}", file=sys.stderr)
        written.append(args.png)
    if args.summary:
        print(json.dumps(summary, indent=2))


def guarded_main(argv: Sequence[str], noted: Callable[[], str | None]) -> int:
    """``script_entry``'s way in: from here on SIGINT and SIGTERM raise KeyboardInterrupt
    (``main`` turns it into one line); one ``noted()`` during the imports stops the
    replay before any work."""
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, raise_interrupt)
    try:
        if noted():
            print(f"replay.sh: interrupted ({noted()}) while starting; nothing written",
                  file=sys.stderr)
            return INTERRUPTED
        return main(argv)
    except KeyboardInterrupt:  # before main's own handling (its options, say)
        print("replay.sh: interrupted; nothing written", file=sys.stderr)
        return INTERRUPTED


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if not (args.gif or args.png or args.summary):
        print("replay.sh: nothing to do: give --gif FILE, --png FILE or --summary",
              file=sys.stderr)
        return 2
    refused = _bad_outputs(args)
    if refused:
        print(f"replay.sh: {refused}", file=sys.stderr)
        return 2
    written = Written()
    try:
        log, summary = _load(args)
        _write(args, log, summary, written)
    except KeyboardInterrupt:
        if written.bar_open and not sys.stderr.isatty():  # (a terminal's is cleared)
            print(file=sys.stderr)  # the line starts after the progress bar's
        kept = f"{', '.join(written)} written; " if written else ""
        print(f"replay.sh: interrupted; {kept}nothing half-written", file=sys.stderr)
        return INTERRUPTED
    except (ReplayError, BagError, ValueError, OSError) as error:
        print(f"replay.sh: {' '.join(str(error).split())}", file=sys.stderr)
        return 1
    except (AttributeError, KeyError, IndexError, TypeError) as error:
        # A bag whose messages lack what a pursuit's have (another schema, an older
        # stack): said in one line, not a traceback.
        print(f"replay.sh: {args.run}: not a pursuit of this stack's messages "
              f"({type(error).__name__}: {error})", file=sys.stderr)
        return 1
    return 0


def _bad_outputs(args: argparse.Namespace) -> str | None:
    """Refused before any work: an output named for another format (so the GIF and the
    PNG never share a path either), or a folder."""
    for option, path, suffix in (("--gif", args.gif, ".gif"), ("--png", args.png, ".png")):
        if path and Path(path).suffix.lower() != suffix:
            return f"{option}: {path}: the file name must end in {suffix}"
        if path and Path(path).is_dir():
            return f"{option}: {path} is a folder; give a file name"
    return None


if __name__ == "__main__":
    sys.exit(main())
