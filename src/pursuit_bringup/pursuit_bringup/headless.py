"""``scripts/experiment.sh run``: one episode headless, its summary printed or saved.

The same options as ``run_pursuit.sh``; ``--json`` prints the summary (the schema of
``summary.json``), ``--out DIR`` also writes ``summary.json``, ``episode.json`` (the
per-tick log) and ``episode.png`` there, once the episode has ended: all three or none
(Ctrl-C or SIGTERM stops the run in one line, exit status 130, and leaves none).
A Q-learning policy trained in another setting (map, team sizes, strategy: its
``training`` record) is used, with one warning line naming the differences.
"""

from __future__ import annotations

import json
import signal
import sys
from pathlib import Path

from pursuit_sim.atomic_file import unwritable, write_text_atomic
from pursuit_sim.ros_signals import raise_interrupt
from pursuit_sim.summary import write_summary

from .episode import HeadlessEpisode
from .options import OPTION_OF_FIELD, parse_run_args

PROG = "experiment.sh run"


def _extra_options(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--out", default=None,
                        help="folder for summary.json, episode.json, episode.png, new or "
                             "without them (default: none, the summary is printed only)")


def _progress(stream):
    if not stream.isatty():
        return None

    def show(episode: HeadlessEpisode) -> None:
        m, w = episode.metrics, episode.config.world
        if m.ticks % 25 == 0 or m.done:
            stream.write(f"\rtick {m.ticks}/{w.max_ticks} | captures "
                         f"{len(m.captures)}/{w.n_evaders}")
            stream.flush()
    return show


OUTPUTS = ("summary.json", "episode.json", "episode.png")


def _bad_out(out: str | None) -> str | None:
    """Why ``--out`` is refused, if it is: a file, or a folder holding an earlier run's
    outputs (a run never overwrites one)."""
    if not out:
        return None
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        return f"{out} exists and is not a directory"
    held = [name for name in OUTPUTS if (folder / name).exists()]
    if held:
        return f"{out} already holds {', '.join(held)} (a run never overwrites one)"
    return unwritable(folder)


def setting_warning(episode: HeadlessEpisode) -> str | None:
    """One line naming where the run's setting differs from the one its policy was
    trained in (None: no policy, or the same setting, or a file that records none)."""
    motion, config = episode.motion, episode.config
    if motion is None:
        return None
    differences = motion.policy.setting_differences(config.to_dict()["world"],
                                                    config.coordinator.strategy)
    if not differences:
        return None
    from pursuit_predator.qlearning.loader import resolve_policy

    def shown(value) -> str:
        return ",".join(str(v) for v in value) if isinstance(value, list) else str(value)

    items = "; ".join(f"{OPTION_OF_FIELD.get(key, key)} {shown(trained)}, here {shown(now)}"
                      for key, trained, now in differences)
    path = resolve_policy(config.motion, config.policy_file)
    return (f"warning: the {config.motion} policy {path} was trained in another setting "
            f"({items}); using it anyway")


def write_outputs(episode: HeadlessEpisode, summary: dict, out: Path) -> None:
    """``OUTPUTS`` into ``out``, which holds none of them (``_bad_out``): all three, or,
    on any failure or interrupt while writing, none (those written are removed)."""
    try:
        write_summary(summary, out / "summary.json")
        write_text_atomic(out / "episode.json", json.dumps(episode.log.to_dict()) + "\n")
        from .figures import plot_log

        plot_log(episode.log, out / "episode.png", summary)
    except BaseException:
        for name in OUTPUTS:
            (out / name).unlink(missing_ok=True)
        raise


class _Stage:
    """How far the run got, for the interrupt's line."""

    episode: HeadlessEpisode | None = None
    writing = False
    written: Path | None = None  # --out, once write_outputs has returned

    def where(self) -> str:
        """Where the interrupt came, and what that leaves (``write_outputs`` is all or
        nothing: its files exist only once it has returned)."""
        if self.written is not None:
            return (f"after the episode and its outputs ({', '.join(OUTPUTS)} in "
                    f"{self.written}, complete)")
        if self.episode is None:
            return "before the first tick; no summary, nothing written"
        m, w = self.episode.metrics, self.episode.config.world
        if self.writing:
            return (f"while writing the outputs (the episode had ended at tick {m.ticks}); "
                    f"no summary, nothing written")
        return f"at tick {m.ticks} of {w.max_ticks}; no summary, nothing written"


def main(argv: list[str] | None = None) -> int:
    previous = signal.signal(signal.SIGTERM, raise_interrupt)  # a kill stops as Ctrl-C does
    stage = _Stage()
    try:
        return _main(argv, stage)
    except KeyboardInterrupt:
        fresh = "\n" if sys.stderr.isatty() else ""  # ends a terminal's progress line
        print(f"{fresh}{PROG}: interrupted {stage.where()}", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)


def _main(argv: list[str] | None, stage: _Stage) -> int:
    args, config = parse_run_args(PROG, argv, _extra_options)
    refused = _bad_out(args.out)
    if refused:
        print(f"{PROG}: --out: {refused}", file=sys.stderr)
        return 2
    episode = stage.episode = HeadlessEpisode(config)
    warning = setting_warning(episode)
    if warning:
        print(f"{PROG}: {warning}", file=sys.stderr)
    summary = episode.run(_progress(sys.stderr))
    if sys.stderr.isatty():
        sys.stderr.write("\n")
    if args.out:
        stage.writing = True
        write_outputs(episode, summary, Path(args.out))
        stage.written = Path(args.out)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        written = f"; {', '.join(OUTPUTS)} in {args.out}" if args.out else ""
        print(f"{summary['ticks']} ticks, {summary['n_captures']} captures, capture_time "
              f"{summary['capture_time']}, censored {summary['censored']}, total reward "
              f"{summary['total_reward']:g}, pursuit benefit {summary['pursuit_benefit']:.4f}, "
              f"trajectory {summary['trajectory_sha256'][:16]}{written}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
