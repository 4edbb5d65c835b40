"""Every constant of the coordinator, with the default of shared/spec/algorithm.md.

One frozen dataclass so that a ROS node (parameters) and a headless runner (config
file) build the same object and `validate()` rejects a bad value in one line.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

STRATEGIES = ("association", "random", "cbr", "hungarian")
ALGORITHMS = ("apriori", "fpgrowth")
SERVICE_ORDERS = ("reward_per_member", "first_seen", "evader_id")
UNINTERESTING_SCOPES = ("any", "former")


@dataclass(frozen=True)
class CoordinatorParams:
    """Coordinator constants; names follow the spec (section 3).

    Defaults marked "ours" are not in the paper or the spec; they are documented
    choices, kept as parameters so experiments can vary them.
    """

    strategy: str = "association"
    # k2 credibility: Cre += eps1 (1 - Cre) on capture, Cre -= eps2 Cre on failure.
    eps1: float = 0.1
    eps2: float = 0.2
    cre0: float = 0.7
    cre_min: float = 0.1
    cre_max: float = 0.99
    # k3 capture probability: "longest actual effect" T in ticks.
    effect_ticks: int = 500
    # k4 reward: Rew = kappa * R^3 / R.
    kappa: float = 20.0
    # k5 eligibility Eli = alpha Cab + beta (+beta spare, -beta busy); used by predators.
    alpha: float = 0.8
    beta: float = 0.2
    # Mining: minconfidence = max(confidence_floor, C).
    min_confidence: float = 0.5
    confidence_floor: float = 0.5
    algorithm: str = "apriori"
    # "former" (default): a rule is uninteresting when its consequent holds c1/d1
    # and its antecedent uses only k1, k2, k5 items, the paper's rule shape ("k1, k2,
    # k5 are the former attribute, k3, k4 the back attribute, k6 the reference").
    # "any": the consequent alone decides (the spec's sentence read literally); then
    # a rule such as f1 => c1 sets aside every spare predator.
    uninteresting_scope: str = "former"
    # False (default): step 3 before step 4, so a predator matched by an interesting
    # rule stays a candidate even if it also matches an uninteresting one. True: set
    # aside first (the paper's example B read literally). See association.py.
    set_aside_first: bool = False
    max_mining_passes: int = 8
    # Fill from predators set aside by uninteresting rules when the others run out
    # (ours: without it no team forms at cold start, when every Pro is 0 -> c1).
    fill_from_set_aside: bool = True
    # V = w1 Pro + w2 Rev_norm ; U = w3 F_norm + w4 Cre + w5 Eli  (weights: ours).
    w1: float = 0.5
    w2: float = 0.5
    w3: float = 1.0 / 3.0
    w4: float = 1.0 / 3.0
    w5: float = 1.0 / 3.0
    # Lifecycle (ours): a team is dismissed after this many ticks without capture.
    team_timeout: int = 300
    service_order: str = "reward_per_member"
    # Serve a later evader when an earlier one cannot be staffed (ours).
    skip_unfillable: bool = True
    # cbr baseline (ours, our reading of Zhou, Hong & Wang 2005).
    cbr_geometry_size: int = 6
    cbr_geometry_pad: float = 100.0
    cbr_invite_margin: int = 2
    cbr_life_base: float = 40.0
    cbr_life_per_step: float = 2.0
    cbr_life_decay: float = 1.0
    cbr_life_penalty: float = 10.0
    cbr_max_cases: int = 500

    def validate(self) -> CoordinatorParams:
        """Raise ValueError naming the first bad parameter and its allowed range."""
        for name, allowed in _CHOICES.items():
            if getattr(self, name) not in allowed:
                _fail(name, getattr(self, name), "one of " + ", ".join(allowed))
        for name, (low, high, low_open, high_open) in _RANGES.items():
            _check_range(name, getattr(self, name), low, high, low_open, high_open)
        for name in _POSITIVE_INTS:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                _fail(name, value, "an integer >= 1")
        if not isinstance(self.cbr_invite_margin, int) or self.cbr_invite_margin < 0:
            _fail("cbr_invite_margin", self.cbr_invite_margin, "an integer >= 0")
        for name in ("fill_from_set_aside", "skip_unfillable", "set_aside_first"):
            if not isinstance(getattr(self, name), bool):
                _fail(name, getattr(self, name), "true or false")
        if not self.cre_min < self.cre_max:
            _fail("cre_min", self.cre_min, f"below cre_max ({self.cre_max})")
        if not self.cre_min <= self.cre0 <= self.cre_max:
            _fail("cre0", self.cre0, f"[cre_min, cre_max] = [{self.cre_min}, {self.cre_max}]")
        if self.w1 + self.w2 <= 0 or self.w3 + self.w4 + self.w5 <= 0:
            _fail("w1..w5", (self.w1, self.w2, self.w3, self.w4, self.w5),
                  "w1 + w2 > 0 and w3 + w4 + w5 > 0")
        return self

    def as_dict(self) -> dict[str, object]:
        """Plain dict, e.g. to declare ROS parameters or write a run's config."""
        return asdict(self)

    @classmethod
    def from_dict(cls, values: dict[str, object]) -> CoordinatorParams:
        """Build and validate; an unknown key is an error, not silently ignored."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown coordinator parameter(s): {', '.join(unknown)}")
        return cls(**values).validate()


_CHOICES = {
    "strategy": STRATEGIES,
    "algorithm": ALGORITHMS,
    "service_order": SERVICE_ORDERS,
    "uninteresting_scope": UNINTERESTING_SCOPES,
}
# name: (low, high, low_open, high_open)
_RANGES = {
    "eps1": (0.0, 1.0, True, False),
    "eps2": (0.0, 1.0, True, True),
    "cre0": (0.0, 1.0, False, False),
    "cre_min": (0.0, 1.0, True, True),
    "cre_max": (0.0, 1.0, True, True),
    "kappa": (0.0, math.inf, True, True),
    "alpha": (0.0, 1.0, False, False),
    "beta": (0.0, 1.0, False, False),
    "min_confidence": (0.0, 1.0, False, False),
    "confidence_floor": (0.0, 1.0, False, False),
    "w1": (0.0, math.inf, False, True),
    "w2": (0.0, math.inf, False, True),
    "w3": (0.0, math.inf, False, True),
    "w4": (0.0, math.inf, False, True),
    "w5": (0.0, math.inf, False, True),
    "cbr_geometry_pad": (0.0, math.inf, True, True),
    "cbr_life_base": (0.0, math.inf, True, True),
    "cbr_life_per_step": (0.0, math.inf, False, True),
    "cbr_life_decay": (0.0, math.inf, True, True),
    "cbr_life_penalty": (0.0, math.inf, False, True),
}
_POSITIVE_INTS = (
    "effect_ticks", "max_mining_passes", "team_timeout", "cbr_geometry_size", "cbr_max_cases",
)


def _fail(name: str, value: object, allowed: str) -> None:
    raise ValueError(f"coordinator parameter {name}={value!r} out of range: must be {allowed}")


def _check_range(name, value, low, high, low_open, high_open) -> None:
    left = "(" if low_open else "["
    right = ")" if high_open else "]"
    allowed = f"a number in {left}{low}, {high}{right}"
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
        _fail(name, value, allowed)
    too_low = value <= low if low_open else value < low
    too_high = value >= high if high_open else value > high
    if too_low or too_high:
        _fail(name, value, allowed)
