"""The interface every team-formation strategy implements.

Kept in its own module so strategies and the registry (formation.py) can import it
without importing each other.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence

import numpy as np

from .attributes import EvaderInfo, PredatorAttributes, Team
from .params import CoordinatorParams

# Why a team closed; TeamBook passes one of these to on_team_closed.
CAPTURED = "captured"
TIMEOUT = "timeout"
OFFLINE = "offline"
ALLIANCE_LIFE = "alliance_life"
WITHDRAWN = "withdrawn"
OUTCOMES = (CAPTURED, TIMEOUT, OFFLINE, ALLIANCE_LIFE, WITHDRAWN)


class TeamFormer(ABC):
    """Forms teams for waiting evaders; may also end them (cbr alliance life).

    `form` receives only the evaders that wait for a team and only the predators
    that may be assigned (online and in no team); it returns new teams, each of
    exactly R distinct members from `available`, none shared. An evader it cannot
    staff gets no team and waits for a later round.
    """

    name: str = ""

    def __init__(self, params: CoordinatorParams, rng: np.random.Generator) -> None:
        self.params = params
        self.rng = rng

    @abstractmethod
    def form(
        self,
        tick: int,
        evaders: Sequence[EvaderInfo],
        attributes: Mapping[tuple[int, int], PredatorAttributes],
        available: set[int],
        history,
    ) -> list[Team]:
        """New teams for some of `evaders`, sorted by evader id."""

    def expired(self, tick: int, teams: Mapping[int, Team]) -> list[int]:
        """Evader ids whose teams this strategy ends now (default: none)."""
        return []

    def on_team_closed(self, team: Team, tick: int, outcome: str, history) -> None:
        """Hook after a team closed for `outcome` (one of OUTCOMES); default no-op."""
        return None
