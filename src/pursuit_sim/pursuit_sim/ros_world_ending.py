"""The world node's end of an episode: its summary, and stopping early on a signal.

Mixed into ``WorldNode`` (as ``WorldStartup`` and ``WorldFaults`` are). The summary path
is checked at start-up, so a run never plays an episode whose summary it cannot write;
at the end the summary is written before the final state goes out (that state makes
every other node exit). SIGINT and SIGTERM only set a flag (``request_stop``): the
episode ends at the next tick boundary, and a second signal stops at once.
"""

from __future__ import annotations

import signal
from pathlib import Path

from .atomic_file import unwritable
from .ros_parameters import ParameterError
from .summary import episode_summary, write_summary


class WorldEnding:
    """The summary and the early stop (the node's world, metrics and topics are the
    world's)."""

    @staticmethod
    def _new_summary_path(path: str) -> str:
        """Refused at start, not after the episode: a path holding a summary already (a
        run never overwrites one, e.g. an old run's params.yaml reused), or a folder
        nothing can be written into (the summary would be lost at the end)."""
        if not path:
            return path
        target = Path(path)
        if target.exists():
            raise ParameterError(f"parameter summary_path: {path} exists (a run never "
                                 "overwrites one); give a new path")
        reason = unwritable(target.parent)
        if reason:
            raise ParameterError(f"parameter summary_path: {reason}")
        return path

    def request_stop(self, why: str) -> None:
        """End the episode at the next tick boundary (SIGINT, SIGTERM): only a flag here,
        so it may come at any moment, inside a callback too."""
        if self.stop_requested is None:
            self.stop_requested = why
        else:
            self.stop_now = True

    def _finish_episode(self) -> None:
        self.phase = "finished"
        self.interrupted = not self.metrics.done
        self._end_time = self._now()
        # The summary first: the final state makes every other node exit, and a
        # launcher that sees one exit before summary.json exists counts it a death.
        summary = self.summary()
        if self.summary_path:
            write_summary(summary, self.summary_path)
        stamp = self._stamp()
        self.state_pub.publish(self._state_message(stamp, finished=True))
        self._publish_markers(stamp, force=True)
        rate = summary["ticks"] / max(summary["wall_seconds"] or 0.0, 1e-9)
        how = f"interrupted ({self.stop_requested})" if self.interrupted else "over"
        self.get_logger().info(
            f"episode {how} after {summary['ticks']} ticks ({rate:.0f} ticks/s): "
            f"{summary['n_captures']} captures, capture_time {summary['capture_time']}, "
            f"censored {summary['censored']}")
        self.finished = True

    def summary(self) -> dict:
        offline = [i for i, up in enumerate(self.world.online) if not up]
        dropped = dict(self.dropped)
        start = self._first_tick_time or self._started
        wall = (self._end_time or self._now()) - start
        summary = episode_summary(self.metrics, self.run_config, runner="ros",
                                  width=self.grid.width, dropped_messages=dropped,
                                  dropped_by_nodes=self.node_drops.counts,
                                  missed_actions=self.missed_actions,
                                  offline_predators=offline, faults=self.faults,
                                  fault_events=self.fault_events, wall_seconds=wall)
        if self.interrupted:  # only then: a full episode's summary keeps the common schema
            summary["interrupted"] = True
        return summary


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def stop_on_signals(node: WorldEnding) -> None:
    """From here on SIGINT and SIGTERM ask the world to end its episode
    (``request_stop``), in place of the nodes' common handling (``ros_signals``: stop at
    the next spin turn, which would leave the robots without a final state and the run
    without a summary) and of rclpy's, if installed (a KeyboardInterrupt raised inside
    whatever callback runs: "[FATAL] Exception in 'timers' callback"). The handler only
    sets a flag. A signal before this (during construction) still stops the node the
    common way: there is no episode yet."""
    import rclpy.signals

    rclpy.signals.uninstall_signal_handlers()
    for sig in STOP_SIGNALS:
        signal.signal(sig, lambda signum, _frame: node.request_stop(signal.Signals(signum).name))
