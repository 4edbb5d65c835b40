"""Table states for the two learners (spec section 4, state "ours").

Our reading of the paper's state, which it leaves unspecified: per member, the path
distance to its target (buckets 0..4, 4 meaning "4 or more") and a progress mask (for each
of the 4 moves: not allowed, brings it closer to its target by path, or not); per team,
the free-neighbour count of c^. The spec's 7 x 7 target offset is replaced by the path
distance and mask: an offset ignores obstacles, so a learner on offsets must relearn
every obstacle layout, while the mask makes "step along a shortest path" one feature.

The factored learner's per-member state adds the number of other members within one
step of their targets (0..3): the part of the team's progress a member needs to time
its own closing in. The joint learner sees every member's features directly.

The prior (our choice): an unvisited state-action starts at ``base`` minus the member's
path distance after the move, so an untrained table acts like greedy motion. ``base``
is pessimistic, -step_cost / (1 - gamma), the value of a chase that never ends: an
action tried once is then worth more than an untried one unless it proved worse, so
learning refines greedy motion instead of thrashing through every untried move (with
an optimistic prior near 0 it did: every episode ran to its tick limit).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pursuit_sim.grid import ACTIONS, STAY, Grid

from .situation import N_ACTIONS, MemberView, TeamSituation

DIST_BUCKETS = 5
MASK_VALUES = 3 ** (N_ACTIONS - 1)
BLOCKED, CLOSER, NOT_CLOSER = 0, 1, 2
MAX_CLOSE_OTHERS = 3
FREE_SIDES = 5
N_MEMBER_STATES = DIST_BUCKETS * MASK_VALUES * FREE_SIDES * (MAX_CLOSE_OTHERS + 1)

MemberFeature = tuple[int, int]  # (distance bucket, progress mask)


def member_feature(grid: Grid, member: MemberView) -> MemberFeature:
    row = grid.distance_rows
    d = row[member.cell][member.target]
    mask = 0
    for j, action in enumerate(ACTIONS[1:]):
        dest = member.moves[action]
        if dest < 0:
            code = BLOCKED
        elif row[dest][member.target] < d:
            code = CLOSER
        else:
            code = NOT_CLOSER
        mask += code * 3 ** j
    return min(d, DIST_BUCKETS - 1), mask


def team_features(grid: Grid, situation: TeamSituation) -> list[MemberFeature]:
    return [member_feature(grid, m) for m in situation.members]


def mask_code(mask: int, action: int) -> int:
    """The progress code of ``action`` (1..4) in a mask."""
    return (mask // 3 ** (action - 1)) % 3


def prior(feature: MemberFeature, base: float = 0.0) -> np.ndarray:
    """Prior values of the 5 moves: ``base`` minus the path distance after the move."""
    d, mask = feature
    values = np.empty(N_ACTIONS)
    values[STAY] = base - d
    for action in ACTIONS[1:]:
        code = mask_code(mask, action)
        values[action] = base - (d - 1 if code == CLOSER else d + 1)
    return values


def factored_states(features: Sequence[MemberFeature], free: int) -> list[int]:
    """Per-member state indices of the factored learner's shared table."""
    close = [d <= 1 for d, _ in features]
    total_close = sum(close)
    states = []
    for (d, mask), mine in zip(features, close, strict=True):
        others = min(total_close - int(mine), MAX_CLOSE_OTHERS)
        states.append(((d * MASK_VALUES + mask) * FREE_SIDES + free)
                      * (MAX_CLOSE_OTHERS + 1) + others)
    return states


def joint_state(features: Sequence[MemberFeature], free: int) -> str:
    """The joint learner's state key: c^'s free sides, then each member's features in
    id order (a string, so it is also the key in a policy file)."""
    return f"{free}|" + ",".join(f"{d}.{m}" for d, m in features)


def joint_features(key: str) -> list[MemberFeature]:
    """Inverse of ``joint_state``; ValueError for a key it did not make."""
    free, sep, members = key.partition("|")
    try:
        pairs = [p.split(".") for p in members.split(",")]
        features = [(int(d), int(m)) for d, m in pairs]
    except ValueError:
        features = []
    if (not sep or not free.isdigit() or not features
            or any(not (0 <= d < DIST_BUCKETS and 0 <= m < MASK_VALUES) for d, m in features)):
        raise ValueError(f"not a joint state: {key[:40]!r}")
    return features
