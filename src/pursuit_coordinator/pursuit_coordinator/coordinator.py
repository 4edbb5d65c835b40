"""The facade a ROS node and a headless runner both drive, one call per tick.

Typical use:

    result = History.load(path, params)          # log result.warning if not None
    coord = Coordinator(params, np.random.default_rng(seed), result.history)
    teams = coord.step(tick, evaders, attributes, online)
    coord.on_capture(tick, evader_id); coord.on_offline(predator_id)
    coord.history.save(path)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from .attributes import EvaderInfo, PredatorAttributes, Team
from .formation import TeamBook, TeamEvent, make_team_former
from .history import History
from .params import CoordinatorParams


class Coordinator:
    """Keeps the teams, forms new ones each step, routes events to the history.

    `online_predators` passed to `step` is the truth about who is alive; a member
    missing from it is treated as gone offline. `on_offline` lets a caller report a
    loss between steps.
    """

    def __init__(
        self,
        params: CoordinatorParams,
        rng: np.random.Generator,
        history: History | None = None,
    ) -> None:
        self.params = params.validate()
        self.history = history if history is not None else History(params)
        self.former = make_team_former(params.strategy, params, rng)
        self.book = TeamBook(self.former, self.history, params)
        self._tick = 0

    @property
    def teams(self) -> list[Team]:
        """Current teams, sorted by evader id."""
        return [self.book.teams[e] for e in sorted(self.book.teams)]

    def step(
        self,
        tick: int,
        evaders: Sequence[EvaderInfo],
        attributes: Mapping[tuple[int, int], PredatorAttributes],
        online_predators: Iterable[int],
    ) -> list[Team]:
        """Dismiss what must end, form teams for waiting evaders; all current teams."""
        self._tick = tick
        online = set(online_predators)
        reported = _check_evaders(evaders)
        for pid in sorted(self.book.members() - online):
            self.book.member_offline(pid, tick)
        for evader_id in sorted(set(self.book.teams) - set(reported)):
            self.book.withdraw(evader_id, tick)
        self.book.expire(tick)
        waiting = [reported[e] for e in sorted(reported) if e not in self.book.teams]
        available = online - self.book.members()
        if waiting and available:
            for team in self.former.form(tick, waiting, attributes, set(available), self.history):
                self.book.add(team, available)
        return self.teams

    def on_capture(self, tick: int, evader_id: int) -> Team | None:
        """The evader was captured: its team (if any) is rewarded and dismissed."""
        self._tick = tick
        return self.book.capture(evader_id, tick)

    def on_offline(self, predator_id: int, tick: int | None = None) -> Team | None:
        """A predator went offline: its team is dismissed and its evader waits."""
        return self.book.member_offline(predator_id, self._tick if tick is None else tick)

    def end_episode(self, tick: int) -> list[Team]:
        """Withdraw every team (censored, no history update) and advance the clock."""
        closed = [self.book.withdraw(e, tick) for e in sorted(self.book.teams)]
        self.history.end_episode(tick)
        self._tick = 0
        return [t for t in closed if t is not None]

    def drain_events(self) -> list[TeamEvent]:
        """Teams closed since the last call (for logs and topics)."""
        events, self.book.events = self.book.events, []
        return events


def _check_evaders(evaders: Sequence[EvaderInfo]) -> dict[int, EvaderInfo]:
    out: dict[int, EvaderInfo] = {}
    for evader in evaders:
        if evader.evader_id in out:
            raise ValueError(f"evader {evader.evader_id} reported twice")
        if isinstance(evader.evader_type, bool) or not isinstance(evader.evader_type, int) \
                or evader.evader_type < 1:
            raise ValueError(f"evader {evader.evader_id} has type {evader.evader_type!r}, not >= 1")
        out[evader.evader_id] = evader
    return out
