"""Plain values exchanged between predators, the coordinator and its callers.

Frozen dataclasses with no ROS types, so the ROS node and the headless runner share
them and tests can build them by hand.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)  # slotted: one per robot and evader, every tick
class PredatorAttributes:
    """What predator `predator_id` broadcasts about evader `evader_id` (spec section 3).

    force: k1, F_ij, the component along P_i -> E_j of the potential-field force.
    cab: Cab_ij = 1 - pathlen/diameter, the predator's ability in [0, 1].
    eli: k5, Eli_ij = alpha Cab_ij + beta, clipped to [0, 1].
    path_length: shortest-path length in cells from the predator to the evader.
    cost: Cos_ij, the predator's own cost terms (steps, communication, penalties).
    busy: k6, the predator's own report of its load (True = busy, False = spare).
    """

    predator_id: int
    evader_id: int
    force: float
    cab: float
    eli: float
    path_length: int
    cost: float
    busy: bool


@dataclass(frozen=True)
class EvaderInfo:
    """A sighted evader: id, type R in 1..4 (predators needed), last seen cell."""

    evader_id: int
    evader_type: int
    cell: tuple[int, int]
    first_seen_tick: int


@dataclass(frozen=True)
class Team:
    """A published pursuit team CG(E_j).

    rule: for 'association' the strongest rule that picked members (with "+fill<k>"
    when k members were filled by U_ij, or "fill" alone); for baselines a short tag.
    support/confidence: of that rule (0.0 when none).
    """

    evader_id: int
    evader_type: int
    members: tuple[int, ...]
    strategy: str
    rule: str
    support: float
    confidence: float
    formed_tick: int


@dataclass(frozen=True, slots=True)  # slotted: one per pooled robot and waiting evader
class PairFeatures:
    """The six attribute values of one transaction of D_Ej, before discretisation.

    force, eli and busy come from the predator's broadcast; cre and pro from the
    coordinator's history; rev = Rew - Cos computed by the coordinator.
    """

    predator_id: int
    evader_id: int
    force: float
    cre: float
    pro: float
    rev: float
    eli: float
    busy: bool
    path_length: int = 0
