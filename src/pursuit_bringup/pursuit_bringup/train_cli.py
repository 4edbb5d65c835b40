"""``scripts/experiment.sh train``: train a Q-learning motion headless, save its policy.

    experiment.sh train --motion factored --episodes 400 --seed 0 --out policy.json.gz

Writes the policy file, and beside it ``<name>.curve.csv`` and ``<name>.curve.png`` (the
learning curve), each atomically; the three paths are checked before the first episode.
The world options are those of a run (default: the paper's setting); ``--ticks``
defaults to 500 here: a training episode that long has stopped teaching.

Ctrl-C (or SIGTERM) keeps what was learned: the policy of the episodes that finished,
and their curve, are written as at the end, the policy's ``training`` record saying
``episodes`` k of ``episodes_asked`` N, and the exit status is 130.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import time
from collections.abc import Iterator
from dataclasses import fields
from pathlib import Path

from pursuit_predator.qlearning.config import LEARNERS, Schedule
from pursuit_sim.atomic_file import replace_atomic, unwritable

from .csv_rows import write_rows_csv
from .learning_curve import plot_curve
from .options import OneLineParser, add_run_options, run_config_from_args
from .training import CURVE_COLUMNS, TrainingInterrupted, TrainingRun, train

PROG = "experiment.sh train"
TRAIN_TICKS = 500
TRAIN_EPISODES = 400


def _parser() -> OneLineParser:
    parser = OneLineParser(prog=PROG,
                           description="Train a Q-learning motion headless.")
    add_run_options(parser, motions=LEARNERS, policy_options=False)  # it learns from scratch
    parser.set_defaults(ticks=TRAIN_TICKS)
    parser.add_argument("--episodes", type=int, default=TRAIN_EPISODES, help="default %(default)s")
    parser.add_argument("--out", required=True, help="the policy file to write (.json.gz)")
    for f in fields(Schedule):
        parser.add_argument("--" + f.name.replace("_", "-"), type=float, default=f.default,
                            help="default %(default)s")
    return parser


def _schedule_option(message: str) -> str:
    """Name the option of a schedule field the message starts with (--epsilon-start)."""
    for f in fields(Schedule):
        if message.startswith(f.name + " "):
            return f"--{f.name.replace('_', '-')}: {message}"
    return message


def _stems(out: Path) -> tuple[Path, Path]:
    name = out.name.removesuffix(".gz").removesuffix(".json")
    return out.with_name(name + ".curve.csv"), out.with_name(name + ".curve.png")


def _refusals(out: Path) -> list[str]:
    """Why the three outputs could not be written, one line a path: asked before the
    training, whose result would be lost at the end."""
    refused = unwritable(out.parent)
    if refused:
        return [f"--out: {refused}"]
    csv_path, png_path = _stems(out)
    lines = [f"--out: {out} is a directory; give a file name"] if out.is_dir() else []
    lines += [f"--out: {path}, where the learning curve goes, is a directory; move it or "
              f"give another --out" for path in (csv_path, png_path) if path.is_dir()]
    return lines


class _Stop:
    """The SIGINT and SIGTERM handler of a training: while episodes run it raises
    KeyboardInterrupt (``train`` keeps the finished episodes); from the end of the last
    episode, and while outputs are written, it only notes the signal, so the policy and
    its curve are written whole and the run still ends with status 130."""

    def __init__(self) -> None:
        self.raising = True
        self.signal: str | None = None

    def __call__(self, signum, _frame) -> None:
        self.signal = self.signal or signal.Signals(signum).name
        if self.raising:
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def held(self) -> Iterator[None]:
        raising, self.raising = self.raising, False
        try:
            yield
        finally:
            self.raising = raising


_STOP = _Stop()


def _save(run: TrainingRun, out: Path, title: str) -> str:
    """The policy, its curve CSV and PNG (each atomically); the policy's SHA-256."""
    csv_path, png_path = _stems(out)
    with _STOP.held():
        digest = run.policy.save(out)
        replace_atomic(csv_path, lambda path: write_rows_csv(run.curve, path, CURVE_COLUMNS))
        replace_atomic(png_path, lambda path: plot_curve(run.curve, path, title))
    return digest


def _after_ctrl_c() -> str:
    return "\n" if sys.stderr.isatty() else ""


def main(argv: list[str] | None = None) -> int:
    _STOP.raising, _STOP.signal = True, None
    # a kill stops as Ctrl-C does
    previous = {s: signal.signal(s, _STOP) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        return _main(argv)
    except KeyboardInterrupt:  # before the first episode: nothing to keep
        # "\n" after a terminal's "^C"; the bar, if any, has ended its own line
        print(f"{_after_ctrl_c()}{PROG}: interrupted before the first episode; nothing "
              "written", file=sys.stderr)
        return 130
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def _main(argv: list[str] | None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    prog = parser.prog
    if args.episodes < 1:
        print(f"{prog}: --episodes: must be an integer >= 1, got {args.episodes}",
              file=sys.stderr)
        return 2
    out = Path(args.out)
    refused = _refusals(out)
    if refused:
        print("\n".join(f"{prog}: {line}" for line in refused), file=sys.stderr)
        return 2
    learner = args.motion
    args.motion = "greedy"  # the base run config; train() sets the learner
    try:
        base = run_config_from_args(args)
        schedule = Schedule(**{f.name: getattr(args, f.name) for f in fields(Schedule)})
        schedule.validate()
    except ValueError as error:
        print(f"{prog}: {_schedule_option(str(error))}", file=sys.stderr)
        return 2
    from tqdm import tqdm

    started = time.perf_counter()
    # On a terminal the bar redraws in place; into a log file, a line every 30 s (the
    # postfix must not redraw it: update() does, at most once a mininterval).
    with tqdm(total=args.episodes, desc=f"train {learner}", unit="ep", file=sys.stderr,
              mininterval=0.1 if sys.stderr.isatty() else 30) as bar:
        def progress(row):
            if row["episode"] == args.episodes - 1:
                _STOP.raising = False  # the training is whole: a signal now is only noted
            bar.set_postfix(ticks=row["ticks"], reward=row["total_reward"],
                            table=row["table_size"], refresh=False)
            bar.update(1)
        try:
            run = train(base, learner, args.episodes, args.seed, schedule,
                        progress=progress)
        except TrainingInterrupted as stop:
            interrupted = stop
        else:
            interrupted = None
    if interrupted is not None:
        return _keep(interrupted, out, learner, args.seed)
    seconds = time.perf_counter() - started
    csv_path, png_path = _stems(out)
    digest = _save(run, out, f"{learner} Q-learning, {args.episodes} episodes, "
                   f"seed {args.seed}")
    size = out.stat().st_size
    print(f"{out}: {learner} policy, {run.policy.table.size()} learned values, {size} bytes, "
          f"sha256 {digest[:16]}; {args.episodes} episodes in {seconds:.0f} s; curve "
          f"{csv_path}, {png_path}")
    if _STOP.signal:
        print(f"{PROG}: interrupted ({_STOP.signal}) after the last episode; the policy "
              "and its curve are written whole", file=sys.stderr)
        return 130
    return 0


def _keep(stop: TrainingInterrupted, out: Path, learner: str, seed: int) -> int:
    """Write what the finished episodes learned; one line; exit status 130."""
    k, asked = stop.done, stop.asked
    if k == 0:
        print(f"{PROG}: interrupted in the first episode; nothing written",
              file=sys.stderr)
        return 130
    csv_path, png_path = _stems(out)
    digest = _save(stop.run, out, f"{learner} Q-learning, {k} of {asked} episodes "
                   f"(interrupted), seed {seed}")
    print(f"{PROG}: interrupted after {k} of {asked} episodes; {out} holds the policy of "
          f"those {k} (training record: episodes {k}, episodes_asked {asked}; sha256 "
          f"{digest[:16]}), its curve {csv_path}, {png_path}", file=sys.stderr)
    return 130


if __name__ == "__main__":
    sys.exit(main())
