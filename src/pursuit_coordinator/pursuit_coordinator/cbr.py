"""Strategy 'cbr': case-based reasoning with an assistant decision matrix.

Our reading of Zhou, Hong & Wang (2005), an extended Contract Net; the paper we
follow only names it, so every step below is a reconstruction:

1. Situation: for evader E_j, the spare predators that broadcast for it, nearest
   first (path length, then id); geometry = their first `cbr_geometry_size` path
   lengths, padded with `cbr_geometry_pad`.
2. Retrieval: the nearest successful case of the same evader type (Euclidean on
   geometry) narrows the call for proposals to the predators at the case's member
   ranks plus the next `cbr_invite_margin` nearest; with no case, all are invited.
3. Bids: each invited predator bids its path cost (path length to E_j).
4. Decision matrix: predators x evaders of bids (inf where not invited); the
   smallest bid is awarded first (ties: service order, then predator id) until
   every evader has R members. Evaders still short get a second call open to all
   spare predators; those still short wait.
5. Alliance life: life0 = cbr_life_base + cbr_life_per_step * (largest member
   path length); it falls by cbr_life_decay each tick without capture and the team
   is dissolved at zero (members get the failure update and cbr_life_penalty).
6. Outcomes (capture, timeout, dissolved) are stored as new cases in the history's
   case base; failures are kept but never reused as templates.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .attributes import EvaderInfo, PredatorAttributes, Team
from .base import ALLIANCE_LIFE, CAPTURED, TIMEOUT, TeamFormer
from .cases import Case
from .scoring import admit, in_service_order

_REMEMBERED = (CAPTURED, TIMEOUT, ALLIANCE_LIFE)


@dataclass(frozen=True)
class Situation:
    """Spare predators nearest first for one evader, and the geometry they make."""

    order: tuple[int, ...]
    paths: Mapping[int, int]
    geometry: tuple[float, ...]


@dataclass(frozen=True)
class Alliance:
    """A cbr team's formation context, used for its life and for its case."""

    team: Team
    geometry: tuple[float, ...]
    pattern: tuple[int, ...]
    life0: float

    def life(self, tick: int, decay: float) -> float:
        return self.life0 - decay * (tick - self.team.formed_tick)


def situation(
    evader: EvaderInfo,
    attributes: Mapping[tuple[int, int], PredatorAttributes],
    spare: Sequence[int],
    size: int,
    pad: float,
) -> Situation:
    paths = {
        pid: int(attributes[(pid, evader.evader_id)].path_length)
        for pid in spare
        if (pid, evader.evader_id) in attributes
    }
    order = tuple(sorted(paths, key=lambda p: (paths[p], p)))
    lengths = [float(paths[p]) for p in order[:size]]
    geometry = tuple(lengths + [pad] * (size - len(lengths)))
    return Situation(order, paths, geometry)


def invitation(order: Sequence[int], case: Case | None, need: int, margin: int) -> list[int]:
    """Step 2: who receives the call for proposals."""
    if case is None:
        return list(order)
    invited = [order[r] for r in case.pattern if r < len(order)]
    extra = [p for p in order if p not in invited]
    wanted = max(need - len(invited), 0) + margin
    return invited + extra[:wanted]


def decision_matrix(
    predators: Sequence[int],
    evaders: Sequence[EvaderInfo],
    invited: Mapping[int, Sequence[int]],
    paths: Mapping[int, Mapping[int, int]],
) -> np.ndarray:
    """Step 3-4: bids (path cost) of invited predators, inf elsewhere."""
    matrix = np.full((len(predators), len(evaders)), np.inf)
    row_of = {pid: r for r, pid in enumerate(predators)}
    for col, evader in enumerate(evaders):
        for pid in invited.get(evader.evader_id, ()):
            matrix[row_of[pid], col] = paths[evader.evader_id][pid]
    return matrix


def award(
    matrix: np.ndarray,
    predators: Sequence[int],
    evaders: Sequence[EvaderInfo],
    teams: dict[int, list[int]],
    taken: set[int],
) -> None:
    """Smallest bid first; fills `teams` in place up to R members each."""
    rows, cols = np.nonzero(np.isfinite(matrix))
    entries = sorted(
        zip(rows, cols, strict=True), key=lambda rc: (matrix[rc], rc[1], predators[rc[0]])
    )
    for row, col in entries:
        pid, evader = predators[row], evaders[col]
        if pid in taken or len(teams[evader.evader_id]) >= evader.evader_type:
            continue
        teams[evader.evader_id].append(pid)
        taken.add(pid)


class CbrTeamFormer(TeamFormer):
    """Strategy 'cbr'; the case base lives in `history.case_base` (persisted)."""

    name = "cbr"

    def __init__(self, params, rng) -> None:
        super().__init__(params, rng)
        self.alliances: dict[int, Alliance] = {}

    def form(self, tick, evaders, attributes, available, history) -> list[Team]:
        spare = sorted(available)
        ordered = in_service_order(evaders, self.params.service_order)
        admitted = admit(ordered, len(spare), self.params.skip_unfillable)
        if not admitted:
            return []
        p = self.params
        seen = {e.evader_id: situation(e, attributes, spare, p.cbr_geometry_size,
                                       p.cbr_geometry_pad) for e in admitted}
        cases = {e.evader_id: history.case_base.nearest_success(
            e.evader_type, seen[e.evader_id].geometry) for e in admitted}
        paths = {eid: s.paths for eid, s in seen.items()}
        invited = {e.evader_id: invitation(seen[e.evader_id].order, cases[e.evader_id],
                                           e.evader_type, p.cbr_invite_margin) for e in admitted}
        teams: dict[int, list[int]] = {e.evader_id: [] for e in admitted}
        taken: set[int] = set()
        award(decision_matrix(spare, admitted, invited, paths), spare, admitted, teams, taken)
        short = [e for e in admitted if len(teams[e.evader_id]) < e.evader_type]
        if short:
            reopened = {e.evader_id: seen[e.evader_id].order for e in short}
            award(decision_matrix(spare, short, reopened, paths), spare, short, teams, taken)
        return self._publish(tick, admitted, teams, seen, cases)

    def _publish(self, tick, admitted, teams, seen, cases) -> list[Team]:
        out = []
        for evader in admitted:
            members = teams[evader.evader_id]
            if len(members) < evader.evader_type:
                continue  # waits; its predators stay spare
            situ = seen[evader.evader_id]
            case = cases[evader.evader_id]
            tag = "case " + ",".join(map(str, case.pattern)) if case else "contract net"
            team = Team(evader.evader_id, evader.evader_type, tuple(sorted(members)),
                        self.name, tag, 0.0, 0.0, tick)
            rank = {pid: r for r, pid in enumerate(situ.order)}
            pattern = tuple(sorted(rank[m] for m in members))
            longest = max(situ.paths[m] for m in members)
            life0 = self.params.cbr_life_base + self.params.cbr_life_per_step * longest
            self.alliances[evader.evader_id] = Alliance(team, situ.geometry, pattern, life0)
            out.append(team)
        return sorted(out, key=lambda t: t.evader_id)

    def expired(self, tick: int, teams: Mapping[int, Team]) -> list[int]:
        """Evaders whose current cbr team's alliance life has reached zero."""
        out = []
        for evader_id in sorted(teams):
            alliance = self.alliances.get(evader_id)
            if alliance is not None and alliance.team == teams[evader_id]:
                if alliance.life(tick, self.params.cbr_life_decay) <= 0:
                    out.append(evader_id)
        return out

    def life(self, evader_id: int, tick: int) -> float | None:
        """Remaining alliance life of the evader's cbr team (None if none)."""
        alliance = self.alliances.get(evader_id)
        return None if alliance is None else alliance.life(tick, self.params.cbr_life_decay)

    def on_team_closed(self, team: Team, tick: int, outcome: str, history) -> None:
        alliance = self.alliances.get(team.evader_id)
        if alliance is None or alliance.team != team:
            return
        del self.alliances[team.evader_id]
        if outcome == ALLIANCE_LIFE:
            for member in team.members:
                history.add_penalty(member, self.params.cbr_life_penalty)
        if outcome in _REMEMBERED:
            history.case_base.add(
                Case(team.evader_type, alliance.geometry, alliance.pattern,
                     outcome == CAPTURED, max(0, tick - team.formed_tick))
            )
