"""``scripts/experiment.sh train``: train a Q-learning motion headless, save its policy.

    experiment.sh train --motion factored --episodes 400 --seed 0 --out policy.json.gz

Writes the policy file, and beside it ``<name>.curve.csv`` and ``<name>.curve.png`` (the
learning curve). The world options are those of a run (default: the paper's setting);
``--ticks`` defaults to 500 here: a training episode that long has stopped teaching.
"""

from __future__ import annotations

import sys
import time
from dataclasses import fields
from pathlib import Path

from pursuit_predator.qlearning.config import LEARNERS, Schedule
from pursuit_sim.atomic_file import unwritable

from .csv_rows import write_rows_csv
from .learning_curve import plot_curve
from .options import OneLineParser, add_run_options, run_config_from_args
from .training import CURVE_COLUMNS, train

TRAIN_TICKS = 500
TRAIN_EPISODES = 400


def _parser() -> OneLineParser:
    parser = OneLineParser(prog="experiment.sh train",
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


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    prog = parser.prog
    if args.episodes < 1:
        print(f"{prog}: --episodes: must be an integer >= 1, got {args.episodes}",
              file=sys.stderr)
        return 2
    out = Path(args.out)
    if out.is_dir():
        print(f"{prog}: --out: {out} is a directory; give a file name", file=sys.stderr)
        return 2
    refused = unwritable(out.parent)  # before the training, whose result would be lost
    if refused:
        print(f"{prog}: --out: {refused}", file=sys.stderr)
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
    # On a terminal the bar redraws in place; into a log file, a line every 30 s.
    with tqdm(total=args.episodes, desc=f"train {learner}", unit="ep", file=sys.stderr,
              mininterval=0.1 if sys.stderr.isatty() else 30) as bar:
        def progress(row):
            bar.update(1)
            bar.set_postfix(ticks=row["ticks"], reward=row["total_reward"],
                            table=row["table_size"])
        run = train(base, learner, args.episodes, args.seed, schedule, progress=progress)
    seconds = time.perf_counter() - started
    digest = run.policy.save(out)
    csv_path, png_path = _stems(out)
    write_rows_csv(run.curve, csv_path, CURVE_COLUMNS)
    plot_curve(run.curve, png_path, f"{learner} Q-learning, {args.episodes} episodes, "
               f"seed {args.seed}")
    size = out.stat().st_size
    print(f"{out}: {learner} policy, {run.policy.table.size()} learned values, {size} bytes, "
          f"sha256 {digest[:16]}; {args.episodes} episodes in {seconds:.0f} s; curve "
          f"{csv_path}, {png_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
