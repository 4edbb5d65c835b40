"""``scripts/experiment.sh run``: one episode headless, its summary printed or saved.

The same options as ``run_pursuit.sh``; ``--json`` prints the summary (the schema of
``summary.json``), ``--out DIR`` also writes ``summary.json``, ``episode.json`` (the
per-tick log) and ``episode.png`` there.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from pursuit_sim.atomic_file import unwritable
from pursuit_sim.summary import write_summary

from .episode import HeadlessEpisode
from .options import parse_run_args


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


def main(argv: list[str] | None = None) -> int:
    args, config = parse_run_args("experiment.sh run", argv, _extra_options)
    refused = _bad_out(args.out)
    if refused:
        print(f"experiment.sh run: --out: {refused}", file=sys.stderr)
        return 2
    episode = HeadlessEpisode(config)
    summary = episode.run(_progress(sys.stderr))
    if sys.stderr.isatty():
        sys.stderr.write("\n")
    if args.out:
        out = Path(args.out)
        write_summary(summary, out / "summary.json")
        (out / "episode.json").write_text(json.dumps(episode.log.to_dict()) + "\n")
        from .figures import plot_log

        plot_log(episode.log, out / "episode.png", summary)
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
