"""The deadlock breakers' pure parts: flight tracking, the interception point and the
commitment to it, held targets in the assignment, and the capturing step."""

from __future__ import annotations

import pytest

from pursuit_predator.greedy import capturing_step
from pursuit_predator.intercept import (
    Flight,
    FlightTracker,
    in_front,
    interception_point,
    move_action,
    plan_intercepts,
)
from pursuit_predator.memory import Sighting
from pursuit_predator.params import PredatorParams
from pursuit_predator.targets import assign_all_targets, preference_lists
from pursuit_sim.grid import EAST, NORTH, STAY, WEST
from pursuit_sim.perception import SightTable

pytestmark = pytest.mark.unit

LANE = [
    "####################",
    "....................",
    "####################",
]


def lane(scene, topology="torus"):
    grid, _, _ = scene(LANE, topology)
    return grid, (lambda x: grid.index(x, 1))


def test_move_action_names_one_step_and_nothing_else(scene):
    grid, at = lane(scene)
    assert move_action(grid, at(5), at(4)) == WEST
    assert move_action(grid, at(0), at(19)) == WEST  # across the seam
    assert move_action(grid, at(5), at(5)) == STAY
    assert move_action(grid, at(5), at(7)) is None


def test_flight_tracker_counts_a_straight_run_and_resets(scene):
    grid, at = lane(scene)
    tracker = FlightTracker(grid)
    for tick, x in enumerate([9, 8, 7, 6]):
        tracker.observe(tick, [Sighting(0, 1, at(x), tick, 0)])
        tracker.observe(tick, [Sighting(0, 1, at(x), tick, 1)])  # idempotent per tick
    assert tracker.flights[0] == Flight(at(6), 3, WEST, 3)
    tracker.observe(4, [Sighting(0, 1, at(7), 4, 0)])
    assert (tracker.flights[0].heading, tracker.flights[0].run) == (EAST, 1)
    tracker.observe(6, [Sighting(0, 1, at(8), 6, 0)])  # a gap: no move is known
    assert (tracker.flights[0].heading, tracker.flights[0].run) == (STAY, 0)
    tracker.forget(0)
    assert 0 not in tracker.flights


def test_interception_point_goes_the_other_way_round_a_torus_lane(scene):
    grid, at = lane(scene)
    # evader at x=8 fleeing west (c^ = 7), member two cells behind at x=10: behind, it
    # can never close in; 8 ticks after c^ the evader is at x=19 (across the seam), and
    # the cell ahead of it, x=18, is 8 <= 9 steps away going east, the other way round
    assert interception_point(grid, at(10), at(7), WEST) == at(18)
    assert grid.distance(at(11), at(18)) < grid.distance(at(10), at(18))
    assert not in_front(grid, at(10), at(8), WEST)
    assert in_front(grid, at(4), at(8), WEST)


def test_no_interception_on_a_lane_that_ends(scene):
    grid, at = lane(scene, topology="bounded")
    assert interception_point(grid, at(10), at(7), WEST) is None
    # from the front: the cell ahead of r_2 = 5, two steps away (<= j + 1 = 3)
    assert interception_point(grid, at(2), at(7), WEST) == at(4)


def test_commitment_outlasts_the_flight_and_ends_in_front(scene):
    grid, at = lane(scene)
    teams = {0: (0, 1)}
    fleeing = {0: Flight(at(8), 20, WEST, 12)}
    preds = {0: at(9), 1: at(10)}
    targets, commits = plan_intercepts(grid, teams, preds, {0: at(7)}, {0: at(8)},
                                       fleeing, {}, 20, 10)
    assert set(targets) == {1} and commits == {1: (0, WEST)}  # 0 is adjacent: it follows
    # the evader stops (nobody it sees): the committed member goes on regardless
    still = {0: Flight(at(8), 21, STAY, 0)}
    preds = {0: at(9), 1: at(11)}
    targets, commits = plan_intercepts(grid, teams, preds, {0: at(8)}, {0: at(8)},
                                       still, commits, 21, 10)
    assert set(targets) == {1} and commits == {1: (0, WEST)}
    # once in front (nearer the cell ahead than the evader), the spec's motion resumes
    preds = {0: at(9), 1: at(2)}
    targets, commits = plan_intercepts(grid, teams, preds, {0: at(8)}, {0: at(8)},
                                       still, commits, 22, 10)
    assert targets == {} and commits == {}
    # a short run triggers nothing
    short = {0: Flight(at(8), 20, WEST, 9)}
    preds = {0: at(9), 1: at(10)}
    assert plan_intercepts(grid, teams, preds, {0: at(7)}, {0: at(8)}, short, {}, 20,
                           10) == ({}, {})


def test_intercepting_members_skip_the_assignment(scene):
    grid, at = lane(scene)
    sight = SightTable(grid, 3.0)
    teams = {0: (0, 1)}
    preds = {0: at(9), 1: at(10)}
    normal = assign_all_targets(grid, teams, preds, {0: at(7)}, {0: at(8)}, sight,
                                PredatorParams())
    assert set(normal.values()) == {at(8), at(6)}
    out = assign_all_targets(grid, teams, preds, {0: at(7)}, {0: at(8)}, sight,
                             PredatorParams(), intercepts={1: at(0)})
    assert out == {0: at(8), 1: at(0)}


def test_held_targets_go_last_in_the_assignment(open_grid):
    grid = open_grid(5, 5)
    targets = (grid.index(2, 1), grid.index(3, 2))  # S of (2,2), E of (2,2)
    member = grid.index(3, 1)  # one step from both
    assert preference_lists(grid, [member], targets)[0][0] == targets[0]  # index tie
    held = {targets[0]}  # another evader will stand on it
    assert preference_lists(grid, [member], targets, held)[0] == [targets[1], targets[0]]
    two = preference_lists(grid, [member, grid.index(1, 1)], targets, held)
    assert [p[0] for p in two] == [targets[1], targets[0]]  # the extra member waits


def test_capturing_step_completes_rule_1_or_rule_2(open_grid, scene):
    grid = open_grid(5, 5)
    c_hat = grid.index(2, 2)
    assert capturing_step(grid, grid.index(3, 1), [(c_hat, 1)], others=()) == NORTH
    # type 2 with one predator already adjacent: the second completes rule 1
    others = {grid.index(1, 2)}
    assert capturing_step(grid, grid.index(3, 1), [(c_hat, 2)], others) == NORTH
    assert capturing_step(grid, grid.index(3, 1), [(c_hat, 3)], others) is None
    assert capturing_step(grid, grid.index(3, 1), [(c_hat, 1)], (),
                          hard={grid.index(3, 2)}) == WEST  # (2,1), the south side
    # rule 2: the last free side of a cornered evader
    grid, _, _ = scene(["#.#",
                        "...",
                        "###"])
    corner = grid.index(1, 1)
    others = {grid.index(0, 1), grid.index(2, 1)}
    assert capturing_step(grid, grid.index(1, 2), [(corner, 4)], others) is None  # on it
    grid, _, _ = scene(["#..",
                        "...",
                        "###"])
    assert capturing_step(grid, grid.index(2, 2), [(corner, 4)], others) == WEST
