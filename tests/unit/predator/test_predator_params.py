"""PredatorParams: spec defaults, one-line validation errors, mapping construction."""

from __future__ import annotations

import pytest

from pursuit_predator.params import PredatorParams

pytestmark = pytest.mark.unit


def test_defaults_are_the_specs_and_valid():
    p = PredatorParams().validate()
    assert (p.radius, p.alpha, p.beta_spare, p.beta_busy) == (3.0, 0.8, 0.2, -0.2)
    assert p.forecast_model == "intelligent"
    assert p.fallback is True
    assert (p.intercept, p.intercept_after, p.capture_step) == (True, 10, True)


@pytest.mark.parametrize(("field", "value", "message"), [
    ("radius", 0.0, "radius must be a finite number > 0"),
    ("alpha", 1.5, "alpha must be a number in [0, 1]"),
    ("beta_spare", -0.1, "beta_spare must be a number in [0, 1]"),
    ("beta_busy", 0.2, "beta_busy must be a number in [-1, 0]"),
    ("forecast_model", "psychic", "forecast_model must be one of intelligent, random"),
    ("rho0_bound", "always", "rho0_bound must be one of none, evader, paper"),
    ("fallback", 1, "fallback must be true or false"),
    ("eta", float("nan"), "eta must be a number in [0, inf]"),
    ("step_cost", -1.0, "step_cost must be a number in [0, inf]"),
    ("k_ec", -0.5, "k_ec must be a number in [0, inf]"),
    ("intercept", 1, "intercept must be true or false"),
    ("intercept_after", 0, "intercept_after must be an integer >= 1"),
    ("intercept_after", 2.5, "intercept_after must be an integer >= 1"),
    ("capture_step", "yes", "capture_step must be true or false"),
])
def test_validate_names_parameter_and_range(field, value, message):
    with pytest.raises(ValueError) as err:
        PredatorParams(**{field: value}).validate()
    text = str(err.value)
    assert message in text
    assert "\n" not in text


def test_from_mapping_rejects_unknown_keys():
    assert PredatorParams.from_mapping({"xi": 2.0}).xi == 2.0
    with pytest.raises(ValueError, match="unknown predator parameter"):
        PredatorParams.from_mapping({"zeta": 1.0})
