"""Team building steps 1-6 on the paper's examples and on conflicts between evaders."""

import dataclasses

import pytest
from coord_helpers import (
    StubHistory,
    add_predator,
    build,
    build_bc,
    evader,
    paper_example_a,
)
from hypothesis import given, settings
from hypothesis import strategies as st

from pursuit_coordinator.association import AssociationTeamFormer, form_association
from pursuit_coordinator.mining import classify
from pursuit_coordinator.params import CoordinatorParams

pytestmark = pytest.mark.unit

PARAMS = CoordinatorParams()


def _form(evaders, attributes, history, available, params=PARAMS):
    return form_association(0, evaders, attributes, set(available), history, params)


def test_paper_example_a_yields_the_matching_predators():
    target = evader(0, 4)
    attributes, history = build(target, paper_example_a())
    result = _form([target], attributes, history, range(12))
    (team,) = result.teams
    assert team.members == (0, 1, 2, 3)
    assert team.evader_type == 4 and team.strategy == "association"
    assert team.confidence == pytest.approx(4 / 6)
    assert team.support == pytest.approx(4 / 12)
    assert "+fill" not in team.rule
    mined = {r.text: r for r in result.minings[0].passes[0]}
    assert mined["a1^b2^e1 => c3^d2"].support == pytest.approx(4 / 12)


def test_candidates_beyond_r_ranked_by_v():
    # P4 and P5 hold rule A's antecedent too; they lose on V = w1 Pro + w2 Rev.
    target = evader(0, 4)
    attributes, history = build(target, paper_example_a())
    mining = _form([target], attributes, history, range(12)).minings[0]
    assert [c.predator_id for c in mining.claims] == [0, 1, 2, 3, 4, 5]
    # Raise P5's Pro and Rev above the others: it now takes a place.
    add_predator(attributes, history, 5, target, "a1 b2 c3 d2 e1 f1", rev=199.0)
    history.pro[(5, 0)] = 0.95
    (team,) = _form([target], attributes, history, range(12)).teams
    assert 5 in team.members and len(team.members) == 4


def test_spare_preferred_over_busy():
    target = evader(0, 4)
    specs = paper_example_a()
    specs[0] = specs[1] = "a1 b2 c3 d2 e1 f2"  # best V, but busy
    attributes, history = build(target, specs)
    (team,) = _form([target], attributes, history, range(12)).teams
    assert team.members == (2, 3, 4, 5)


def test_uninteresting_rule_sets_predators_aside_and_mining_repeats():
    target = evader(0, 4)
    attributes, history = build_bc(target)
    result = _form([target], attributes, history, range(12))
    mining = result.minings[0]
    assert mining.set_aside == frozenset(range(5))
    assert len(mining.passes) == 2
    first_interesting, first_uninteresting = classify(mining.passes[0])
    assert first_interesting == []
    assert any(r.text == "a2^b2^e1 => c1^d1" for r in first_uninteresting)
    second = {r.text: r for r in mining.passes[1]}
    rule_c = second["a1^b1^e2 => c2^d2"]
    assert rule_c.support == pytest.approx(3 / 7)  # same 4/12 threshold over the 7 left
    assert [c.predator_id for c in mining.claims] == [5, 6, 7]
    (team,) = result.teams
    assert team.members == (5, 6, 7, 10)
    assert team.rule.endswith("+fill1")


def test_fill_by_largest_u():
    target = evader(0, 4)
    attributes, history = build_bc(target)
    add_predator(attributes, history, 11, target, "a1 b3 c1 d1 e2 f1", force=5.0)
    (team,) = _form([target], attributes, history, range(12)).teams
    assert team.members == (5, 6, 7, 11)
    # Credibility counts in U too (w4): P8 becomes the most credible of the rest.
    history.cre[(8, 0)] = 0.99
    add_predator(attributes, history, 11, target, "a1 b3 c1 d1 e2 f1")
    add_predator(attributes, history, 10, target, "a1 b3 c1 d1 e2 f1")
    (team,) = _form([target], attributes, history, range(12)).teams
    assert team.members == (5, 6, 7, 8)


def test_no_rules_at_all_fills_by_u_only():
    target = evader(0, 2)
    specs = {0: "a1 b1 c1 d1 e1 f1", 1: "a2 b2 c2 d2 e2 f2", 2: "a1 b3 c3 d3 e2 f1"}
    attributes, history = build(target, specs)
    for pid, force in [(0, 0.0), (1, 9.0), (2, 4.0)]:
        add_predator(attributes, history, pid, target, specs[pid], force=force)
    # support 2/3: no pair of distinct transactions share an item pair, so no rule.
    (team,) = _form([target], attributes, history, range(3)).teams
    assert team.rule == "fill"
    u = {0: 0 + 0.95 + 0.8, 1: 1.0 + 0.7 + 0.3, 2: 4 / 9 + 0.3 + 0.3}
    assert set(team.members) == set(sorted(u, key=u.get, reverse=True)[:2])


def test_set_aside_first_reads_example_b_literally():
    target = evader(0, 4)
    attributes, history = build_bc(target)
    for pid in range(5):  # the paper's B: a2^b2^e1 => c1^d2
        add_predator(attributes, history, pid, target, "a2 b2 c1 d2 e1 f1")
    default = _form([target], attributes, history, range(12)).teams[0]
    assert set(default.members) <= set(range(5))  # a2 => d2 is interesting too
    literal = dataclasses.replace(PARAMS, set_aside_first=True)
    (team,) = _form([target], attributes, history, range(12), literal).teams
    assert team.members == (5, 6, 7, 10)


def _two_evaders(e2_extra_holders):
    """E1 (id 1) and E2 (id 2), both R = 2; P4 fits both."""
    e1, e2 = evader(1, 2), evader(2, 2)
    attributes, history = {}, StubHistory()
    good1, bad = "a1 b2 c3 d2 e1 f1", "a2 b3 c1 d1 e2 f1"
    for pid in (0, 1, 4):
        add_predator(attributes, history, pid, e1, good1, rev=190.0 if pid == 4 else None)
    add_predator(attributes, history, 2, e1, "a1 b2 c1 d1 e1 f1")  # E1's rule: 3/4
    for pid in (3, 5):
        add_predator(attributes, history, pid, e1, bad)
    for pid in (3, 4, 5):
        add_predator(attributes, history, pid, e2, "a1 b1 c2 d3 e1 f1")
    for pid in (0, 1, 2):
        spec = "a1 b1 c1 d1 e1 f1" if pid in e2_extra_holders else bad
        add_predator(attributes, history, pid, e2, spec)
    return [e1, e2], attributes, history


def test_predator_fitting_two_teams_joins_higher_confidence():
    evaders, attributes, history = _two_evaders(e2_extra_holders=())
    result = _form(evaders, attributes, history, range(6))
    teams = {t.evader_id: t for t in result.teams}
    assert teams[2].confidence == pytest.approx(1.0)
    assert teams[1].confidence == pytest.approx(0.75)
    assert 4 in teams[2].members
    assert teams[1].members == (0, 1)


def test_predator_joins_e1_when_its_rule_is_stronger():
    evaders, attributes, history = _two_evaders(e2_extra_holders=(0, 1))  # E2's rule: 3/5
    result = _form(evaders, attributes, history, range(6))
    teams = {t.evader_id: t for t in result.teams}
    assert teams[2].confidence == pytest.approx(0.6)
    assert teams[1].members == (0, 4)
    assert teams[2].members == (3, 5)


def test_evaders_wait_when_predators_are_scarce():
    big, small = evader(0, 4), evader(1, 1)
    attributes, history = build(big, {p: "a1 b2 c3 d2 e1 f1" for p in range(3)})
    build(small, {p: "a1 b2 c3 d2 e1 f1" for p in range(3)}, attributes, history)
    result = _form([big, small], attributes, history, range(3))
    assert [t.evader_id for t in result.teams] == [1]
    assert result.waiting == (0,)
    strict = dataclasses.replace(PARAMS, skip_unfillable=False)
    result = _form([big, small], attributes, history, range(3), strict)
    assert result.teams == () and result.waiting == (0, 1)


@pytest.mark.parametrize(("order", "served"), [("reward_per_member", 2), ("evader_id", 1)])
def test_service_order(order, served):
    four, two = evader(2, 4), evader(1, 2)
    specs = {p: "a1 b2 c3 d2 e1 f1" for p in range(5)}
    attributes, history = build(four, specs)
    build(two, specs, attributes, history)
    params = dataclasses.replace(PARAMS, service_order=order)
    result = _form([two, four], attributes, history, range(5), params)
    assert [t.evader_id for t in result.teams] == [served]


def test_predators_without_broadcast_are_not_used():
    target = evader(0, 2)
    attributes, history = build(target, {0: "a1 b2 c3 d2 e1 f1", 1: "a1 b2 c3 d2 e1 f1"})
    assert _form([target], attributes, history, range(5)).teams[0].members == (0, 1)
    attributes.pop((1, 0))
    result = _form([target], attributes, history, range(5))
    assert result.teams == () and result.waiting == (0,)


def test_former_wrapper_keeps_last_round():
    target = evader(0, 4)
    attributes, history = build(target, paper_example_a())
    former = AssociationTeamFormer(PARAMS, None)
    teams = former.form(3, [target], attributes, set(range(12)), history)
    assert teams[0].formed_tick == 3 and former.last_round.teams == tuple(teams)


SPEC = st.tuples(
    st.sampled_from(["a1", "a2"]), st.sampled_from(["b1", "b2", "b3"]),
    st.sampled_from(["c1", "c2", "c3"]), st.sampled_from(["d1", "d2", "d3"]),
    st.sampled_from(["e1", "e2"]), st.sampled_from(["f1", "f2"]),
).map(" ".join)


@settings(max_examples=30, deadline=None)
@given(
    st.dictionaries(st.integers(0, 30), SPEC, min_size=1, max_size=14),
    st.lists(st.integers(1, 4), min_size=1, max_size=4),
    st.sampled_from(["apriori", "fpgrowth"]),
)
def test_teams_are_valid_and_deterministic(specs, types, algorithm):
    evaders = [evader(10 + j, r) for j, r in enumerate(types)]
    attributes, history = {}, StubHistory()
    for target in evaders:
        build(target, specs, attributes, history)
    params = dataclasses.replace(PARAMS, algorithm=algorithm)
    result = _form(evaders, attributes, history, specs, params)
    used = [m for t in result.teams for m in t.members]
    assert len(used) == len(set(used)) and set(used) <= set(specs)
    assert all(len(t.members) == t.evader_type for t in result.teams)
    assert sum(t.evader_type for t in result.teams) <= len(specs)
    shuffled = dict(reversed(list(attributes.items())))
    again = _form(list(reversed(evaders)), shuffled, history, set(reversed(list(specs))), params)
    assert again.teams == result.teams
    if algorithm == "fpgrowth":
        other = _form(evaders, attributes, history, specs, PARAMS)
        assert other.teams == result.teams
