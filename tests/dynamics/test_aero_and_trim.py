"""Differentiable tables (B-spline and linear interpolants) and steady flight (trim)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from saccon_fdm.dynamics import InterpolantAero, RigidBodyModel, TableAero, table_difference
from saccon_fdm.dynamics.aero import aero_model, envelope_bounds
from saccon_fdm.dynamics.eom import control_vector, flight_state
from saccon_fdm.dynamics.steady import trim_steady
from saccon_fdm.flight.trim import trim_level_flight


def test_linear_interpolant_reproduces_the_tables(tables):
    diff = table_difference(tables, "linear", points_per_cell=2)
    assert max(diff.values()) < 1e-12


def test_bspline_interpolant_is_close_to_the_tables(tables):
    """B-spline vs the JSBSim tables, max abs per coefficient (measured on the embedded
    low-fidelity tables; the bound guards against a broken fit, it is not a property of splines).
    """
    diff = table_difference(tables, "bspline", points_per_cell=2)
    assert all(np.isfinite(v) for v in diff.values())
    assert diff["CL_baseline"] < 0.01 and diff["Cm_baseline"] < 0.005
    assert max(diff.values()) < 0.05, diff


def test_bspline_equals_the_tables_at_breakpoints(tables):
    aero = InterpolantAero(tables, "bspline")
    exact = TableAero(tables)
    for a in (-5.0, 0.0, 7.0, 13.0):
        got = aero.coefficients(0.2, math.radians(a), math.radians(2.0), math.radians(3.0), 0.0, 0.0, 0.0)
        ref = exact.coefficients(0.2, math.radians(a), math.radians(2.0), math.radians(3.0), 0.0, 0.0, 0.0)
        for k in ref:
            assert float(got[k]) == pytest.approx(ref[k], abs=1e-9)


def test_unknown_aero_method_names_the_allowed(tables):
    with pytest.raises(ValueError, match="allowed"):
        aero_model(tables, "cubic")


def test_envelope_bounds_in_radians(tables):
    b = envelope_bounds(tables, 0.5)
    assert b["alpha"][0] == pytest.approx(math.radians(-14.5))
    assert b["alpha"][1] == pytest.approx(math.radians(29.5))


@pytest.mark.parametrize("vectoring, speed", [(True, 84.7), (False, 79.2)])
def test_level_trim_is_an_equilibrium_of_the_equations(tables, aircraft, vectoring, speed):
    """The level trim (Table 6.1 cases) balances, in the body-axis form theta = alpha,
    X - W sin(theta) = Z + W cos(theta) = M = 0 to 1e-9 W (and W c_ref), and all twelve derivatives
    but x' vanish (|f| < 1e-8): the symmetric reduction leaves the lateral equations satisfied.
    """
    trim = trim_level_flight(aircraft, tables, speed, 305.0, vectoring=vectoring)
    assert trim.converged, trim.message
    model = RigidBodyModel(aircraft, TableAero(tables))
    alpha = math.radians(trim.alpha_deg)
    x = flight_state(trim.speed_mps, alpha, altitude=305.0, attitude=(0.0, math.radians(trim.theta_deg), 0.0))
    u = control_vector(trim.throttle, math.radians(trim.tv_pitch_deg))
    ld = model.loads(x, u)
    w = aircraft.weight
    assert abs(ld.force[0] - w * math.sin(alpha)) < 1e-9 * w
    assert abs(ld.force[2] + w * math.cos(alpha)) < 1e-9 * w
    assert abs(ld.moment[1]) < 1e-9 * w * aircraft.reference.chord
    f = model.numpy_derivatives(x, u)
    assert np.abs(f[2:]).max() < 1e-8
    assert trim.theta_deg == trim.alpha_deg and (vectoring or trim.tv_pitch_deg == 0.0)


def test_level_trim_reports_the_steady_solution(tables, aircraft):
    """trim_level_flight is trim_steady at zero bank: same alpha, throttle, eta_theta and speed."""
    ours = trim_steady(RigidBodyModel(aircraft, TableAero(tables)), 80.0, 305.0, vectoring=True)
    ref = trim_level_flight(aircraft, tables, 80.0, 305.0, vectoring=True)
    assert (ours.alpha_deg, ours.throttle, ours.tv_pitch_deg, ours.speed_mps) == (ref.alpha_deg, ref.throttle,
                                                                                 ref.tv_pitch_deg, ref.speed_mps)


def test_steady_turn_is_an_equilibrium(tables, aircraft):
    """A 15 deg banked level turn: all derivatives but the position and heading vanish, the turn
    rate is g tan(phi) / V to 1 %, and the load factor is about 1 / cos(phi).
    """
    model = RigidBodyModel(aircraft, TableAero(tables))
    turn = trim_steady(model, 80.0, 305.0, bank_deg=15.0)
    assert turn.converged, turn.message
    f = model.numpy_derivatives(turn.state, turn.controls)
    assert np.abs(f[3:11]).max() < 1e-8
    assert abs(f[2]) < 1e-7
    assert math.radians(turn.turn_rate_deg_s) == pytest.approx(9.80665 * math.tan(math.radians(15.0)) / 80.0, rel=0.01)
    assert turn.load_factor == pytest.approx(1.0 / math.cos(math.radians(15.0)), rel=0.02)
    assert f[11] == pytest.approx(math.radians(turn.turn_rate_deg_s), rel=1e-9)


def test_trim_rejects_bad_input(tables, aircraft):
    model = RigidBodyModel(aircraft, TableAero(tables))
    with pytest.raises(ValueError, match="bank_deg"):
        trim_steady(model, 80.0, 305.0, bank_deg=85.0)


def test_table_aero_equals_the_table_lookups_inside_and_defers_to_them_outside(tables):
    """TableAero's compiled path (linear CasADi interpolants inside the envelope) against the
    tables' own multilinear look-ups at 200 seeded random conditions: equal to 1e-15 (round-off;
    measured 3e-17); outside the envelope the tables raise, or clamp as JSBSim does.
    """
    from saccon_fdm.sources.base import AeroConditions
    from saccon_fdm.tables.table import EnvelopeError

    rng = np.random.default_rng(7)
    env = tables.envelope
    fast = TableAero(tables)
    for _ in range(200):
        m = rng.uniform(*env["mach"])
        a, b, d = (math.radians(rng.uniform(*env[k])) for k in ("alpha_deg", "beta_deg", "delta_ail_deg"))
        p, q, r = rng.normal(scale=0.05, size=3)
        got = fast.coefficients(m, a, b, d, p, q, r)
        ref = tables.coefficients(AeroConditions(mach=m, alpha=a, beta=b, delta_ail=d, p_hat=p, q_hat=q,
                                                 r_hat=r)).as_dict()
        assert max(abs(got[k] - float(ref[k][0])) for k in ref) < 1e-15
    outside = (0.2, math.radians(env["alpha_deg"][1] + 5.0), 0.0, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(EnvelopeError):
        fast.coefficients(*outside)
    clamped = TableAero(tables, on_outside="clamp").coefficients(*outside)
    edge = fast.coefficients(0.2, math.radians(env["alpha_deg"][1]), 0.0, 0.0, 0.0, 0.0, 0.0)
    assert clamped == pytest.approx(edge, abs=1e-12)
