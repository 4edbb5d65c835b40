"""One robot's parameters: a frozen dataclass with the spec's defaults.

Every constant of the predator's algorithm (spec sections 2, 3 and 4) lives here, so a
predator node and a headless runner configure a brain from the same object, and
``validate()`` is the one place that says what a legal value is.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

FORECAST_MODELS = ("intelligent", "random")
RHO0_BOUNDS = ("none", "evader", "paper")


@dataclass(frozen=True)
class PredatorParams:
    """Parameters of one predator brain.

    Search (spec 2): ``radius`` is the perceptive radius (cells, Euclidean, torus-aware)
    of predators and evaders alike, and ``sight_through_obstacles`` the world's sight
    rule (both must equal the world's, since the forecast replays the evader's view);
    ``fallback`` switches our extension on: when the best local gain G falls below
    ``fallback_threshold`` (default 1: less than one fresh cell's worth) the robot heads
    for the cell of largest expectation.

    Forecast (spec 4): ``forecast_model`` 'intelligent' predicts the evader with its own
    model (pursuit_sim.capture_probability); 'random' is algorithm B's random-walk
    assumption, whose forecast is the evader's current cell (a symmetric random walk's
    expected next position).

    Potential field (item k1): ``xi`` (attraction), ``eta`` (repulsion), ``rho0`` (reach
    of the repulsion, cells between cell centres). ``rho0_bound`` applies the paper's
    bound rho0 <= min(d1, d2): 'paper' uses min(rho0, d1, d2) (d1 half the shortest gap
    between distinct obstacle blobs, d2 the evader's distance to the nearest obstacle);
    'evader' uses min(rho0, d2) only; 'none' uses rho0. The default is 'evader': on
    the default maps blobs lie one cell or a diagonal apart, d1 is 0.7-1.5, and rho >= 1
    then (almost) never repels, so the full bound leaves only bin a1; the d2 part keeps
    the reason for the bound (the evader's own cell is outside every repulsive zone). The defaults
    xi = 1, eta = 48, rho0 = 2 give a repulsion of 24 next to an obstacle, more than the
    attraction from anywhere on the default 36 x 25 torus (xi * d <= 21.9): a robot
    right behind an obstacle (seen from the evader) is in bin a2 (F < 0), everyone else
    in a1; on the default maps that is about 3-4% of robot-evader pairs.

    Ability and cost (items k4, k5): Eli = clip(alpha * Cab + beta), beta
    ``beta_spare`` when spare and ``beta_busy`` when busy; cost = ``step_cost`` *
    path length + ``comm_cost`` + the accrued ``failure_penalty`` / ``exit_penalty``
    (ours: 1, 1, 10, 10; with Rew = 20 R^2 these spread Rev over the bins d1..d3).

    Target conflicts (spec 4): the contribution P = k1 dDC + k2 dOC + k3 dEC uses the
    weights ``k_dc``, ``k_oc``, ``k_ec`` (the paper's k1..k3 of P, not the items k1..k6).

    Interception (ours, ``intercept.py``; switch ``intercept``): a member behind an
    evader that has fled in a straight line for ``intercept_after`` consecutive ticks
    can never close the gap (both move one cell a tick); it heads for the point where
    it meets the evader head-on instead, the other way round on a torus lane. Default
    10 ticks: over seeds 0..159 of the default setting no episode is censored for any
    value from 3 to 40; 3 to 6 turn members round on the short straight runs of an
    ordinary chase (mean capture time +10 to +40 %), 10 to 25 are equally good.

    ``capture_step`` (ours): a team member whose single step completes a capture of any
    evader (by its forecast, the other predators taken to stay) takes that step instead
    of its own; a member of one team parked next to another team's evader no longer
    shields it from its own team's approach.
    """

    radius: float = 3.0
    sight_through_obstacles: bool = True
    fallback: bool = True
    fallback_threshold: float = 1.0
    forecast_model: str = "intelligent"
    xi: float = 1.0
    eta: float = 48.0
    rho0: float = 2.0
    rho0_bound: str = "evader"
    alpha: float = 0.8
    beta_spare: float = 0.2
    beta_busy: float = -0.2
    step_cost: float = 1.0
    comm_cost: float = 1.0
    failure_penalty: float = 10.0
    exit_penalty: float = 10.0
    k_dc: float = 1.0 / 3.0
    k_oc: float = 1.0 / 3.0
    k_ec: float = 1.0 / 3.0
    intercept: bool = True
    intercept_after: int = 10
    capture_step: bool = True

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> PredatorParams:
        """Build from a dict (e.g. node parameters); unknown keys are an error."""
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - names)
        if unknown:
            raise ValueError(f"unknown predator parameter(s): {', '.join(unknown)}")
        return cls(**dict(values))

    def validate(self) -> PredatorParams:
        """Raise ValueError (one line: parameter and allowed range); return self if ok."""
        _check_positive("radius", self.radius)
        _check_bool("sight_through_obstacles", self.sight_through_obstacles)
        _check_bool("fallback", self.fallback)
        _check_real("fallback_threshold", self.fallback_threshold, 0.0, math.inf)
        _check_choice("forecast_model", self.forecast_model, FORECAST_MODELS)
        _check_positive("xi", self.xi)
        _check_real("eta", self.eta, 0.0, math.inf)
        _check_positive("rho0", self.rho0)
        _check_choice("rho0_bound", self.rho0_bound, RHO0_BOUNDS)
        _check_real("alpha", self.alpha, 0.0, 1.0)
        _check_real("beta_spare", self.beta_spare, 0.0, 1.0)
        _check_real("beta_busy", self.beta_busy, -1.0, 0.0)
        for name in ("step_cost", "comm_cost", "failure_penalty", "exit_penalty",
                     "k_dc", "k_oc", "k_ec"):
            _check_real(name, getattr(self, name), 0.0, math.inf)
        _check_bool("intercept", self.intercept)
        _check_int("intercept_after", self.intercept_after, 1)
        _check_bool("capture_step", self.capture_step)
        return self


def _fail(message: str) -> None:
    raise ValueError(f"PredatorParams.{message}")


def _is_real(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check_real(name: str, value: Any, low: float, high: float) -> None:
    if not _is_real(value) or math.isnan(value) or not low <= value <= high:
        _fail(f"{name} must be a number in [{low:g}, {high:g}], got {value!r}")


def _check_int(name: str, value: Any, low: int) -> None:
    if not isinstance(value, int) or isinstance(value, bool) or value < low:
        _fail(f"{name} must be an integer >= {low}, got {value!r}")


def _check_positive(name: str, value: Any) -> None:
    if not _is_real(value) or not math.isfinite(value) or value <= 0:
        _fail(f"{name} must be a finite number > 0, got {value!r}")


def _check_bool(name: str, value: Any) -> None:
    if not isinstance(value, bool):
        _fail(f"{name} must be true or false, got {value!r}")


def _check_choice(name: str, value: Any, choices: tuple[str, ...]) -> None:
    if value not in choices:
        _fail(f"{name} must be one of {', '.join(choices)}, got {value!r}")
