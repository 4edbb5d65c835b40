"""The cbr baseline's case base: past (situation, team, outcome) triples.

Kept apart from the cbr team former so that History can persist it in its own file
section ("cbr_cases") without importing the former. Our reading of Zhou, Hong &
Wang (2005): the paper we follow names the method but gives no detail.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Case:
    """One outcome of a cbr team.

    geometry: sorted path lengths of the nearest spare predators at formation,
    padded to a fixed length. pattern: the members' ranks (0 = nearest) in that
    nearest-first order, so a case transfers to other predator ids.
    ticks: ticks from formation to capture or dissolution.
    """

    evader_type: int
    geometry: tuple[float, ...]
    pattern: tuple[int, ...]
    success: bool
    ticks: int

    def to_dict(self) -> dict[str, object]:
        return {
            "evader_type": self.evader_type,
            "geometry": list(self.geometry),
            "pattern": list(self.pattern),
            "success": self.success,
            "ticks": self.ticks,
        }

    @classmethod
    def from_dict(cls, raw: object) -> Case:
        """Strict parse; raises ValueError with a short reason."""
        if not isinstance(raw, dict):
            raise ValueError("a case is not an object")
        expected = {"evader_type", "geometry", "pattern", "success", "ticks"}
        if set(raw) != expected:
            raise ValueError(f"a case has keys {sorted(raw)}, expected {sorted(expected)}")
        evader_type = _int(raw["evader_type"], "evader_type", 1)
        geometry = raw["geometry"]
        if not isinstance(geometry, list) or not all(_is_number(g) for g in geometry):
            raise ValueError("a case geometry is not a list of finite numbers")
        pattern = raw["pattern"]
        if not isinstance(pattern, list):
            raise ValueError("a case pattern is not a list")
        ranks = tuple(_int(p, "pattern rank", 0) for p in pattern)
        if not isinstance(raw["success"], bool):
            raise ValueError("a case success flag is not true/false")
        return cls(
            evader_type=evader_type,
            geometry=tuple(float(g) for g in geometry),
            pattern=ranks,
            success=raw["success"],
            ticks=_int(raw["ticks"], "ticks", 0),
        )


def _is_number(value: object) -> bool:
    return (
        isinstance(value, (int, float))
        and not isinstance(value, bool)
        and math.isfinite(value)
    )


def _int(value: object, name: str, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise ValueError(f"a case {name} is not an integer >= {low}")
    return value


class CaseBase:
    """Bounded list of cases, oldest dropped first; nearest-neighbour retrieval."""

    def __init__(self, max_cases: int = 500, cases: list[Case] | None = None) -> None:
        self.max_cases = max_cases
        self._cases: list[Case] = []
        for case in cases or []:
            self.add(case)

    def __len__(self) -> int:
        return len(self._cases)

    @property
    def cases(self) -> tuple[Case, ...]:
        return tuple(self._cases)

    def add(self, case: Case) -> None:
        self._cases.append(case)
        if len(self._cases) > self.max_cases:
            del self._cases[: len(self._cases) - self.max_cases]

    def nearest_success(self, evader_type: int, geometry: tuple[float, ...]) -> Case | None:
        """The successful case of this type with the closest geometry (Euclidean).

        Ties: fewer ticks to capture, then the most recent. Failed cases are kept
        as a record but never reused as a template.
        """
        best: tuple[float, int, int] | None = None
        chosen = None
        for index, case in enumerate(self._cases):
            if not case.success or case.evader_type != evader_type:
                continue
            if len(case.geometry) != len(geometry):
                continue
            distance = math.dist(case.geometry, geometry)
            key = (distance, case.ticks, -index)
            if best is None or key < best:
                best, chosen = key, case
        return chosen

    def to_list(self) -> list[dict[str, object]]:
        return [case.to_dict() for case in self._cases]

    @classmethod
    def from_list(cls, raw: object, max_cases: int = 500) -> CaseBase:
        if not isinstance(raw, list):
            raise ValueError("cbr_cases is not a list")
        return cls(max_cases, [Case.from_dict(item) for item in raw])
