"""World rules on hand-built scenes: capture, move resolution, reward, relocation."""

from __future__ import annotations

import pytest

from pursuit_sim.grid import EAST, NORTH, SOUTH, STAY, WEST

pytestmark = pytest.mark.unit

# an evader walled into a one-cell pocket, so it cannot interfere with predator tests
CONFLICT_ROWS = ["a#......",
                 "##......",
                 "........",
                 "........",
                 "........"]


def _cell(world, x, y):
    return world.grid.index(x, y)


# -- capture rule 1: count ----------------------------------------------------------------
def test_capture_by_count_in_a_corridor(scene):
    world = scene(["#######",
                   ".0.a.1.",
                   "#######"], types=[2])
    result = world.step({0: EAST, 1: WEST})
    assert [c.evader_id for c in result.captures] == [0]
    event = result.captures[0]
    assert (event.rule, event.adjacent, event.evader_type) == (1, (0, 1), 2)
    assert event.cell == _cell(world, 3, 1)


def test_count_rule_needs_r_predators(scene):
    world = scene([".....",
                   ".1a0.",
                   "....."], types=[3])
    assert world.capture_rule(0) == (0, (0, 1))
    world = scene([".....",
                   ".1a0.",
                   "..2.."], types=[3])
    assert world.capture_rule(0) == (1, (0, 1, 2))


# -- capture rule 2: surround -------------------------------------------------------------
def test_capture_by_surround_against_obstacles(scene):
    world = scene(["#####",
                   "##a##",
                   "##.##",
                   "##0##",
                   "#...#"], types=[4])
    result = world.step({0: NORTH})
    assert len(result.captures) == 1
    assert (result.captures[0].rule, result.captures[0].adjacent) == (2, (0,))


def test_capture_by_surround_against_the_bounded_border(scene):
    world = scene(["a.0..",
                   ".....",
                   "1....",
                   ".....",
                   "....."], types=[3])
    result = world.step({0: WEST, 1: NORTH})
    assert len(result.captures) == 1
    assert result.captures[0].cell == _cell(world, 0, 4)  # it stayed in the corner
    assert (result.captures[0].rule, result.captures[0].adjacent) == (2, (0, 1))


def test_the_torus_has_no_border_to_trap_against(scene):
    rows = ["a1...",
            "0....",
            ".....",
            ".....",
            "....."]
    assert scene(rows, types=[3], topology="bounded").capture_rule(0) == (2, (0, 1))
    assert scene(rows, types=[3], topology="torus").capture_rule(0) == (0, (0, 1))


def test_capture_by_surround_against_predators(scene):
    world = scene([".....",
                   "..#..",
                   ".0a1.",
                   "..2..",
                   "....."], types=[4])
    assert world.capture_rule(0) == (2, (0, 1, 2))
    world = scene([".....",
                   "..3..",
                   ".0a1.",
                   "..2..",
                   "....."], types=[4])
    assert world.capture_rule(0) == (1, (0, 1, 2, 3))


def test_no_capture_while_a_neighbour_is_free(scene):
    world = scene(["#####",
                   "#.a0#",
                   "##.##"], types=[2])
    assert world.capture_rule(0) == (0, (0,))
    result = world.step({})
    assert result.captures == ()


def test_another_evader_does_not_close_a_side(scene):
    world = scene(["#####",
                   "#ba0#",
                   "#####"], types=[4, 4])
    assert world.capture_rule(0) == (0, (0,))
    assert world.capture_rule(1) == (0, ())


def test_no_adjacent_predator_means_no_capture_even_when_trapped(scene):
    world = scene(["###..",
                   "#a#..",
                   "###.0"], types=[1])
    assert world.capture_rule(0) == (0, ())
    assert world.step({}).captures == ()


# -- move resolution ------------------------------------------------------------------------
def test_same_target_goes_to_the_lower_id(scene):
    world = scene([*CONFLICT_ROWS[:3], "..0.1...", CONFLICT_ROWS[4]])
    result = world.step({0: EAST, 1: WEST})
    assert result.predator_cells == (_cell(world, 3, 1), _cell(world, 4, 1))
    assert result.refused == (("predator", 1),)
    assert result.predator_moves == 1


def test_swaps_are_refused(scene):
    world = scene([*CONFLICT_ROWS[:3], "..01....", CONFLICT_ROWS[4]])
    before = world.predator_cells
    result = world.step({0: EAST, 1: WEST})
    assert result.predator_cells == before
    assert result.refused == (("predator", 0), ("predator", 1))
    assert result.predator_moves == 0


def test_entering_a_cell_vacated_earlier_in_the_tick_is_allowed(scene):
    world = scene([*CONFLICT_ROWS[:3], "..10....", CONFLICT_ROWS[4]])
    result = world.step({0: EAST, 1: EAST})  # 0 moves first, 1 follows into its cell
    assert result.predator_cells == (_cell(world, 4, 1), _cell(world, 3, 1))
    world = scene([*CONFLICT_ROWS[:3], "..01....", CONFLICT_ROWS[4]])
    result = world.step({0: EAST, 1: EAST})  # 0 first: 1 still there, refused
    assert result.predator_cells == (_cell(world, 2, 1), _cell(world, 4, 1))
    assert result.refused == (("predator", 0),)


def test_predator_cannot_enter_an_evader_cell(scene):
    world = scene(["###",
                   "#a#",
                   "#0#",
                   "#.#"], types=[4])
    result = world.step({0: NORTH})
    assert ("predator", 0) in result.refused
    assert result.predator_cells == (_cell(world, 1, 1),)


def test_evaders_move_first_and_free_their_cell(scene):
    world = scene(["########",
                   "....a0..",
                   "########"], types=[2])
    result = world.step({0: WEST})
    assert result.evader_cells == (_cell(world, 3, 1),)
    assert result.predator_cells == (_cell(world, 4, 1),)


def test_invalid_actions_stay_and_are_counted(scene):
    world = scene(["a#..#",
                   "##.0#",
                   "..1..",
                   "....2"])
    before = world.predator_cells
    result = world.step({0: EAST, 1: 9, 2: SOUTH})
    assert result.predator_cells == before
    assert result.invalid == (0, 1, 2)
    assert world.invalid_actions == 3
    world.step({0: WEST, 2: "north"})
    assert world.invalid_actions == 4


def test_torus_moves_wrap(scene):
    world = scene([*CONFLICT_ROWS[:4], ".......0"], topology="torus")
    result = world.step({0: EAST})
    assert result.predator_cells == (_cell(world, 0, 0),)
    result = world.step({0: SOUTH})
    assert result.predator_cells == (_cell(world, 0, 4),)
    assert result.invalid == ()


def test_torus_capture_across_the_seam(scene):
    world = scene(["#...#",
                   "a...0",
                   "#...#"], types=[1], topology="torus")
    assert world.capture_rule(0) == (1, (0,))


def test_offline_predators_stay_and_block(scene):
    world = scene([*CONFLICT_ROWS[:3], "..0.1...", CONFLICT_ROWS[4]])
    world.set_online(0, False)
    result = world.step({0: EAST, 1: WEST})
    assert result.predator_cells[0] == _cell(world, 2, 1)
    result = world.step({1: WEST})  # into the offline predator's cell
    assert result.refused == (("predator", 1),)
    assert world.online == (False, True)
    world.set_online(0, True)
    assert world.step({0: SOUTH}).predator_cells[0] == _cell(world, 2, 0)


def test_unknown_ids_are_rejected_before_anything_moves(scene):
    world = scene([*CONFLICT_ROWS[:3], "..0.1...", CONFLICT_ROWS[4]])
    with pytest.raises(ValueError, match="predator_id must be in 0..1, got 5"):
        world.step({5: EAST})
    with pytest.raises(ValueError, match="predator_id must be in 0..1, got 7"):
        world.step({0: EAST}, teams={0: (0, 7)})
    with pytest.raises(ValueError, match="teams keys must be evader ids"):
        world.step({}, teams={3: (0,)})
    with pytest.raises(ValueError, match="predator_id"):
        world.set_online(2, False)
    assert world.tick == 0 and world.predator_cells == (_cell(world, 2, 1),
                                                        _cell(world, 4, 1))


# -- reward and relocation ------------------------------------------------------------------
CORRIDOR = ["#######",
            ".0.a.1.",
            "#######",
            "......2"]


def test_reward_goes_to_adjacent_predators_without_a_team(scene):
    event = scene(CORRIDOR, types=[2]).step({0: EAST, 1: WEST}).captures[0]
    assert (event.reward, event.team, event.share, event.assigned) == (8.0, (0, 1), 4.0,
                                                                        False)


def test_reward_goes_to_the_assigned_team(scene):
    world = scene(CORRIDOR, types=[2])
    event = world.step({0: EAST, 1: WEST}, teams={0: (1, 2)}).captures[0]
    assert (event.team, event.share, event.assigned) == ((1, 2), 4.0, True)
    assert event.adjacent == (0, 1)


@pytest.mark.parametrize("kind, reward", [(1, 1.0), (2, 8.0), (3, 27.0), (4, 64.0)])
def test_reward_is_r_cubed(scene, kind, reward):
    world = scene(["###",
                   "#a#",
                   "#.#",
                   "#0#"], types=[kind])
    event = world.step({0: NORTH}).captures[0]
    assert event.reward == reward and event.share == reward


def test_relocation_keeps_id_and_type(scene):
    world = scene(CORRIDOR + [".b....."], types=[2, 3])
    world.note_sighting(0)
    old = world.evader_cells[0]
    result = world.step({0: EAST, 1: WEST})
    event = result.captures[0]
    assert world.evader_types == (2, 3)
    new = world.evader_cells[0]
    assert new == event.relocated_to != old
    assert world.grid.is_free(new)
    assert new not in world.predator_cells and new != world.evader_cells[1]
    assert world.first_seen[0] is None
    assert event.first_seen == 0 and event.ticks_since_sighting == 1


def test_relocation_is_seeded(scene):
    a = scene(CORRIDOR, types=[2], seed=4).step({0: EAST, 1: WEST})
    b = scene(CORRIDOR, types=[2], seed=4).step({0: EAST, 1: WEST})
    assert a.captures[0].relocated_to == b.captures[0].relocated_to


# -- perception and evader policy -----------------------------------------------------------
def test_observe_within_the_radius_only(scene):
    world = scene(["######",
                   "0..a.b",
                   "######"], types=[1, 2])
    assert world.observe(0) == [(0, 1, _cell(world, 3, 1))]
    assert world.first_seen == (0, None)


def test_line_of_sight_option_blocks_behind_obstacles(scene):
    rows = [".......",
            "0.#a...",
            "......."]
    assert scene(rows, types=[1]).observe(0) != []
    assert scene(rows, types=[1], sight_through_obstacles=False).observe(0) == []
    diagonal = [".....",
                "..a..",
                ".....",
                "0#..."]
    assert scene(diagonal, types=[1], sight_through_obstacles=False).observe(0) != []
    blocked_diagonal = [".....",
                        "..a..",
                        ".#...",
                        "0...."]
    assert scene(blocked_diagonal, types=[1], sight_through_obstacles=False).observe(0) == []


def test_observe_across_the_torus_seam(scene):
    world = scene(["########",
                   "a......0",
                   "########"], types=[1], topology="torus")
    assert world.observe(0) == [(0, 1, _cell(world, 0, 1))]


def test_note_sighting_keeps_the_earliest_tick(scene):
    world = scene(CORRIDOR, types=[2])
    world.note_sighting(0, 5)
    world.note_sighting(0, 3)
    world.note_sighting(0, 9)
    assert world.first_seen == (3,)
    with pytest.raises(ValueError, match="evader_id"):
        world.note_sighting(4)


def test_evader_mode_depends_on_predators_in_radius(scene):
    rows = ["..........",
            "a.....0..b",
            ".........."]
    assert scene(rows, types=[1, 1]).step({}).evader_modes == ("random", "intelligent")
    assert scene(rows, types=[1, 1], evader_policy="random").step({}).evader_modes == (
        "random", "random")


def test_random_walk_never_enters_an_occupied_cell(scene):
    world = scene(["#####",
                   "#ab.#",
                   "#####",
                   "0...."], types=[1, 1], evader_policy="random")
    for _ in range(30):
        world.step({})
        assert len(set(world.evader_cells)) == 2


def test_state_snapshot(scene):
    world = scene(CORRIDOR, types=[2])
    world.set_online(2, False)
    state = world.state()
    assert state.tick == 0 and state.predator_cells == world.predator_cells
    assert state.evader_types == (2,) and state.online == (True, True, False)
    world.step({0: STAY})
    assert world.state().tick == 1


def test_relocation_takes_the_only_free_cell(scene):
    world = scene(["###",
                   "a0.",
                   "###"], types=[1])
    event = world.step({}).captures[0]
    assert event.relocated_to == world.evader_cells[0] == _cell(world, 2, 1)


def test_relocation_without_any_free_cell_stays_put(scene):
    world = scene(["###",
                   "a01",
                   "###"], types=[1])
    event = world.step({}).captures[0]
    assert event.relocated_to == world.evader_cells[0] == _cell(world, 0, 1)
