"""Message validation (ROS-free): every bad field is a one-line reason, a good message None."""

from __future__ import annotations

import math
from types import SimpleNamespace as NS

import pytest

from pursuit_sim.protocol import BACK, LOST, Liveness, TickInbox
from pursuit_sim.validation import (
    MAX_CELLS,
    Limits,
    check_action,
    check_attributes,
    check_grid_size,
    check_observation,
    check_occupancy,
    check_sightings,
    check_teams,
    check_world_state,
    observation_tick,
    state_tick,
)

pytestmark = pytest.mark.unit
LIM = Limits(n_predators=3, n_evaders=2, width=5, height=4)


def cell(x=1, y=1):
    return NS(x=x, y=y)


def action(**kw):
    base = dict(predator_id=1, action=2, has_target=True, target=cell(), team_evader_id=0)
    return NS(**{**base, **kw})


def team(**kw):
    base = dict(evader_id=0, evader_type=2, members=[0, 1], strategy="association",
                rule="a1 => b2", support=0.5, confidence=1.0, formed_tick=3)
    return NS(**{**base, **kw})


def sighting(**kw):
    return NS(**{**dict(evader_id=1, evader_type=3, cell=cell(), tick=4), **kw})


def attr(**kw):
    base = dict(evader_id=0, evader_type=1, force=-2.0, cab=0.3, eligibility=0.9,
                path_length=7, cost=9.0, busy=False)
    return NS(**{**base, **kw})


def state(**kw):
    base = dict(width=5, height=4, topology="torus",
                predators=[NS(id=i, cell=cell(i, 0)) for i in range(3)],
                evaders=[NS(id=j, type=j + 1, cell=cell(j, 3)) for j in range(2)],
                captured_evaders=[1])
    return NS(**{**base, **kw})


def test_good_messages_pass():
    assert check_action(action(), 1, LIM) is None
    assert check_teams(NS(tick=3, teams=[team()], sightings=[], missing_inputs=[]), LIM) is None
    assert check_sightings(NS(tick=4, predator_id=2, sightings=[sighting()]), LIM) is None
    assert check_attributes(NS(predator_id=0, attributes=[attr()]), LIM) is None
    assert check_world_state(state(), LIM, "torus") is None
    assert check_observation(NS(predator_id=2, evaders=[NS(id=0, type=1, cell=cell())]),
                             2, LIM) is None


@pytest.mark.parametrize("bad", [
    dict(predator_id=2), dict(action=5), dict(action=255), dict(target=cell(5, 0)),
    dict(target=cell(-1, 0)), dict(team_evader_id=2), dict(team_evader_id=-2)])
def test_bad_actions(bad):
    reason = check_action(action(**bad), 1, LIM)
    assert reason and "\n" not in reason


@pytest.mark.parametrize("bad", [
    dict(evader_id=2), dict(evader_type=0), dict(evader_type=5), dict(members=[0, 0]),
    dict(members=[3]), dict(members=list(range(4))), dict(support=math.nan),
    dict(confidence=math.inf), dict(support=1.5), dict(rule="x" * 300),
    dict(formed_tick=4)])
def test_bad_teams(bad):
    assert check_teams(NS(tick=3, teams=[team(**bad)], sightings=[], missing_inputs=[]), LIM)


def test_teams_with_a_robot_in_two_teams_or_an_evader_twice():
    two = [team(), team(evader_id=1, members=[1])]
    assert check_teams(NS(tick=3, teams=two, sightings=[], missing_inputs=[]), LIM)
    assert check_teams(NS(tick=3, teams=[team(), team(members=[2])], sightings=[],
                          missing_inputs=[]), LIM)


@pytest.mark.parametrize("missing", [[LIM.n_predators], list(range(LIM.n_predators + 1))])
def test_teams_listing_unknown_or_too_many_missing_inputs(missing):
    assert check_teams(NS(tick=3, teams=[team()], sightings=[], missing_inputs=missing), LIM)
    assert check_teams(NS(tick=3, teams=[team()], sightings=[], missing_inputs=[0, 1]),
                       LIM) is None


@pytest.mark.parametrize("bad", [
    dict(evader_id=2), dict(evader_type=9), dict(cell=cell(0, 4)), dict(tick=5)])
def test_bad_sightings(bad):
    assert check_sightings(NS(tick=4, predator_id=0, sightings=[sighting(**bad)]), LIM)


def test_too_many_sightings():
    many = [sighting(evader_id=j % 2) for j in range(3)]
    assert check_sightings(NS(tick=4, predator_id=0, sightings=many), LIM)


@pytest.mark.parametrize("bad", [
    dict(force=math.nan), dict(cab=math.inf), dict(cab=1.01), dict(eligibility=-0.1),
    dict(cost=-1.0), dict(path_length=21), dict(evader_id=7), dict(evader_type=0)])
def test_bad_attributes(bad):
    assert check_attributes(NS(predator_id=0, attributes=[attr(**bad)]), LIM)


def test_unreachable_path_length_is_allowed():
    assert check_attributes(NS(predator_id=0, attributes=[attr(path_length=2**31 - 1)]),
                            LIM) is None


@pytest.mark.parametrize("bad", [
    dict(width=6), dict(topology="bounded"), dict(predators=[]),
    dict(predators=[NS(id=i, cell=cell()) for i in (0, 2, 1)]),
    dict(evaders=[NS(id=0, type=1, cell=cell())]),
    dict(evaders=[NS(id=0, type=7, cell=cell()), NS(id=1, type=1, cell=cell())]),
    dict(evaders=[NS(id=0, type=1, cell=cell(9, 9)), NS(id=1, type=1, cell=cell())]),
    dict(captured_evaders=[2]), dict(captured_evaders=[0, 1, 0])])
def test_bad_world_states(bad):
    assert check_world_state(state(**bad), LIM, "torus")


def test_grid_sizes_are_bounded_without_overflow():
    assert check_grid_size(2, 3, 6) is None
    assert check_grid_size(0, 3, 0)
    assert check_grid_size(2**32 - 1, 2**32 - 1, 1)  # uint32 extremes: no huge product
    assert check_grid_size(MAX_CELLS, 2, MAX_CELLS * 2)
    assert check_grid_size(2, 3, 5)


def test_occupancy_values_and_resolution():
    def grid(data, resolution=1.0):
        return NS(info=NS(width=2, height=2, resolution=resolution), data=data)
    assert check_occupancy(grid([0, 100, -1, 0])) is None
    assert check_occupancy(grid([0, 101, 0, 0]))
    assert check_occupancy(grid([0, 0, 0]))
    assert check_occupancy(grid([0, 0, 0, 0], math.nan))
    assert check_occupancy(grid([0, 0, 0, 0], 0.0))


def test_world_states_come_one_tick_at_a_time():
    assert state_tick(17, None) is None
    assert state_tick(5, 4) is None
    assert state_tick(4, 4) == "duplicate"
    assert state_tick(3, 4) == "stale"
    assert state_tick(6, 4) == "future"


def test_observations_answer_the_current_or_next_state():
    assert observation_tick(4, 4, []) is None and observation_tick(5, 4, [4]) is None
    assert observation_tick(4, 4, [4]) == "duplicate"
    assert observation_tick(3, 4, []) == "stale"
    assert observation_tick(6, 4, []) == "future"
    assert observation_tick(10**9, None, []) is None  # no state yet: kept, then pruned


def test_liveness_reports_lost_and_back_once():
    live = Liveness()
    assert live.update(1, 1) is None and not live.lost(1)
    assert live.update(1, 0) == LOST and live.lost(1)
    assert live.update(1, 0) is None
    assert live.update(1, 1) == BACK and not live.lost(1)
    assert not live.lost(2)  # never heard of: alive (start-up is the handshake's job)


def test_an_inbox_stops_waiting_for_a_dead_sender_but_keeps_what_it_sent():
    box: TickInbox[int] = TickInbox()
    box.open(0, [0, 1, 2])
    box.offer(0, 1, 10, lambda s: True)
    box.stop_waiting_for(1)
    box.stop_waiting_for(2)
    assert box.missing == {0} and box.items == {1: 10}
    box.offer(0, 0, 11, lambda s: True)
    assert box.complete
