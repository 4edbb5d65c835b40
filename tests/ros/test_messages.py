"""Every pursuit_msgs message constructs, fills and round-trips through rclpy's CDR."""

from __future__ import annotations

import pytest
from pursuit_msgs import msg as pm
from rclpy.serialization import deserialize_message, serialize_message

pytestmark = pytest.mark.ros

ALL_MESSAGES = [
    pm.Cell, pm.PredatorState, pm.EvaderState, pm.WorldState, pm.Observation, pm.Sighting,
    pm.SightingArray, pm.EvaderAttributes, pm.AttributeArray, pm.TeamAssignment,
    pm.TeamAssignmentArray, pm.PredatorAction, pm.CaptureEvent,
]


def sample(msg_type):
    """A message of ``msg_type`` with every field set to a non-default value."""
    return {
        pm.Cell: lambda: pm.Cell(x=35, y=24),
        pm.PredatorState: lambda: pm.PredatorState(
            id=9, cell=pm.Cell(x=3, y=4), online=False, missed_ticks=3),
        pm.EvaderState: lambda: pm.EvaderState(id=2, type=4, cell=pm.Cell(x=1, y=2)),
        pm.WorldState: lambda: pm.WorldState(
            tick=17, width=36, height=25, captures=2, finished=True, censored=True,
            predators=[sample(pm.PredatorState)], evaders=[sample(pm.EvaderState)]),
        pm.Observation: lambda: pm.Observation(
            tick=5, predator_id=3, evaders=[sample(pm.EvaderState)]),
        pm.Sighting: lambda: pm.Sighting(
            evader_id=1, evader_type=3, cell=pm.Cell(x=7, y=8), tick=11),
        pm.SightingArray: lambda: pm.SightingArray(
            tick=11, predator_id=4, sightings=[sample(pm.Sighting)] * 2),
        pm.EvaderAttributes: lambda: pm.EvaderAttributes(
            evader_id=1, evader_type=2, force=-1.25, cab=0.5, eligibility=0.7,
            path_length=12, cost=13.5, busy=True),
        pm.AttributeArray: lambda: pm.AttributeArray(
            tick=3, predator_id=2, attributes=[sample(pm.EvaderAttributes)]),
        pm.TeamAssignment: lambda: pm.TeamAssignment(
            evader_id=3, evader_type=4, members=[0, 2, 5, 7], strategy="association",
            rule="a1^b2^e1 => c3^d2", support=0.35, confidence=0.72, formed_tick=40),
        pm.TeamAssignmentArray: lambda: pm.TeamAssignmentArray(
            tick=41, teams=[sample(pm.TeamAssignment)]),
        pm.PredatorAction: lambda: pm.PredatorAction(
            tick=41, predator_id=7, action=pm.PredatorAction.WEST, has_target=True,
            target=pm.Cell(x=4, y=4), team_evader_id=3),
        pm.CaptureEvent: lambda: pm.CaptureEvent(
            tick=99, evader_id=3, evader_type=4, cell=pm.Cell(x=4, y=5), rule=2,
            team=[0, 2, 5, 7], rewarded=[0, 2, 5, 7], reward=64.0,
            relocated_to=pm.Cell(x=30, y=20)),
    }[msg_type]()


@pytest.mark.parametrize("msg_type", ALL_MESSAGES, ids=lambda t: t.__name__)
def test_round_trip(msg_type):
    message = sample(msg_type)
    assert message != msg_type(), "the sample must differ from the default message"
    data = serialize_message(message)
    assert deserialize_message(data, msg_type) == message


@pytest.mark.parametrize("msg_type", ALL_MESSAGES, ids=lambda t: t.__name__)
def test_default_constructs_and_round_trips(msg_type):
    message = msg_type()
    assert deserialize_message(serialize_message(message), msg_type) == message


def test_action_constants_match_the_core():
    from pursuit_sim.grid import EAST, NORTH, SOUTH, STAY, WEST

    action = pm.PredatorAction
    assert (action.STAY, action.NORTH, action.EAST, action.SOUTH, action.WEST) == (
        STAY, NORTH, EAST, SOUTH, WEST)

