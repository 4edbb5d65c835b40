"""Validation of every incoming message, ROS-free: a bad message is a reason, never a crash.

Every node checks each message it receives against what it knows of the run (robot and
evader counts, the grid) before any of it reaches a core. A check returns ``None`` for
a good message or a one-line reason; the node drops the message and counts the reason
(``DropLog``), so a buggy peer, a replayed bag or a fuzzer can cost a message but never
a node. The checks only read attributes, so they work on pursuit_msgs objects and on
any stand-in with the same fields (the unit tests use SimpleNamespace).

What is checked: ids in range and unique where the protocol says so, cells inside the
grid, floats finite and in their documented range, sequences no longer than the run
can produce, strings of bounded length, and grid sizes against their data computed in
Python integers with an upper bound (``MAX_CELLS``), so no product can overflow or ask
for an absurd allocation. Whether the tick is current, next, stale or future is the
inboxes' business (``protocol.TickInbox``), except for world states (``state_tick``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

MAX_CELLS = 1 << 22  # 4 M cells (2048 x 2048): far above any pursuit map, far below harm
MAX_AGENTS = 1 << 12  # robots or evaders in one run
MAX_TEXT = 256  # characters of a strategy or rule string
EVADER_TYPES = (1, 2, 3, 4)
ACTIONS = (0, 1, 2, 3, 4)
UNREACHABLE = (1 << 31) - 1  # grid.UNREACHABLE: the path length of an unreachable cell


@dataclass(frozen=True)
class Limits:
    """What a node knows of the run; 0 evaders means "not known yet" (any id passes)."""

    n_predators: int
    n_evaders: int
    width: int
    height: int

    def predator(self, pid: int) -> bool:
        return 0 <= pid < self.n_predators

    def evader(self, eid: int) -> bool:
        return 0 <= eid < (self.n_evaders or MAX_AGENTS)

    @property
    def max_evaders(self) -> int:
        return self.n_evaders or MAX_AGENTS


def finite(*values: float) -> bool:
    return all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)


def in_grid(cell, limits: Limits) -> bool:
    return 0 <= cell.x < limits.width and 0 <= cell.y < limits.height


def unique(values: Iterable[int]) -> bool:
    values = list(values)
    return len(set(values)) == len(values)


# -- grids --------------------------------------------------------------------------------
def check_grid_size(width: int, height: int, n_data: int) -> str | None:
    """width x height against the data length, bounded (Python ints: no overflow)."""
    if width < 1 or height < 1:
        return f"grid size {width} x {height} is empty"
    if width > MAX_CELLS or height > MAX_CELLS or width * height > MAX_CELLS:
        return f"grid size {width} x {height} exceeds {MAX_CELLS} cells"
    if n_data != width * height:
        return f"grid data has {n_data} cells, not width x height = {width} x {height}"
    return None


def check_occupancy(message) -> str | None:
    """A nav_msgs/OccupancyGrid the robots can build a grid from."""
    info = message.info
    reason = check_grid_size(int(info.width), int(info.height), len(message.data))
    if reason:
        return reason
    if not finite(info.resolution) or info.resolution <= 0:
        return f"map resolution {info.resolution} is not a positive number"
    data = message.data
    low, high = (min(data), max(data)) if len(data) else (0, 0)
    if low < -1 or high > 100:
        return f"map values outside -1..100 ({low}..{high})"
    return None


# -- the world's inputs -------------------------------------------------------------------
def check_action(message, topic_id: int, limits: Limits) -> str | None:
    """A PredatorAction on ``predator_<topic_id>/action``."""
    if message.predator_id != topic_id:
        return f"action on predator {topic_id}'s topic names predator {message.predator_id}"
    if message.action not in ACTIONS:
        return f"action {message.action} of predator {topic_id} is not 0..4"
    if message.has_target and not in_grid(message.target, limits):
        return f"action target ({message.target.x}, {message.target.y}) outside the grid"
    if message.team_evader_id != -1 and not limits.evader(message.team_evader_id):
        return f"action names team evader {message.team_evader_id}"
    return None


def check_team(team, limits: Limits, tick: int) -> str | None:
    members = list(team.members)
    if not limits.evader(team.evader_id) or team.evader_type not in EVADER_TYPES:
        return f"team for evader {team.evader_id} of type {team.evader_type}"
    if len(members) > limits.n_predators or not unique(members) or not all(
            limits.predator(m) for m in members):
        return f"team for evader {team.evader_id} with members {members[:16]}"
    if len(team.strategy) > MAX_TEXT or len(team.rule) > MAX_TEXT:
        return f"team for evader {team.evader_id}: strategy or rule longer than {MAX_TEXT}"
    if not (finite(team.support, team.confidence) and 0 <= team.support <= 1
            and 0 <= team.confidence <= 1):
        return f"team for evader {team.evader_id}: support {team.support}, " \
               f"confidence {team.confidence}"
    if team.formed_tick > tick:
        return f"team for evader {team.evader_id} formed at {team.formed_tick} > tick {tick}"
    return None


def check_teams(message, limits: Limits) -> str | None:
    """A TeamAssignmentArray's teams, and a bound on its relayed sightings (each relayed
    SightingArray is checked by its reader on its own, like a direct one)."""
    teams = message.teams
    if len(teams) > limits.max_evaders or not unique(t.evader_id for t in teams):
        return f"teams for tick {message.tick}: {len(teams)} teams or an evader twice"
    for team in teams:
        reason = check_team(team, limits, message.tick)
        if reason:
            return reason
    taken = [m for team in teams for m in team.members]
    if not unique(taken):
        return f"teams for tick {message.tick}: a robot in two teams"
    if len(message.sightings) > MAX_AGENTS:
        return f"teams for tick {message.tick} relay {len(message.sightings)} sightings"
    missing = list(message.missing_inputs)
    if len(missing) > limits.n_predators or not all(limits.predator(m) for m in missing):
        return f"teams for tick {message.tick} list missing inputs {missing[:16]}"
    return None


# -- broadcasts ---------------------------------------------------------------------------
def check_sightings(message, limits: Limits) -> str | None:
    """A SightingArray: what one robot saw this tick (its sender id and tick are the
    inbox's to judge: unknown_sender, stale, future)."""
    seen = message.sightings
    if len(seen) > limits.max_evaders or not unique(s.evader_id for s in seen):
        return f"sightings from {message.predator_id}: {len(seen)} or an evader twice"
    for s in seen:
        if (not limits.evader(s.evader_id) or s.evader_type not in EVADER_TYPES
                or not in_grid(s.cell, limits) or s.tick != message.tick):
            return f"sighting of evader {s.evader_id} (type {s.evader_type}, cell " \
                   f"({s.cell.x}, {s.cell.y}), tick {s.tick}) from {message.predator_id}"
    return None


def check_attributes(message, limits: Limits) -> str | None:
    """An AttributeArray: one robot's attributes per remembered evader (sender and
    tick: the inbox's)."""
    rows = message.attributes
    if len(rows) > limits.max_evaders or not unique(a.evader_id for a in rows):
        return f"attributes from {message.predator_id}: {len(rows)} or an evader twice"
    cells = limits.width * limits.height
    for a in rows:
        if (not limits.evader(a.evader_id) or a.evader_type not in EVADER_TYPES
                or not finite(a.force, a.cab, a.eligibility, a.cost)
                or not 0 <= a.cab <= 1 or not 0 <= a.eligibility <= 1 or a.cost < 0
                or (a.path_length > cells and a.path_length != UNREACHABLE)):
            return f"attributes for evader {a.evader_id} from {message.predator_id}"
    return None


# -- the world's outputs, as robots and the coordinator read them -------------------------
def check_world_state(message, limits: Limits, topology: str | None = None) -> str | None:
    """A WorldState against the run: grid, ids in order, cells inside, counts bounded."""
    if (message.width, message.height) != (limits.width, limits.height):
        return f"world state size {message.width} x {message.height} differs from the map"
    if topology is not None and message.topology != topology:
        return f"world state topology {message.topology[:32]!r} is not {topology!r}"
    predators, evaders = message.predators, message.evaders
    if [p.id for p in predators] != list(range(limits.n_predators)):
        return f"world state lists {len(predators)} predators, not ids 0..{limits.n_predators - 1}"
    if len(evaders) > limits.max_evaders or (limits.n_evaders and len(evaders) != limits.n_evaders):
        return f"world state lists {len(evaders)} evaders"
    if [e.id for e in evaders] != list(range(len(evaders))):
        return "world state evader ids are not 0..m-1 in order"
    if any(e.type not in EVADER_TYPES for e in evaders):
        return "world state names an evader type outside 1..4"
    if not all(in_grid(a.cell, limits) for a in (*predators, *evaders)):
        return "world state has a cell outside the grid"
    captured = message.captured_evaders
    if len(captured) > len(evaders) or any(c >= len(evaders) for c in captured):
        return f"world state lists captured evaders {list(captured)[:8]}"
    return None


def state_tick(tick: int, last: int | None) -> str | None:
    """World states come one tick at a time: the first one sets the clock, then each
    next one must be exactly ``last + 1`` (a repeat is a duplicate, older is stale, a
    jump ahead is from the future: a node never skips a tick)."""
    if last is None or tick == last + 1:
        return None
    if tick == last:
        return "duplicate"
    return "stale" if tick < last else "future"


def check_observation(message, predator_id: int, limits: Limits) -> str | None:
    """An Observation on this robot's own topic."""
    if message.predator_id != predator_id:
        return f"observation for predator {message.predator_id} on {predator_id}'s topic"
    seen = message.evaders
    if len(seen) > limits.max_evaders or not unique(e.id for e in seen):
        return f"observation lists {len(seen)} evaders or one twice"
    for e in seen:
        if not limits.evader(e.id) or e.type not in EVADER_TYPES or not in_grid(e.cell, limits):
            return f"observation of evader {e.id} (type {e.type}, cell ({e.cell.x}, {e.cell.y}))"
    return None


def observation_tick(tick: int, last_state: int | None, held: Iterable[int]) -> str | None:
    """An observation answers the current world state or the next one (it may beat the
    state over the wire); anything else would only crowd out the real ones."""
    if tick in set(held):
        return "duplicate"
    if last_state is None or last_state <= tick <= last_state + 1:
        return None
    return "stale" if tick < last_state else "future"
