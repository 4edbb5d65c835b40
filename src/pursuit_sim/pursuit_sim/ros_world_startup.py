"""The world node's start-up: tick 0 waits until the whole graph is there.

Mixed into ``WorldNode`` (as ``WorldFaults`` is). Tick 0 waits for every robot's
``action`` writer and ``observation`` reader, the coordinator's ``teams`` writer and
enough ``world_state`` readers (one a robot process and the coordinator), the recorder
when asked (``wait_for_recorder``), then ``start_grace``; past ``startup_timeout`` it
starts without what is missing and names it. Meanwhile it looks for what would spoil
the run: another world on the domain (refused: its robots would answer both), and a
robot id with two ``action`` writers (named: two robots started with one id).
"""

from __future__ import annotations

import os

from .ros_interface import refuse
from .ros_parameters import ParameterError


class WorldStartup:
    """Discovery before tick 0 (the node's topics, config and timers are the world's)."""

    def _graph_ready(self) -> bool:
        return not self._missing_from_graph()

    def _missing_from_graph(self) -> list[str]:
        """What tick 0 still waits for, in words (empty: nothing): the start-up timeout
        names it, since "robots not all discovered" sent users after the wrong node."""
        t = self.topics
        silent = [i for i in range(self.config.n_predators)
                  if self.count_publishers(t.action(i)) < 1
                  or self.obs_pubs[i].get_subscription_count() < 1]
        missing = [f"robot(s) {_id_list(silent)}"] if silent else []
        if self.wait_for_recorder and not self._recorder_ready():
            missing.append("the recorder (wait_for_recorder)")
        if not self.expect_coordinator:
            return missing
        if self.count_publishers(t.teams) < 1:
            missing.append("the coordinator (no teams publisher; or expect_coordinator:=false)")
        processes = -(-self.config.n_predators // self.robots_per_process)
        readers = processes + 1  # every robot process and the coordinator
        have = self.state_pub.get_subscription_count()
        if have < readers and not silent:
            missing.append(f"world_state readers: {have} of {readers} (one a robot process, "
                           f"robots_per_process={self.robots_per_process}, and the "
                           "coordinator)")
        return missing

    def _recorder_ready(self) -> bool:
        """The recorder subscribes to every topic of the run (per-robot ones as they
        appear); a short episode could end before it has, so the world waits."""
        t = self.topics
        wanted = {t.map, t.world_state, t.captures, t.markers, t.sightings,
                  self._run_config_topic}
        wanted |= {t.action(i) for i in range(self.config.n_predators)}
        wanted |= {t.observation(i) for i in range(self.config.n_predators)}
        if self.expect_coordinator:
            wanted |= {t.teams, t.attributes}
        try:
            listened = self.get_subscriber_names_and_types_by_node(
                "recorder", t.prefix or "/")
        except Exception:  # the recorder is not in the graph (yet)
            return False
        return wanted <= {name for name, _ in listened}

    def _wait_for_graph(self) -> None:
        now = self._now()
        self._name_twin_robots()
        if self._another_world():
            return
        if not self._graph_ready():
            self._ready_since = None
            if now - self._started > self.startup_timeout:
                self.get_logger().error(
                    f"not discovered within startup_timeout={self.startup_timeout:g} s: "
                    f"{'; '.join(self._missing_from_graph())}; starting without them")
                self._begin_tick()
            return
        if self._ready_since is None:
            self._ready_since = now
        elif now - self._ready_since >= self.start_grace:
            self.get_logger().info("every robot discovered; tick 0")
            self._begin_tick()

    def _another_world(self) -> bool:
        """Two worlds on one domain: refused in one line (``run_pursuit.sh`` checks this
        before it starts anything; a world started by hand did not)."""
        topic = self.topics.world_state
        if self.count_publishers(topic) <= 1:
            return False
        domain = os.environ.get("ROS_DOMAIN_ID") or "0"
        refuse(self, ParameterError(
            f"another world publishes {topic} on ROS_DOMAIN_ID {domain}: two pursuits on "
            "one host need two ROS_DOMAIN_IDs (or another prefix)"))
        return True

    def _name_twin_robots(self) -> None:
        """A robot id with two ``action`` writers, said once per id: the world takes the
        first action a tick and drops the other as a duplicate, so the run goes on, but
        two robots believe they are robot i."""
        named = self.__dict__.setdefault("twins_named", set())
        for i in range(self.config.n_predators):
            writers = self.count_publishers(self.topics.action(i))
            if writers > 1 and i not in named:
                named.add(i)
                self.get_logger().error(f"predator {i}'s action has {writers} writers: two "
                                        f"robots started with id {i}?")


def _id_list(ids: list[int]) -> str:
    return ", ".join(map(str, ids))
