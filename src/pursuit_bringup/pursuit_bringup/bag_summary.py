"""The summary of a recorded run, recomputed from its bag (``replay.sh --summary``).

Nothing is copied from the run's summary.json: the world's record is rebuilt from what
the graph published, tick by tick, and fed to the same ``EpisodeMetrics`` and
``episode_summary`` the world node uses, so an equal result checks the recording.

- the configuration: the world's latched ``run_config`` (JSON of the run's RunConfig);
- per tick t: cells before and after (``world_state`` t and t+1), the moves (cells that
  changed), the captures (``captures`` events, the reward split equally among
  ``rewarded`` as the world splits it) and the invalid actions (a recorded non-stay
  action of a robot online after the tick that leads into an obstacle or off a bounded
  grid, judged with the world's own ``Grid``);
- a capture's first sighting: the first tick since the evader was (re)placed at which
  it was in some robot's ``observation`` (the world counts a sighting when it hands
  out an observation, so this is its own definition).

Transport fields: ``missed_actions`` counts the online robots without a recorded action
for a tick, ``offline_predators`` comes from the final state and ``wall_seconds`` from
the stamps of the first and final states, ``dropped_by_nodes`` from the counts that
every recorded action and teams message carries (those the world's checks accept,
tallied as the world tallies them, ``summary.DropTally``; null for a bag recorded
before the messages had them);
``dropped_messages``, ``faults`` and ``fault_events`` are the world's own counters, not
in a bag (null: unknown, not none).

A final state before the episode's end (neither the m-th capture nor the tick limit) is
the world's answer to Ctrl-C or SIGTERM: the summary is then marked ``"interrupted":
true``, as the world marks its own.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from pursuit_sim.events import CaptureEvent, TickResult
from pursuit_sim.grid import ACTIONS, STAY, Grid
from pursuit_sim.metrics import EpisodeMetrics
from pursuit_sim.summary import DropTally, episode_summary
from pursuit_sim.validation import Limits, check_action, check_teams

from .bag_episode import _blocked, _index, _only_map, _states_by_tick
from .bag_io import DEFAULT_PREFIX, BagError, bag_topics, normalise_prefix, read_bag

ROBOT_TOPIC = re.compile(r"/predator_(\d+)/(action|observation)")


def summary_from_bag(path: str | os.PathLike, prefix: str = DEFAULT_PREFIX) -> dict[str, Any]:
    """The run's summary as the world wrote it (equal under ``summary.comparable``)."""
    prefix = normalise_prefix(prefix)
    names = {k: f"{prefix}/{k}" for k in ("map", "world_state", "captures", "run_config",
                                          "teams")}
    robot_topics = [t for t in bag_topics(path)
                    if t.startswith(prefix + "/") and ROBOT_TOPIC.fullmatch(t[len(prefix):])]
    bag = read_bag(path, [*names.values(), *robot_topics])
    states = _states_by_tick(path, bag.get(names["world_state"], []))
    if not states[-1].finished:
        raise BagError(f"{path}: the episode did not finish (no final world state after "
                       f"tick {states[-1].tick}): no summary")
    config = _run_config(path, bag.get(names["run_config"], []))
    width, _, blocked = _blocked(_only_map(path, bag.get(names["map"], [])))
    grid = Grid(np.asarray(blocked, dtype=bool), str(states[0].topology))
    actions, seen = _robot_messages(bag, prefix, robot_topics, width)
    captures = [m for _, m in bag.get(names["captures"], [])]
    metrics = _replay_metrics(config, states, grid, actions, seen, captures)
    if metrics.ticks != len(states) - 1 or len(metrics.captures) != states[-1].captures:
        raise BagError(f"{path}: the recording is inconsistent ({len(metrics.captures)} "
                       f"capture events, the final state counts {states[-1].captures})")
    summary = episode_summary(
        metrics, config, runner="ros", width=width,
        missed_actions=_missed(states, actions),
        offline_predators=[p.id for p in states[-1].predators if not p.online],
        wall_seconds=_seconds(states[-1]) - _seconds(states[0]))
    limits = Limits(int(config["world"]["n_predators"]), int(config["world"]["n_evaders"]),
                    grid.width, grid.height)
    summary["dropped_by_nodes"] = _node_drops(bag, prefix, robot_topics, names["teams"],
                                              limits, states)
    if not metrics.done:  # the world ended the episode early (SIGINT, SIGTERM)
        summary["interrupted"] = True
    # The world's counters are not recorded: unknown here, which {} or [] would deny.
    summary["dropped_messages"] = summary["faults"] = summary["fault_events"] = None
    return summary


def _run_config(path: Any, messages: Sequence[tuple[int, Any]]) -> dict[str, Any]:
    if not messages:
        raise BagError(f"{path}: no run_config in the bag (recorded before the world "
                       f"published it?): no summary")
    try:
        config = json.loads(messages[-1][1].data)
    except json.JSONDecodeError as error:
        raise BagError(f"{path}: run_config is not JSON ({error})") from None
    if not isinstance(config, dict) or not isinstance(config.get("world"), dict):
        raise BagError(f"{path}: run_config has no world section")
    return config


def _robot_messages(bag: Mapping[str, list], prefix: str, topics: Sequence[str], width: int):
    """({(tick, robot): action} first per pair, {tick: evaders seen by any robot})."""
    actions: dict[tuple[int, int], int] = {}
    seen: dict[int, set[int]] = {}
    for topic in topics:
        robot, kind = ROBOT_TOPIC.fullmatch(topic[len(prefix):]).groups()
        for _, message in bag[topic]:
            tick = int(message.tick)
            if kind == "action":
                actions.setdefault((tick, int(robot)), int(message.action))
            else:
                seen.setdefault(tick, set()).update(int(e.id) for e in message.evaders)
    return actions, seen


def _node_drops(bag: Mapping[str, list], prefix: str, robot_topics: Sequence[str],
                teams_topic: str, limits: Limits, states: Sequence[Any]
                ) -> dict[str, int] | None:
    """Each node's own count of dropped messages from its recorded actions (a robot) or
    teams (the coordinator), of the messages the world's checks accept, tallied as the
    world tallies them (a robot rejoins at the first state that shows it online again);
    None when a message has no such field (a bag recorded before it existed)."""
    sources = [("coordinator", None, bag.get(teams_topic, []))] + [
        (f"predator_{robot}", int(robot), bag[t]) for t in robot_topics
        if t.endswith("/action") for robot in [ROBOT_TOPIC.fullmatch(t[len(prefix):])[1]]]
    tally, rejoined = DropTally(), _rejoin_ticks(states)
    for name, robot, messages in sources:
        rejoins = list(rejoined.get(robot, ()))
        for _, message in messages:
            count = getattr(message, "dropped_messages", None)
            if count is None:
                return None
            while rejoins and int(message.tick) >= rejoins[0]:
                tally.renewed(name)
                rejoins.pop(0)
            invalid = (check_teams(message, limits) if robot is None
                       else check_action(message, robot, limits))
            if not invalid:
                tally.note(name, int(count))
    return tally.counts


def _rejoin_ticks(states: Sequence[Any]) -> dict[int, list[int]]:
    """Robot id -> the ticks whose state shows it online after one that showed it
    offline (one pass over the states, not one per robot)."""
    out: dict[int, list[int]] = {}
    before: dict[int, bool] = {}
    for t, state in enumerate(states):
        for p in state.predators:
            robot, up = int(p.id), bool(p.online)
            if up and before.get(robot) is False:
                out.setdefault(robot, []).append(t)
            before[robot] = up
    return out


def _replay_metrics(config: Mapping[str, Any], states: Sequence[Any], grid: Grid,
                    actions: Mapping[tuple[int, int], int], seen: Mapping[int, set[int]],
                    captures: Sequence[Any]) -> EpisodeMetrics:
    world = config["world"]
    metrics = EpisodeMetrics(int(world["n_evaders"]), int(world["max_ticks"]))
    placed = {e.id: 0 for e in states[0].evaders}  # tick each evader was (re)placed
    by_tick: dict[int, list[Any]] = {}
    for event in captures:
        by_tick.setdefault(int(event.tick), []).append(event)
    for t in range(len(states) - 1):
        before, after = states[t], states[t + 1]
        cells = [_index(p.cell, grid.width) for p in before.predators]
        then = [_index(p.cell, grid.width) for p in after.predators]
        events = []
        for event in sorted(by_tick.get(t + 1, []), key=lambda e: e.evader_id):
            j = int(event.evader_id)
            first = next((k for k in range(placed[j], t + 1) if j in seen.get(k, ())), None)
            events.append(_capture(event, grid.width, first))
            placed[j] = t + 1
        invalid = tuple(i for i, p in enumerate(after.predators)
                        if p.online and _invalid(grid, cells[i], actions.get((t, i), STAY)))
        metrics.record(TickResult(
            t + 1, tuple(then), tuple(_index(e.cell, grid.width) for e in after.evaders),
            tuple(events), invalid, (), sum(a != b for a, b in zip(cells, then, strict=True)),
            ()))
    return metrics


def _invalid(grid: Grid, cell: int, action: int) -> bool:
    """The world's rule: a move into an obstacle or off a bounded grid (the robot stays)."""
    return action != STAY and action in ACTIONS and grid.target(cell, action) < 0


def _capture(event: Any, width: int, first_seen: int | None) -> CaptureEvent:
    rewarded = tuple(int(p) for p in event.rewarded)
    reward = float(event.reward)
    return CaptureEvent(
        tick=int(event.tick), evader_id=int(event.evader_id),
        evader_type=int(event.evader_type), cell=_index(event.cell, width),
        rule=int(event.rule), adjacent=(), team=rewarded, assigned=len(event.team) > 0,
        reward=reward, share=reward / max(len(rewarded), 1), first_seen=first_seen,
        relocated_to=_index(event.relocated_to, width))


def _missed(states: Sequence[Any], actions: Mapping[tuple[int, int], int]) -> int:
    """Actions the world waited for in vain: online robots at tick t without one."""
    return sum(1 for t, state in enumerate(states[:-1]) for p in state.predators
               if p.online and (t, int(p.id)) not in actions)


def _seconds(state: Any) -> float:
    return int(state.header.stamp.sec) + int(state.header.stamp.nanosec) * 1e-9
