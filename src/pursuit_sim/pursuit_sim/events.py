"""Plain records the world hands out: its state, one tick's result, one capture.

Frozen and made of tuples/ints/floats only, so nodes can turn them into messages and
the recorder/metrics can keep them without copying.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class WorldState:
    """Snapshot of the world after ``tick`` ticks (0: the initial configuration)."""

    tick: int
    predator_cells: tuple[int, ...]
    evader_cells: tuple[int, ...]
    evader_types: tuple[int, ...]
    online: tuple[bool, ...]


@dataclass(frozen=True)
class CaptureEvent:
    """One capture: who, where, by which rule, who was paid, and where it reappears.

    ``rule`` is 1 (>= R predators adjacent) or 2 (no free side, >= 1 predator adjacent);
    when both hold, 1. ``team`` are the predators that share ``reward``: the assigned
    team if there was one, else the adjacent predators. ``first_seen`` is the tick of
    the first sighting of this evader since it was (re)placed, None if never seen.
    """

    tick: int
    evader_id: int
    evader_type: int
    cell: int
    rule: int
    adjacent: tuple[int, ...]
    team: tuple[int, ...]
    assigned: bool
    reward: float
    share: float
    first_seen: int | None
    relocated_to: int

    @property
    def ticks_since_sighting(self) -> int | None:
        return None if self.first_seen is None else self.tick - self.first_seen

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["team"] = list(self.team)
        out["adjacent"] = list(self.adjacent)
        out["ticks_since_sighting"] = self.ticks_since_sighting
        return out


@dataclass(frozen=True)
class TickResult:
    """What one ``World.step`` did; the cells are the state at the end of the tick.

    ``invalid`` are predators whose action was not a legal move (obstacle, off a
    bounded grid, not an action); ``refused`` are agents whose legal move met an
    occupied cell (``("evader"|"predator", id)``); ``predator_moves`` counts predators
    that changed cell; ``evader_modes`` is "intelligent" or "random" per evader.
    """

    tick: int
    predator_cells: tuple[int, ...]
    evader_cells: tuple[int, ...]
    captures: tuple[CaptureEvent, ...]
    invalid: tuple[int, ...]
    refused: tuple[tuple[str, int], ...]
    predator_moves: int
    evader_modes: tuple[str, ...]
