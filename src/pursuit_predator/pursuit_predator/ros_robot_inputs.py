"""A robot's inputs other than the world state: checked, then into the tick's inboxes.

Mixed into ``PredatorNode`` (as ``RobotAgreement`` is). Every message is checked
against the run's sizes (``pursuit_sim.validation``) before it reaches the core; one
that names an unknown robot or evader, or a tick from the past or the future, is
dropped and counted (``DropLog``), never a crash. The first world state must fit the
robot's parameters, or the robot refuses in one line (``refuse``).
"""

from __future__ import annotations

from pursuit_msgs.msg import Observation, SightingArray, TeamAssignmentArray, WorldState

from pursuit_sim.ros_interface import from_cell, refuse, teams_from_message
from pursuit_sim.ros_parameters import ParameterError
from pursuit_sim.validation import (
    MAX_CELLS,
    Limits,
    check_observation,
    check_sightings,
    check_teams,
    check_world_state,
    observation_tick,
)

from .memory import Sighting as CoreSighting

COORDINATOR = 0  # the one sender of the teams inbox


class RobotInputs:
    """The checks and inboxes (the node's brain, limits and inboxes are the robot's)."""

    def _matches_world(self, message: WorldState) -> bool:
        """The first state must fit this robot's parameters (else a one-line parameter
        error, noted for the spin loop: ``refuse``; the world's run_config has settled
        them before, so this catches only a world whose state contradicts it); every later one
        is checked against the run and dropped if it does not fit (a foreign or corrupt
        message must not stop the robot)."""
        if self.limits is not None:
            invalid = check_world_state(message, self.limits, self.brain.grid.topology)
            if invalid:
                self._drop("invalid", invalid)
            return not invalid
        grid = self.brain.grid
        if message.topology != grid.topology:
            refuse(self, ParameterError(
                f"parameter topology is {grid.topology} but the world's is "
                f"{message.topology}; set -p topology:={message.topology}"))
            return False
        if (message.width, message.height) != (grid.width, grid.height):
            self._drop("invalid", "world state size differs from the map")
            return False
        if len(message.predators) != self.expected_predators:
            refuse(self, ParameterError(
                f"parameter n_predators is {self.expected_predators} but the world's is "
                f"{len(message.predators)}; set -p n_predators:={len(message.predators)}"))
            return False
        self.n_predators, self.n_evaders = len(message.predators), len(message.evaders)
        limits = Limits(self.n_predators, self.n_evaders, grid.width, grid.height)
        invalid = check_world_state(message, limits, grid.topology)
        if invalid:
            self._drop("invalid", invalid)
            return False
        self.limits = limits
        return True

    def _on_observation(self, message: Observation) -> None:
        invalid = check_observation(message, self.predator_id, self._limits())
        reason = "invalid" if invalid else observation_tick(
            message.tick, None if self.state is None else self.state.tick, self.observations)
        if reason:
            self._drop(reason, invalid or f"observation for tick {message.tick}")
            return
        self.observations = {t: m for t, m in self.observations.items() if t >= message.tick - 1}
        self.observations[message.tick] = message
        self._try_sense()

    def _limits(self) -> Limits:
        """The run's sizes once the first state is in; before it, what the robot knows
        (its parameters and, once built, the map; any evader id)."""
        if self.limits is not None:
            return self.limits
        side = (self.brain.grid.width, self.brain.grid.height) if self.brain else (
            MAX_CELLS, MAX_CELLS)
        return Limits(self.expected_predators, 0, *side)

    def _on_sightings(self, message: SightingArray) -> None:
        if self.brain is None:
            return
        invalid = check_sightings(message, self._limits())
        if invalid:
            self._drop("invalid", invalid)
            return
        if message.predator_id == self.predator_id:
            return  # our own, taken when we sensed (read back from the shared topic)
        sightings = self._core_sightings(message)
        reason = self.sightings.offer(message.tick, message.predator_id, sightings,
                                      lambda s: 0 <= s < self.expected_predators)
        if reason:
            self._drop(reason, f"sightings for tick {message.tick} from {message.predator_id}")
        self._try_act()

    def _core_sightings(self, message: SightingArray) -> list[CoreSighting]:
        """A checked message's sightings as the core's values."""
        width, height = self.brain.grid.width, self.brain.grid.height
        return [CoreSighting(s.evader_id, s.evader_type, from_cell(s.cell, width, height),
                             s.tick, message.predator_id) for s in message.sightings]

    def _on_teams(self, message: TeamAssignmentArray) -> None:
        invalid = check_teams(message, self._limits())
        if invalid:
            self._drop("invalid", invalid)
            return
        teams = teams_from_message(message)
        reason = self.teams_inbox.offer(message.tick, COORDINATOR, teams, lambda s: True)
        if reason:  # a stale, future or repeated relay brings no sightings either
            self._drop(reason, f"teams for tick {message.tick}")
            return
        for relayed in message.sightings:
            if relayed.tick != message.tick:  # only this tick's sightings ride along
                self._drop("future" if relayed.tick > message.tick else "stale",
                           f"relayed sightings of tick {relayed.tick} in teams({message.tick})")
                continue
            self._on_sightings(relayed)  # ours is skipped: it went in when we sensed
        self._try_act()
