"""CPU per tick of every ROS node process, by callback (bench/bench_cpu_per_tick.py).

Python imports this module at start-up when its folder is first on PYTHONPATH. With
PURSUIT_CPU_ACCOUNT=<folder> set, it wraps the callbacks of every subscription and
timer that rclpy nodes create, sums the thread CPU time spent in each, and notes the
main thread's and the whole process's CPU time when a callback first sees a message of
tick A or later and of tick B or later (PURSUIT_CPU_TICKS="A,B", default "50,100").
At exit it writes <folder>/<pid>.json with the figures per tick between the two.
Without the variable it does nothing. Not part of the stack: a measuring tool, like a profiler.
"""

from __future__ import annotations

import atexit
import builtins
import collections
import json
import os
import sys
import time

FOLDER = os.environ.get("PURSUIT_CPU_ACCOUNT")


def _install() -> None:
    first, last = (int(v) for v in os.environ.get("PURSUIT_CPU_TICKS", "50,100").split(","))
    spent: collections.Counter = collections.Counter()
    calls: collections.Counter = collections.Counter()
    marks: dict[int, tuple] = {}
    argv = list(getattr(sys, "orig_argv", sys.argv))
    program = argv[argv.index("-m") + 1] if "-m" in argv else os.path.basename(sys.argv[0])
    name = " ".join([program.rsplit(".", 1)[-1]]
                    + [a for a in argv if a.startswith(("id:=", "--ids"))])

    def wrap(label: str, callback):
        def accounted(*args, **kwargs):
            tick = getattr(args[0], "tick", None) if args else None
            if isinstance(tick, int):  # the first message at or past each mark
                for mark in (first, last):
                    if tick >= mark and mark not in marks:
                        marks[mark] = (time.thread_time(), time.process_time(), dict(spent),
                                       dict(calls), tick)
            start = time.thread_time()
            try:
                return callback(*args, **kwargs)
            finally:
                spent[label] += time.thread_time() - start
                calls[label] += 1
        return accounted

    def patch(node_module) -> None:
        subscribe, timer = node_module.Node.create_subscription, node_module.Node.create_timer

        def create_subscription(self, kind, topic, callback, *args, **kwargs):
            return subscribe(self, kind, topic, wrap(f"sub {topic.rsplit('/', 1)[-1]}",
                                                     callback), *args, **kwargs)

        def create_timer(self, period, callback, *args, **kwargs):
            return timer(self, period, wrap(f"timer {period:g} s", callback), *args, **kwargs)

        node_module.Node.create_subscription = create_subscription
        node_module.Node.create_timer = create_timer

    original_import = builtins.__import__

    def watching_import(module, *args, **kwargs):
        loaded = original_import(module, *args, **kwargs)
        node_module = sys.modules.get("rclpy.node")
        if node_module is not None and hasattr(node_module, "Node"):
            builtins.__import__ = original_import  # patched once; imports cost nothing more
            patch(node_module)
        return loaded

    builtins.__import__ = watching_import

    @atexit.register
    def write() -> None:
        if first not in marks or last not in marks:
            return
        (t0, p0, s0, c0, k0), (t1, p1, s1, c1, k1) = marks[first], marks[last]
        ticks = max(1, k1 - k0)  # readers of the latest sample only may skip ticks
        out = {"name": name, "ticks": ticks,
               "main_thread_ms": (t1 - t0) * 1000 / ticks,
               "process_ms": (p1 - p0) * 1000 / ticks,
               "callbacks_ms": {k: (s1.get(k, 0) - s0.get(k, 0)) * 1000 / ticks for k in s1},
               "calls": {k: (c1.get(k, 0) - c0.get(k, 0)) / ticks for k in c1}}
        with open(os.path.join(FOLDER, f"{os.getpid()}.json"), "w") as f:
            json.dump(out, f)


if FOLDER:
    _install()
