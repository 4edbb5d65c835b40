"""Strategy registry and the team lifecycle (TeamBook).

TeamBook owns the current teams and is the only place that turns team events into
history updates, so every strategy is judged by the same bookkeeping:

* captured      -> history.on_capture (all members)
* timeout       -> history.on_failure (all members), after `team_timeout` ticks
* alliance_life -> history.on_failure (all members), when the cbr former says so
* offline       -> history.on_failure (the member that went offline only: it "left
                   the team"; the others are released without penalty, as the loss
                   is not theirs); the evader waits for a new team
* withdrawn     -> no update (the evader is no longer reported, or the episode ended)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .association import AssociationTeamFormer
from .attributes import Team
from .base import ALLIANCE_LIFE, CAPTURED, OFFLINE, TIMEOUT, WITHDRAWN, TeamFormer
from .baselines import HungarianTeamFormer, RandomTeamFormer
from .cbr import CbrTeamFormer
from .params import CoordinatorParams

FORMERS: dict[str, type[TeamFormer]] = {
    "association": AssociationTeamFormer,
    "random": RandomTeamFormer,
    "cbr": CbrTeamFormer,
    "hungarian": HungarianTeamFormer,
}


def make_team_former(
    strategy: str, params: CoordinatorParams, rng: np.random.Generator
) -> TeamFormer:
    """The TeamFormer registered under `strategy`; ValueError lists the allowed names."""
    if strategy not in FORMERS:
        allowed = ", ".join(sorted(FORMERS))
        raise ValueError(f"unknown team-formation strategy {strategy!r}; allowed: {allowed}")
    if not isinstance(rng, np.random.Generator):
        raise ValueError("rng must be a numpy.random.Generator (pass one seeded explicitly)")
    return FORMERS[strategy](params, rng)


@dataclass(frozen=True)
class TeamEvent:
    """A team closed at `tick` for `reason` (one of base.OUTCOMES)."""

    team: Team
    tick: int
    reason: str


class TeamBook:
    """Current teams by evader id; dismissal rules and their history updates."""

    def __init__(self, former: TeamFormer, history, params: CoordinatorParams) -> None:
        self.former = former
        self.history = history
        self.params = params
        self.teams: dict[int, Team] = {}
        self.events: list[TeamEvent] = []

    def members(self) -> set[int]:
        return {m for team in self.teams.values() for m in team.members}

    def team_of(self, predator_id: int) -> Team | None:
        for evader_id in sorted(self.teams):
            if predator_id in self.teams[evader_id].members:
                return self.teams[evader_id]
        return None

    def add(self, team: Team, available: set[int]) -> None:
        """Publish a new team; guards against a strategy breaking the contract."""
        if team.evader_id in self.teams:
            raise RuntimeError(f"evader {team.evader_id} already has a team")
        members = set(team.members)
        if len(members) != len(team.members) or len(members) != team.evader_type:
            raise RuntimeError(f"team for evader {team.evader_id} is not R distinct members")
        if not members <= available or members & self.members():
            raise RuntimeError(f"team for evader {team.evader_id} uses unavailable predators")
        self.teams[team.evader_id] = team
        self.history.on_team_formed(team)

    def capture(self, evader_id: int, tick: int) -> Team | None:
        """Evader captured: reward its team's history, or record t0 alone."""
        team = self.teams.pop(evader_id, None)
        if team is None:
            self.history.on_evader_captured(evader_id, tick)
            return None
        self.history.on_capture(team, tick)
        self._closed(team, tick, CAPTURED)
        return team

    def member_offline(self, predator_id: int, tick: int) -> Team | None:
        team = self.team_of(predator_id)
        if team is None:
            return None
        del self.teams[team.evader_id]
        self.history.on_failure(team, [predator_id])
        self._closed(team, tick, OFFLINE)
        return team

    def expire(self, tick: int) -> list[Team]:
        """Dismiss timed-out teams, then those the strategy ends (alliance life)."""
        out = []
        for evader_id in sorted(self.teams):
            if tick - self.teams[evader_id].formed_tick >= self.params.team_timeout:
                out.append(self._fail(evader_id, tick, TIMEOUT))
        for evader_id in self.former.expired(tick, dict(self.teams)):
            if evader_id in self.teams:
                out.append(self._fail(evader_id, tick, ALLIANCE_LIFE))
        return out

    def withdraw(self, evader_id: int, tick: int) -> Team | None:
        """Close without any history update."""
        team = self.teams.pop(evader_id, None)
        if team is not None:
            self._closed(team, tick, WITHDRAWN)
        return team

    def _fail(self, evader_id: int, tick: int, reason: str) -> Team:
        team = self.teams.pop(evader_id)
        self.history.on_failure(team)
        self._closed(team, tick, reason)
        return team

    def _closed(self, team: Team, tick: int, reason: str) -> None:
        self.former.on_team_closed(team, tick, reason, self.history)
        self.events.append(TeamEvent(team, tick, reason))
