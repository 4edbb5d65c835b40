"""Greedy motion (spec section 4's baseline): one step along a shortest path.

Local avoidance follows the world's move rule (evaders first, then predators in id
order; a move into a cell occupied after earlier moves is refused): cells that will
surely still be occupied when this robot moves (evaders, higher-id predators) are
*hard*: never entered. Cells of lower-id predators are *soft*: they move first and may
leave, so entering is allowed but a free cell at the same distance is preferred.
Staying is always a candidate, so a step never increases the path length to the goal.

``capturing_step`` (ours, ``PredatorParams.capture_step``) overrides the step when a
single move completes a capture of any evader at its forecast cell.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence

from pursuit_sim.grid import ACTIONS, STAY, Grid


def step_towards(grid: Grid, cell: int, goal: int, hard: Collection[int] = (),
                 soft: Collection[int] = (), row: Sequence[int] | None = None) -> int:
    """The action that brings ``cell`` closest (by path) to ``goal``.

    Ranking: path distance of the reached cell, then not in ``soft``, then the lowest
    action number (so every robot computes the same step). ``row``: the path lengths
    from ``goal`` if the caller has them (``ExpectationMap.lengths_to``).
    """
    # Lengths to goal (symmetric), searched only around it: goals (a team's targets, a
    # searching robot's richest cell) change from tick to tick.
    if row is None:
        row = grid.near_rows[goal]
    best_action = STAY
    best_key = (row[cell], cell in soft)
    for action in ACTIONS[1:]:
        target = grid.target(cell, action)
        if target < 0 or target in hard:
            continue
        key = (row[target], target in soft)
        if key < best_key:
            best_action, best_key = action, key
    return best_action


def split_occupied(predator_id: int, predator_cells: Mapping[int, int],
                   evader_cells: Collection[int]) -> tuple[frozenset, frozenset]:
    """(hard, soft) cells for ``predator_id`` under the world's id-order move rule."""
    hard = set(evader_cells)
    soft = set()
    for pid, c in predator_cells.items():
        if pid > predator_id:
            hard.add(c)
        elif pid < predator_id:
            soft.add(c)
    return frozenset(hard), frozenset(soft - hard)


class PoseOrder:
    """The tick's predator cells by id, for ``split_occupied`` and "every other robot's
    cell" as membership tests: each robot of a process asks only ``in`` of them, for a
    few cells, where building the two sets cost up to 511 cells a robot (512 at scale).
    The lowest and highest robot id on a cell decide every answer."""

    def __init__(self, predator_cells: Mapping[int, int]):
        self._lowest: dict[int, int] = {}  # cell -> the lowest id on it
        self._highest: dict[int, int] = {}  # cell -> the highest id on it
        for pid, c in sorted(predator_cells.items()):
            self._lowest.setdefault(c, pid)
            self._highest[c] = pid

    def held(self, predator_id: int, evader_cells: frozenset[int]
             ) -> tuple[HardCells, SoftCells]:
        """``split_occupied(predator_id, predator_cells, evader_cells)`` as membership
        tests."""
        return (HardCells(self._highest, predator_id, evader_cells),
                SoftCells(self._lowest, self._highest, predator_id, evader_cells))

    def others_and(self, predator_id: int, extra: frozenset[int]) -> OtherCells:
        """Every other robot's cell and ``extra``, as a membership test."""
        return OtherCells(self._lowest, self._highest, predator_id, extra)


class HardCells:
    """``c in hard``: an evader's cell or a higher id's (``PoseOrder.held``)."""

    __slots__ = ("_highest", "_pid", "_evaders")

    def __init__(self, highest: Mapping[int, int], pid: int, evaders: frozenset[int]):
        self._highest, self._pid, self._evaders = highest, pid, evaders

    def __contains__(self, cell: object) -> bool:
        return cell in self._evaders or self._highest.get(cell, self._pid) > self._pid

    def __or__(self, soft: SoftCells) -> OtherCells:
        """``hard | soft``: every other robot's cell and the evaders' cells."""
        return soft.with_evaders()


class SoftCells:
    """``c in soft``: a lower id's cell that is not hard (``PoseOrder.held``)."""

    __slots__ = ("_lowest", "_highest", "_pid", "_evaders")

    def __init__(self, lowest: Mapping[int, int], highest: Mapping[int, int], pid: int,
                 evaders: frozenset[int]):
        self._lowest, self._highest, self._pid = lowest, highest, pid
        self._evaders = evaders

    def __contains__(self, cell: object) -> bool:
        pid = self._pid
        return (self._lowest.get(cell, pid) < pid and cell not in self._evaders
                and self._highest.get(cell, pid) <= pid)

    def with_evaders(self) -> OtherCells:
        return OtherCells(self._lowest, self._highest, self._pid, self._evaders)


class OtherCells:
    """``c in others | extra``: another robot's cell, or one of ``extra``."""

    __slots__ = ("_lowest", "_highest", "_pid", "_extra")

    def __init__(self, lowest: Mapping[int, int], highest: Mapping[int, int], pid: int,
                 extra: frozenset[int]):
        self._lowest, self._highest, self._pid, self._extra = lowest, highest, pid, extra

    def __contains__(self, cell: object) -> bool:
        pid = self._pid
        return (cell in self._extra or self._lowest.get(cell, pid) < pid
                or self._highest.get(cell, pid) > pid)


def capturing_step(grid: Grid, cell: int, evaders: Collection[tuple[int, int]],
                   others: Collection[int], hard: Collection[int] = ()) -> int | None:
    """An action after which an evader at its forecast cell is captured, else None.

    ``evaders`` are (forecast cell, type), ``others`` the other predators' cells (taken
    to stay). The step must add this robot to the evader's sides and complete rule 1 (R
    predators adjacent) or rule 2 (every free side a predator). First evader in the
    given order, then the lowest action.
    """
    for c_hat, kind in evaders:
        sides = grid.neighbours(c_hat)
        if cell in sides:
            continue
        held = [s for s in sides if s in others]
        for action in ACTIONS[1:]:
            target = grid.target(cell, action)
            if target < 0 or target in hard or target not in sides or target in others:
                continue
            if len(held) + 1 >= kind or len(held) + 1 == len(sides):
                return action
    return None


class CaptureIndex:
    """``capturing_step`` for every robot of a tick at once: which evader each free
    side cell would complete.

    ``capturing_step`` scans every evader for every robot (some 100 x 300 a tick at
    512 robots). Its answer depends on the robot only through its cell: a robot on a
    side of an evader skips it, so for the evaders it does consider its own cell is
    no side, and "held" and "not another predator's cell" read the same for every
    robot (given ``predator_cells``, all of them). So the sides that complete a capture
    are indexed once, side cell -> evader ranks, and a robot looks up its four moves.
    """

    def __init__(self, grid: Grid, evaders: Sequence[tuple[int, int]],
                 predator_cells: Collection[int]):
        self.grid = grid
        occupied = set(predator_cells)
        self.sides: list[tuple[int, ...]] = []
        self.completes: dict[int, list[int]] = {}  # free side cell -> evader ranks, ascending
        for rank, (c_hat, kind) in enumerate(evaders):
            sides = grid.neighbours(c_hat)
            self.sides.append(sides)
            held = sum(1 for s in sides if s in occupied)
            if held + 1 >= kind or held + 1 == len(sides):
                for s in sides:
                    if s not in occupied:
                        self.completes.setdefault(s, []).append(rank)

    def step(self, cell: int, hard: Collection[int] = ()) -> int | None:
        """``capturing_step(grid, cell, evaders, others, hard)`` for a robot on ``cell``
        (``others``: every other robot's cell, as in the index)."""
        best: tuple[int, int] | None = None  # (evader rank, action)
        for action in ACTIONS[1:]:
            target = self.grid.target(cell, action)
            if target < 0 or target in hard:
                continue
            for rank in self.completes.get(target, ()):
                if cell not in self.sides[rank]:
                    if best is None or rank < best[0]:
                        best = (rank, action)
                    break
        return None if best is None else best[1]
