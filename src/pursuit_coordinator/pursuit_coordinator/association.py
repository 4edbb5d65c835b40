"""Team building by association rules: steps 1-6 of spec section 3, one round.

For each evader waiting for a team (in service order, only those a full team can be
reserved for):

1. mine D_Ej (minsupport = R/|D_Ej|, minconfidence = max(0.5, C));
2-3. interesting rules, strongest first, make candidates: the predators whose
   transaction holds the antecedent; within one rule spare before busy, then larger
   V_ij; a predator matched by several rules ranks by the first (strongest);
4. predators matching an uninteresting rule's antecedent (among those not already
   candidates) are set aside; mining repeats over the rest with the same fractions
   (the paper keeps minsupport 4/12 when it mines the 8 left, which lets its rule C
   at 3 of 8 be frequent); it stops once R candidates are found, nothing new is set
   aside, or max_mining_passes is reached;
5. short teams are filled by the largest U_ij from predators nobody holds: first
   those not set aside, then (fill_from_set_aside) the set-aside ones;
6. a team is published only when it reaches R; otherwise the evader waits and its
   predators go back to the pool.

Why step 3 before step 4 by default (set_aside_first=False): confidence of X => d2 is
never below that of X => c1^d2, so whenever an uninteresting rule with a partly good
consequent exists, an interesting rule with the same antecedent exists too; and Pro
is in c1 for most predators most of the time (C_s / C_a >= 0.3 needs a predator that
keeps capturing the same evader), so X => c1 holds for almost every X. Set-aside
first would then empty nearly every D_Ej and leave all choices to U_ij. So, by
default, uninteresting rules set aside the predators whose antecedent reaches no good
consequent with minconfidence (e.g. X => c1^d1: low probability and no profit).
set_aside_first=True reads the paper's example literally (its B: a2^b2^e1 => c1^d2
excludes B's predators, although a2^b2^e1 => d2 is interesting).

Conflicts between evaders (our reading of "joins the one whose rule has the higher
confidence"): predators propose to evaders in order of their rule confidence (ties:
service order), evaders keep their best R by the step-3 order: deferred acceptance,
so a predator rejected by a full team still joins its next-best evader.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from .attributes import EvaderInfo, PairFeatures, PredatorAttributes, Team
from .base import TeamFormer
from .mining import (
    Rule,
    classify,
    mine_team_rules,
    thresholds,
)
from .params import CoordinatorParams
from .sample import as_sample_set
from .scoring import (
    HistoryView,
    admit,
    in_service_order,
    sample_set,
    u_scores,
    v_scores,
)

STRATEGY = "association"


@dataclass(frozen=True)
class Claim:
    """A predator matched by an interesting rule for one evader."""

    predator_id: int
    evader_id: int
    rule: Rule
    rank: tuple  # (pass, rule index, busy, -V_ij, predator id): smaller is better


@dataclass(frozen=True)
class EvaderMining:
    """Steps 1-4 for one evader: ordered claims, set-aside predators, rules per pass."""

    evader: EvaderInfo
    claims: tuple[Claim, ...]
    set_aside: frozenset[int]
    passes: tuple[tuple[Rule, ...], ...]


@dataclass(frozen=True)
class AssociationRound:
    """The published teams plus what led to them (for tests, logs and analysis)."""

    teams: tuple[Team, ...]
    minings: tuple[EvaderMining, ...]
    waiting: tuple[int, ...]


def mine_evader(
    evader: EvaderInfo, sample: Mapping[int, PairFeatures], params: CoordinatorParams
) -> EvaderMining:
    """Steps 1-4 over D_Ej (`sample`)."""
    need = evader.evader_type
    if len(sample) < need:
        return EvaderMining(evader, (), frozenset(), ())
    min_sup, min_conf = thresholds(
        need, len(sample), params.min_confidence, params.confidence_floor
    )
    sample = as_sample_set(sample)
    items = sample.transactions
    v = v_scores(sample, params)
    rest = list(sample.pids)
    claims: dict[int, Claim] = {}
    set_aside: set[int] = set()
    passes: list[tuple[Rule, ...]] = []
    for pass_no in range(params.max_mining_passes):
        scope = params.uninteresting_scope
        rules = mine_team_rules([items[p] for p in rest], min_sup, min_conf,
                                params.algorithm, scope)
        passes.append(tuple(rules))
        interesting, uninteresting = classify(rules, params.uninteresting_scope)
        newly: set[int] = set()
        if params.set_aside_first:
            newly = _matching(rest, items, uninteresting)
            rest = [p for p in rest if p not in newly]
        for index, rule in enumerate(interesting):
            for pid in rest:
                if pid not in claims and rule.matches(items[pid]):
                    rank = (pass_no, index, sample.busy_of(pid), -v[pid], pid)
                    claims[pid] = Claim(pid, evader.evader_id, rule, rank)
        rest = [p for p in rest if p not in claims]
        if not params.set_aside_first:
            newly = _matching(rest, items, uninteresting)
            rest = [p for p in rest if p not in newly]
        set_aside |= newly
        if len(claims) >= need or not newly or not rest:
            break
    ordered = tuple(sorted(claims.values(), key=lambda c: c.rank))
    return EvaderMining(evader, ordered, frozenset(set_aside), tuple(passes))


def _matching(pids: Sequence[int], items: Mapping[int, frozenset[str]], rules) -> set[int]:
    """Predators whose transaction holds the antecedent of any of `rules`."""
    return {p for p in pids if any(r.matches(items[p]) for r in rules)}


def resolve_conflicts(
    minings: Sequence[EvaderMining],
) -> dict[int, list[Claim]]:
    """Deferred acceptance: evader id -> kept claims (at most R, in rank order).

    `minings` must be in service order; it breaks confidence ties between evaders.
    """
    service = {m.evader.evader_id: i for i, m in enumerate(minings)}
    capacity = {m.evader.evader_id: m.evader.evader_type for m in minings}
    prefs: dict[int, list[Claim]] = {}
    for mining in minings:
        for claim in mining.claims:
            prefs.setdefault(claim.predator_id, []).append(claim)
    for pid in prefs:
        prefs[pid].sort(key=lambda c: (-round(c.rule.confidence, 12), service[c.evader_id]))
    held: dict[int, list[Claim]] = {eid: [] for eid in service}
    next_choice = dict.fromkeys(prefs, 0)
    free = deque(sorted(prefs))
    while free:
        pid = free.popleft()
        if next_choice[pid] >= len(prefs[pid]):
            continue
        claim = prefs[pid][next_choice[pid]]
        next_choice[pid] += 1
        kept = held[claim.evader_id]
        kept.append(claim)
        kept.sort(key=lambda c: c.rank)
        if len(kept) > capacity[claim.evader_id]:
            free.append(kept.pop().predator_id)
    return held


def fill_order(
    sample: Mapping[int, PairFeatures],
    free: set[int],
    set_aside: frozenset[int],
    params: CoordinatorParams,
) -> list[int]:
    """Step 5: free predators of D_Ej by U_ij desc, set-aside ones last (or never)."""
    u = u_scores(sample, params)
    pool = [p for p in sample if p in free]
    if not params.fill_from_set_aside:
        pool = [p for p in pool if p not in set_aside]
    return sorted(pool, key=lambda p: (p in set_aside, -u[p], p))


def make_team(evader: EvaderInfo, kept: Sequence[Claim], filled: Sequence[int], tick: int) -> Team:
    """Step 6: the published CG(E_j), tagged with its strongest rule."""
    members = tuple(sorted([c.predator_id for c in kept] + list(filled)))
    if kept:
        rule = kept[0].rule
        text = rule.text + (f" +fill{len(filled)}" if filled else "")
        support, confidence = rule.support, rule.confidence
    else:
        text, support, confidence = "fill", 0.0, 0.0
    return Team(evader.evader_id, evader.evader_type, members, STRATEGY, text,
                support, confidence, tick)


def form_association(
    tick: int,
    evaders: Sequence[EvaderInfo],
    attributes: Mapping[tuple[int, int], PredatorAttributes],
    available: set[int],
    history: HistoryView,
    params: CoordinatorParams,
) -> AssociationRound:
    """One round of steps 1-6 for every waiting evader."""
    ordered = in_service_order(evaders, params.service_order)
    admitted = admit(ordered, len(available), params.skip_unfillable)
    samples = {
        e.evader_id: sample_set(e, attributes, available, history, tick, params) for e in admitted
    }
    minings = [mine_evader(e, samples[e.evader_id], params) for e in admitted]
    held = resolve_conflicts(minings)
    free = set(available) - {c.predator_id for kept in held.values() for c in kept}
    teams, waiting = [], [e.evader_id for e in ordered if e not in admitted]
    for mining in minings:
        evader = mining.evader
        kept = held[evader.evader_id]
        short = evader.evader_type - len(kept)
        filled = fill_order(samples[evader.evader_id], free, mining.set_aside, params)[:short]
        if len(kept) + len(filled) < evader.evader_type:
            waiting.append(evader.evader_id)
            free |= {c.predator_id for c in kept}
            continue
        free -= set(filled)
        teams.append(make_team(evader, kept, filled, tick))
    return AssociationRound(tuple(teams), tuple(minings), tuple(sorted(waiting)))


class AssociationTeamFormer(TeamFormer):
    """Strategy 'association': the paper's method; keeps the last round for inspection."""

    name = STRATEGY

    def __init__(self, params: CoordinatorParams, rng) -> None:
        super().__init__(params, rng)
        self.last_round: AssociationRound | None = None

    def form(self, tick, evaders, attributes, available, history) -> list[Team]:
        self.last_round = form_association(
            tick, evaders, attributes, set(available), history, self.params
        )
        return sorted(self.last_round.teams, key=lambda t: t.evader_id)
