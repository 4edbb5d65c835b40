"""The predator node alone: it senses, acts, and drops bad messages without crashing."""

from __future__ import annotations

import json

import numpy as np
import pytest
from nav_msgs.msg import OccupancyGrid
from pursuit_msgs.msg import (
    AttributeArray,
    Cell,
    EvaderState,
    Observation,
    PredatorAction,
    PredatorState,
    Sighting,
    SightingArray,
    TeamAssignment,
    TeamAssignmentArray,
    WorldState,
)
from rclpy.node import Node
from rclpy.parameter import Parameter
from ros_helpers import spin_until
from std_msgs.msg import String

from pursuit_predator.predator_node import PredatorNode
from pursuit_sim.grid import Grid
from pursuit_sim.ros_interface import MAP_QOS, PROTOCOL_QOS, WATCHED_QOS, Topics
from pursuit_sim.ros_world_messages import occupancy_grid

pytestmark = pytest.mark.ros

W, H = 10, 8


class Feeder(Node):
    def __init__(self, context):
        super().__init__("feeder", context=context)
        t = Topics()
        self.map = self.create_publisher(OccupancyGrid, t.map, MAP_QOS)
        self.state = self.create_publisher(WorldState, t.world_state, PROTOCOL_QOS)
        self.observation = self.create_publisher(Observation, t.observation(0), PROTOCOL_QOS)
        self.sightings = self.create_publisher(SightingArray, t.sightings, PROTOCOL_QOS)
        self.teams = self.create_publisher(TeamAssignmentArray, t.teams, WATCHED_QOS)
        # as every world does (latched): a robot senses only once it agrees with it
        self.run_config = self.create_publisher(String, t.run_config, MAP_QOS)
        self.run_config.publish(String(data=json.dumps({"world": {
            "width": W, "height": H, "topology": "bounded", "n_predators": 2}})))
        self.actions: list[PredatorAction] = []
        self.attributes: list[AttributeArray] = []
        self.broadcasts: list[SightingArray] = []
        self.create_subscription(PredatorAction, t.action(0), self.actions.append, PROTOCOL_QOS)
        self.create_subscription(AttributeArray, t.attributes, self.attributes.append,
                                 PROTOCOL_QOS)
        self.create_subscription(SightingArray, t.sightings, self.broadcasts.append,
                                 PROTOCOL_QOS)

    def tick(self, tick: int, robot: Cell, other: Cell, evader: Cell) -> None:
        self.state.publish(WorldState(tick=tick, width=W, height=H, topology="bounded",
                                      predators=[PredatorState(id=0, cell=robot, online=True),
                                                 PredatorState(id=1, cell=other, online=True)],
                                      evaders=[EvaderState(id=0, type=2, cell=evader)]))
        self.observation.publish(Observation(tick=tick, predator_id=0, evaders=[
            EvaderState(id=0, type=2, cell=evader)]))


def test_robot_senses_acts_and_drops_bad_messages(ros_context, executor):
    robot = PredatorNode(context=ros_context, namespace="/pursuit/predator_0",
                         parameter_overrides=[Parameter("id", value=0),
                                              Parameter("topology", value="bounded"),
                                              Parameter("n_predators", value=2)])
    feeder = Feeder(ros_context)
    for n in (robot, feeder):
        executor.add_node(n)
    try:
        assert spin_until(executor, lambda: feeder.state.get_subscription_count() > 0, 10.0)
        feeder.map.publish(occupancy_grid(Grid(np.zeros((H, W), bool), "bounded"),
                                          robot.get_clock().now().to_msg()))
        assert spin_until(executor, lambda: robot.brain is not None, 5.0)
        # Built with the brain, before any tick: not in the first ticks (bench_first_ticks).
        assert {"distance_rows", "_neighbours"} <= set(vars(robot.brain.grid))
        here, other, evader = Cell(x=2, y=2), Cell(x=8, y=6), Cell(x=4, y=2)
        feeder.tick(0, here, other, evader)
        assert spin_until(executor, lambda: feeder.attributes and len(feeder.broadcasts) >= 1)
        assert [s.evader_id for s in feeder.broadcasts[0].sightings] == [0]
        assert [a.evader_id for a in feeder.attributes[0].attributes] == [0]
        relayed = [SightingArray(tick=0, predator_id=7),                  # unknown robot
                   SightingArray(tick=9, predator_id=1),                  # future
                   SightingArray(tick=0, predator_id=1, sightings=[      # unknown evader
                       Sighting(evader_id=5, evader_type=2, cell=evader, tick=0)]),
                   SightingArray(tick=0, predator_id=1)]                  # the good one
        feeder.teams.publish(TeamAssignmentArray(tick=0, sightings=relayed, teams=[
            TeamAssignment(evader_id=0, evader_type=2, members=[0, 1])]))
        assert spin_until(executor, lambda: feeder.actions, 10.0)
        action = feeder.actions[0]
        assert action.tick == 0 and action.team_evader_id == 0 and action.has_target
        assert action.action == PredatorAction.EAST  # towards the evader at (4, 2)
        assert robot.dropped == {"unknown_sender": 1, "future": 1, "invalid": 1}
        assert action.dropped_messages == 3  # the world's summary lists it
        feeder.tick(1, Cell(x=3, y=2), other, Cell(x=5, y=2))
        assert spin_until(executor, lambda: robot.sensed_tick == 1, 10.0)
        feeder.teams.publish(TeamAssignmentArray(tick=0, sightings=relayed[-1:]))  # stale
        # the stale relay is one drop: its sightings are not even looked at
        assert spin_until(executor, lambda: robot.dropped["stale"] == 1, 10.0)
    finally:
        robot.destroy_node()
        feeder.destroy_node()
