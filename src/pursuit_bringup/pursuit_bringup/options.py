"""The command-line options shared by ``run_pursuit.sh`` and the headless runner.

Defaults are the paper's setting (36 x 25 torus, 10 predators, 4 evaders of types
I..IV, association-rule teams). A bad value stops the program with one line that names
the option and what it allows, never a usage dump or a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from pursuit_coordinator.params import STRATEGIES
from pursuit_predator.qlearning.loader import load_motion_policy
from pursuit_predator.qlearning.policy import PolicyError
from pursuit_sim.cli import OneLineParser  # noqa: F401  (the runners' parsers import it here)
from pursuit_sim.config import EVADER_POLICIES, MAX_OBSTACLE_RATIO, WorldConfig
from pursuit_sim.grid import TOPOLOGIES

from .cli_types import int_at_least, positive_number
from .run_config import MOTIONS, RUN_DEFAULT_MOTION, RunConfig

# World/run field -> the option that sets it, so a validation error names the option.
OPTION_OF_FIELD = {
    "n_predators + n_evaders": "--predators + --evaders", "width x height": "--width x --height",
    "width": "--width", "height": "--height", "topology": "--topology",
    "obstacle_ratio": "--obstacle-ratio", "n_predators": "--predators",
    "n_evaders": "--evaders", "evader_types": "--evader-types",
    "evader_policy": "--evader-policy", "radius": "--radius", "strategy": "--strategy",
    "motion": "--motion", "max_ticks": "--ticks", "seed": "--seed",
    "policy_file": "--policy", "learn_online": "--learn-online",
}


def _ratio(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0.0 <= value <= MAX_OBSTACLE_RATIO:
        raise argparse.ArgumentTypeError(
            f"must be a number in [0, {MAX_OBSTACLE_RATIO}], got {text!r}")
    return value


def _types(text: str) -> tuple[int, ...]:
    try:
        values = tuple(int(t) for t in text.split(",") if t.strip())
    except ValueError:
        values = ()
    if not values or any(v not in (1, 2, 3, 4) for v in values):
        raise argparse.ArgumentTypeError(
            f"must be a comma list of evader types from 1,2,3,4, got {text!r}")
    return values


def add_run_options(parser: argparse.ArgumentParser, motions: Sequence[str] = MOTIONS,
                    policy_options: bool = True) -> None:
    """The options of a pursuit run; defaults from the cores' own defaults. ``motions``
    and ``policy_options`` narrow them for a command that runs only some (training)."""
    w = WorldConfig()
    add = parser.add_argument
    add("--width", type=int_at_least(3), default=w.width,
        help="grid columns (default %(default)s)")
    add("--height", type=int_at_least(3), default=w.height,
        help="grid rows (default %(default)s)")
    add("--topology", choices=TOPOLOGIES, default=w.topology, help="default %(default)s")
    add("--obstacle-ratio", type=_ratio, default=w.obstacle_ratio,
        help="share of cells that are obstacles, 0..0.6 (default %(default)s)")
    add("--predators", type=int_at_least(1), default=w.n_predators, help="default %(default)s")
    add("--evaders", type=int_at_least(1), default=w.n_evaders, help="default %(default)s")
    add("--evader-types", type=_types, default=None,
        help="comma list of types 1..4, one per evader (default 1,2,3,4 repeated)")
    add("--evader-policy", choices=EVADER_POLICIES, default=w.evader_policy,
        help="default %(default)s")
    add("--radius", type=positive_number, default=w.radius,
        help="alert radius in cells (default %(default)s)")
    add("--strategy", choices=STRATEGIES, default="association",
        help="team formation (default %(default)s)")
    add("--motion", choices=motions, default=RUN_DEFAULT_MOTION,
        help=("greedy, or Q-learning: " if "greedy" in motions else "Q-learning: ")
        + "joint (the paper's) or factored (default %(default)s)")
    if policy_options:
        add("--policy", default="", metavar="FILE",
            help="policy file of a Q-learning motion (default: the committed one)")
        add("--learn-online", action="store_true",
            help="Q-learning motions go on learning during the run")
    add("--ticks", type=int_at_least(1), default=w.max_ticks,
        help="tick limit; an episode that reaches it is censored (default %(default)s)")
    add("--seed", type=int_at_least(0), default=w.seed, help="default %(default)s")


def run_config_from_args(args: argparse.Namespace) -> RunConfig:
    """Build and validate the RunConfig; ValueError names the offending option."""
    base = RunConfig()
    n_evaders = args.evaders
    types = args.evader_types or ()
    if types and len(types) != n_evaders:
        raise ValueError(f"--evader-types: needs one type per evader ({n_evaders}), "
                         f"got {len(types)}")
    config = base.with_world(
        width=args.width, height=args.height, topology=args.topology,
        obstacle_ratio=args.obstacle_ratio, n_predators=args.predators, n_evaders=n_evaders,
        evader_types=types, evader_policy=args.evader_policy, radius=args.radius,
        max_ticks=args.ticks, seed=args.seed)
    policy = getattr(args, "policy", "")
    # Absolute, once: the run's record and every robot then name one file, from any
    # working directory (a robot started by hand takes the run's path).
    config = replace(config, motion=args.motion,
                     policy_file=str(Path(policy).resolve()) if policy else "",
                     learn_online=getattr(args, "learn_online", False),
                     coordinator=replace(base.coordinator, strategy=args.strategy))
    try:
        config.validate()
    except ValueError as error:
        raise ValueError(_name_option(str(error))) from None
    if policy and config.motion == "greedy":
        raise ValueError("--policy: only a Q-learning motion (joint, factored) uses a policy")
    try:
        load_motion_policy(config.motion, config.policy_file)
    except PolicyError as error:
        raise ValueError(f"--policy: {error}") from None
    return config


def _name_option(message: str) -> str:
    """Prefix a core's validation message with the option that sets the field."""
    for field_name, option in OPTION_OF_FIELD.items():
        if message.startswith(field_name + " ") or message.startswith(field_name + ":"):
            return f"{option}: {message}"
    return message


def parse_run_args(prog: str, argv: list[str] | None = None,
                   extra: callable = None) -> tuple[argparse.Namespace, RunConfig]:
    """Parse argv into (namespace, RunConfig), exiting with one line on a bad value."""
    parser = OneLineParser(prog=prog, description="Run one pursuit episode.")
    add_run_options(parser)
    if extra is not None:
        extra(parser)
    args = parser.parse_args(argv)
    try:
        return args, run_config_from_args(args)
    except ValueError as error:
        print(f"{prog}: {error}", file=sys.stderr)
        raise SystemExit(2) from None
