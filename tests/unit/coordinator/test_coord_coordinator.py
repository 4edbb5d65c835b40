"""The Coordinator facade and TeamBook lifecycle; CoordinatorParams validation."""

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from coord_helpers import evader

from pursuit_coordinator.attributes import PredatorAttributes, Team
from pursuit_coordinator.base import TeamFormer
from pursuit_coordinator.coordinator import Coordinator
from pursuit_coordinator.formation import TeamBook
from pursuit_coordinator.history import History
from pursuit_coordinator.params import CoordinatorParams

pytestmark = pytest.mark.unit


def _attributes(evaders, predators, busy=()):
    out = {}
    for e in evaders:
        for p in predators:
            length = 1 + (p * 7 + e.evader_id * 3) % 11
            eli = 0.8 * (1 - length / 20) + (-0.2 if p in busy else 0.2)
            out[(p, e.evader_id)] = PredatorAttributes(
                p, e.evader_id, float(10 - length), 1 - length / 20, eli, length,
                float(length), p in busy,
            )
    return out


def _coordinator(strategy="association", **overrides):
    params = dataclasses.replace(CoordinatorParams(strategy=strategy), **overrides)
    return Coordinator(params, np.random.default_rng(0))


EVADERS = [evader(1, 2), evader(2, 1)]
PREDATORS = range(6)


@pytest.mark.parametrize("strategy", ["association", "random", "cbr", "hungarian"])
def test_step_forms_teams_and_keeps_them(strategy):
    coord = _coordinator(strategy)
    teams = coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    assert [t.evader_id for t in teams] == [1, 2]
    assert all(t.formed_tick == 0 for t in teams)
    again = coord.step(1, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    assert again == teams  # no re-formation while teams stand
    for team in teams:
        for member in team.members:
            assert coord.history.record(member, team.evader_id).hunts == 1


def test_capture_dismisses_and_rewards():
    coord = _coordinator()
    teams = coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    team = next(t for t in teams if t.evader_id == 1)
    assert coord.on_capture(5, 1) == team
    assert [t.evader_id for t in coord.teams] == [2]
    for member in team.members:
        assert coord.history.record(member, 1).successes == 1
        assert coord.history.credibility(member, 1) == pytest.approx(0.73)
    assert coord.history.last_capture(1) == 5
    assert [e.reason for e in coord.drain_events()] == ["captured"]
    assert coord.drain_events() == []
    # The evader is relocated and seen again: a new team is formed next step.
    teams = coord.step(6, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    assert [t.evader_id for t in teams] == [1, 2]
    assert next(t for t in teams if t.evader_id == 1).formed_tick == 6


def test_capture_without_team_records_t0_only():
    coord = _coordinator()
    assert coord.on_capture(3, 9) is None
    assert coord.history.last_capture(9) == 3


def test_timeout_dismisses_as_failure():
    coord = _coordinator(team_timeout=10)
    teams = coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    coord.step(9, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    assert coord.teams == teams
    coord.step(10, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    events = coord.drain_events()
    assert sorted(e.reason for e in events) == ["timeout", "timeout"]
    for team in teams:
        for member in team.members:
            assert coord.history.record(member, team.evader_id).failures == 1
            assert coord.history.credibility(member, team.evader_id) == pytest.approx(0.56)
    assert all(t.formed_tick == 10 for t in coord.teams)  # re-formed at once


def test_offline_member_dismisses_its_team_and_evader_waits():
    coord = _coordinator()
    teams = coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    team = next(t for t in teams if t.evader_id == 1)
    lost, kept = team.members[0], team.members[1]
    assert coord.on_offline(lost, 4) == team
    assert 1 not in {t.evader_id for t in coord.teams}
    assert coord.history.record(lost, 1).failures == 1
    assert coord.history.record(kept, 1).failures == 0  # released without penalty
    online = [p for p in PREDATORS if p != lost]
    teams = coord.step(5, EVADERS, _attributes(EVADERS, PREDATORS), online)
    new = next(t for t in teams if t.evader_id == 1)
    assert lost not in new.members and new.formed_tick == 5


def test_member_missing_from_online_set_counts_as_offline():
    coord = _coordinator()
    teams = coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    lost = teams[0].members[0]
    coord.step(1, EVADERS, _attributes(EVADERS, PREDATORS), [p for p in PREDATORS if p != lost])
    assert [e.reason for e in coord.drain_events()] == ["offline"]
    assert all(lost not in t.members for t in coord.teams)


def test_scarce_predators_make_evaders_wait():
    coord = _coordinator()
    evaders = [evader(1, 4), evader(2, 4)]
    teams = coord.step(0, evaders, _attributes(evaders, range(5)), range(5))
    assert [t.evader_id for t in teams] == [1]
    coord.on_capture(3, 1)
    teams = coord.step(4, [evaders[1]], _attributes(evaders, range(5)), range(5))
    assert [t.evader_id for t in teams] == [2]


def test_unreported_evader_is_withdrawn_without_history_update():
    coord = _coordinator()
    teams = coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    coord.step(1, EVADERS[:1], _attributes(EVADERS, PREDATORS), PREDATORS)
    assert [t.evader_id for t in coord.teams] == [1]
    gone = next(t for t in teams if t.evader_id == 2)
    assert coord.history.record(gone.members[0], 2).failures == 0
    assert [e.reason for e in coord.drain_events()] == ["withdrawn"]


def test_cbr_alliance_life_dissolves_through_the_facade():
    coord = _coordinator("cbr", cbr_life_base=3.0, cbr_life_per_step=0.0, cbr_life_penalty=2.0)
    teams = coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    coord.step(2, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    assert coord.drain_events() == []
    coord.step(3, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    assert sorted(e.reason for e in coord.drain_events()) == ["alliance_life"] * 2
    member = teams[0].members[0]
    assert coord.history.penalty(member) == pytest.approx(2.0)
    assert coord.history.record(member, teams[0].evader_id).failures == 1
    assert len(coord.history.case_base) == 2


def test_end_episode_withdraws_and_advances_clock():
    coord = _coordinator()
    coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    closed = coord.end_episode(40)
    assert len(closed) == 2 and coord.teams == []
    assert coord.history.clock_offset == 41


def test_history_survives_a_restart(tmp_path):
    path = tmp_path / "h.json"
    coord = _coordinator()
    coord.step(0, EVADERS, _attributes(EVADERS, PREDATORS), PREDATORS)
    coord.on_capture(8, 1)
    coord.history.save(path)
    params = CoordinatorParams()
    result = History.load(path, params)
    restarted = Coordinator(params, np.random.default_rng(0), result.history)
    assert restarted.history.to_dict() == coord.history.to_dict()


def test_duplicate_or_bad_evaders_are_refused():
    coord = _coordinator()
    with pytest.raises(ValueError, match="twice"):
        coord.step(0, [evader(1, 1), evader(1, 2)], {}, PREDATORS)
    with pytest.raises(ValueError, match="type 0"):
        coord.step(0, [evader(1, 0)], {}, PREDATORS)


class _Cheater(TeamFormer):
    name = "cheater"

    def form(self, tick, evaders, attributes, available, history):
        return [Team(e.evader_id, e.evader_type, (99,) * e.evader_type, "x", "", 0, 0, tick)
                for e in evaders]


def test_book_refuses_a_strategy_breaking_the_contract():
    book = TeamBook(_Cheater(CoordinatorParams(), None), History(), CoordinatorParams())
    with pytest.raises(RuntimeError, match="unavailable"):
        book.add(Team(1, 1, (99,), "x", "", 0, 0, 0), {1, 2})
    with pytest.raises(RuntimeError, match="distinct"):
        book.add(Team(1, 2, (1, 1), "x", "", 0, 0, 0), {1, 2})


@pytest.mark.parametrize(
    ("overrides", "name"),
    [
        ({"eps1": 0.0}, "eps1"), ({"eps2": 1.0}, "eps2"), ({"cre0": 0.05}, "cre0"),
        ({"effect_ticks": 0}, "effect_ticks"), ({"kappa": -1.0}, "kappa"),
        ({"min_confidence": 1.5}, "min_confidence"), ({"algorithm": "eclat"}, "algorithm"),
        ({"strategy": "greedy"}, "strategy"), ({"service_order": "fifo"}, "service_order"),
        ({"team_timeout": 0}, "team_timeout"), ({"w1": -0.1}, "w1"),
        ({"w1": 0.0, "w2": 0.0}, "w1..w5"), ({"cre_min": 0.995}, "cre_min"),
        ({"fill_from_set_aside": 1}, "fill_from_set_aside"), ({"kappa": float("nan")}, "kappa"),
        ({"cbr_invite_margin": -1}, "cbr_invite_margin"),
    ],
)
def test_params_validate_names_the_parameter(overrides, name):
    params = dataclasses.replace(CoordinatorParams(), **overrides)
    with pytest.raises(ValueError) as info:
        params.validate()
    message = str(info.value)
    assert f"parameter {name}=" in message and "\n" not in message


def test_params_defaults_and_round_trip():
    params = CoordinatorParams().validate()
    assert (params.eps1, params.eps2, params.cre0, params.effect_ticks) == (0.1, 0.2, 0.7, 500)
    assert (params.kappa, params.min_confidence, params.algorithm) == (20.0, 0.5, "apriori")
    assert CoordinatorParams.from_dict(params.as_dict()) == params
    with pytest.raises(ValueError, match="unknown coordinator parameter"):
        CoordinatorParams.from_dict({"epsilon": 1})


def test_core_does_not_import_rclpy():
    code = (
        "import sys, pursuit_coordinator, pursuit_coordinator.coordinator;"
        "import pursuit_coordinator.cbr, pursuit_coordinator.baselines;"
        "sys.exit('rclpy' in sys.modules)"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
