"""Forecast c^: the cell an evader will occupy after its move this tick (spec 4).

'intelligent' replays the evader's own rule from ``pursuit_sim.capture_probability``:
when a predator is inside the evader's alert radius it takes the cell of least Pro_cap
(``best_cells``); a tie that the simulator breaks with its seeded stream is forecast as
the first tied cell in the fixed order (stay, N, E, S, W), so every robot forecasts the
same cell. With no predator in its radius the evader walks at random, which we forecast
as staying. 'random' is algorithm B's assumption (a random walk everywhere): the forecast
is the evader's current cell, the expected position of a symmetric walk.

The world moves evaders in id order before the predators, each avoiding every agent's
cell at that moment; so the forecaster does too: evader j avoids all predator cells, the
forecast cells of lower-id evaders and the last known cells of the others. The forecast
equals the world's move whenever the robots' memory is current (every evader seen this
tick) and the minimiser is unique; evaders nobody remembers cannot be avoided.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from pursuit_sim.capture_probability import DEFAULT_WEIGHTS, CaptureWeights, best_cells
from pursuit_sim.grid import Grid
from pursuit_sim.perception import SightTable

from .last_call import LastCall
from .memory import Sighting

_LAST_FORECAST: LastCall[dict[int, int]] = LastCall()


def predators_in_radius(sight: SightTable, evader_cell: int,
                        predator_cells: Iterable[int]) -> tuple[int, ...]:
    """The predator cells the evader at ``evader_cell`` perceives, sorted (the smaller
    of the two sets is scanned: at 512 robots the evader's sight is the smaller)."""
    seen = sight.visible_from(evader_cell)
    predators = predator_cells if isinstance(predator_cells, frozenset) \
        else frozenset(predator_cells)
    if len(seen) < len(predators):
        return tuple(sorted(c for c in seen if c in predators))
    return tuple(sorted(c for c in predators if c in seen))


def forecast_cell(grid: Grid, sight: SightTable, evader_cell: int, evader_type: int,
                  predator_cells: Iterable[int], occupied: Iterable[int] = (),
                  model: str = "intelligent",
                  weights: CaptureWeights = DEFAULT_WEIGHTS) -> int:
    """c^ for one evader; ``occupied`` are the other evaders' cells."""
    if model == "random":
        return evader_cell
    predators = frozenset(predator_cells)
    near = predators_in_radius(sight, evader_cell, predators)
    if not near:
        return evader_cell
    blocked = predators.union(occupied)
    return best_cells(grid, evader_cell, evader_type, near, blocked, weights)[0]


def forecast_all(grid: Grid, sight: SightTable, sightings: Sequence[Sighting],
                 predator_cells: Iterable[int], model: str = "intelligent",
                 weights: CaptureWeights = DEFAULT_WEIGHTS) -> dict[int, int]:
    """c^ for every remembered evader, in id order like the world moves them.

    Remembered for the next call with equal inputs (``last_call``): the robots of one
    process ask this with the same sightings and poses every tick."""
    predators = tuple(predator_cells)
    key = (grid, sight, tuple((s.evader_id, s.evader_type, s.cell) for s in sightings),
           predators, model, weights)
    return dict(_LAST_FORECAST.get(key, lambda: _forecast_all(grid, sight, sightings,
                                                              predators, model, weights)))


def _forecast_all(grid: Grid, sight: SightTable, sightings: Sequence[Sighting],
                  predators: tuple[int, ...], model: str,
                  weights: CaptureWeights) -> dict[int, int]:
    cells: dict[int, int] = {s.evader_id: s.cell for s in sightings}
    types: Mapping[int, int] = {s.evader_id: s.evader_type for s in sightings}
    out: dict[int, int] = {}
    at = frozenset(predators)  # once, not once per evader
    for eid in sorted(cells):
        occupied = [cell for other, cell in cells.items() if other != eid]
        out[eid] = forecast_cell(grid, sight, cells[eid], types[eid], at, occupied,
                                 model, weights)
        cells[eid] = out[eid]
    return out
