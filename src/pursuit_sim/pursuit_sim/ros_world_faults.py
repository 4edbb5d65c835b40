"""The world node's side of faults: dead, stalled and restarted robots and coordinator.

Mixed into ``WorldNode`` (kept apart so the tick logic stays readable). Three signals:

- missed ticks (``offline_after`` in a row, the protocol's own timeout): a robot that is
  alive but never answers in time goes offline;
- DDS liveliness of every watched writer (``WATCHED_QOS``): a robot whose ``action``
  writer is gone (process killed: one lease later; node destroyed: at once) is no
  longer waited for in the open tick and is marked offline when the tick closes; the
  coordinator's ``teams`` writer gone means ticks stop waiting for teams and keep the
  last ones, until a new coordinator's writer appears;
- DDS deadline events (a watched writer silent for ``DEADLINE`` s): counted as stalls.

A robot marked offline rejoins when it answers an open tick again (a restarted process
with the same id that has caught up, or a slow one that recovered): it is marked
online at the next tick boundary, so no tick changes its expected senders halfway.
Every event is counted (``faults``) and listed with its tick and its wall time from
tick 0 (``fault_events``); both go into summary.json as transport fields.
"""

from __future__ import annotations

from collections import Counter

from rclpy.event_handler import SubscriptionEventCallbacks

from .protocol import BACK, LOST, Liveness

COORDINATOR_KEY = "coordinator"


class WorldFaults:
    """Fault bookkeeping of the world node (expects ``self.world``, ``self.actions``,
    ``self.teams_inbox``, ``self.missed`` and ``self.get_logger``)."""

    def _init_faults(self) -> None:
        self.liveness = Liveness()
        self.faults: Counter = Counter()
        self.fault_events: list[dict] = []
        self._rejoining: set[int] = set()

    def _watch(self, key) -> SubscriptionEventCallbacks:
        """Liveliness and deadline callbacks for one watched subscription."""
        return SubscriptionEventCallbacks(
            liveliness=lambda info: self._on_liveliness(key, info.alive_count),
            deadline=lambda info: self._on_deadline(key))

    def _event(self, kind: str, who) -> None:
        self.faults[kind] += 1
        since = self._now() - (self._first_tick_time or self._started)
        self.fault_events.append({"tick": int(self.world.tick), "event": kind, "who": who,
                                  "wall": round(since, 3)})

    def _on_liveliness(self, key, alive_count: int) -> None:
        change = self.liveness.update(key, alive_count)
        if change is None:
            return
        name = "the coordinator" if key == COORDINATOR_KEY else f"predator {key}"
        self._event(f"liveliness_{change}", key)
        self.get_logger().warning(f"tick {self.world.tick}: {name}'s writer is "
                                  f"{'gone' if change == LOST else 'alive again'}")
        if change == LOST and self.phase == "acting":
            if key == COORDINATOR_KEY:
                self.teams_inbox.stop_waiting_for(0)
            else:
                self.actions.stop_waiting_for(key)
            self._maybe_step()
        if change == BACK and key == COORDINATOR_KEY:
            self.get_logger().info("a coordinator is back: teams are awaited from the next tick")

    def _on_deadline(self, key) -> None:
        self.faults["deadline_missed"] += 1

    def _coordinator_expected(self) -> bool:
        return self.expect_coordinator and not self.liveness.lost(COORDINATOR_KEY)

    def _note_offline_answer(self, predator_id: int, tick: int) -> None:
        """An action from a robot marked offline, for the open tick: it is back."""
        if (not self.world.online[predator_id] and tick == self.actions.tick
                and not self.liveness.lost(predator_id)):
            self._rejoining.add(predator_id)

    def _rejoin(self) -> None:
        """At a tick boundary: robots that answered while offline are online again."""
        for i in sorted(self._rejoining):
            self.world.set_online(i, True)
            self.missed.answered(i)
            self._event("rejoined", i)
            self.node_drops.renewed(f"predator_{i}")  # maybe a new process, counting anew
            self.get_logger().info(f"tick {self.world.tick}: predator {i} rejoined")
        self._rejoining.clear()

    def _expected_robots(self) -> list[int]:
        return [i for i, up in enumerate(self.world.online) if up and not self.liveness.lost(i)]

    def _mark_lost_offline(self) -> None:
        """When a tick closes: online robots whose writer is gone and who did not answer
        are offline now (without waiting for ``offline_after`` missed ticks)."""
        for i, up in enumerate(self.world.online):
            if up and self.liveness.lost(i) and i not in self.actions.items:
                self.world.set_online(i, False)
                self._event("offline", i)
                self.get_logger().warning(f"tick {self.world.tick}: predator {i} offline "
                                          f"(its writer is gone)")
