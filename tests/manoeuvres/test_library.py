"""The manoeuvre library: names, validation, problem building."""

from __future__ import annotations

import math

import pytest

from saccon_fdm.manoeuvres import LIBRARY, ManoeuvreSpec, PlanSettings, get_spec, names
from saccon_fdm.manoeuvres.check import CheckSettings
from saccon_fdm.manoeuvres.problem import build_problem
from saccon_fdm.manoeuvres.spec import RateLimits
from saccon_fdm.tables.io import load_tables


@pytest.fixture(scope="module")
def tables():
    return load_tables(None)


def test_library_has_the_thesis_names():
    assert names() == ["trim", "pull-up", "immelmann", "turn-90", "lazy-eight-slow", "lazy-eight-fast"]


def test_unknown_name_lists_the_known_ones():
    with pytest.raises(KeyError, match="known"):
        get_spec("barrel-roll")


def test_unknown_bound_key_names_the_allowed():
    with pytest.raises(ValueError, match="allowed"):
        ManoeuvreSpec(name="x", description="", bounds={"aoa": (0, 1)})


def test_bad_duration_and_objective_are_rejected():
    with pytest.raises(ValueError, match="duration_s"):
        ManoeuvreSpec(name="x", description="", duration_s=(10.0, 5.0))
    with pytest.raises(ValueError, match="objective"):
        ManoeuvreSpec(name="x", description="", objective="max_fun")


def test_specs_are_editable_copies():
    spec = get_spec("pull-up").with_changes(duration_s=(20.0, 20.0))
    assert spec.duration_s == (20.0, 20.0) and get_spec("pull-up").duration_s == (15.0, 15.0)
    with pytest.raises(ValueError):
        get_spec("pull-up").with_changes(effort_weight=-1.0)


@pytest.mark.parametrize("name", list(LIBRARY))
def test_every_spec_builds_from_a_trim(tables, name):
    """Each manoeuvre starts from a converged trim that satisfies its own bounds."""
    problem = build_problem(get_spec(name), tables)
    assert problem.trim.converged
    x0 = problem.initial_state
    for s, v in zip(problem.phase.states, x0):
        assert s.lower - 1e-9 <= v <= s.upper + 1e-9, s.name


def test_relative_bounds_are_about_the_trim(tables):
    problem = build_problem(get_spec("pull-up"), tables)
    alpha = problem.phase.states[4]
    a0 = problem.initial_state[4]
    assert alpha.lower == pytest.approx(a0 - math.radians(4.0)) and alpha.upper == pytest.approx(a0 + math.radians(4.0))
    h = problem.phase.states[2]
    assert h.final == pytest.approx((problem.initial_state[2] - 295.0,) * 2)


@pytest.mark.parametrize("build, message", [
    (lambda: PlanSettings(refine_target=0.0), r"PlanSettings.refine_target = 0.0: must be > 0.0 \(allowed \(0, 1\]\)"),
    (lambda: PlanSettings(max_iter=0), r"PlanSettings.max_iter = 0: must be >= 1"),
    (lambda: PlanSettings(polish="yes"), r"PlanSettings.polish = 'yes': must be True or False"),
    (lambda: PlanSettings(aero_method="cubic"), r"PlanSettings.aero_method = 'cubic': allowed values are \['bspline'"),
    (lambda: CheckSettings(dt=1.0), r"CheckSettings.dt = 1.0: must be <= 0.05"),
    (lambda: RateLimits(tv_deg_s=0.0), r"RateLimits.tv_deg_s = 0.0: must be > 0.0"),
    (lambda: ManoeuvreSpec(name="x", description="", speed_mps=5.0), r"ManoeuvreSpec.speed_mps = 5.0: must be >= 10"),
    (lambda: ManoeuvreSpec(name="x", description="", segments=2.5),
     r"ManoeuvreSpec.segments = 2.5: must be an integer"),
])
def test_bad_settings_name_the_field_the_value_and_what_is_allowed(build, message):
    with pytest.raises(ValueError, match=message):
        build()


def test_the_linear_table_polish_is_opt_in():
    """The re-solve on the kinked linear tables cycles without converging on every manoeuvre with
    active bounds (docs/optimal.md), so the plan does not run it unless asked (``--polish``).
    """
    from saccon_fdm.cli.main import build_parser

    assert PlanSettings().polish is False
    parser = build_parser()
    assert parser.parse_args(["plan", "turn-90"]).polish is None
    assert parser.parse_args(["plan", "turn-90", "--polish"]).polish is True
    assert parser.parse_args(["plan", "turn-90", "--no-polish"]).polish is False
