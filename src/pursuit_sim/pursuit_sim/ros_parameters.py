"""Node parameters: declared read-only with the cores' defaults, coerced to their
types with one-line errors, checked against what the world publishes (settings every
node of a run must share), and the ones a process was given that no node declares.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import MISSING, fields, replace
from typing import Any

from rcl_interfaces.msg import ParameterDescriptor


# -- parameters ---------------------------------------------------------------------------
class ParameterError(ValueError):
    """A node parameter is missing, of the wrong type or out of range (one line)."""


def declare_dataclass(node, kind: type, skip: tuple[str, ...] = (),
                      overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """Declare one ROS parameter per field of the frozen dataclass ``kind``.

    Defaults come from the dataclass (the cores own them); read-only (``declare_value``).
    Parameters are dynamically typed so ``radius: 3`` in a YAML file is not refused for
    being an int; the value is coerced to the field's type here, and a value that does
    not fit raises a ParameterError naming it. Returns the values, ready for ``kind(**values)``.
    """
    overrides = overrides or {}
    values = {}
    for f in fields(kind):
        if f.name in skip:
            continue
        default = overrides.get(f.name, _default_of(f))
        descriptor = ParameterDescriptor(dynamic_typing=True, read_only=True,
                                         description=f"{kind.__name__}.{f.name}")
        declared = default if not isinstance(default, tuple) else list(default)
        if isinstance(declared, list) and not declared:
            declared = None  # an empty list has no ROS type; None leaves it unset
        value = node.declare_parameter(f.name, declared, descriptor).value
        values[f.name] = coerce(f.name, default, value)
    return values


def declare_value(node, name: str, default: Any, description: str = "") -> Any:
    """Declare one extra parameter (dynamically typed) and coerce it to the default's type.

    Every parameter of the stack is read once, when its node starts, so all are read-only:
    a later ``ros2 param set`` is refused instead of silently changing nothing."""
    descriptor = ParameterDescriptor(dynamic_typing=True, read_only=True,
                                     description=description)
    return coerce(name, default, node.declare_parameter(name, default, descriptor).value)


def _default_of(f) -> Any:
    if f.default is not MISSING:
        return f.default
    if f.default_factory is not MISSING:  # type: ignore[misc]
        return f.default_factory()  # type: ignore[misc]
    raise ParameterError(f"{f.name}: no default")


def coerce(name: str, default: Any, value: Any) -> Any:
    """``value`` as the type of ``default``; ParameterError if it cannot be."""
    if value is None:
        return default
    if isinstance(default, bool):
        if isinstance(value, bool):
            return value
    elif isinstance(default, int):
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    elif isinstance(default, float):
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return float(value)
    elif isinstance(default, str):
        if isinstance(value, str):
            return value
    elif isinstance(default, tuple):
        if isinstance(value, (list, tuple)) and all(
                isinstance(v, int) and not isinstance(v, bool) for v in value):
            return tuple(int(v) for v in value)
    else:
        return value
    kind = _KINDS.get(type(default), type(default).__name__)
    raise ParameterError(f"parameter {name} must be {kind}, got {value!r}")


_KINDS = {bool: "true or false", int: "an integer", float: "a number", str: "a string",
          tuple: "a list of integers"}


# -- agreeing with the world ----------------------------------------------------------------
def given_parameters(node) -> set[str]:
    """The parameters a node was given (``-p``, a params file, overrides), as opposed to
    those left at their defaults."""
    return set(getattr(node, "_parameter_overrides", {}))  # rclpy's


def world_section(text: str) -> dict | None:
    """The ``world`` section of the world's ``run_config`` message (JSON), or None when
    the message is not one (it is then dropped, not trusted)."""
    settings = run_settings(text)
    return None if settings is None else settings[1]


def run_settings(text: str, sections: tuple[str, ...] = (),
                 top: tuple[str, ...] = ()) -> tuple[dict, dict] | None:
    """(the world section, every name a node shares with the run) of the world's
    ``run_config`` message, or None when it is not one. The names are the world
    section's, those of ``sections`` (a node's own section, ``predator`` or
    ``coordinator``, which only the launcher's whole run configuration has) and the
    ``top``-level keys present (``motion``, ``policy_file``); where two sections name one
    value (``radius``) the world's counts."""
    try:
        data = json.loads(text)
    except (TypeError, ValueError):
        return None
    world = data.get("world") if isinstance(data, dict) else None
    if not isinstance(world, dict):
        return None
    shared: dict = {}
    for name in sections:
        section = data.get(name)
        if isinstance(section, dict):
            shared.update(section)
    shared.update({key: data[key] for key in top if key in data})
    shared.update(world)
    return world, shared


def agree(own: dict[str, Any], given: set[str], world: dict) -> tuple[dict[str, Any], list[str]]:
    """What a node must share with the world (``own``: name -> this node's value),
    settled against the world's ``run_config`` section ``world``: a value the node was
    given (``given``) must equal the world's, else a ParameterError naming both; a value
    left unset takes the world's. Returns the values to use and the names taken from the
    world. A name the world does not publish keeps the node's value."""
    values, adopted = dict(own), []
    for name, mine in own.items():
        if name not in world:
            continue
        try:
            theirs = coerce(name, mine, world[name])
        except ParameterError:
            theirs = world[name]
        if theirs == mine:
            continue
        if name in given:
            raise ParameterError(
                f"parameter {name} is {_ros_value(mine)} but the world's is "
                f"{_ros_value(theirs)}: every node of a run must agree (set -p "
                f"{name}:={_ros_value(theirs)}, or leave it unset to take the world's)")
        values[name] = theirs
        adopted.append(name)
    return values, adopted


def _ros_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def with_values(params, values: dict[str, Any]):
    """``params`` (a frozen dataclass with ``validate``) with each of its fields that
    ``values`` names set to that value; a set that does not fit is a ParameterError."""
    names = {f.name for f in fields(params)}
    return built(lambda: replace(params, **{k: v for k, v in values.items()
                                            if k in names}).validate())


def built(make: Callable[[], object]):
    """``make()``, a node's construction: a core's validation error there (ValueError,
    naming the field) is a bad parameter. Past construction a ValueError is a bug, and
    keeps its traceback."""
    try:
        made = make()
    except ParameterError:
        raise  # a node's own, worded already
    except ValueError as error:
        raise ParameterError(f"invalid parameter: {error}") from None
    return made


def unknown_parameters(*nodes) -> list[str]:
    """Parameters the nodes of one process were given (``-p``, a params file) that none
    of them declared. rclpy ignores them without a word, so a misspelt one (``sead``)
    would leave its default. (A process's nodes all get its ``-p`` values: a robot's
    parameter given to a group process is not the hub's mistake.)"""
    given = set().union(*(getattr(n, "_parameter_overrides", {}) for n in nodes))  # rclpy's
    return sorted(name for name in given if not any(n.has_parameter(name) for n in nodes))


def warn_unknown_parameters(*nodes) -> None:
    unknown = unknown_parameters(*nodes)
    if unknown:
        own = sorted(set().union(*(n._parameters for n in nodes)))
        nodes[0].get_logger().warning(
            f"ignoring parameter(s) no node here has: {', '.join(unknown)} "
            f"(theirs: {', '.join(own)})")
