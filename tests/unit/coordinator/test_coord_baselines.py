"""Baselines random, hungarian and cbr: valid teams, their own rules, alliance life."""

import dataclasses
import itertools

import numpy as np
import pytest
from coord_helpers import evader
from hypothesis import given, settings
from hypothesis import strategies as st

from pursuit_coordinator.attributes import PredatorAttributes
from pursuit_coordinator.base import ALLIANCE_LIFE, CAPTURED, OFFLINE
from pursuit_coordinator.cases import Case
from pursuit_coordinator.cbr import CbrTeamFormer, invitation
from pursuit_coordinator.formation import make_team_former
from pursuit_coordinator.history import History
from pursuit_coordinator.params import CoordinatorParams

pytestmark = pytest.mark.unit

PARAMS = CoordinatorParams()


def _attrs(paths):
    """{(pid, eid): path_length} -> attributes (other fields plausible constants)."""
    return {
        (pid, eid): PredatorAttributes(pid, eid, 1.0, 0.5, 0.6, length, float(length), False)
        for (pid, eid), length in paths.items()
    }


def _former(strategy, seed=0, params=PARAMS):
    return make_team_former(strategy, params, np.random.default_rng(seed))


world = st.integers(2, 12).flatmap(
    lambda n: st.tuples(
        st.just(n),
        st.lists(st.integers(1, 4), min_size=1, max_size=4),
        st.lists(st.integers(0, 40), min_size=n * 4, max_size=n * 4),
        st.sets(st.integers(0, n - 1), min_size=1),
    )
)


@settings(max_examples=40, deadline=None)
@given(world, st.sampled_from(["random", "hungarian", "cbr", "association"]), st.integers(0, 9))
def test_every_strategy_returns_distinct_available_predators(w, strategy, seed):
    n, types, lengths, available = w
    evaders = [evader(100 + j, r) for j, r in enumerate(types)]
    paths = {(p, e.evader_id): lengths[p * 4 + j] for p in range(n) for j, e in enumerate(evaders)}
    teams = _former(strategy, seed).form(0, evaders, _attrs(paths), set(available), History())
    used = [m for t in teams for m in t.members]
    assert len(used) == len(set(used)) and set(used) <= available
    assert all(len(t.members) == t.evader_type and t.strategy == strategy for t in teams)
    assert len({t.evader_id for t in teams}) == len(teams)
    # With enough predators for everyone, nobody waits.
    if sum(types) <= len(available):
        assert sorted(t.evader_id for t in teams) == [e.evader_id for e in evaders]


def test_random_is_reproducible_and_uses_the_generator():
    evaders = [evader(1, 2), evader(2, 1)]
    paths = {(p, e.evader_id): p for p in range(10) for e in evaders}
    draw = [
        _former("random", seed).form(0, evaders, _attrs(paths), set(range(10)), History())
        for seed in (5, 5, 6, 7, 8)
    ]
    assert draw[0] == draw[1]
    assert len({tuple(t.members for t in d) for d in draw}) > 1


def test_hungarian_minimises_total_path_length():
    rng = np.random.default_rng(3)
    evaders = [evader(1, 2), evader(2, 1)]
    lengths = rng.integers(1, 50, size=(6, 2))
    paths = {(p, e.evader_id): int(lengths[p, j]) for p in range(6) for j, e in enumerate(evaders)}
    teams = _former("hungarian").form(0, evaders, _attrs(paths), set(range(6)), History())
    total = sum(paths[(m, t.evader_id)] for t in teams for m in t.members)
    best = min(
        lengths[a, 0] + lengths[b, 0] + lengths[c, 1]
        for a, b, c in itertools.permutations(range(6), 3)
        if a < b
    )
    assert total == best


def test_hungarian_evader_waits_without_broadcasts():
    evaders = [evader(1, 2)]
    teams = _former("hungarian").form(0, evaders, _attrs({(0, 1): 3}), {0, 1}, History())
    assert teams == []


def test_cbr_without_cases_awards_lowest_bids():
    evaders = [evader(1, 2), evader(2, 1)]
    paths = {(0, 1): 1, (1, 1): 2, (2, 1): 9, (0, 2): 5, (1, 2): 5, (2, 2): 3, (3, 2): 1}
    paths[(3, 1)] = 8
    teams = _former("cbr").form(0, evaders, _attrs(paths), {0, 1, 2, 3}, History())
    by_evader = {t.evader_id: t for t in teams}
    assert by_evader[1].members == (0, 1) and by_evader[2].members == (3,)
    assert by_evader[1].rule == "contract net"


def test_invitation_narrowed_by_case():
    order = [10, 11, 12, 13, 14]
    case = Case(2, (1.0, 2.0), (0, 2), True, 10)
    assert invitation(order, None, 2, 1) == order
    assert invitation(order, case, 2, 0) == [10, 12]
    assert invitation(order, case, 2, 1) == [10, 12, 11]
    assert invitation(order, Case(2, (1.0,), (0, 9), True, 1), 2, 0) == [10, 11]


def test_cbr_nearest_case_picks_the_team():
    history = History()
    history.case_base.add(Case(2, (1.0, 2.0, 3.0), (0, 2), True, 30))
    history.case_base.add(Case(2, (9.0, 9.0, 9.0), (0, 1), True, 5))
    history.case_base.add(Case(2, (1.0, 2.0, 3.0), (1, 2), False, 300))  # failures unused
    params = dataclasses.replace(PARAMS, cbr_geometry_size=3, cbr_invite_margin=0)
    paths = {(0, 1): 1, (1, 1): 2, (2, 1): 3}
    (team,) = _former("cbr", params=params).form(0, [evader(1, 2)], _attrs(paths), {0, 1, 2},
                                                  history)
    assert team.members == (0, 2) and team.rule == "case 0,2"


def test_cbr_alliance_life_dissolves_and_is_remembered():
    params = dataclasses.replace(PARAMS, cbr_life_base=10.0, cbr_life_per_step=1.0,
                                 cbr_life_penalty=7.0)
    former = _former("cbr", params=params)
    history = History(params)
    paths = {(0, 1): 2, (1, 1): 4, (2, 1): 9}
    (team,) = former.form(5, [evader(1, 2)], _attrs(paths), {0, 1, 2}, history)
    assert isinstance(former, CbrTeamFormer)
    assert former.life(1, 5) == pytest.approx(14.0)  # 10 + 1 * longest path (4)
    assert former.expired(18, {1: team}) == []
    assert former.expired(19, {1: team}) == [1]
    former.on_team_closed(team, 19, ALLIANCE_LIFE, history)
    assert history.penalty(0) == pytest.approx(7.0)
    (case,) = history.case_base.cases
    assert not case.success and case.ticks == 14 and case.pattern == (0, 1)
    assert former.expired(30, {1: team}) == []  # forgotten once closed


def test_cbr_capture_stores_a_reusable_case():
    former = _former("cbr")
    history = History()
    paths = {(0, 1): 2, (1, 1): 4, (2, 1): 9}
    (team,) = former.form(0, [evader(1, 2)], _attrs(paths), {0, 1, 2}, history)
    former.on_team_closed(team, 25, CAPTURED, history)
    assert history.case_base.cases[0].success
    (again,) = former.form(30, [evader(1, 2)], _attrs(paths), {0, 1, 2}, history)
    assert again.rule.startswith("case")
    former.on_team_closed(again, 31, OFFLINE, history)
    assert len(history.case_base) == 1  # an offline member says nothing about the case


def test_unknown_strategy_lists_allowed():
    with pytest.raises(ValueError, match="association, cbr, hungarian, random"):
        make_team_former("greedy", PARAMS, np.random.default_rng(0))
    with pytest.raises(ValueError, match="Generator"):
        make_team_former("random", PARAMS, None)
