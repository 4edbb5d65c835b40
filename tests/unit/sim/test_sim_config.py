"""WorldConfig defaults, evader types and one-line validation messages."""

from __future__ import annotations

import pytest

from pursuit_sim import config as config_module
from pursuit_sim.config import WorldConfig
from pursuit_sim.grid import disc_offsets

pytestmark = pytest.mark.unit


def test_defaults_are_the_spec_values():
    c = WorldConfig()
    assert (c.width, c.height, c.topology) == (36, 25, "torus")
    assert (c.n_predators, c.n_evaders, c.radius) == (10, 4, 3.0)
    assert c.obstacle_ratio == pytest.approx(0.10)
    assert (c.l1, c.l2, c.l3, c.l4) == (0.4, 0.2, 0.2, 0.2)
    assert c.sight_through_obstacles is True and c.evader_policy == "intelligent"
    assert c.validate() is c


@pytest.mark.parametrize("n, types, expected", [
    (4, (), (1, 2, 3, 4)),
    (6, (), (1, 2, 3, 4, 1, 2)),
    (1, (), (1,)),
    (3, (4, 4, 2), (4, 4, 2)),
])
def test_resolved_evader_types(n, types, expected):
    assert WorldConfig(n_evaders=n, evader_types=types).resolved_evader_types() == expected


def test_list_types_are_frozen_to_a_tuple():
    c = WorldConfig(n_evaders=2, evader_types=[3, 1])
    assert c.evader_types == (3, 1)
    hash(c)


@pytest.mark.parametrize("overrides, expected", [
    ({"width": 2}, "width must be an integer >= 3, got 2"),
    ({"height": 0}, "height must be an integer >= 3, got 0"),
    ({"width": True}, "width must be an integer >= 3, got True"),
    ({"topology": "sphere"}, "topology must be one of torus, bounded, got 'sphere'"),
    ({"obstacle_ratio": 0.61}, "obstacle_ratio must be a number in [0, 0.6], got 0.61"),
    ({"obstacle_ratio": -0.1}, "obstacle_ratio must be a number in [0, 0.6], got -0.1"),
    ({"n_predators": 0}, "n_predators must be an integer >= 1, got 0"),
    ({"n_evaders": 0}, "n_evaders must be an integer >= 1, got 0"),
    ({"width": 3, "height": 3, "obstacle_ratio": 0.0, "n_predators": 8, "n_evaders": 2},
     "n_predators + n_evaders must be <= 9 free cells"),
    ({"evader_types": (1, 5, 2, 3)}, "evader_types entries must be in 1..4, got 5"),
    ({"evader_types": (0, 1, 2, 3)}, "evader_types entries must be in 1..4, got 0"),
    ({"evader_types": (1, 2)}, "evader_types must be empty or have n_evaders = 4 entries"),
    ({"radius": 0.0}, "radius must be a number > 0, got 0.0"),
    ({"radius": float("nan")}, "radius must be a number > 0"),
    ({"radius": 55}, "radius must be <= 54 on a 36 x 25 map (its sight table would pass "
     "8388608 entries; 21.64 already sees the whole map), got 55"),
    ({"radius": 10, "sight_through_obstacles": False},
     "radius must be <= 9 on a 36 x 25 map (its sight table would pass 8388608 entries), "
     "got 10"),
    ({"radius": float("inf")}, "radius must be a number > 0, got inf"),
    ({"radius": 1e12}, "radius must be <= 54 on a 36 x 25 map"),
    ({"radius": 13, "width": 128, "height": 128},
     "radius must be <= 12 on a 128 x 128 map (its sight table would pass 8388608 entries), "
     "got 13"),
    ({"width": 257, "height": 256}, "width x height must be <= 65536 cells (256 x 256"),
    ({"width": 10**5, "height": 10**5}, "width x height must be <= 65536 cells (256 x 256; "
     "the set-up grows with the cells squared), got 100000 x 100000 = 10000000000"),
    ({"sight_through_obstacles": "no"}, "sight_through_obstacles must be true or false"),
    ({"evader_policy": "smart"},
     "evader_policy must be one of intelligent, random, got 'smart'"),
    ({"max_ticks": 0}, "max_ticks must be an integer >= 1, got 0"),
    ({"seed": -1}, "seed must be an integer >= 0, got -1"),
    ({"seed": 2**63}, "seed must be an integer <= 9223372036854775807"),
    ({"l1": 0.5}, "l1 + l2 + l3 + l4 must sum to 1, got 1.1"),
    ({"l2": -0.2, "l1": 0.8}, "l2 must be a number in [0, 1], got -0.2"),
    ({"reward_exponent": 0}, "reward_exponent must be a number > 0, got 0"),
    ({"obstacle_min_blob": 5, "obstacle_max_blob": 4},
     "obstacle_max_blob must be an integer >= 5, got 4"),
])
def test_validation_names_the_parameter_and_range(overrides, expected):
    with pytest.raises(ValueError) as info:
        WorldConfig(**overrides).validate()
    message = str(info.value)
    assert message.startswith(expected)
    assert "\n" not in message


@pytest.mark.parametrize("overrides", [
    {"width": 256, "height": 256},
    {"radius": 54},
    {"radius": 54, "topology": "bounded"},
    {"radius": 9, "sight_through_obstacles": False},
    {"radius": 3, "width": 3, "height": 3, "n_predators": 3, "n_evaders": 1},
    {"radius": 12, "width": 128, "height": 128},
    {"radius": 3, "width": 256, "height": 256},
])
def test_the_largest_map_and_radii_allowed(overrides):
    WorldConfig(**overrides).validate()


@pytest.mark.parametrize("radius", [0.5, 1, 1.5, 2.9, 3, 5, 7.07, 7.08, 12.5, 38])
def test_the_sight_budget_counts_the_disc_the_table_is_built_from(radius):
    assert config_module._disc_size(radius) == len(disc_offsets(radius))


def test_agents_fit_uses_the_obstacle_target():
    # 5 x 5 at 20 % obstacles leaves 20 free cells: 20 agents fit, 21 do not
    WorldConfig(width=5, height=5, obstacle_ratio=0.2, n_predators=16, n_evaders=4).validate()
    with pytest.raises(ValueError, match="<= 20 free cells"):
        WorldConfig(width=5, height=5, obstacle_ratio=0.2, n_predators=17,
                    n_evaders=4).validate()


def test_from_mapping_rejects_unknown_keys():
    assert WorldConfig.from_mapping({"width": 10}).width == 10
    with pytest.raises(ValueError, match="unknown world parameter\\(s\\): colour"):
        WorldConfig.from_mapping({"colour": "red"})


def test_weights_property_carries_l1_to_l4():
    w = WorldConfig(l1=0.25, l2=0.25, l3=0.25, l4=0.25).weights
    assert (w.l1, w.l2, w.l3, w.l4) == (0.25, 0.25, 0.25, 0.25)
