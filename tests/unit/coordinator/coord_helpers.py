"""Builders for coordinator tests: predators described by their bins.

`spec` strings such as "a1 b2 c3 d2 e1 f1" pick a value inside each bin, so a test
states the transaction it wants and the builder produces attributes plus a stub
history (Cre and Pro live in the coordinator's history, not in the broadcast).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pursuit_coordinator.attributes import EvaderInfo, PredatorAttributes
from pursuit_coordinator.discretise import reward_share

FORCE = {"a1": 1.0, "a2": -1.0}
CRE = {"b1": 0.95, "b2": 0.7, "b3": 0.3}
PRO = {"c1": 0.1, "c2": 0.45, "c3": 0.8}
REV = {"d1": -10.0, "d2": 100.0, "d3": 500.0}
ELI = {"e1": 0.8, "e2": 0.3}
BUSY = {"f1": False, "f2": True}


@dataclass
class StubHistory:
    """Satisfies scoring.HistoryView with fixed Cre and Pro per pair."""

    cre: dict[tuple[int, int], float] = field(default_factory=dict)
    pro: dict[tuple[int, int], float] = field(default_factory=dict)

    def credibility(self, predator_id: int, evader_id: int) -> float:
        return self.cre.get((predator_id, evader_id), 0.7)

    def capture_probability(self, predator_id: int, evader_id: int, tick: int) -> float:
        return self.pro.get((predator_id, evader_id), 0.0)


def evader(evader_id: int, evader_type: int, first_seen: int = 0) -> EvaderInfo:
    return EvaderInfo(evader_id, evader_type, (0, 0), first_seen)


def add_predator(
    attributes: dict,
    history: StubHistory,
    pid: int,
    target: EvaderInfo,
    spec: str,
    force: float | None = None,
    eli: float | None = None,
    rev: float | None = None,
    path_length: int = 5,
) -> None:
    """Register predator `pid` for `target` with the bins named in `spec`."""
    bins = {item[0]: item for item in spec.split()}
    assert sorted(bins) == list("abcdef"), spec
    rev_value = REV[bins["d"]] if rev is None else rev
    cost = reward_share(target.evader_type) - rev_value
    attributes[(pid, target.evader_id)] = PredatorAttributes(
        predator_id=pid,
        evader_id=target.evader_id,
        force=FORCE[bins["a"]] if force is None else force,
        cab=0.5,
        eli=ELI[bins["e"]] if eli is None else eli,
        path_length=path_length,
        cost=cost,
        busy=BUSY[bins["f"]],
    )
    history.cre[(pid, target.evader_id)] = CRE[bins["b"]]
    history.pro[(pid, target.evader_id)] = PRO[bins["c"]]


def build(target: EvaderInfo, specs: dict[int, str], attributes=None, history=None):
    """Attributes and stub history for predators {pid: spec} hunting `target`."""
    attributes = {} if attributes is None else attributes
    history = StubHistory() if history is None else history
    for pid, spec in specs.items():
        add_predator(attributes, history, pid, target, spec)
    return attributes, history


PAPER_A = "a1 b2 c3 d2 e1 f1"  # matches rule A: a1^b2^e1 => c3^d2


def paper_example_a() -> dict[int, str]:
    """12 predators, R = IV: a1^b2^e1 => c3^d2 has support 4/12, confidence 4/6.

    P0-P3 hold the whole rule; P4, P5 hold its antecedent only (low Pro, no profit);
    P6-P11 are pushed away, unreliable and ineligible.
    """
    specs = {pid: PAPER_A for pid in range(4)}
    specs.update({4: "a1 b2 c1 d1 e1 f1", 5: "a1 b2 c1 d1 e1 f1"})
    specs.update({pid: "a2 b3 c1 d1 e2 f1" for pid in range(6, 12)})
    return specs


def paper_example_bc() -> dict[int, str]:
    """12 predators, R = IV: rule B is uninteresting, rule C only frequent among the rest.

    P0-P4 hold B: a2^b2^e1 => c1^d1 (5/12, confidence 1): set aside in pass 1.
    P5-P7 hold C: a1^b1^e2 => c2^d2: 3/12 < 4/12 in pass 1, 3/7 >= 4/12 in pass 2.
    P8-P11 share a1^b3^e2 but split on c/d, so they make no rule; P10 pulls hardest
    (largest F, hence largest U) and fills the fourth slot.
    """
    specs = {pid: "a2 b2 c1 d1 e1 f1" for pid in range(5)}
    specs.update({pid: "a1 b1 c2 d2 e2 f1" for pid in range(5, 8)})
    specs.update({pid: "a1 b3 c3 d3 e2 f1" for pid in (8, 9)})
    specs.update({pid: "a1 b3 c1 d1 e2 f1" for pid in (10, 11)})
    return specs


def build_bc(target: EvaderInfo):
    """paper_example_bc with P10's force raised so it has the largest U_ij."""
    attributes, history = build(target, paper_example_bc())
    add_predator(attributes, history, 10, target, "a1 b3 c1 d1 e2 f1", force=3.0)
    return attributes, history
