"""The predator node's side of faults: a dead or restarted coordinator.

Mixed into ``PredatorNode``. The robot watches the coordinator's ``teams`` writer
(DDS liveliness and deadline, ``WATCHED_QOS``). While it is alive the robot waits for
teams(t), which also relay every robot's sightings(t). Once it is gone (a killed
process is noticed one lease later), the robot stops waiting for teams in the open
tick, keeps its last teams, and reads the other robots' sightings from the shared
topic itself, as it does when run without a coordinator; so each tick costs no timeout
and every robot still merges every robot's sightings. When a coordinator's writer is
alive again (a restarted coordinator) the robot waits for teams from its next tick on
and leaves the shared topic. Every change is counted in ``faults``.
"""

from __future__ import annotations

from collections import Counter

from pursuit_msgs.msg import SightingArray
from rclpy.event_handler import SubscriptionEventCallbacks

from pursuit_sim.protocol import BACK, LOST, Liveness
from pursuit_sim.ros_interface import fan_in_qos

COORDINATOR = 0  # the one sender of the teams inbox
COORDINATOR_KEY = "coordinator"


class PredatorFaults:
    """Coordinator-loss handling (expects ``self.teams_inbox``, ``self.topics``,
    ``self.expect_coordinator``, ``self._on_sightings`` and ``self._try_act``)."""

    def _init_faults(self) -> None:
        self.liveness = Liveness()
        self.faults: Counter = Counter()
        self._direct_sub = None

    def _watch_coordinator(self) -> SubscriptionEventCallbacks:
        return SubscriptionEventCallbacks(
            liveliness=lambda info: self._on_coordinator_liveliness(info.alive_count),
            deadline=lambda info: self.faults.update(["deadline_missed"]))

    def _coordinator_alive(self) -> bool:
        return self.expect_coordinator and not self.liveness.lost(COORDINATOR_KEY)

    def _reads_sightings_directly(self) -> bool:
        return not self._coordinator_alive()

    def _on_coordinator_liveliness(self, alive_count: int) -> None:
        change = self.liveness.update(COORDINATOR_KEY, alive_count)
        if change is None:
            return
        self.faults[f"coordinator_{change}"] += 1
        if change == LOST:
            self.get_logger().warning("the coordinator's writer is gone: keeping the last "
                                      "teams and reading the robots' sightings directly")
            self._direct_sightings(True)
            self.teams_inbox.stop_waiting_for(COORDINATOR)
            self._try_act()
        elif change == BACK:  # the open tick goes on as it started (see _try_sense)
            self.get_logger().info("a coordinator is back: waiting for its teams from the "
                                   "next tick")

    def _direct_sightings(self, on: bool) -> None:
        """Subscribe to (or leave) the shared sightings topic; a new subscription gets
        the writers' recent history (transient_local), this tick's sightings included."""
        if on and self._direct_sub is None:
            self._direct_sub = self.create_subscription(
                SightingArray, self.topics.sightings, self._on_sightings,
                fan_in_qos(self.expected_predators))
        elif not on and self._direct_sub is not None and self.expect_coordinator:
            self.destroy_subscription(self._direct_sub)
            self._direct_sub = None
