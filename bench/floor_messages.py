"""The messages of ``bench_protocol_floor.py``: what each role sends, as rclpy messages,
as rosbags dataclasses (with rosbags' codec) or as bytes serialized once."""

from __future__ import annotations


def messages(n: int, payload: str):
    """The messages each role sends, as builders ``(robot, tick) -> message``; with
    ``raw``, the paper's messages serialized once (bytes: ticks are not filled in, the
    readers count messages instead of reading them); with ``rosbags``, rosbags'
    dataclasses of the same messages (``send`` serializes them)."""
    if payload == "rosbags":
        codec = _Rosbags()
        build = codec.build
    else:
        import pursuit_msgs.msg as kinds

        def build(name, **fields):
            return getattr(kinds, name)(**fields)
    m = 0 if payload == "empty" else 4

    def cell(x, y):
        return build("Cell", x=x, y=y)
    state = build("WorldState", width=36, height=25, topology="torus", predators=[
        build("PredatorState", id=i, cell=cell(i, i), online=True) for i in range(n)],
        evaders=[build("EvaderState", id=j, type=j + 1, cell=cell(j, 1)) for j in range(m)])
    seen = [build("EvaderState", id=0, type=1, cell=cell(1, 1))] if m else []
    sighting = [build("Sighting", evader_id=0, evader_type=1, cell=cell(1, 1))] if m else []
    attributes = [build("EvaderAttributes", evader_id=j, evader_type=j + 1, force=0.5,
                        cab=0.5, eligibility=0.5, path_length=4, cost=3.0)
                  for j in range(m)]
    teams = [build("TeamAssignment", evader_id=j, evader_type=j + 1,
                   members=list(range(j + 1)), strategy="association", rule="a1^b2 => c3",
                   support=0.5, confidence=0.7) for j in range(m)]
    make = {"observation": lambda i, t: build("Observation", tick=t, predator_id=i,
                                              evaders=seen),
            "sightings": lambda i, t: build("SightingArray", tick=t, predator_id=i,
                                            sightings=sighting),
            "attributes": lambda i, t: build("AttributeArray", tick=t, predator_id=i,
                                             attributes=attributes),
            "action": lambda i, t: build("PredatorAction", tick=t, predator_id=i),
            "teams": lambda relay, t: build("TeamAssignmentArray", tick=t, teams=teams,
                                            sightings=relay)}
    if payload == "raw":
        from rclpy.serialization import serialize_message

        relay = [make["sightings"](i, 0) for i in range(n)]
        wire = {k: serialize_message(v(0, 0)) for k, v in make.items() if k != "teams"}
        wire["teams"] = serialize_message(make["teams"](relay, 0))
        make = {k: _always(b) for k, b in wire.items()}
    return state, make, (codec if payload == "rosbags" else None)


class _Rosbags:
    """rosbags' CDR codec for pursuit_msgs: dataclasses built with every field (missing
    ones default as in rclpy, primitive sequences as numpy arrays), serialized to bytes,
    and decoded from a raw take. Each type's fields are read once."""

    def __init__(self):
        from pursuit_bringup.bag_io import build_typestore

        self.store = build_typestore()
        self._fields: dict[str, list] = {}

    def build(self, name: str, **fields):
        typename = name if "/" in name else f"pursuit_msgs/msg/{name}"
        specs = self._fields.get(typename) or self._specs(typename)
        for field, default, array in specs:
            if field not in fields:
                fields[field] = default()
            elif array is not None:
                fields[field] = array(fields[field])
        return self.store.types[typename](**fields)

    def _specs(self, typename: str) -> list:
        """(field, default factory, array maker for a primitive sequence) per field."""
        import numpy as np

        specs = []
        for field, (node, detail) in self.store.fielddefs[typename][1]:
            array = None
            if node.name == "NAME":
                default = (lambda n: lambda: self.build(n))(detail)
            elif node.name == "SEQUENCE" and detail[0][0].name == "BASE":
                dtype = np.dtype(detail[0][1][0] if detail[0][1][0] != "bool" else np.bool_)
                array = (lambda d: lambda values: np.array(values, dtype=d))(dtype)
                default = (lambda a: lambda: a([]))(array)
            elif node.name == "SEQUENCE":
                default = list
            else:
                value = {"string": "", "bool": False}.get(detail[0], 0)
                default = (lambda v: lambda: v)(value)
            specs.append((field, default, array))
        self._fields[typename] = specs
        return specs

    def encode(self, message) -> bytes:
        return bytes(self.store.serialize_cdr(message, message.__msgtype__))

    def decode(self, raw: bytes, kind):
        package = kind.__module__.split(".")[0]
        return self.store.deserialize_cdr(raw, f"{package}/msg/{kind.__name__}")


def _always(value):
    return lambda *_: value
