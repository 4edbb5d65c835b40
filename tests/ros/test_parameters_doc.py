"""docs/parameters.md lists every parameter each node declares, with its default (so the
table cannot drift from the code), and the example parameters file starts a consistent
graph through rcl's own parser (the one ``--params-file`` uses)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
import rclpy
import yaml
from rclpy.context import Context
from rclpy.parameter import Parameter

from pursuit_bringup.recorder_node import Recorder
from pursuit_coordinator.coordinator_node import CoordinatorNode
from pursuit_predator.predator_node import PredatorNode
from pursuit_sim.ros_parameters import unknown_parameters
from pursuit_sim.world_node import WorldNode

pytestmark = pytest.mark.ros

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "parameters.md"
EXAMPLE = ROOT / "src" / "pursuit_bringup" / "config" / "pursuit_params.yaml"
RCLPY_OWN = {"use_sim_time", "start_type_description_service"}
ROW = re.compile(r"^\| `([a-z0-9_]+)` \| (`[^`]*`|unset) \|")


def documented() -> dict[str, dict[str, object]]:
    """{executable: {name: default}} of the doc's tables (``unset``: None)."""
    tables: dict[str, dict[str, object]] = {}
    current = None
    for line in DOC.read_text(encoding="utf-8").splitlines():
        heading = re.match(r"^## (\w+) ", line)
        if heading:
            current = tables.setdefault(heading.group(1), {})
            continue
        row = ROW.match(line)
        if row and current is not None:
            cell = row.group(2)
            current[row.group(1)] = None if cell == "unset" else yaml.safe_load(cell[1:-1])
    return tables


def declared(node) -> dict[str, object]:
    return {name: p.value for name, p in node._parameters.items() if name not in RCLPY_OWN}


def same(doc, code) -> bool:
    if isinstance(code, float) and isinstance(doc, int | float) and not isinstance(doc, bool):
        return math.isclose(doc, code, rel_tol=1e-3)
    return doc == code


def test_the_doc_lists_every_declared_parameter_with_its_default(ros_context, tmp_path):
    nodes = {"world_node": WorldNode(context=ros_context),
             "coordinator_node": CoordinatorNode(context=ros_context),
             "predator_node": PredatorNode(context=ros_context,
                                           parameter_overrides=[Parameter("id", value=0)]),
             "recorder_node": Recorder(context=ros_context, parameter_overrides=[
                 Parameter("output", value=str(tmp_path / "bag"))])}
    try:
        tables = documented()
        for executable, node in nodes.items():
            code, doc = declared(node), tables.get(executable, {})
            assert sorted(code) == sorted(doc), (executable, set(code) ^ set(doc))
            overridden = {"predator_node": {"id": -1}, "recorder_node": {"output": ""}}
            code.update(overridden.get(executable, {}))
            wrong = {n: (doc[n], v) for n, v in code.items() if not same(doc[n], v)}
            assert not wrong, (executable, wrong)
    finally:
        for node in nodes.values():
            node.destroy_node()


def test_every_node_script_help_points_at_the_doc():
    import subprocess

    for script in ("world.sh", "coordinator.sh", "predator.sh", "recorder.sh",
                   "predator_group.sh"):
        result = subprocess.run([str(ROOT / "scripts" / script), "--help"], capture_output=True,
                                text=True, timeout=60, check=False)
        assert result.returncode == 0, (script, result.stderr)
        assert "docs/parameters.md" in result.stdout, (script, result.stdout)
    group = subprocess.run([str(ROOT / "scripts" / "predator_group.sh"), "--help"],
                           capture_output=True, text=True, timeout=60, check=False).stdout
    assert "--ros-args" in group and "robots_per_process" in group, group


def test_the_example_params_file_starts_a_consistent_graph():
    """Through rcl's parser (``--params-file``), as the scripts pass it: every node gets
    its values, none is a name no node has, and the robots and coordinator agree with
    the world (they take its seed and size)."""
    assert yaml.safe_load(EXAMPLE.read_text(encoding="utf-8"))  # plain YAML too
    context = Context()
    rclpy.init(context=context, args=["--ros-args", "--params-file", str(EXAMPLE)])
    try:
        world = WorldNode(context=context, namespace="/pursuit")
        coordinator = CoordinatorNode(context=context, namespace="/pursuit")
        robot = PredatorNode(context=context, namespace="/pursuit/predator_1",
                             parameter_overrides=[Parameter("id", value=1)])
        nodes = [world, coordinator, robot]
        try:
            assert (world.config.n_predators, world.config.seed, world.config.width) == (2, 4, 12)
            assert coordinator.params.strategy == "association" and robot.motion == "joint"
            assert [unknown_parameters(n) for n in nodes] == [[], [], []]
            from rclpy.executors import SingleThreadedExecutor
            from ros_helpers import spin_until

            executor = SingleThreadedExecutor(context=context)
            for node in nodes:
                executor.add_node(node)
            assert spin_until(executor, lambda: coordinator.agreed and robot.agreed, 20.0)
            assert coordinator.seed == 4 and robot.expected_predators == 2
            assert coordinator.refusal is None and robot.refusal is None
            executor.shutdown()
        finally:
            for node in nodes:
                node.destroy_node()
    finally:
        context.try_shutdown()
