"""Target cells around c^, their assignment, and each conflict rule on a hand-built scene.

The base scene: evaders a (team of evader 0) and b (evader 1) two cells apart; the
obstacles leave each of them two free sides, and the cell X between them is a target of
both teams. Forecasts are "stays" so the targets are the evaders' free neighbours.
"""

from __future__ import annotations

import pytest

from pursuit_predator.params import PredatorParams
from pursuit_predator.targets import (
    Member,
    Scene,
    assign_all_targets,
    contribution,
    keeps,
    preference_lists,
    resolve,
    team_targets,
)
from pursuit_sim.perception import SightTable

pytestmark = pytest.mark.unit


BASE = [
    "............",  # y = 10
    "............",
    "............",
    "............",
    ".....#.#....",  # y = 6
    ".....a.b....",  # y = 5: X = (6, 5) is a target of both teams
    ".....#.#....",
    "............",
    "............",
    "............",
    "............",  # y = 0
]


def drawn(**rows):
    """BASE with rows replaced, keyed ``y<k>``."""
    out = list(BASE)
    for key, row in rows.items():
        out[10 - int(key[1:])] = row
    return out


def solve(scene, rows, teams):
    grid, preds, evs = scene(rows)
    sight = SightTable(grid, 3.0)
    forecasts = dict(evs)
    params = PredatorParams()
    targets = assign_all_targets(grid, teams, preds, forecasts, evs, sight, params)
    members = {pid: Member(pid, eid, preds[pid], grid.distance(preds[pid], evs[eid]),
                           preds[pid] in sight.visible_from(evs[eid]))
               for eid, ids in teams.items() for pid in ids}
    return grid, Scene(grid, sight, params, preds, forecasts, evs), targets, members


def cells(grid):
    return grid.index(6, 5), grid.index(4, 5), grid.index(8, 5)  # X, a's west, b's east


def test_team_targets_are_the_free_neighbours_of_the_forecast(scene):
    grid, _, evs = scene(BASE)
    x, west, east = cells(grid)
    assert team_targets(grid, evs[0]) == tuple(sorted((x, west)))
    assert team_targets(grid, evs[1]) == tuple(sorted((x, east)))


def test_assignment_minimises_total_path_length(open_grid):
    grid = open_grid(9, 9)
    targets = team_targets(grid, grid.index(4, 4))
    members = [grid.index(4, 8), grid.index(0, 4), grid.index(8, 4), grid.index(4, 0)]
    prefs = preference_lists(grid, members, targets)
    first = [p[0] for p in prefs]
    assert first == [grid.index(4, 5), grid.index(3, 4), grid.index(5, 4), grid.index(4, 3)]
    assert preference_lists(grid, members[:1] * 5, targets)[4] == []  # left over


def test_neither_inside_the_nearer_member_keeps_the_cell(scene):
    rows = drawn(y9="......0.....", y0="......1.....")
    grid, _, targets, m = solve(scene, rows, {0: (0,), 1: (1,)})
    x, west, east = cells(grid)
    assert not m[0].inside and not m[1].inside and m[0].distance < m[1].distance
    assert targets == {0: x, 1: east}


def test_inside_beats_outside_even_when_farther(scene):
    # 0 is inside a's range but walled off (path 6); 1 is outside b's range (path 4)
    rows = drawn(y4="....1###....", y3="......#0....")
    grid, _, targets, m = solve(scene, rows, {0: (0,), 1: (1,)})
    x, west, east = cells(grid)
    assert m[0].inside and not m[1].inside and m[0].distance > m[1].distance
    assert targets[0] == x and targets[1] == east


def test_both_inside_the_higher_contribution_keeps_the_cell(scene):
    rows = drawn(y3=".....10.....")
    grid, sc, targets, m = solve(scene, rows, {0: (0,), 1: (1,)})
    x, west, east = cells(grid)
    assert m[0].inside and m[1].inside
    p0, p1 = contribution(sc, m[0], x), contribution(sc, m[1], x)
    assert p1 > p0 and m[1].distance > m[0].distance  # P decides, not distance
    assert targets == {0: west, 1: x}


def test_same_team_the_member_nearer_the_evader_keeps_the_cell(scene):
    # predator 1 (team b) takes X from predator 0; 0 falls back onto a's west cell,
    # held by its teammate 2, and keeps it because it is nearer the evader.
    rows = drawn(y5=".2...a.b....", y3=".....10.....")
    grid, _, targets, m = solve(scene, rows, {0: (0, 2), 1: (1,)})
    x, west, east = cells(grid)
    assert m[0].distance < m[2].distance
    assert targets[1] == x and targets[0] == west
    assert targets[2] == west  # no cell left: it queues for its nearest target


def test_keeps_rule_table(scene):
    grid, _, evs = scene(BASE)
    sight = SightTable(grid, 3.0)
    sc = Scene(grid, sight, PredatorParams(), {0: 0, 1: 1}, dict(evs), evs)
    near_out = Member(0, 0, 0, distance=2, inside=False)
    far_in = Member(1, 0, 1, distance=5, inside=True)
    assert keeps(sc, near_out, far_in, 0)  # same team: nearer, whatever "inside" says
    assert not keeps(sc, far_in, near_out, 0)
    other_team_far_in = Member(1, 1, 1, distance=5, inside=True)
    assert keeps(sc, other_team_far_in, near_out, 0)  # different teams: inside wins
    tie_a, tie_b = Member(3, 0, 0, 4, False), Member(2, 1, 1, 4, False)
    assert keeps(sc, tie_b, tie_a, 0) and not keeps(sc, tie_a, tie_b, 0)  # lower id


def test_losers_take_their_next_best_target(scene):
    grid, _, evs = scene(BASE)
    sc = Scene(grid, SightTable(grid, 3.0), PredatorParams(), {}, dict(evs), evs)
    a, b, c = (Member(i, 0, 0, d, False) for i, d in ((0, 3), (1, 1), (2, 2)))
    prefs = {0: [10, 11, 12], 1: [10, 12], 2: [10, 11]}
    out = resolve(sc, [a, b, c], prefs, queue_for={0: 10, 1: 10, 2: 10})
    assert out == {1: 10, 2: 11, 0: 12}
