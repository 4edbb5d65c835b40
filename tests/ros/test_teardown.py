"""A finished process never hangs in DDS teardown: ``teardown`` exits after its bound,
and the launcher stops every process before closing its own node, whose close is
bounded too (Fast DDS can deadlock there: eProsima/Fast-DDS#6502)."""

from __future__ import annotations

import threading
import time

import pytest

from pursuit_bringup.launch_pursuit import _close_within
from pursuit_sim.ros_interface import teardown

pytestmark = pytest.mark.ros


def test_steps_run_in_order_and_nothing_exits():
    done, exits = [], []
    teardown("node", 0, lambda: done.append("destroy"), lambda: done.append("shutdown"),
             seconds=0.1, exit_now=exits.append)
    time.sleep(0.3)  # past the bound: a watchdog left running would have fired
    assert done == ["destroy", "shutdown"] and exits == []


def test_a_stuck_step_exits_with_the_status_after_the_bound(capsys):
    stuck, exits = threading.Event(), []

    def destroy() -> None:  # stands for destroy_node deadlocked in Fast DDS
        stuck.wait(2.0)

    def exit_now(status: int) -> None:
        exits.append(status)
        stuck.set()  # a real os._exit never returns; the stand-in lets the step end

    start = time.monotonic()
    teardown("predator_node", 2, destroy, seconds=0.2, exit_now=exit_now)
    assert exits == [2] and time.monotonic() - start < 1.5
    assert "predator_node: DDS teardown not done after 0.2 s" in capsys.readouterr().err


def test_a_failing_step_still_cancels_the_watchdog():
    exits = []
    with pytest.raises(RuntimeError, match="boom"):
        teardown("node", 0, lambda: (_ for _ in ()).throw(RuntimeError("boom")),
                 seconds=0.1, exit_now=exits.append)
    time.sleep(0.3)
    assert exits == []


def test_the_launchers_close_is_waited_for_a_bounded_time(capsys):
    assert _close_within(lambda: None, 1.0) is True
    release = threading.Event()
    start = time.monotonic()
    assert _close_within(lambda: release.wait(5.0), 0.2) is False
    assert time.monotonic() - start < 1.0
    release.set()
    assert "progress line's DDS teardown not done after 0.2 s" in capsys.readouterr().err


def test_the_launcher_stops_every_process_before_its_own_node_closes():
    from pursuit_bringup.launch_pursuit import _stop_everything

    calls, release = [], threading.Event()

    class Group:
        def stop_all(self) -> None:
            calls.append("stop_all")

    class StuckProgress:
        def close(self) -> None:  # the progress node's teardown, deadlocked
            calls.append("close")
            release.wait(5.0)

    assert _stop_everything(Group(), StuckProgress(), seconds=0.2) is False
    assert calls == ["stop_all", "close"]
    release.set()
