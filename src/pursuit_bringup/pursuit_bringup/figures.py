"""The figure of one episode, for either runner: from the headless log or from a bag."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .episode import EpisodeLog


def title_of(summary: dict[str, Any]) -> str:
    world = summary.get("config", {}).get("world", {})
    end = (f"capture time {summary['capture_time']}" if not summary.get("censored")
           else f"censored at {summary['ticks']}")
    return (f"seed {summary.get('seed')}, {world.get('n_predators')} predators, "
            f"{summary['n_captures']} captures, {end}, reward {summary['total_reward']:g}")


def plot_log(log: EpisodeLog, path: Path, summary: dict[str, Any]) -> Path:
    from .episode_plot import plot_episode

    plot_episode(log, path, title=title_of(summary))
    return path


def episode_figure_from_run(folder: Path, recorded: bool) -> str | None:
    """Write ``episode.png`` of a ROS run from its bag; the problem in one line, or None."""
    import json

    from .bag_episode import episode_log_from_bag
    from .bag_io import BagError

    if not recorded:
        return "no bag recorded (--no-record): no episode.png"
    try:
        log = episode_log_from_bag(folder / "bag")
    except BagError as error:
        return f"episode.png not drawn: {error}"
    summary = json.loads((folder / "summary.json").read_text())
    plot_log(log, folder / "episode.png", summary)
    return None
