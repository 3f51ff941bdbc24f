"""Bad settings and bad problem descriptions raise errors naming the field, value and what is allowed."""

import dataclasses

import numpy as np
import pytest

from saccon_fdm.optimal import (
    Control,
    Event,
    Guess,
    IpoptSettings,
    LGLTranscription,
    PathConstraint,
    RefinementSettings,
    State,
    TimeSpec,
    problems,
    settings_from_mapping,
)


@pytest.mark.parametrize("kwargs, message", [
    ({"max_iter": -1}, r"IpoptSettings.max_iter = -1: must be >= 0"),
    ({"tol": 0.0}, r"IpoptSettings.tol = 0.0: must be > 0"),
    ({"linear_solver": "umfpack"}, r"IpoptSettings.linear_solver = 'umfpack': allowed values are \['mumps'"),
    ({"hessian": "bfgs"}, r"IpoptSettings.hessian = 'bfgs': allowed values are \['exact', 'limited-memory'\]"),
    ({"symbolic": "sx"}, r"IpoptSettings.symbolic = 'sx': allowed values are \['SX', 'MX'\]"),
    ({"print_level": 13}, r"IpoptSettings.print_level = 13: must be <= 12 \(allowed \[0, 12\]\)"),
    ({"expand": "yes"}, r"IpoptSettings.expand = 'yes': must be True or False"),
    ({"max_iter": 2.5}, r"IpoptSettings.max_iter = 2.5: must be an integer"),
    ({"extra": ["tol"]}, r"IpoptSettings.extra = \['tol'\]: must map IPOPT option names to values"),
])
def test_bad_ipopt_settings(kwargs, message):
    with pytest.raises(ValueError, match=message):
        IpoptSettings(**kwargs)


def test_unknown_settings_key_lists_valid_keys():
    with pytest.raises(ValueError, match=r"unknown IpoptSettings keys \['maxiter'\]; valid keys are \['max_iter'"):
        settings_from_mapping(IpoptSettings, {"maxiter": 10})
    assert settings_from_mapping(RefinementSettings, {"tolerance": 1e-5}).tolerance == 1e-5


def test_settings_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        IpoptSettings().tol = 1.0


@pytest.mark.parametrize("kwargs, message", [
    ({"nodes_per_segment": 1}, r"nodes_per_segment entry 1 is not allowed; use an integer in 2..400"),
    ({"segments": 0}, r"segments=0 must be >= 1"),
    ({"segments": [0.0, 0.6, 0.5, 1.0]}, r"breakpoints=\(0.0, 0.6, 0.5, 1.0\) must increase strictly"),
    ({"segments": 2, "nodes_per_segment": [5, 6, 7]}, r"nodes_per_segment has 3 entries; 2 segments need one each"),
])
def test_bad_grid(kwargs, message):
    with pytest.raises(ValueError, match=message):
        LGLTranscription(**kwargs)


def test_bad_refinement_settings():
    with pytest.raises(ValueError, match=r"RefinementSettings.max_nodes = 3: must be >= min_nodes \(4\)"):
        RefinementSettings(min_nodes=4, max_nodes=3)


@pytest.mark.parametrize("build, message", [
    (lambda: State("x", lower=2.0, upper=1.0), r"State 'x': lower=2.0 must be <= upper=1.0"),
    (lambda: State("x", upper=1.0, initial=3.0), r"State 'x' initial=3.0 lies outside its bounds"),
    (lambda: State("x", scale=0.0), r"State 'x' scale=0.0 must be a finite number > 0"),
    (lambda: State("x", final=(2.0, 1.0)), r"State 'x' final=\(2.0, 1.0\) needs lower <= upper"),
    (lambda: Control("u", lower=1.0, upper=0.0), r"Control 'u': lower=1.0 must be <= upper=0.0"),
    (lambda: TimeSpec(initial=0.0), r"TimeSpec needs both initial and final"),
    (lambda: TimeSpec(initial=5.0, final=(1.0, 2.0)), r"TimeSpec final=\(1.0, 2.0\) ends before initial=5.0"),
    (lambda: PathConstraint("g", lambda x, u, t, p: x, lower=[0, 1], size=3),
     r"PathConstraint 'g': lower/upper need 3 values"),
    (lambda: Event("e", "not callable"), r"Event 'e' function='not callable' must be callable"),
])
def test_bad_problem_pieces(build, message):
    with pytest.raises((ValueError, TypeError), match=message):
        build()


def test_phase_checks():
    base = problems.double_integrator()
    with pytest.raises(ValueError, match=r"names must be unique; repeated: \['s'\]"):
        dataclasses.replace(base, controls=(Control("s"),))
    with pytest.raises(ValueError, match="Phase needs a cost"):
        dataclasses.replace(base, mayer=None)
    with pytest.raises(KeyError, match=r"unknown variable 'w'; states \['s', 'v'\]"):
        base.index("w")


def test_dynamics_of_wrong_size_raise_naming_the_function():
    bad = dataclasses.replace(problems.double_integrator(), dynamics=lambda x, u, t, p: [x[1]])
    with pytest.raises(ValueError, match=r"Phase dynamics returned shape \(1, 1\); expected 2 entries"):
        LGLTranscription(1, 5).solve(bad)


def test_bad_guess_and_interpolation_range():
    with pytest.raises(ValueError, match="strictly increasing"):
        Guess(np.array([1.0, 0.0]), np.zeros((2, 2)), np.zeros((2, 1)))
    g = Guess(np.array([0.0, 1.0]), np.zeros((2, 3)), np.zeros((2, 1)))
    with pytest.raises(ValueError, match="Guess has 3 states and 1 controls; the phase has 2 and 1"):
        LGLTranscription(1, 5).solve(problems.double_integrator(), guess=g)
    sol = LGLTranscription(2, 6).solve(problems.double_integrator())
    with pytest.raises(ValueError, match=r"interpolation times must lie in \[t0, tf\]"):
        sol.interpolate([sol.tf + 1.0])
    with pytest.raises(ValueError, match=r"values='rates' is not allowed"):
        sol.interpolate([0.0], "rates")
