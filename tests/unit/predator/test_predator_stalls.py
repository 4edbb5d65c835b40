"""Stalls that kept evaders uncaught for hundreds of ticks, on hand-built scenes driven
through the World and every robot's PredatorBrain (a fixed-team stand-in coordinator).

* ``RING``: a tail chase down an endless lane (a torus row walled in on both sides).
  The evader flees west one cell a tick; both members follow at a constant gap, and the
  configuration repeats every lap (seeds 3, 12, 26, 34 of the default setting were
  censored at 1500 ticks this way). Interception sends the trailing member round the
  other way, so the evader is caught between the two.
* ``HELD``: seed 33, tick 150, cropped. Evader a (type 1) has a free side east of it and
  its south side held by evader b, which cannot move; a's lone member 0 is one step
  from both and used to take b's cell on the cell-index tie, waiting there for good.
* ``POCKET``: seed 35, tick 200, cropped. a (type 1) sits next to d (type 4); a's open
  side can only be reached through the cell where d's member 1 is parked, so a's member
  4 queued behind it for good. Member 1 can capture a with one step and now does.
"""

from __future__ import annotations

import pytest

from pursuit_predator.brain import MapContext, PredatorBrain
from pursuit_predator.params import PredatorParams
from pursuit_predator.targets import assign_all_targets
from pursuit_sim.config import WorldConfig
from pursuit_sim.perception import SightTable
from pursuit_sim.world import World

pytestmark = pytest.mark.unit

RING = [
    "####################",
    "........a01.........",
    "####################",
]
HELD = [
    ".#..........#.",  # y = 12 (x = 12..25 of seed 33)
    ".#.####...####",
    ".####.a.....#.",
    "..####b0......",
    "...#.21.......",
    "......3.......",
    "..............",  # y = 6
]
POCKET = [
    "..###.....#.",  # y = 20 (x = 14..25 of seed 35)
    "..#####...##",
    "#######2....",
    "...#.ad30...",
    "...##.14....",
    "....###.....",
    "......##....",  # y = 14
]


def drive(scene, rows, types, teams, ticks, topology, **params):
    """Run the scene until the first capture (its tick and event) or ``ticks``; every
    robot's plan must equal every other's on every tick."""
    grid, preds, evs = scene(rows, topology)
    config = WorldConfig(topology=topology)
    world = World.from_scene(grid.blocked, [preds[i] for i in sorted(preds)],
                             [evs[j] for j in sorted(evs)], types, config)
    p = PredatorParams(**params)
    context = MapContext.build(world.grid, p)
    brains = [PredatorBrain(i, world.grid, p, config.weights, context)
              for i in range(len(preds))]
    for _ in range(ticks):
        tick, cells = world.tick, world.predator_cells
        sent = [b.observe(tick, cells, world.observe(b.predator_id)) for b in brains]
        for b in brains:
            b.merge_sightings(s for out in sent for s in out)
        plans = [b.plan(teams) for b in brains]
        assert all(plan == plans[0] for plan in plans)
        actions = {b.predator_id: b.decide(tick, teams)[0] for b in brains}
        result = world.step(actions, teams)
        if result.captures:
            return tick, result.captures[0]
    return None, None


def test_a_tail_chase_round_a_torus_lane_ends_in_a_pincer(scene):
    tick, capture = drive(scene, RING, (2,), {0: (0, 1)}, 300, "torus")
    assert tick is not None and tick < 60
    assert capture.evader_id == 0 and set(capture.adjacent) == {0, 1}


def test_without_interception_the_tail_chase_never_ends(scene):
    tick, _ = drive(scene, RING, (2,), {0: (0, 1)}, 300, "torus", intercept=False)
    assert tick is None


def test_the_assignment_sends_the_member_to_the_open_side(scene):
    grid, preds, evs = scene(HELD)
    teams = {0: (0,), 1: (1, 2, 3)}
    targets = assign_all_targets(grid, teams, preds, dict(evs), evs, SightTable(grid, 3.0),
                                 PredatorParams())
    a_x, a_y = grid.coords(evs[0])
    assert targets[0] == grid.index(a_x + 1, a_y)  # east of a, not b's cell south of it


def test_a_side_held_by_another_evader_is_not_waited_for(scene):
    teams = {0: (0,), 1: (1, 2, 3)}
    tick, capture = drive(scene, HELD, (1, 3), teams, 50, "bounded", capture_step=False)
    assert tick == 0 and capture.evader_id == 0 and capture.adjacent == (0,)


def test_a_parked_member_captures_the_evader_it_shields(scene):
    teams = {0: (4,), 1: (0, 1, 2, 3)}
    tick, capture = drive(scene, POCKET, (1, 4), teams, 50, "bounded")
    assert tick == 0 and capture.evader_id == 0 and capture.adjacent == (1,)


def test_without_the_capture_step_the_pocket_stalls(scene):
    teams = {0: (4,), 1: (0, 1, 2, 3)}
    tick, _ = drive(scene, POCKET, (1, 4), teams, 200, "bounded", capture_step=False)
    assert tick is None
