"""The evader model: DC, OC, EC, Pro_cap and the intelligent choice on built scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pursuit_sim.capture_probability as cp
from pursuit_sim.capture_probability import CaptureWeights

pytestmark = pytest.mark.unit

OPEN = [".......",
        ".......",
        ".0.a...",
        ".......",
        "......."]


def test_distance_term_uses_path_length_not_euclid(gscene):
    grid, (p,), (e,) = gscene([".....",
                               "0#a..",
                               "....."])
    assert grid.euclid(p, e) == 2.0
    assert cp.distance_term(grid, e, [p]) == pytest.approx(1 / 4)
    assert cp.dc_max([p]) == 1


def test_distance_term_sums_inverse_distances(gscene):
    grid, preds, (e,) = gscene([".......",
                                "0..a.1.",
                                "......."])
    assert cp.distance_term(grid, e, preds) == pytest.approx(1 / 3 + 1 / 2)
    assert cp.dc_max(preds) == 2


def test_obstruction_term_counts_enterable_sides(gscene):
    grid, (p,), _ = gscene(["#####",
                            "#...#",
                            "#.#0#",
                            "#.#.#",
                            "#####"])
    dead_end = grid.index(3, 1)  # only side: the predator
    corridor = grid.index(1, 2)
    corner = grid.index(3, 3)    # sides: west free, south the predator
    assert cp.obstruction_term(grid, corridor, [p]) == pytest.approx(1 / 2)
    assert cp.obstruction_term(grid, corner, [p]) == pytest.approx(1.0)
    assert cp.obstruction_term(grid, dead_end, [p]) == pytest.approx(1.0)  # NA = 0
    assert cp.obstruction_term(grid, corner, []) == pytest.approx(1 / 2)


def test_obstruction_term_in_the_open_is_a_quarter(gscene):
    grid, _, (e,) = gscene(OPEN)
    assert cp.obstruction_term(grid, e, []) == pytest.approx(0.25)


@pytest.mark.parametrize("rows, expected", [
    ([".....", ".....", "..a0.", ".....", "....."], 0.0),   # one predator
    ([".....", ".....", ".1a0.", ".....", "....."], 0.5),   # opposite sides
    ([".....", "..2..", ".1a0.", ".....", "....."], 0.5),   # three, gap of pi
    ([".....", "..2..", ".1a0.", "..3..", "....."], 0.75),  # four around
    ([".....", "...1.", "..a0.", ".....", "....."], 1 - (7 / 4) * math.pi / (2 * math.pi)),
])
def test_encirclement_term(gscene, rows, expected):
    grid, preds, (e,) = gscene(rows)
    assert cp.encirclement_term(grid, e, preds) == pytest.approx(expected)


def test_encirclement_sees_across_the_torus_seam(gscene):
    rows = ["a.....1",
            ".......",
            "0......"]
    grid, preds, (e,) = gscene(rows, topology="torus")
    # predator 1 is just west of a through the seam, predator 0 just south of it
    assert cp.encirclement_term(grid, e, preds) == pytest.approx(1 - 0.75)
    bounded, preds_b, (e_b,) = gscene(rows, topology="bounded")
    assert cp.encirclement_term(bounded, e_b, preds_b) == pytest.approx(1 - 0.75)
    angle_torus = cp._angle(grid, e, preds[1])
    angle_bounded = cp._angle(bounded, e_b, preds_b[1])
    assert angle_torus == pytest.approx(math.pi) and angle_bounded == pytest.approx(0.0)


def test_pro_cap_is_the_weighted_sum(gscene):
    grid, preds, (e,) = gscene(["......",
                                "..1...",
                                ".0a...",
                                "......"])
    w = CaptureWeights(0.1, 0.2, 0.3, 0.4)
    n_adj, dc, oc = 2, 2.0, 1 / 2
    ec = 1 - 1.5 * math.pi / (2 * math.pi)
    expected = 0.1 * min(1, n_adj / 3) + 0.2 * dc / 2 + 0.3 * oc + 0.4 * ec
    score = cp.score_cell(grid, e, 3, preds, w)
    assert (score.n_adj, score.dc, score.oc, score.ec) == pytest.approx((n_adj, dc, oc, ec))
    assert cp.capture_probability(grid, e, 3, preds, w) == pytest.approx(expected)
    # a type-1 evader counts each adjacent predator as a full capture
    assert cp.score_cell(grid, e, 1, preds, w).pro_cap == pytest.approx(expected + 0.1 / 3)


def test_without_predators_only_obstruction_counts(gscene):
    grid, _, (e,) = gscene(OPEN)
    assert cp.capture_probability(grid, e, 2, []) == pytest.approx(0.2 * 0.25)


def test_flees_a_lone_predator(gscene):
    grid, (p,), (e,) = gscene(OPEN)
    best = cp.best_cells(grid, e, 1, [p], {p})
    north, east, south = grid.index(3, 3), grid.index(4, 2), grid.index(3, 1)
    assert best == (north, east, south)
    chosen = cp.intelligent_move(grid, e, 1, [p], {p}, cp.DEFAULT_WEIGHTS,
                                 np.random.default_rng(0))
    assert chosen in best and grid.distance(p, chosen) == 3


def test_avoids_a_dead_end(gscene):
    grid, (p,), (e,) = gscene(["#######",
                               "###.###",
                               "#..a..#",
                               "###0###",
                               "#######"])
    pocket, east, west = grid.index(3, 3), grid.index(4, 2), grid.index(2, 2)
    assert grid.distance(p, pocket) == grid.distance(p, east) == 2
    best = cp.best_cells(grid, e, 2, [p], {p})
    assert best == (east, west)
    scores = {s.cell: s.pro_cap for s in cp.score_candidates(grid, e, 2, [p], {p})}
    assert scores[pocket] > scores[east]  # same distance, but the pocket has one exit


def test_a_junction_beats_a_corridor_when_the_predator_is_two_away(gscene):
    grid, (p,), (e,) = gscene(["#######",
                               "###.###",
                               "#..a..#",
                               "###.###",
                               "###0###",
                               "#######"])
    assert cp.best_cells(grid, e, 2, [p], {p}) == (e,)


def test_tie_on_pro_cap_goes_to_the_cell_farther_from_predators(gscene):
    grid, (p,), (e,) = gscene(OPEN)
    only_oc = CaptureWeights(0.0, 0.0, 1.0, 0.0)
    scores = {s.cell: s for s in cp.score_candidates(grid, e, 1, [p], {p}, only_oc)}
    north = grid.index(3, 3)
    assert scores[e].pro_cap == scores[north].pro_cap  # staying ties on Pro_cap ...
    best = cp.best_cells(grid, e, 1, [p], {p}, only_oc)
    assert e not in best and north in best             # ... but is nearer the predator


def test_tied_minimisers_agrees_with_best_cells(gscene):
    grid, preds, (e,) = gscene(["......",
                                "..1...",
                                ".0a...",
                                "......"])
    scores = cp.score_candidates(grid, e, 2, preds, set(preds))
    assert cp.tied_minimisers(scores) == cp.best_cells(grid, e, 2, preds, set(preds))


def test_candidates_exclude_occupied_and_predator_cells(gscene):
    grid, (p,), (e, other) = gscene([".....",
                                     "..b..",
                                     ".0a..",
                                     "....."])
    cands = cp.candidate_cells(grid, e, {e, other}, {p})
    assert cands == (e, grid.index(3, 1), grid.index(2, 0))  # stay first, then E, S
    assert cp.candidate_cells(grid, e, {other, p})[0] == e


def test_trapped_evader_stays(gscene):
    grid, preds, (e,) = gscene(["#####",
                                "##1##",
                                "#0a2#",
                                "##3##"])
    assert cp.best_cells(grid, e, 4, preds, set(preds)) == (e,)


def test_pick_draws_only_when_there_is_a_choice():
    rng = np.random.default_rng(5)
    before = rng.bit_generator.state
    assert cp.pick(rng, (7,)) == 7
    assert rng.bit_generator.state == before
    draws = {cp.pick(rng, (1, 2, 3)) for _ in range(200)}
    assert draws == {1, 2, 3}
    assert rng.bit_generator.state != before


def test_pick_is_reproducible_from_the_seed():
    a = [cp.pick(np.random.default_rng(9), (1, 2, 3, 4)) for _ in range(3)]
    r1, r2 = np.random.default_rng(11), np.random.default_rng(11)
    assert [cp.pick(r1, range(10)) for _ in range(20)] == [cp.pick(r2, range(10))
                                                           for _ in range(20)]
    assert len(set(a)) == 1


def test_intelligent_move_without_rng_takes_the_first_tie(gscene):
    grid, (p,), (e,) = gscene(OPEN)
    assert cp.intelligent_move(grid, e, 1, [p], {p}) == grid.index(3, 3)
